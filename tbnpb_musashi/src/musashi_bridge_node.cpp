// musashi_bridge: the ROS side of the MusashiLarm's low level, whose boards (and musashi_sim)
// speak LCM only. Joint trajectories in, muscle-length commands out; muscle states in, joint and
// muscle states out.
//
// Subscribes  musashi/command (trajectory_msgs/JointTrajectory: some or all of ~joints)
// Publishes   musashi/joint_states (sensor_msgs/JointState: every joint as measured),
//             musashi/muscle_states (tbnpb_msgs/MuscleStates), /diagnostics
// Calls       ~conversion_service (tbnpb_msgs/JointToMuscle, musashi_muscle_conversion's), through
//             one persistent connection
// LCM         sends tbnpb_lcm::muscle_command_t on ~command_channel, receives
//             tbnpb_lcm::muscle_state_t on ~state_channel (~lcm_url)
// Parameters  ~robot_description (or robot_description): the URDF, for the joints and their
//             limits; ~joints (the 5 shoulder and elbow joints), ~lcm_url
//             (udpm://239.255.76.67:7667?ttl=0), ~command_channel (MUSASHI_MUSCLE_COMMAND),
//             ~state_channel (MUSASHI_MUSCLE_STATE), ~conversion_service
//             (musashi_muscle_conversion/joint_to_muscle), ~command_rate (100 Hz), ~resend_rate
//             (10 Hz), ~stale_after (0.5 s), ~diagnostic_period (1 s)
//
// Bad input is dropped and counted, with a throttled warning: trajectories naming unknown or
// repeated joints, with NaN, sizes that differ, times not increasing or angles beyond the limits;
// states that do not decode (any bytes: the counts in them are checked before decoding), whose
// counts differ from the model's, or with NaN.
//
// A trajectory is sampled at ~command_rate of ROS time (simulated with /use_sim_time), linearly,
// from the posture commanded when it arrived. Once it has ended the last command is sent again at
// ~resend_rate of wall time, and at once when the state stream resumes after a gap: LCM has no
// connections, so a restarted simulator (or board) would otherwise never hear it.
//
// Lock step (/tbnpb/lock_step with /use_sim_time; tbnpb_common/lock_step.h): the trajectory is
// sampled on each muscle state instead (at ~command_rate of the states' time), and the command for
// a state is sent stamped with its time before the state is acknowledged, passing on the joint
// state and the command; trajectories are acknowledged on receipt; nothing is sent again on the
// wall clock (a command sent at a wall-clock time would act at a step that depends on the machine).
//
// Threads: LCM is handled in its own thread (it publishes the states; in lock step it also samples
// the trajectory and calls the conversion); ROS callbacks run in ros::spin's single thread
// (trajectories, timers, the service calls, diagnostics). `mutex_` guards what they share; no
// service call is made while holding it (`client_mutex_` serialises the conversion's client).
#include <diagnostic_updater/diagnostic_updater.h>
#include <ros/ros.h>
#include <sensor_msgs/JointState.h>
#include <tbnpb_common/lock_step.h>
#include <tbnpb_msgs/JointToMuscle.h>
#include <tbnpb_msgs/MuscleStates.h>
#include <trajectory_msgs/JointTrajectory.h>
#include <urdf_parser/urdf_parser.h>
#include <lcm/lcm-cpp.hpp>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <limits>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "tbnpb_musashi/bridge_options.h"
#include "tbnpb_musashi/lcm_codec.h"

