// musashi_muscle_conversion: the MusashiLarm's geometric joint-muscle mapping as a ROS service
// (a thin shell over tbnpb_musashi::JointMuscleMapping): joint angles -> the muscle lengths to command.
//
// Service     ~joint_to_muscle (tbnpb_msgs/JointToMuscle)
// Parameters  ~robot_description (or robot_description): the URDF; ~margin [m]: the pre-tension
//             margin (default MuscleParams().margin, > 0); ~diagnostic_period [s, wall] (1)
// Publishes   /diagnostics: the conversions (rate, age of the last, refused by reason)
//
// Bad input (unknown or repeated joint, sizes, NaN, an angle outside the limits) gets
// success=false and the mapping's sentence, with the muscle fields empty.
#include <diagnostic_updater/diagnostic_updater.h>
#include <ros/ros.h>
#include <tbnpb_msgs/JointToMuscle.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <memory>
#include <stdexcept>
#include <string>

#include "tbnpb_common/input_stats.h"
#include "tbnpb_common/wall_diagnostics.h"
#include "tbnpb_kinematics/tree_kinematics.h"
#include "tbnpb_musashi/muscles.h"

namespace tbnpb_musashi {

class MuscleConversionNode {
 public:
  MuscleConversionNode(ros::NodeHandle nh, ros::NodeHandle pnh) : diag_(nh, pnh) {
    std::string urdf;
    if (!pnh.getParam("robot_description", urdf) && !nh.getParam("robot_description", urdf)) {
      throw std::runtime_error("need the MusashiLarm's URDF on 'robot_description' (or '~robot_description')");
    }
    double margin = MuscleParams().margin;
    pnh.param("margin", margin, margin);
    if (!(std::isfinite(margin) && margin > 0)) {
      throw std::runtime_error("'~margin' must be > 0 [m] (the pre-tension margin), not " + std::to_string(margin));
    }
    try {
      kinematics_ = std::make_unique<tbnpb_kinematics::TreeKinematics>(urdf);
      geometry_ = std::make_unique<MuscleGeometry>(*kinematics_, musashiMuscleRoutes());
      mapping_ = std::make_unique<JointMuscleMapping>(*geometry_, margin);
    } catch (const std::exception& e) {
      throw std::runtime_error(std::string("cannot build the muscle model from the URDF: ") + e.what());
    }
    server_ = pnh.advertiseService("joint_to_muscle", &MuscleConversionNode::convert, this);
    diag_.add("conversions", this, &MuscleConversionNode::diagnose);
    diag_timer_ = tbnpb_common::reportOnWallClock(nh, pnh, diag_);
    ROS_INFO("musashi_muscle_conversion: %zu muscles over %zu joints, margin %.2f mm, on %s", geometry_->size(),
             geometry_->kinematics().joints().size(), margin * 1e3, server_.getService().c_str());
  }

 private:
  // ros::spin's single thread only: the mapping keeps scratch buffers (not thread-safe).
  bool convert(tbnpb_msgs::JointToMuscle::Request& req, tbnpb_msgs::JointToMuscle::Response& res) {
    std::string why;
    calls_.received();
    if (!mapping_->convert(req.joint_names, req.joint_angles, lengths_, why)) {
      ++refused_;
      calls_.refused(reason(why), why);
      ROS_WARN_THROTTLE(2.0, "musashi_muscle_conversion: refused a conversion (%llu so far): %s",
                        static_cast<unsigned long long>(refused_), why.c_str());
      res.success = false;
      res.message = why;
      return true;  // answered: the caller reads success and message
    }
    res.success = true;
    res.muscle_names = geometry_->names();
    res.muscle_lengths.assign(lengths_.data(), lengths_.data() + lengths_.size());
    return true;
  }

  // The reason counted for one of JointMuscleMapping::convert's sentences.
  static std::string reason(const std::string& why) {
    if (why.find("unknown joint") != std::string::npos || why.find("named twice") != std::string::npos)
      return "unknown or repeated joint";
    if (why.find("NaN") != std::string::npos) return "NaN or Inf";
    if (why.find("outside its limits") != std::string::npos) return "beyond the limits";
    return "sizes";
  }

  // ros::spin's thread, on a wall timer.
  void diagnose(diagnostic_updater::DiagnosticStatusWrapper& stat) {
    const tbnpb_common::InputStats::Window w = calls_.window();
    using diagnostic_msgs::DiagnosticStatus;
    if (calls_.summarizeRefusals(stat, w)) {
      // the refusals are the summary
    } else if (w.total_received == 0) {
      stat.summaryf(DiagnosticStatus::OK, "no conversion asked for on %s yet", server_.getService().c_str());
    } else {
      stat.summaryf(DiagnosticStatus::OK, "converting at %.1f Hz", w.rate);
    }
    stat.add("service", server_.getService());
    stat.add("muscles", geometry_->size());
    calls_.add(stat, w);
  }

  diagnostic_updater::Updater diag_;
  ros::WallTimer diag_timer_;
  tbnpb_common::InputStats calls_{"conversion",
                                  {"unknown or repeated joint", "sizes", "NaN or Inf", "beyond the limits"}};
  std::unique_ptr<tbnpb_kinematics::TreeKinematics> kinematics_;
  std::unique_ptr<MuscleGeometry> geometry_;
  std::unique_ptr<JointMuscleMapping> mapping_;  // refers to *geometry_
  Eigen::VectorXd lengths_;
  uint64_t refused_ = 0;
  ros::ServiceServer server_;
};

}  // namespace tbnpb_musashi

int main(int argc, char** argv) {
  ros::init(argc, argv, "musashi_muscle_conversion");
  try {
    tbnpb_musashi::MuscleConversionNode node(ros::NodeHandle(), ros::NodeHandle("~"));
    ros::spin();
  } catch (const std::exception& e) {
    ROS_FATAL("musashi_muscle_conversion: %s", e.what());
    std::fprintf(stderr, "musashi_muscle_conversion: %s\n", e.what());
    return 1;
  }
  return 0;
}
