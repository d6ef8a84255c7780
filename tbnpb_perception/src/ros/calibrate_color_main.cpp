// rosrun tbnpb_perception calibrate_color --out FILE [options]: fits the colour filter's HSV bounds to a cloth held
// in front of the head camera and writes them into a perception parameter file (tbnpb_perception/color_calibration.h
// does the work; this is the shell: the cloud, tf, the command line, the report).
#include <geometry_msgs/PointStamped.h>
#include <ros/package.h>
#include <ros/ros.h>
#include <sensor_msgs/PointCloud2.h>
#include <tf2_geometry_msgs/tf2_geometry_msgs.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_listener.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <deque>
#include <fstream>
#include <memory>
#include <mutex>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "tbnpb_perception/color_calibration.h"
#include "tbnpb_perception/ros/cloud_bridge.h"
#include "tbnpb_perception/tool_tip.h"

namespace tp = tbnpb_perception;

namespace {

const char* kUsage =
    "usage: rosrun tbnpb_perception calibrate_color --out FILE [options]\n"
    "\n"
    "Fits the colour filter's HSV bounds (h_min .. v_max) to a cloth held in front of the head camera and writes\n"
    "them into a copy of a perception parameter file. The cloth's points are either those within a radius of a\n"
    "point you give (--point), or the cluster nearest to the camera in the middle of the image (the default).\n"
    "\n"
    "  --out FILE              the parameter file to write (atomically; nothing is written on failure)\n"
    "  --input TOPIC           the camera's cloud (/kinect_head/depth_registered/points)\n"
    "  --frames N              frames to take (10)\n"
    "  --timeout S             [s, wall] to wait for them (30)\n"
    "  --point X Y Z           the cloth's centre [m] in --frame (base_link) ...\n"
    "  --frame F\n"
    "  --radius R              ... and the points within R [m] of it (0.05)\n"
    "  --window F              no --point: the central window, this fraction of the image's width and height (0.25)\n"
    "  --min-depth D           ... its points between these depths [m] along the optical axis (0.3 .. 1.5) ...\n"
    "  --max-depth D\n"
    "  --cluster-tolerance T   ... clustered (0.02 m): the nearest cluster of at least --min-points is the cloth\n"
    "  --low-percentile P      the bounds are these percentiles of the cloth's colours (2 .. 98) ...\n"
    "  --high-percentile P\n"
    "  --hue-margin DEG        ... widened by these margins (10 deg, 0.1, 0.1)\n"
    "  --saturation-margin M\n"
    "  --value-margin M\n"
    "  --hue-window DEG        the cloth's colour: the selected points within this of the commonest hue (20);\n"
    "                          grey ones (below 0.15 saturation) and other colours are left out of the fit\n"
    "  --min-points N          fewer cloth points than this in all the frames together is an error (50)\n"
    "  --base FILE             the file the other parameters are taken from ($(rospack find\n"
    "                          tbnpb_perception)/config/tool_tip_perception.yaml)\n"
    "  --force                 write the file even when the check below fails\n"
    "\n"
    "Check: the detector (the nodelet's code) runs on the frames with the fitted bounds; unless its tip is found\n"
    "in at least half of them within 5 cm of the selected points' centre, nothing is written (exit 1).\n";

struct Args {
  std::string out, input = "/kinect_head/depth_registered/points", frame = "base_link", base;
  int frames = 10;
  double timeout = 30.0, radius = 0.05;
  bool have_point = false, force = false;
  double point[3] = {0, 0, 0};
  tp::CentreSelection centre;
  tp::CalibrationParams calib;
};

double number(const std::string& s, const std::string& what) {
  char* end = nullptr;
  const double v = std::strtod(s.c_str(), &end);
  if (s.empty() || *end != '\0' || !std::isfinite(v))
    throw std::invalid_argument(what + " needs a number, not '" + s + "'");
  return v;
}

Args parse(int argc, char** argv) {
  Args a;
  auto next = [&](int& i, const std::string& what) {
    if (i + 1 >= argc) throw std::invalid_argument(what + " needs a value");
    return std::string(argv[++i]);
  };
  for (int i = 1; i < argc; ++i) {
    const std::string s = argv[i];
    if (s == "-h" || s == "--help") {
      std::fputs(kUsage, stdout);
      std::exit(0);
    } else if (s == "--out") {
      a.out = next(i, s);
    } else if (s == "--input") {
      a.input = next(i, s);
    } else if (s == "--frames") {
      a.frames = static_cast<int>(number(next(i, s), s));
    } else if (s == "--timeout") {
      a.timeout = number(next(i, s), s);
    } else if (s == "--point") {
      for (int k = 0; k < 3; ++k) a.point[k] = number(next(i, s), s);
      a.have_point = true;
    } else if (s == "--frame") {
      a.frame = next(i, s);
    } else if (s == "--radius") {
      a.radius = number(next(i, s), s);
    } else if (s == "--window") {
      a.centre.window = static_cast<float>(number(next(i, s), s));
    } else if (s == "--min-depth") {
      a.centre.min_depth = static_cast<float>(number(next(i, s), s));
    } else if (s == "--max-depth") {
      a.centre.max_depth = static_cast<float>(number(next(i, s), s));
    } else if (s == "--cluster-tolerance") {
      a.centre.cluster.tolerance = static_cast<float>(number(next(i, s), s));
    } else if (s == "--low-percentile") {
      a.calib.low_percentile = static_cast<float>(number(next(i, s), s));
    } else if (s == "--high-percentile") {
      a.calib.high_percentile = static_cast<float>(number(next(i, s), s));
    } else if (s == "--hue-margin") {
      a.calib.hue_margin = static_cast<float>(number(next(i, s), s));
    } else if (s == "--hue-window") {
      a.calib.hue_window = static_cast<float>(number(next(i, s), s));
    } else if (s == "--saturation-margin") {
      a.calib.saturation_margin = static_cast<float>(number(next(i, s), s));
    } else if (s == "--value-margin") {
      a.calib.value_margin = static_cast<float>(number(next(i, s), s));
    } else if (s == "--min-points") {
      const double n = number(next(i, s), s);
      if (n < 1) throw std::invalid_argument("--min-points must be >= 1");
      a.calib.min_points = static_cast<std::size_t>(n);
    } else if (s == "--base") {
      a.base = next(i, s);
    } else if (s == "--force") {
      a.force = true;
    } else {
      throw std::invalid_argument("unknown argument '" + s + "'");
    }
  }
  if (a.out.empty()) throw std::invalid_argument("give --out FILE");
  if (a.frames < 1) throw std::invalid_argument("--frames must be >= 1");
  if (!(a.timeout > 0)) throw std::invalid_argument("--timeout must be > 0");
  if (!(a.radius > 0)) throw std::invalid_argument("--radius must be > 0");
  a.centre.cluster.min_size = static_cast<int>(std::min<std::size_t>(a.calib.min_points, 1000000));
  a.centre.cluster.max_size = 10000000;
  tp::validate(a.centre);
  tp::validate(a.calib);
  return a;
}

std::string readFile(const std::string& path) {
  std::ifstream f(path);
  if (!f) throw std::runtime_error("cannot read the base parameter file " + path);
  std::ostringstream s;
  s << f.rdbuf();
  return s.str();
}

std::string fmt(const char* f, double a, double b = 0, double c = 0) {
  char buf[256];
  std::snprintf(buf, sizeof(buf), f, a, b, c);
  return buf;
}

int run(const Args& args) {
  std::string base_path = args.base;
  if (base_path.empty()) {
    const std::string dir = ros::package::getPath("tbnpb_perception");
    if (dir.empty()) throw std::runtime_error("cannot find the package tbnpb_perception (give --base FILE)");
    base_path = dir + "/config/tool_tip_perception.yaml";
  }
  const std::string base = readFile(base_path);
  if (!ros::master::check()) throw std::runtime_error("no ROS master at " + ros::master::getURI());

  ros::NodeHandle nh;
  std::mutex mutex;
  std::deque<sensor_msgs::PointCloud2::ConstPtr> clouds;
  ros::Subscriber sub =
      nh.subscribe<sensor_msgs::PointCloud2>(args.input, 2, [&](const sensor_msgs::PointCloud2::ConstPtr& m) {
        std::lock_guard<std::mutex> lock(mutex);
        clouds.push_back(m);
      });
  tf2_ros::Buffer tf;
  tf2_ros::TransformListener listener(tf);

  std::printf("calibrate_color: %d frames of %s; the cloth: %s\n", args.frames, args.input.c_str(),
              args.have_point ? fmt("the points within %.3f m of (%.3f, ", args.radius, args.point[0])
                                    .append(fmt("%.3f, %.3f) in ", args.point[1], args.point[2]))
                                    .append(args.frame)
                                    .c_str()
                              : fmt("the nearest cluster in the central %.0f%% of the image, %.2f .. %.2f m deep",
                                    100.0 * args.centre.window, args.centre.min_depth, args.centre.max_depth)
                                    .c_str());
  std::fflush(stdout);

  struct Frame {
    sensor_msgs::PointCloud2::ConstPtr msg;
    Eigen::Vector3d centroid;  // of the selected points, cloud frame
    std::size_t selected = 0;
  };
  std::vector<Frame> frames;
  std::vector<tp::Hsv> cloth, others;
  std::size_t refused = 0;
  std::string last_refusal;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(args.timeout);
  while (ros::ok() && static_cast<int>(frames.size()) < args.frames) {
    if (std::chrono::steady_clock::now() > deadline) {
      std::string why = "got " + std::to_string(frames.size()) + " of " + std::to_string(args.frames) + " frames of " +
                        args.input + " in " + fmt("%.0f s", args.timeout);
      if (sub.getNumPublishers() == 0) why += " (nobody publishes it: is the camera running? --input)";
      if (refused > 0) why += "; " + std::to_string(refused) + " refused, the last: " + last_refusal;
      throw std::runtime_error(why);
    }
    ros::spinOnce();
    sensor_msgs::PointCloud2::ConstPtr msg;
    {
      std::lock_guard<std::mutex> lock(mutex);
      if (!clouds.empty()) {
        msg = clouds.front();
        clouds.pop_front();
      }
    }
    if (!msg) {
      ros::WallDuration(0.01).sleep();
      continue;
    }
    tp::CloudView view;
    std::string why;
    if (!tp::makeView(*msg, &view, &why)) {
      ++refused;
      last_refusal = why;
      continue;
    }
    std::vector<std::uint32_t> selected;
    if (args.have_point) {
      geometry_msgs::PointStamped p, q;
      p.header.frame_id = args.frame;
      p.header.stamp = msg->header.stamp;
      p.point.x = args.point[0];
      p.point.y = args.point[1];
      p.point.z = args.point[2];
      try {
        q = tf.transform(p, msg->header.frame_id, ros::Duration(1.0));
      } catch (const tf2::TransformException& e) {
        ++refused;
        last_refusal = "cannot put the point into the cloud's frame '" + msg->header.frame_id + "': " + e.what();
        continue;
      }
      selected = tp::pointsNear(
          view,
          Eigen::Vector3f(static_cast<float>(q.point.x), static_cast<float>(q.point.y), static_cast<float>(q.point.z)),
          static_cast<float>(args.radius));
    } else {
      if (view.height <= 1) throw std::runtime_error(args.input + " is not organised: give the cloth's --point");
      selected = tp::centreCluster(view, args.centre);
    }
    Frame f;
    f.msg = msg;
    f.centroid.setZero();
    std::vector<bool> is_selected(view.size(), false);
    for (std::uint32_t i : selected) {
      is_selected[i] = true;
      cloth.push_back(tp::hsvAt(view, i));
      f.centroid += view.xyz(i).cast<double>();
    }
    if (!selected.empty()) f.centroid /= static_cast<double>(selected.size());
    for (std::size_t i = 0; i < view.size(); i += 3) {  // every third of the rest: the background's colours
      if (!is_selected[i] && tp::finiteAt(view, i)) others.push_back(tp::hsvAt(view, i));
    }
    std::printf("  frame %zu: %zu cloth points\n", frames.size() + 1, selected.size());
    std::fflush(stdout);
    f.selected = selected.size();
    frames.push_back(f);  // (one without the cloth too: the fit says what is missing)
  }
  if (!ros::ok()) throw std::runtime_error("interrupted");

  const tp::HsvFit fit = tp::fitHsvRange(cloth, args.calib);
  const std::size_t cloth_pass = tp::countPassing(cloth, fit.range);
  const std::size_t others_pass = tp::countPassing(others, fit.range);
  const double cloth_share = 100.0 * cloth_pass / cloth.size();
  const double others_share = others.empty() ? 0.0 : 100.0 * others_pass / others.size();

  // the check: the detector with the fitted bounds (and its default region and clustering) on the frames
  tp::DetectorParams dp;
  dp.filter.hsv = fit.range;
  tp::ToolTipDetector detector(dp);
  int found = 0, near = 0, with_cloth = 0;
  double distance_sum = 0;
  for (const Frame& f : frames) {
    if (f.selected == 0) continue;
    ++with_cloth;
    tp::CloudView view;
    std::string why;
    if (!tp::makeView(*f.msg, &view, &why)) continue;
    const tp::TipResult r = detector.detect(view);
    if (!r.found()) continue;
    ++found;
    const double d = (r.centroid - f.centroid).norm();
    distance_sum += d;
    if (d < 0.05) ++near;
  }

  std::printf(
      "selected: %zu points in %zu frames, %zu with a hue, %zu of the cloth's colour (within %.0f deg of the "
      "commonest hue); background points sampled: %zu\n",
      cloth.size(), frames.size(), fit.hue_points, fit.cloth_points, args.calib.hue_window, others.size());
  std::printf("fitted: hue %.1f .. %.1f deg%s (centre %.1f, percentiles %.1f deg apart, +- %.1f margin)\n",
              fit.range.h_min, fit.range.h_max, fit.wraps() ? " (wraps through 0)" : "", fit.hue_centre, fit.hue_spread,
              args.calib.hue_margin);
  std::printf("        saturation %.3f .. %.3f (percentiles %.3f .. %.3f), value %.3f .. %.3f (%.3f .. %.3f)\n",
              fit.range.s_min, fit.range.s_max, fit.s_low, fit.s_high, fit.range.v_min, fit.range.v_max, fit.v_low,
              fit.v_high);
  std::printf(
      "passing: %zu of the selected points (%.1f%%; %.1f%% of the cloth's colour), %.2f%% of the background's\n",
      cloth_pass, cloth_share, 100.0 * cloth_pass / std::max<std::size_t>(1, fit.cloth_points), others_share);
  std::printf(
      "check: the detector found a tip in %d of the %d frames with the cloth, %d within 5 cm of it (mean %.1f mm)\n",
      found, with_cloth, near, found ? 1e3 * distance_sum / found : 0.0);
  const bool ok = 2 * near >= with_cloth;
  if (!ok && !args.force) {
    throw std::runtime_error(
        "the fitted bounds do not pick the cloth out (the detector's tip is elsewhere in most frames: something "
        "else of its colour is bigger, or the selection missed the cloth); nothing written (--force to write anyway)");
  }
  std::time_t now = std::time(nullptr);
  char when[64];
  std::strftime(when, sizeof(when), "%Y-%m-%d %H:%M:%S UTC", std::gmtime(&now));
  std::ostringstream header;
  header << "Colour bounds fitted by `rosrun tbnpb_perception calibrate_color` on " << when << "\n"
         << "to the " << fit.cloth_points << " points of the cloth's colour among " << cloth.size() << " selected in "
         << frames.size() << " frames of " << args.input << " ("
         << (args.have_point ? "within " + fmt("%.3f m of a point in ", args.radius) + args.frame
                             : std::string("the nearest cluster in the image's centre"))
         << "):\n"
         << fmt("the %.0fth .. %.0fth percentiles", args.calib.low_percentile, args.calib.high_percentile)
         << fmt(" widened by %.1f deg, %.2f, %.2f;", args.calib.hue_margin, args.calib.saturation_margin,
                args.calib.value_margin)
         << fmt(" passing %.1f%% of the selected points, %.2f%% of the rest.", cloth_share, others_share) << "\n"
         << "The other parameters are those of " << base_path << ".\n"
         << (ok ? "" : "The check failed (written with --force).\n");
  tp::writeFileAtomically(args.out, tp::calibratedYaml(base, fit.range, header.str()));
  std::printf("written: %s\n", args.out.c_str());
  std::printf("use it: roslaunch tbnpb_perception tool_tip_perception.launch params:=%s\n", args.out.c_str());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  // (first: it takes the ROS remapping arguments, __name:= and the like, out of argv)
  ros::init(argc, argv, "calibrate_color", ros::init_options::AnonymousName);
  Args args;
  try {
    args = parse(argc, argv);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "calibrate_color: %s\n\n%s", e.what(), kUsage);
    return 2;
  }
  try {
    return run(args);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "calibrate_color: %s\n", e.what());
    return 1;
  }
}