namespace tbnpb_musashi {

namespace {

using Clock = std::chrono::steady_clock;  // ages and rates: still runs when /clock stops (a dead simulator)

double seconds(Clock::duration d) { return std::chrono::duration<double>(d).count(); }

// The parameters, each defaulting to BridgeOptions' value.
BridgeOptions readOptions(const ros::NodeHandle& pnh) {
  BridgeOptions o;
  pnh.param("joints", o.joints, o.joints);
  pnh.param("lcm_url", o.lcm_url, o.lcm_url);
  pnh.param("command_channel", o.command_channel, o.command_channel);
  pnh.param("state_channel", o.state_channel, o.state_channel);
  pnh.param("conversion_service", o.conversion_service, o.conversion_service);
  pnh.param("command_rate", o.command_rate, o.command_rate);
  pnh.param("resend_rate", o.resend_rate, o.resend_rate);
  pnh.param("stale_after", o.stale_after, o.stale_after);
  return o;
}

// The model's movable joints and their limits, from the URDF (urdfdom: the bridge needs nothing of
// the simulator's core).
struct JointModel {
  std::vector<std::string> movable;
  std::vector<JointRange> limits;  // per commanded joint
};

JointModel readJoints(const std::string& urdf_xml, const std::vector<std::string>& commanded) {
  const urdf::ModelInterfaceSharedPtr model = urdf::parseURDF(urdf_xml);
  if (!model) throw std::runtime_error("cannot parse the URDF on robot_description");
  JointModel m;
  for (const auto& kv : model->joints_) {
    const int type = kv.second->type;
    if (type == urdf::Joint::REVOLUTE || type == urdf::Joint::CONTINUOUS || type == urdf::Joint::PRISMATIC) {
      m.movable.push_back(kv.first);
    }
  }
  for (const std::string& name : commanded) {
    const auto it = model->joints_.find(name);
    if (it == model->joints_.end() || std::find(m.movable.begin(), m.movable.end(), name) == m.movable.end()) {
      throw std::runtime_error("'~joints' names '" + name + "', not a movable joint of the URDF");
    }
    JointRange r{-std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity()};
    if (it->second->type != urdf::Joint::CONTINUOUS && it->second->limits) {
      r.lower = it->second->limits->lower;
      r.upper = it->second->limits->upper;
    }
    m.limits.push_back(r);
  }
  return m;
}

}  // namespace

class MusashiBridge {
 public:
  MusashiBridge(ros::NodeHandle nh, ros::NodeHandle pnh) : nh_(nh), pnh_(pnh), diag_(nh, pnh) {
    std::string urdf;
    if (!pnh_.getParam("robot_description", urdf) && !nh_.getParam("robot_description", urdf)) {
      throw std::runtime_error("need the MusashiLarm's URDF on 'robot_description' (or '~robot_description')");
    }
    const BridgeOptions options = readOptions(pnh_);
    const std::string invalid = options.validate();
    if (!invalid.empty()) throw std::runtime_error(invalid);
    joints_ = options.joints;
    const JointModel model = readJoints(urdf, joints_);
    limits_ = model.limits;
    expected_.joints = model.movable;

    lcm_url_ = options.lcm_url;
    command_channel_ = options.command_channel;
    state_channel_ = options.state_channel;
    service_ = options.conversion_service;
    stale_after_ = options.stale_after;
    const double command_rate = options.command_rate;
    resend_period_ = 1.0 / options.resend_rate;

    lcm_ = std::make_unique<lcm::LCM>(lcm_url_);
    if (!lcm_->good()) throw std::runtime_error("cannot open LCM at '" + lcm_url_ + "'");
    lcm_->subscribe(state_channel_, &MusashiBridge::onState, this);

    js_pub_ = tbnpb_common::PassOnPublisher(nh_.advertise<sensor_msgs::JointState>("musashi/joint_states", 10),
                                            "joint_states");
    ms_pub_ = nh_.advertise<tbnpb_msgs::MuscleStates>("musashi/muscle_states", 10);
    command_period_ = 1.0 / command_rate;
    bool sim_time = false;
    nh_.param("/use_sim_time", sim_time, false);
    const tbnpb_common::LockStep lock_step(nh_);
    state_ack_ = lock_step.acker("muscle_state");  // the LCM thread's input
    // in lock step the simulator's states pace the commands, not timers
    on_states_ = lock_step.enabled() && sim_time;
    // a trajectory the controller passed on (stamped with the goal's time) is acknowledged on receipt
    traj_sub_ = (on_states_ ? lock_step : tbnpb_common::LockStep())
                    .subscribe(nh_, "musashi/command", 10, "command", &MusashiBridge::onTrajectory, this,
                               ros::TransportHints().tcpNoDelay());
    if (!on_states_) {
      command_timer_ = nh_.createTimer(ros::Duration(command_period_), &MusashiBridge::onCommandTimer, this);
    }
    resend_timer_ = nh_.createWallTimer(ros::WallDuration(resend_period_), &MusashiBridge::onResendTimer, this);

    diag_.setHardwareID("MusashiLarm low level (LCM " + lcm_url_ + ")");
    diag_.add("muscle state", this, &MusashiBridge::diagnoseState);
    diag_.add("muscle command", this, &MusashiBridge::diagnoseCommand);
    // forced on a wall timer: the updater's own schedule is in ROS time, which stops with the
    // simulator's /clock, exactly when the state going stale must be reported
    diag_timer_ = nh_.createWallTimer(ros::WallDuration(diag_.getPeriod()),
                                      [this](const ros::WallTimerEvent&) { diag_.force_update(); });
    diag_last_ = Clock::now();

    lcm_thread_ = std::thread(&MusashiBridge::lcmLoop, this);
    ROS_INFO("musashi_bridge: %zu commanded joints, LCM %s (command %s, state %s), conversion %s, %.0f Hz%s",
             joints_.size(), lcm_url_.c_str(), command_channel_.c_str(), state_channel_.c_str(),
             nh_.resolveName(service_).c_str(), command_rate, on_states_ ? ", in lock step" : "");
  }

