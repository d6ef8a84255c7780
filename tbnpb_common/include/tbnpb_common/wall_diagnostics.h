// A node's /diagnostics on the wall clock: in a graph on simulated time the updater's own schedule
// stops with /clock, exactly when a report matters (a simulator stalled, a node behind).
#pragma once

#include <diagnostic_updater/diagnostic_updater.h>
#include <ros/ros.h>

#include <stdexcept>

namespace tbnpb_common {

// Reports `diag` every ~diagnostic_period [s, wall] (1; must be > 0, else std::runtime_error)
// under the node's name as hardware id. Forced on the returned wall timer: the updater's own
// schedule is in ROS time, which stops with /clock. Call after adding the tasks.
inline ros::WallTimer reportOnWallClock(ros::NodeHandle& nh, const ros::NodeHandle& pnh,
                                        diagnostic_updater::Updater& diag) {
  double diagnostic_period = 1.0;
  pnh.param("diagnostic_period", diagnostic_period, 1.0);
  if (!(diagnostic_period > 0)) throw std::runtime_error("'~diagnostic_period' must be > 0 [s]");
  diag.setHardwareID(ros::this_node::getName());
  return nh.createWallTimer(ros::WallDuration(diagnostic_period),
                            [&diag](const ros::WallTimerEvent&) { diag.force_update(); });
}

}  // namespace tbnpb_common
