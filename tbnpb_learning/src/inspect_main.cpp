// rosrun tbnpb_learning inspect MODEL.tbnpb: what a model file holds.
#include <cstdio>
#include <string>

#include "tbnpb_core/model_io.h"
#include "tbnpb_core/pca.h"

using namespace tbnpb;

int main(int argc, char** argv) {
  if (argc != 2 || std::string(argv[1]) == "--help") {
    std::fprintf(argc == 2 ? stdout : stderr,
                 "usage: rosrun tbnpb_learning inspect MODEL.tbnpb\n"
                 "Prints the dimensions, layers, joint names, PB table (with its PCA), normalisation and\n"
                 "training metadata of a model file; exits 1 with the reason if the file is refused.\n");
    return argc == 2 ? 0 : 2;
  }
  try {
    const TbnpbModel m = loadModel(argv[1]);
    std::printf("model       %s\nformat      version %u, float%zu weights\n", argv[1], kModelFormatVersion,
                8 * sizeof(Scalar));
    std::printf("dims        u %d, p %d, output 3 [m] in frame %s\nlayers     ", m.dimU(), m.dimP(),
                m.frame_id.c_str());
    for (int s : m.network().layerSizes()) std::printf(" %d", s);
    std::printf("  (%s, %zu parameters)\njoints     ", activationName(m.network().activation()).c_str(),
                m.network().numParameters());
    for (const auto& j : m.joint_names) std::printf(" %s", j.c_str());
    std::printf("\nPB table    %d grasping states\n", m.pbTable().size());
    Pca r;
    if (m.pbTable().size() > 0 && m.dimP() > 0) r = pca(m.pbTable().values, 2);
    for (int k = 0; k < m.pbTable().size(); ++k) {
      std::printf("  %-16s p =", m.pbTable().labels[static_cast<size_t>(k)].c_str());
      for (int i = 0; i < m.dimP(); ++i) std::printf(" %9.4f", m.pbTable().values(i, k));
      if (r.projected.size() > 0) std::printf("   PCA (%8.4f, %8.4f)", r.projected(0, k), r.projected(1, k));
      std::printf("\n");
    }
    const Normalization& n = m.normalization();
    std::printf("normalisation (input = (x - mean) / std; tip = out * std + mean)\n  input mean ");
    for (int i = 0; i < n.input_mean.size(); ++i) std::printf(" %.4g", n.input_mean[i]);
    std::printf("\n  input std  ");
    for (int i = 0; i < n.input_std.size(); ++i) std::printf(" %.4g", n.input_std[i]);
    std::printf("\n  tip mean    %.4f %.4f %.4f [m]\n  tip std     %.4f %.4f %.4f [m]\nmetadata\n", n.output_mean[0],
                n.output_mean[1], n.output_mean[2], n.output_std[0], n.output_std[1], n.output_std[2]);
    for (const auto& kv : m.metadata) std::printf("  %-20s %s\n", kv.first.c_str(), kv.second.c_str());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "inspect: %s\n", e.what());
    return 1;
  }
  return 0;
}