  ~MusashiBridge() {
    running_ = false;
    if (lcm_thread_.joinable()) lcm_thread_.join();
  }

 private:
  // ---- ROS side (ros::spin's thread) ----

  void onTrajectory(const trajectory_msgs::JointTrajectory::ConstPtr& msg) {
    const ros::Time now = ros::Time::now();
    if (now.isZero()) {  // with /use_sim_time before the first /clock: no time base to run it on
      std::lock_guard<std::mutex> lock(mutex_);
      ++dropped_trajectories_;
      last_trajectory_drop_ = "ROS time has not started (no /clock yet)";
      ROS_WARN_THROTTLE(2.0, "musashi_bridge: dropping a trajectory: %s", last_trajectory_drop_.c_str());
      return;
    }
    const double start_time = msg->header.stamp.isZero() ? now.toSec() : msg->header.stamp.toSec();
    std::vector<double> times;
    std::vector<std::vector<double>> positions;
    for (const auto& p : msg->points) {
      times.push_back(p.time_from_start.toSec());
      positions.push_back(p.positions);
    }
    std::lock_guard<std::mutex> lock(mutex_);
    std::vector<double> start;  // the posture commanded now, or else the measured one
    if (!trajectory_.empty()) {
      // (lock step: at the trajectory's stamp, as /clock may lag the steps)
      start = trajectory_.at(on_states_ ? start_time : now.toSec());
    } else if (!commanded_.empty()) {
      start = commanded_;
    } else if (!measured_.empty()) {
      start = measured_;
    }
    std::string why;
    LinearTrajectory t;
    if (start.empty()) {
      why = "no posture to start from yet (no muscle state received, nothing commanded)";
    } else if (LinearTrajectory::make(joints_, limits_, start_time, start, msg->joint_names, times, positions, t,
                                      why)) {
      trajectory_ = std::move(t);
      ++trajectories_;
      return;
    }
    ++dropped_trajectories_;
    last_trajectory_drop_ = why;
    ROS_WARN_THROTTLE(2.0, "musashi_bridge: dropping a trajectory: %s", why.c_str());
  }

  void onCommandTimer(const ros::TimerEvent&) { sample(ros::Time::now().toSec()); }

