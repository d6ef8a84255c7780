// Benchmark of the fused tool-tip detector against the straightforward PCL pipeline (reference.h) on 640x480
// organised XYZRGB frames with a tool tip and clutter, both in this process, pinned to one core.
// Prints one JSON line.
//   rosrun tbnpb_perception bench [--frames N] [--reference-frames M] [--quick] [--no-pin]
#include <sched.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "tbnpb_perception/reference.h"
#include "tbnpb_perception/synthetic_scene.h"
#include "tbnpb_perception/tool_tip.h"

using namespace tbnpb_perception;

namespace {

double percentile(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  const std::size_t k = std::min(v.size() - 1, static_cast<std::size_t>(q * (v.size() - 1) + 0.5));
  return v[k];
}

template <class F>
std::vector<double> timeMs(int frames, int n_scenes, F&& run) {
  for (int i = 0; i < std::min(frames, 3); ++i) run(i % n_scenes);  // warm-up
  std::vector<double> ms;
  ms.reserve(frames);
  for (int i = 0; i < frames; ++i) {
    const auto t0 = std::chrono::steady_clock::now();
    run(i % n_scenes);
    ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
  }
  return ms;
}

}  // namespace

int main(int argc, char** argv) {
  int frames = 400, ref_frames = 40;
  bool pin = true;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--frames" && i + 1 < argc) {
      frames = std::atoi(argv[++i]);
    } else if (a == "--reference-frames" && i + 1 < argc) {
      ref_frames = std::atoi(argv[++i]);
    } else if (a == "--quick") {
      frames = 40;
      ref_frames = 5;
    } else if (a == "--no-pin") {
      pin = false;
    } else {
      std::fprintf(stderr, "usage: %s [--frames N] [--reference-frames M] [--quick] [--no-pin]\n", argv[0]);
      return 2;
    }
  }
  if (frames < 1 || ref_frames < 1) {
    std::fprintf(stderr, "bench: --frames and --reference-frames need a positive count\n");
    return 2;
  }
  int cpu = -1;
  if (pin) {  // one core: the last one this process may run on
    cpu_set_t set;
    if (sched_getaffinity(0, sizeof(set), &set) == 0) {
      for (int c = CPU_SETSIZE - 1; c >= 0; --c) {
        if (CPU_ISSET(c, &set)) {
          cpu = c;
          break;
        }
      }
      CPU_ZERO(&set);
      CPU_SET(cpu, &set);
      if (sched_setaffinity(0, sizeof(set), &set) != 0) cpu = -1;
    }
  }

  // Four frames, the tip in different places among the same clutter and a smaller red distractor.
  const Eigen::Vector3f tips[] = {
      {0.05f, -0.05f, 0.9f}, {-0.1f, 0.0f, 1.0f}, {0.15f, -0.1f, 0.8f}, {0.0f, 0.05f, 1.1f}};
  std::vector<Scene> scenes;
  for (int s = 0; s < 4; ++s) {
    SceneParams sp;
    sp.seed = 10 + s;
    sp.tip_center = tips[s];
    scenes.push_back(makeScene(sp));
  }
  DetectorParams params;
  params.filter.hsv.h_min = 340.f;
  params.filter.hsv.h_max = 20.f;
  params.filter.hsv.s_min = 0.5f;
  params.filter.hsv.v_min = 0.4f;
  params.filter.region.max_range = 5.f;  // as the launch file's defaults
  params.cluster.tolerance = 0.02f;
  params.cluster.min_size = 30;
  params.cluster.max_size = 100000;

  ToolTipDetector detector(params);
  double max_diff = 0.0, max_truth = 0.0;
  std::size_t filtered = 0, cluster = 0;
  for (const Scene& s : scenes) {
    const TipResult a = detector.detect(viewOf(*s.cloud));
    const TipResult b = referenceDetect(s.cloud, params);
    if (!a.found() || !b.found()) {
      std::fprintf(stderr, "bench: no tip found (%s / %s)\n", toString(a.status), toString(b.status));
      return 1;
    }
    max_diff = std::max(max_diff, (a.centroid - b.centroid).norm());
    max_truth = std::max(max_truth, (a.centroid - s.tip_centroid).norm());
    filtered += a.num_filtered;
    cluster += a.cluster_size;
  }

  volatile double sink = 0.0;
  const std::vector<double> fused =
      timeMs(frames, 4, [&](int s) { sink = sink + detector.detect(viewOf(*scenes[s].cloud)).centroid.x(); });
  const std::vector<double> ref =
      timeMs(ref_frames, 4, [&](int s) { sink = sink + referenceDetect(scenes[s].cloud, params).centroid.x(); });

  const double f50 = percentile(fused, 0.5), f99 = percentile(fused, 0.99);
  const double r50 = percentile(ref, 0.5), r99 = percentile(ref, 0.99);
  std::printf(
      "{\"bench\": \"tbnpb_perception\", \"frame\": \"640x480 organised XYZRGB, tool tip + clutter\", "
      "\"cpu\": %d, \"frames\": {\"fused\": %d, \"reference\": %d}, "
      "\"fused_p50_ms\": %.3f, \"fused_p99_ms\": %.3f, \"reference_p50_ms\": %.3f, \"reference_p99_ms\": %.3f, "
      "\"ratio_p50\": %.4f, \"ratio_p99\": %.4f, \"filtered_points\": %zu, \"tip_cluster_points\": %zu, "
      "\"max_fused_vs_reference_mm\": %.4f, \"max_fused_vs_truth_mm\": %.3f}\n",
      cpu, frames, ref_frames, f50, f99, r50, r99, f50 / r50, f99 / r99, filtered / 4, cluster / 4, 1e3 * max_diff,
      1e3 * max_truth);
  return 0;
}