  // Sends the trajectory's posture at `now` [s, ROS time] (`utime`: the command's time, 0: the wall
  // clock's); false when there was nothing to send or it could not be converted.
  bool sample(double now, int64_t utime = 0) {
    std::vector<double> q;
    bool last;
    uint64_t sampled;  // which trajectory (the count accepted)
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (now < last_tick_ - 1e-6 && !trajectory_.empty()) {
        // a restarted simulator starts /clock again: the trajectory's times are in the old time base
        ROS_WARN(
            "musashi_bridge: ROS time jumped back %.3f s (simulator restarted?): the trajectory is dropped, "
            "the last command held",
            last_tick_ - now);
        trajectory_ = LinearTrajectory();
      }
      last_tick_ = now;
      if (trajectory_.empty()) return false;  // the resend timer keeps the last command alive
      q = trajectory_.at(now);
      last = now >= trajectory_.endTime();
      sampled = trajectories_;
    }
    // done once the final posture has gone out (not when its conversion failed: the next tick
    // tries again), unless a new trajectory came meanwhile (in lock step this runs in the LCM
    // thread, beside the trajectories' callback)
    const bool sent = command(q, utime);
    if (sent && last) {
      std::lock_guard<std::mutex> lock(mutex_);
      if (trajectories_ == sampled) trajectory_ = LinearTrajectory();
    }
    return sent;
  }

  // Converts posture q (indexed like joints_) and sends it; false when it could not be converted.
  bool command(const std::vector<double>& q, int64_t utime) {
    tbnpb_msgs::JointToMuscle srv;
    srv.request.joint_names = joints_;
    srv.request.joint_angles = q;
    std::string why;
    if (!callConversion(srv, why)) {
      ROS_WARN_THROTTLE(2.0, "musashi_bridge: no muscle command: %s", why.c_str());
      return false;
    }
    tbnpb_lcm::muscle_command_t c;
    c.n = static_cast<int32_t>(srv.response.muscle_names.size());
    c.names = srv.response.muscle_names;
    c.lengths = srv.response.muscle_lengths;
    std::lock_guard<std::mutex> lock(mutex_);
    commanded_ = q;
    last_command_ = c;
    has_command_ = true;
    return sendLocked(utime);
  }

  // The conversion through the persistent connection, made anew (at most every kReconnect) once it
  // has failed: a persistent client stays broken after its server went away. Also learns the
  // muscle names. false and why when the service is unavailable or refused the posture.
  bool callConversion(tbnpb_msgs::JointToMuscle& srv, std::string& why) {
    static constexpr std::chrono::milliseconds kReconnect{250};
    std::lock_guard<std::mutex> client_lock(client_mutex_);  // lock step: also the LCM thread's
    const auto now = Clock::now();
    if (!connected_) {
      if (now < reconnect_at_) {
        why = "reconnecting to " + nh_.resolveName(service_);
        return false;
      }
      client_ = nh_.serviceClient<tbnpb_msgs::JointToMuscle>(service_, /*persistent=*/true);
      connected_ = true;
    }
    if (!client_.call(srv)) {
      connected_ = false;
      reconnect_at_ = now + kReconnect;
      why = "the conversion service " + nh_.resolveName(service_) + " is not available";
      std::lock_guard<std::mutex> lock(mutex_);
      ++conversion_unavailable_;
      last_conversion_failure_ = why;
      return false;
    }
    const auto& r = srv.response;
    const bool finite = std::all_of(r.muscle_lengths.begin(), r.muscle_lengths.end(),
                                    [](double v) { return std::isfinite(v) && v > 0; });
    std::lock_guard<std::mutex> lock(mutex_);
    if (!r.success || r.muscle_names.empty() || r.muscle_names.size() != r.muscle_lengths.size() || !finite) {
      ++conversion_refused_;
      why = r.success ? "the conversion service answered inconsistent muscle lengths" : "refused: " + r.message;
      last_conversion_failure_ = why;
      return false;
    }
    if (r.muscle_names != names_) {
      if (!names_.empty()) ROS_WARN("musashi_bridge: the conversion service's muscles changed");
      names_ = r.muscle_names;
      expected_.muscles = names_.size();
      commanded_lengths_.assign(names_.size(), std::numeric_limits<double>::quiet_NaN());
    }
    return true;
  }

  // Sends the last command again when nothing was sent for a resend period; also asks the
  // conversion service for the muscle names until it has answered.
  void onResendTimer(const ros::WallTimerEvent&) {
    bool ask;
    std::vector<double> posture;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (!on_states_ && has_command_ && seconds(Clock::now() - last_send_) >= 0.9 * resend_period_) sendLocked();
      ask = names_.empty();
      // any posture within the limits gives the names: the measured one, else the limits' centre
      posture = measured_;
      if (posture.empty()) {
        for (const JointRange& r : limits_) {
          posture.push_back(std::isfinite(r.lower + r.upper) ? 0.5 * (r.lower + r.upper) : 0.0);
        }
      }
      posture = clampToLimits(posture, limits_);
    }
    if (!ask) return;
    tbnpb_msgs::JointToMuscle srv;
    srv.request.joint_names = joints_;
    srv.request.joint_angles = posture;
    std::string why;
    if (callConversion(srv, why)) {
      ROS_INFO("musashi_bridge: %zu muscles from %s", srv.response.muscle_names.size(),
               nh_.resolveName(service_).c_str());
    } else {
      ROS_INFO_THROTTLE(5.0, "musashi_bridge: waiting for the muscle names: %s", why.c_str());
    }
  }

  // Publishes last_command_ on LCM stamped `utime` [us] (0: now on the wall clock); mutex_ held.
  bool sendLocked(int64_t utime = 0) {
    last_command_.utime = utime > 0 ? utime : static_cast<int64_t>(ros::WallTime::now().toNSec() / 1000);
    if (lcm_->publish(command_channel_, &last_command_) != 0) {
      ++send_failures_;
      ROS_WARN_THROTTLE(5.0, "musashi_bridge: cannot publish on LCM channel %s", command_channel_.c_str());
      return false;
    }
    ++commands_sent_;
    last_send_ = Clock::now();
    if (last_command_.names == names_) commanded_lengths_ = last_command_.lengths;
    tbnpb_common::passedOn("muscle_command");  // with the muscle state being processed, if any
    return true;
  }

  // ---- LCM thread ----

  void lcmLoop() {
    while (running_ && ros::ok()) {
      if (lcm_->handleTimeout(100) < 0) {
        ROS_ERROR_THROTTLE(5.0, "musashi_bridge: LCM receive failed on %s", lcm_url_.c_str());
        std::this_thread::sleep_for(std::chrono::milliseconds(100));
      }
    }
  }

  // Raw bytes, decoded here so that undecodable ones are counted rather than dropped unseen.
  void onState(const lcm::ReceiveBuffer* rbuf, const std::string&) {
    tbnpb_lcm::muscle_state_t s;
    std::string why;
    const bool decoded = decodeMuscleState(rbuf->data, rbuf->data_size, s, why);
    sensor_msgs::JointState js;
    tbnpb_msgs::MuscleStates ms;
    const ros::Time now = ros::Time::now();
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (!decoded || !checkMuscleState(s, expected_, why)) {
        ++(decoded ? invalid_states_ : undecodable_states_);
        last_state_drop_ = why;
        ROS_WARN_THROTTLE(2.0, "musashi_bridge: dropping a muscle state: %s", why.c_str());
        return;
      }
      const auto t = Clock::now();
      // a gap or the sender's clock going back: a restarted simulator, which has not heard the last command
      // (in lock step the states pause while the graph works: only time going back counts)
      const bool resumed =
          states_ > 0 && ((!on_states_ && seconds(t - last_state_) > stale_after_) || s.utime < last_utime_);
      if (resumed) {
        ++resumes_;
        ROS_INFO_THROTTLE(1.0, "musashi_bridge: the muscle state resumed after %.2f s%s", seconds(t - last_state_),
                          has_command_ ? "; sending the last command again" : "");
        if (has_command_ && !on_states_) sendLocked();
      }
      ++states_;
      last_state_ = t;
      last_utime_ = s.utime;
      measured_.resize(joints_.size());
      for (size_t j = 0; j < joints_.size(); ++j) {
        const size_t k = static_cast<size_t>(std::find(s.joint_names.begin(), s.joint_names.end(), joints_[j]) -
                                             s.joint_names.begin());
        measured_[j] = s.joint_angles[k];  // checkMuscleState: every movable joint is there
      }
      if (!names_.empty()) {
        ms.name = names_;
        ms.commanded_length = commanded_lengths_;
      }
    }
    // the time of the measurement, as the muscle states: several states can arrive between two
    // /clock messages of a fast simulation, and tf would drop all but the first at one stamp
    const ros::Time measured =
        s.utime > 0 && s.utime < 4000000000000000LL ? ros::Time().fromNSec(s.utime * 1000ULL) : now;
    js.header.stamp = measured;
    js.name = s.joint_names;
    js.position = s.joint_angles;
    // the state is processed (in lock step: acknowledged on return) with the joint state and
    // the step's command passed on
    tbnpb_common::LockStepAcker::Scope processed(state_ack_, measured);
    js_pub_.publish(js);
    if (on_states_ && measured.toSec() >= next_sample_ - 1e-9) {
      next_sample_ = measured.toSec() + command_period_;
      sample(measured.toSec(), s.utime);
    }
    if (ms.name.empty()) {
      ROS_INFO_THROTTLE(5.0, "musashi_bridge: no muscle_states until the conversion service has named the muscles");
      return;
    }
    ms.header.stamp = measured;  // MuscleStates.msg: the time of the measurement (ros::Time holds up to 2^32 s)
    ms.length = s.lengths;
    ms.tension = s.tensions;
    ms_pub_.publish(ms);
  }

  // ---- diagnostics (ros::spin's thread, on a wall timer) ----

  void diagnoseState(diagnostic_updater::DiagnosticStatusWrapper& stat) {
    std::lock_guard<std::mutex> lock(mutex_);
    const auto now = Clock::now();
    const double period = std::max(1e-3, seconds(now - diag_last_));
    const double rate = static_cast<double>(states_ - diag_states_) / period;
    const uint64_t dropped = undecodable_states_ + invalid_states_;
    const double age = states_ > 0 ? seconds(now - last_state_) : -1;
    if (states_ == 0) {
      stat.summaryf(diagnostic_msgs::DiagnosticStatus::ERROR, "no muscle_state_t received on %s yet",
                    state_channel_.c_str());
    } else if (age > stale_after_) {
      stat.summaryf(diagnostic_msgs::DiagnosticStatus::ERROR, "stale: the last muscle state is %.2f s old", age);
    } else if (dropped > diag_dropped_states_) {
      stat.summaryf(diagnostic_msgs::DiagnosticStatus::WARN, "%llu malformed muscle states dropped",
                    static_cast<unsigned long long>(dropped - diag_dropped_states_));
    } else {
      stat.summaryf(diagnostic_msgs::DiagnosticStatus::OK, "receiving at %.0f Hz", rate);
    }
    stat.add("channel", state_channel_);
    stat.add("age [s]", age);
    stat.add("rate [Hz]", rate);
    stat.add("received", states_);
    stat.add("dropped undecodable", undecodable_states_);
    stat.add("dropped invalid", invalid_states_);
    stat.add("last drop", last_state_drop_);
    stat.add("resumed after a gap", resumes_);
    diag_states_ = states_;
    diag_dropped_states_ = dropped;
    diag_last_ = now;
  }

  void diagnoseCommand(diagnostic_updater::DiagnosticStatusWrapper& stat) {
    std::lock_guard<std::mutex> lock(mutex_);
    const uint64_t failures = conversion_unavailable_ + conversion_refused_;
    if (names_.empty()) {
      stat.summaryf(diagnostic_msgs::DiagnosticStatus::WARN, "no muscle names from %s yet",
                    nh_.resolveName(service_).c_str());
    } else if (failures > diag_failures_ || dropped_trajectories_ > diag_dropped_trajectories_) {
      stat.summaryf(diagnostic_msgs::DiagnosticStatus::WARN, "%llu trajectories dropped, %llu conversions failed",
                    static_cast<unsigned long long>(dropped_trajectories_ - diag_dropped_trajectories_),
                    static_cast<unsigned long long>(failures - diag_failures_));
    } else {
      stat.summary(diagnostic_msgs::DiagnosticStatus::OK, trajectory_.empty() ? "holding" : "following a trajectory");
    }
    stat.add("channel", command_channel_);
    stat.add("muscles", names_.size());
    stat.add("trajectories accepted", trajectories_);
    stat.add("trajectories dropped", dropped_trajectories_);
    stat.add("last trajectory drop", last_trajectory_drop_);
    stat.add("commands sent", commands_sent_);
    stat.add("send failures", send_failures_);
    stat.add("conversion unavailable", conversion_unavailable_);
    stat.add("conversion refused", conversion_refused_);
    stat.add("last conversion failure", last_conversion_failure_);
    diag_failures_ = failures;
    diag_dropped_trajectories_ = dropped_trajectories_;
  }

  ros::NodeHandle nh_, pnh_;
  diagnostic_updater::Updater diag_;
  std::vector<std::string> joints_;
  std::vector<JointRange> limits_;
  std::string lcm_url_, command_channel_, state_channel_, service_;
  double stale_after_ = 0.5, resend_period_ = 0.1, command_period_ = 0.01;
  bool on_states_ = false;  // lock step: commands sampled on each muscle state, nothing sent on the wall clock
  tbnpb_common::LockStepAcker state_ack_;  // the muscle states' (does nothing outside lock step)
  double next_sample_ = 0;                 // lock step: the state's time of the next sample [s] (LCM thread)

  std::unique_ptr<lcm::LCM> lcm_;
  std::thread lcm_thread_;
  std::atomic<bool> running_{true};

  // the persistent conversion client (ros::spin's thread; in lock step also the LCM thread's)
  std::mutex client_mutex_;
  ros::ServiceClient client_;
  bool connected_ = false;
  Clock::time_point reconnect_at_;

  std::mutex mutex_;  // everything below
  StateExpectation expected_;
  std::vector<std::string> names_;         // the muscles, in the conversion service's (= the model's) order
  LinearTrajectory trajectory_;            // empty: none running
  std::vector<double> commanded_;          // the last posture commanded (joints_), empty before the first
  std::vector<double> measured_;           // joints_ as last measured, empty before the first state
  std::vector<double> commanded_lengths_;  // per names_, NaN until sent
  tbnpb_lcm::muscle_command_t last_command_;
  bool has_command_ = false;
  double last_tick_ = 0;  // ROS time of the last command tick [s]
  Clock::time_point last_send_, last_state_, diag_last_;
  int64_t last_utime_ = 0;
  uint64_t states_ = 0, undecodable_states_ = 0, invalid_states_ = 0, resumes_ = 0;
  uint64_t trajectories_ = 0, dropped_trajectories_ = 0, commands_sent_ = 0, send_failures_ = 0;
  uint64_t conversion_unavailable_ = 0, conversion_refused_ = 0;
  uint64_t diag_states_ = 0, diag_dropped_states_ = 0, diag_failures_ = 0, diag_dropped_trajectories_ = 0;
  std::string last_state_drop_, last_trajectory_drop_, last_conversion_failure_;

  tbnpb_common::PassOnPublisher js_pub_;
  ros::Publisher ms_pub_;
  ros::Subscriber traj_sub_;
  ros::Timer command_timer_;
  ros::WallTimer resend_timer_, diag_timer_;
};

}  // namespace tbnpb_musashi

int main(int argc, char** argv) {
  ros::init(argc, argv, "musashi_bridge");
  try {
    tbnpb_musashi::MusashiBridge bridge(ros::NodeHandle(), ros::NodeHandle("~"));
    ros::spin();
  } catch (const std::exception& e) {
    ROS_FATAL("musashi_bridge: %s", e.what());
    std::fprintf(stderr, "musashi_bridge: %s\n", e.what());
    return 1;
  }
  return 0;
}
