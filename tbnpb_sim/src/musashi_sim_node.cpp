// musashi_sim: the MusashiLarm simulator as a ROS node (a thin shell over tbnpb_sim::MusashiSim).
//
// Its muscles speak LCM only, as the real robot's boards do:
//   subscribes ~command_channel (tbnpb_lcm.muscle_command_t: target muscle lengths by name),
//   publishes  ~state_channel   (tbnpb_lcm.muscle_state_t: wire lengths and tensions in the
//              model's muscle order, the joint modules' measured angles) at ~state_rate.
//   A malformed or inconsistent command (undecodable bytes, unknown names, NaN, lengths <= 0) is
//   dropped and counted, never applied.
// Through ROS it publishes what a real robot's other sensors and a test bench give:
//   /clock (with use_sim_time), head_camera/depth_registered/points (organised XYZRGB, lazily),
//   tbnpb_sim/ground_truth/tool_tip (PointStamped, base_link), tbnpb_sim/ground_truth/grasp_state,
//   tbnpb_sim/tool_markers, tbnpb_sim/muscle_markers (lines from yellow to red with tension)
// Lock step   with /use_sim_time and /tbnpb/lock_step true (tbnpb_common/lock_step_link.h), each step's
//   muscle state, frame and ground truth go out only when the graph has processed the last ones:
//   the bridge acknowledges a muscle state once its joint state is out and the step's muscle
//   command sent (stamped with the state's time, which the simulator acknowledges on receipt).
// Services ~set_grasp_state (geometric or a free grasp grasp1..grasp4), ~apply_disturbance,
//   ~reset, ~pause (std_srvs/SetBool), ~step, ~move_and_settle (joint targets through the mapping).
// Diagnostics /diagnostics every ~diagnostic_period [s, wall] (1): the muscle commands (rate, age,
//   dropped by reason) and the simulation (simulated time, the real-time factor reached, the
//   muscle-state rate, refused service calls, moves that did not settle, push waits timed out).
#include <diagnostic_updater/diagnostic_updater.h>
#include <geometry_msgs/PointStamped.h>
#include <ros/ros.h>
#include <rosgraph_msgs/Clock.h>
#include <sensor_msgs/PointCloud2.h>
#include <std_srvs/SetBool.h>
#include <std_srvs/Trigger.h>
#include <tbnpb_msgs/ApplyDisturbance.h>
#include <tbnpb_msgs/MoveAndSettle.h>
#include <tbnpb_msgs/SetGraspState.h>
#include <visualization_msgs/MarkerArray.h>
#include <lcm/lcm-cpp.hpp>
#include <tbnpb_lcm/muscle_command_t.hpp>
#include <tbnpb_lcm/muscle_state_t.hpp>

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <mutex>
#include <thread>

#include "tbnpb_common/input_stats.h"
#include "tbnpb_common/lock_step_link.h"
#include "tbnpb_musashi/lcm_codec.h"
#include "tbnpb_sim/musashi_sim.h"
#include "tbnpb_sim/settle.h"
#include "tbnpb_sim/sim_diagnostics.h"
#include "tbnpb_sim/sim_ros.h"

namespace tbnpb_sim {

namespace {
// "grasp1 (l 0.512 m, phi 31.0 deg, psi -4.2 deg)": a grasp's measured geometry, for messages.
std::string describe(const GraspState& g) {
  char buf[96];
  std::snprintf(buf, sizeof(buf), " (l %.3f m, phi %.1f deg, psi %.1f deg)", g.l_tool, g.phi_tool * 180.0 / M_PI,
                g.psi_tool * 180.0 / M_PI);
  return g.label() + buf;
}
}  // namespace

class MusashiSimNode {
 public:
  MusashiSimNode(ros::NodeHandle nh, ros::NodeHandle pnh) : nh_(nh), pnh_(pnh), diag_(nh, pnh) {
    std::string urdf;
    if (!pnh_.getParam("robot_description", urdf) && !nh_.getParam("robot_description", urdf)) {
      throw std::runtime_error("need the URDF on 'robot_description' (or '~robot_description')");
    }
    MusashiParams mp;
    pnh_.param("dt", mp.dt, mp.dt);
    pnh_.param("scene_objects", mp.scene_objects, true);
    int free_seed = 1, seed = 1;
    pnh_.param("free_grasp_seed", free_seed, 1);
    mp.free_grasp_seed = static_cast<uint64_t>(free_seed);
    std::map<std::string, double> m;
    mp.initial = pnh_.getParam("initial_positions", m) ? m : musashiWorkingPosture();
    pnh_.param("muscle_stiffness", mp.muscle.stiffness, mp.muscle.stiffness);
    pnh_.param("muscle_margin", mp.muscle.margin, mp.muscle.margin);
    pnh_.param("wrist_stiffness", mp.spring_stiffness, mp.spring_stiffness);
    GraspState g;
    pnh_.param("l_tool", g.l_tool, 0.5);
    pnh_.param("phi_tool", g.phi_tool, 0.5236);
    pnh_.param("psi_tool", g.psi_tool, 0.0);
    std::string grasp_name;
    pnh_.param<std::string>("grasp_name", grasp_name, "");
    pnh_.param("real_time_factor", rtf_, 1.0);
    nh_.param("/use_sim_time", sim_time_, false);
    if (rtf_ < 0) throw std::runtime_error("'~real_time_factor' must be >= 0 (0 = as fast as possible)");
    if (rtf_ == 0 && !sim_time_) {
      ROS_WARN("musashi_sim: ~real_time_factor 0 needs /use_sim_time; running in real time");
      rtf_ = 1.0;
    }
    double clock_rate = 1000, state_rate = 200, cam_rate = 15, gt_rate = 50;
    pnh_.param("clock_rate", clock_rate, 1000.0);
    pnh_.param("state_rate", state_rate, 200.0);
    pnh_.param("camera_rate", cam_rate, 15.0);
    pnh_.param("ground_truth_rate", gt_rate, 50.0);
    if (!(clock_rate > 0 && state_rate > 0 && cam_rate > 0 && gt_rate > 0))
      throw std::runtime_error("publish rates must be > 0");
    clock_period_ = 1.0 / clock_rate;
    state_period_ = 1.0 / state_rate;
    cam_period_ = 1.0 / cam_rate;
    gt_period_ = 1.0 / gt_rate;
    pnh_.param("camera_noise", camera_noise_, true);
    pnh_.param("seed", seed, 1);
    int w = 640, h = 480;
    pnh_.param("camera_width", w, 640);
    pnh_.param("camera_height", h, 480);
    if (!((w == 640 && h == 480) || (w == 320 && h == 240))) throw std::runtime_error("camera: 640x480 or 320x240");
    CameraParams cp = astraSCamera().scaled(w, h);
    cp.seed = static_cast<uint64_t>(seed);
    camera_ = std::make_unique<DepthCamera>(cp);
    try {
      sim_ = std::make_unique<MusashiSim>(urdf, mp, musashiDusterParams(), g);
      std::string why;
      if (!grasp_name.empty() && !sim_->setFreeGrasp(grasp_name, why)) throw std::invalid_argument(why);
    } catch (const std::exception& e) {
      throw std::runtime_error(std::string("cannot build the simulation: ") + e.what());
    }
    initial_grasp_name_ = grasp_name;

    std::string url;
    pnh_.param<std::string>("lcm_url", url, "udpm://239.255.76.67:7667?ttl=0");
    pnh_.param<std::string>("command_channel", command_channel_, "MUSASHI_MUSCLE_COMMAND");
    pnh_.param<std::string>("state_channel", state_channel_, "MUSASHI_MUSCLE_STATE");
    lcm_ = std::make_unique<lcm::LCM>(url);
    if (!lcm_->good()) throw std::runtime_error("cannot open LCM at '" + url + "'");
    lcm_->subscribe(command_channel_, &MusashiSimNode::onCommand, this);

    cloud_pub_ = nh_.advertise<sensor_msgs::PointCloud2>("head_camera/depth_registered/points", 2);
    tip_pub_ = nh_.advertise<geometry_msgs::PointStamped>("tbnpb_sim/ground_truth/tool_tip", 10);
    grasp_pub_ = nh_.advertise<tbnpb_msgs::GraspState>("tbnpb_sim/ground_truth/grasp_state", 10, true);
    marker_pub_ = nh_.advertise<visualization_msgs::MarkerArray>("tbnpb_sim/tool_markers", 2);
    muscle_pub_ = nh_.advertise<visualization_msgs::MarkerArray>("tbnpb_sim/muscle_markers", 2);
    if (sim_time_) clock_pub_ = nh_.advertise<rosgraph_msgs::Clock>("/clock", 10);
    srvs_.push_back(pnh_.advertiseService("set_grasp_state", &MusashiSimNode::setGrasp, this));
    srvs_.push_back(pnh_.advertiseService("apply_disturbance", &MusashiSimNode::disturb, this));
    srvs_.push_back(pnh_.advertiseService("reset", &MusashiSimNode::reset, this));
    srvs_.push_back(pnh_.advertiseService("pause", &MusashiSimNode::pause, this));
    srvs_.push_back(pnh_.advertiseService("step", &MusashiSimNode::step, this));
    srvs_.push_back(pnh_.advertiseService("move_and_settle", &MusashiSimNode::moveAndSettle, this));
    pnh_.param("step_duration", step_duration_, 0.1);
    // it takes the muscle commands the bridge sends for a step, and the pushes passed on to it
    gate_ = tbnpb_common::LockStepLink::fromParams(nh_, pnh_, sim_time_, {"muscle_command", "push"});
    if (gate_) {
      // the graph's nodes make themselves known by acknowledging the first state while it waits
      paused_ = gate_->startPaused();
      sim_stats_.setPaused(paused_);
    }
    diag_.add("muscle commands", this, &MusashiSimNode::diagnoseCommands);
    diag_.add("simulation", this, &MusashiSimNode::diagnoseSimulation);
    sim_stats_.start();
    diag_timer_ = tbnpb_common::reportOnWallClock(nh_, pnh_, diag_);
    ROS_INFO(
        "musashi_sim: %zu muscles over LCM %s (command %s, state %s at %.0f Hz), grasp %s, camera %dx%d at %.0f Hz, %s",
        sim_->muscles().size(), url.c_str(), command_channel_.c_str(), state_channel_.c_str(), state_rate,
        sim_->grasp().label().c_str(), w, h, cam_rate,
        sim_time_ ? (gate_ ? "simulated time in lock step" : "simulated time") : "wall time");
  }

  ~MusashiSimNode() {
    running_ = false;
    if (lcm_thread_.joinable()) lcm_thread_.join();
  }

  void run() {
    lcm_thread_ = std::thread([this] {
      while (running_ && ros::ok()) lcm_->handleTimeout(50);
    });
    pace_wall0_ = PaceClock::now();
    pace_sim0_ = sim_->time();
    publishAll(true);
    while (ros::ok()) {
      bool paused, push_ended = false;
      Due due;
      {
        std::lock_guard<std::mutex> lock(mutex_);
        paused = paused_ && pending_steps_ == 0;
        if (!paused) {
          sim_->step();
          sim_stats_.setTime(sim_->time());
          if (pending_steps_ > 0) --pending_steps_;
          due = dueNow(false, true);
          const bool pushing = sim_->duster() && sim_->duster()->pushing();
          push_ended = was_pushing_ && !pushing;
          was_pushing_ = pushing;
          if (!gate_) publishDue(due);
        }
      }
      if (!paused && gate_) publishInLockStep(due, push_ended);
      if (paused) {
        // lock step: the state it stands at again, every 0.2 s, for the nodes starting up
        if (gate_ && gate_->republishDue()) {
          std::lock_guard<std::mutex> lock(mutex_);
          republish();
        }
        std::this_thread::sleep_for(std::chrono::milliseconds(5));
        continue;
      }
      if (rtf_ > 0) {
        double ahead;
        {
          std::lock_guard<std::mutex> lock(mutex_);
          ahead = (sim_->time() - pace_sim0_) / rtf_ -
                  std::chrono::duration<double>(PaceClock::now() - pace_wall0_).count();
        }
        if (ahead > 0.002) std::this_thread::sleep_for(std::chrono::duration<double>(ahead));
      }
    }
    running_ = false;
  }

 private:
  ros::Time stamp() const { return sim_time_ ? ros::Time(1.0 + sim_->time()) : ros::Time::now(); }

  // LCM thread: a muscle command, decoded from the raw bytes without trusting their counts (the
  // generated decode() would allocate whatever count the bytes claim, or throw on a negative one).
  void onCommand(const lcm::ReceiveBuffer* rbuf, const std::string& channel) {
    tbnpb_lcm::muscle_command_t cmd;
    std::string why;
    commands_.received();
    if (!tbnpb_musashi::decodeMuscleCommand(rbuf->data, rbuf->data_size, cmd, why)) {
      ++dropped_commands_;
      commands_.refused("undecodable", why);
      ROS_WARN_THROTTLE(2.0, "musashi_sim: dropped an undecodable message on %s (%d bytes: %s; %lu dropped so far)",
                        channel.c_str(), static_cast<int>(rbuf->data_size), why.c_str(), dropped_commands_.load());
      return;
    }
    bool ok;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      ok = cmd.n >= 0 && static_cast<size_t>(cmd.n) == cmd.names.size() &&
           sim_->setMuscleTargets(cmd.names, cmd.lengths, why);
    }
    if (!ok) {
      ++dropped_commands_;
      commands_.refused(why.empty() ? "counts disagree" : "invalid", why.empty() ? "counts disagree" : why);
      ROS_WARN_THROTTLE(2.0, "musashi_sim: dropped a muscle command on %s: %s (%lu dropped so far)", channel.c_str(),
                        why.empty() ? "counts disagree" : why.c_str(), dropped_commands_.load());
    }
    // lock step: the step's command (stamped with its muscle state's time) is in, applied or not
    if (gate_ && cmd.utime > 0) gate_->ack("muscle_command", fromMicroseconds(cmd.utime));
  }

  // The muscle state at `now`, on LCM; in lock step also kept for republish(). Its time is in
  // microseconds: the stamp the bridge passes on with it.
  void publishState(const ros::Time& now) {
    tbnpb_lcm::muscle_state_t s;
    s.utime = static_cast<int64_t>(now.toNSec() / 1000);
    const Eigen::VectorXd& l = sim_->wireLengths();
    const Eigen::VectorXd& f = sim_->tensions();
    s.n = static_cast<int32_t>(l.size());
    s.lengths.assign(l.data(), l.data() + l.size());
    s.tensions.assign(f.data(), f.data() + f.size());
    const Eigen::VectorXd q = sim_->jointAngles();
    for (size_t j = 0; j < sim_->kinematics().joints().size(); ++j) {
      s.joint_names.push_back(sim_->kinematics().joints()[j].name);
      s.joint_angles.push_back(q[static_cast<Eigen::Index>(j)]);
    }
    s.n_joints = static_cast<int32_t>(s.joint_names.size());
    lcm_->publish(state_channel_, &s);
    ++states_sent_;
    if (gate_) {
      gate_->published("muscle_state", fromMicroseconds(s.utime));
      last_state_ = s;
    }
  }

  static ros::Time fromMicroseconds(int64_t utime) { return ros::Time().fromNSec(static_cast<uint64_t>(utime) * 1000); }

  // What is due at the current simulated time.
  struct Due {
    bool clock = false, state = false, ground_truth = false, markers = false, cloud = false;
  };

  // camera = false skips the head camera (move_and_settle: frames of a moving tool are not wanted
  // and rendering would dominate the call).
  Due dueNow(bool force, bool camera) const {
    const double t = sim_->time();
    Due d;
    d.clock = sim_time_ && (force || t >= next_clock_ - 1e-9);
    d.state = force || t >= next_state_ - 1e-9;
    d.ground_truth = force || t >= next_gt_;
    d.markers = force || t >= next_marker_;
    d.cloud = camera && (force || t >= next_cam_) && cloud_pub_.getNumSubscribers() > 0;
    // lock step: a frame goes out with a muscle state (at most a state period late), so that the
    // tf of its time is there when the detector looks
    if (gate_ && !d.state) d.cloud = false;
    return d;
  }

  void publishAll(bool force, bool camera = true) { publishDue(dueNow(force, camera)); }

  // Lock step: what is due goes out in the order the graph consumes it, and simulated time stands
  // until the graph has processed each part: the end of a push (its caller goes on from there),
  // the muscle state (the bridge's joint state, the controller's arrival test on it, the step's
  // muscle command), the frame (the tip, and p updated from it), then the ground truth (the
  // experiment's decisions, whose goals so act from the next step on).
  void publishInLockStep(const Due& due, bool push_ended) {
    if (push_ended) {
      {
        std::lock_guard<std::mutex> lock(mutex_);
        gate_->published("disturbance", stamp());
      }
      gate_->wait("disturbance");
    }
    Due state, cloud, truth, markers;
    state.clock = due.clock;
    state.state = due.state;
    cloud.cloud = due.cloud;
    truth.ground_truth = due.ground_truth;
    markers.markers = due.markers;
    const std::pair<const char*, Due> parts[] = {{"muscle_state", state}, {"cloud", cloud}, {"ground_truth", truth}};
    for (const auto& [input, what] : parts) {
      {
        std::lock_guard<std::mutex> lock(mutex_);
        publishDue(what);
      }
      if (what.state || what.cloud || what.ground_truth) gate_->wait(input);
    }
    std::lock_guard<std::mutex> lock(mutex_);
    publishDue(markers);
  }

  // Lock step, paused: the state it stands at goes out again (the same messages: the run does not
  // depend on how long it waited).
  void republish() {
    if (sim_time_) {
      rosgraph_msgs::Clock c;
      c.clock = stamp();
      clock_pub_.publish(c);
    }
    Due first;  // what has not gone out yet
    if (last_state_.n > 0) {
      lcm_->publish(state_channel_, &last_state_);
    } else {
      first.state = true;
    }
    if (last_cloud_) {
      cloud_pub_.publish(last_cloud_);
    } else {
      first.cloud = cloud_pub_.getNumSubscribers() > 0;  // its noise is its own: seedFrame
    }
    if (!last_tip_.header.stamp.isZero()) {
      grasp_pub_.publish(last_grasp_);
      tip_pub_.publish(last_tip_);
    } else {
      first.ground_truth = true;
    }
    publishDue(first);
  }

  void publishDue(const Due& due) {
    const double t = sim_->time();
    const ros::Time now = stamp();
    if (due.clock) {
      next_clock_ = t + clock_period_;
      rosgraph_msgs::Clock c;
      c.clock = now;
      clock_pub_.publish(c);
    }
    if (due.state) {
      next_state_ = t + state_period_;
      publishState(now);
    }
    if (due.ground_truth) {
      next_gt_ = t + gt_period_;
      geometry_msgs::PointStamped tip;
      tip.header.stamp = now;
      tip.header.frame_id = sim_->params().model_frame;
      const Eigen::Vector3d x = sim_->tipInModelFrame();
      tip.point.x = x.x();
      tip.point.y = x.y();
      tip.point.z = x.z();
      tbnpb_msgs::GraspState gs = toMsg(sim_->grasp());
      gs.header.stamp = now;
      grasp_pub_.publish(gs);
      tip_pub_.publish(tip);  // last: the experiment's clock in lock step
      if (gate_) {
        last_grasp_ = gs;
        last_tip_ = tip;
        gate_->published("ground_truth", now);
      }
    }
    if (due.markers) {
      next_marker_ = t + 1.0 / 30;
      if (marker_pub_.getNumSubscribers() > 0 && sim_->duster())
        marker_pub_.publish(toolMarkers(sim_->duster()->shapes(), sim_->kinematics().rootLink(), now));
      if (muscle_pub_.getNumSubscribers() > 0) publishMuscles(now);
    }
    if (due.cloud) {
      next_cam_ = t + cam_period_;
      // lock step: frame k's noise whether or not frames went out before the detector subscribed
      if (gate_) camera_->seedFrame(static_cast<uint64_t>(std::llround(t / cam_period_)));
      sim_->render(*camera_, image_, camera_noise_);
      sensor_msgs::PointCloud2Ptr c = boost::make_shared<sensor_msgs::PointCloud2>();
      toCloud(image_, sim_->params().camera_frame, now, *c);
      cloud_pub_.publish(c);
      if (gate_) {
        last_cloud_ = c;
        gate_->published("cloud", now);
      }
    }
  }

  // Each muscle a line strip through its via points, yellow when slack to red at half the
  // maximum tension (colours nothing else in the scene has).
  void publishMuscles(const ros::Time& now) {
    visualization_msgs::MarkerArray arr;
    const auto paths = sim_->musclePaths();
    const double fmax = sim_->params().muscle.max_tension;
    for (size_t m = 0; m < paths.size(); ++m) {
      visualization_msgs::Marker mk;
      mk.header.stamp = now;
      mk.header.frame_id = sim_->kinematics().rootLink();
      mk.ns = "tbnpb_sim_muscles";
      mk.id = static_cast<int>(m);
      mk.type = visualization_msgs::Marker::LINE_STRIP;
      mk.pose.orientation.w = 1.0;
      mk.scale.x = 0.008;
      const double a = std::min(1.0, sim_->tensions()[static_cast<Eigen::Index>(m)] / (0.5 * fmax));
      mk.color.r = 1.0f;
      mk.color.g = static_cast<float>(1 - a);
      mk.color.b = 0.0f;
      mk.color.a = 1.0f;
      mk.lifetime = ros::Duration(0.5);
      for (const Eigen::Vector3d& p : paths[m]) {
        geometry_msgs::Point g;
        g.x = p.x();
        g.y = p.y();
        g.z = p.z();
        mk.points.push_back(g);
      }
      arr.markers.push_back(mk);
    }
    muscle_pub_.publish(arr);
  }

  bool setGrasp(tbnpb_msgs::SetGraspState::Request& req, tbnpb_msgs::SetGraspState::Response& res) {
    std::lock_guard<std::mutex> lock(mutex_);
    std::string why;
    if (!req.grasp_name.empty()) {
      res.success = sim_->setFreeGrasp(req.grasp_name, why);
    } else {
      if (!req.tool_type.empty() && req.tool_type != "normal") {
        res.success = false;
        res.message = "the MusashiLarm holds the normal duster only, not '" + req.tool_type + "'";
        sim_stats_.refuseCall("set_grasp_state", res.message);
        return true;
      }
      GraspState g;
      g.l_tool = req.l_tool;
      g.phi_tool = req.phi_tool;
      g.psi_tool = req.psi_tool;
      res.success = sim_->setGrasp(g, why);
    }
    res.message = res.success ? "grasp set to " + sim_->grasp().label() : why;
    if (!res.success) sim_stats_.refuseCall("set_grasp_state", why);
    return true;
  }

  bool disturb(tbnpb_msgs::ApplyDisturbance::Request& req, tbnpb_msgs::ApplyDisturbance::Response& res) {
    // Lock step: an experiment that passed the push on holds simulated time until it is applied
    // (or refused), here at the time it asked; then the end of the push holds it until the
    // experiment has the answer (publishInLockStep).
    auto applied = [&] {  // under mutex_, once on each path
      if (gate_) gate_->ack("push", stamp());
    };
    std::string why;
    const GraspState before = [&] {
      std::lock_guard<std::mutex> lock(mutex_);
      return sim_->grasp();
    }();
    if (req.slip_to_target) {
      GraspState g;
      g.l_tool = req.target_l_tool;
      g.phi_tool = req.target_phi_tool;
      g.psi_tool = req.target_psi_tool;
      std::lock_guard<std::mutex> lock(mutex_);
      res.success = sim_->setGrasp(g, why);
      applied();
    } else {
      const std::string frame = req.frame_id.empty() ? sim_->params().model_frame : req.frame_id;
      {
        std::lock_guard<std::mutex> lock(mutex_);
        if (sim_->kinematics().linkIndex(frame) < 0) {
          res.success = false;
          res.message = "unknown frame '" + frame + "' (give the force in a link of the robot, e.g. base_link)";
          sim_stats_.refuseCall("apply_disturbance", res.message);
          applied();
          return true;
        }
        const Eigen::Vector3d f =
            sim_->linkPose(frame).linear() * Eigen::Vector3d(req.force.x, req.force.y, req.force.z);
        res.success = sim_->push(f, req.duration, why);
        applied();
      }
      // Answer once the push is over (the run loop steps it), with the grasp it left.
      if (res.success && waitUntil(
                             mutex_, [this] { return pushOver(*sim_, paused_); }, pushWaitTimeout(req.duration, rtf_),
                             [] { return ros::ok(); }) == WaitOutcome::kTimedOut) {
        sim_stats_.pushTimedOut();
        ROS_WARN(
            "musashi_sim: the push of %.2f s is not over after %.1f s of wall time%s; answering with the grasp now",
            req.duration, pushWaitTimeout(req.duration, rtf_), sim_stats_.paused() ? " (paused)" : "");
      }
    }
    if (!res.success) sim_stats_.refuseCall("apply_disturbance", why);
    std::lock_guard<std::mutex> lock(mutex_);
    const GraspState after = sim_->grasp();
    res.slipped = std::abs(after.l_tool - before.l_tool) > 0.005 || std::abs(after.phi_tool - before.phi_tool) > 0.02 ||
                  std::abs(after.psi_tool - before.psi_tool) > 0.02;
    res.grasp_after = toMsg(after);
    res.grasp_after.header.stamp = stamp();
    res.message = !res.success  ? why
                  : res.slipped ? "the grasp moved from " + describe(before) + " to " + describe(after)
                                : "the grasp held: " + describe(after);
    return true;
  }

  bool reset(std_srvs::Trigger::Request&, std_srvs::Trigger::Response& res) {
    std::lock_guard<std::mutex> lock(mutex_);
    sim_->reset();
    sim_stats_.setTime(sim_->time());
    std::string why;
    if (!initial_grasp_name_.empty()) sim_->setFreeGrasp(initial_grasp_name_, why);
    if (gate_) gate_->reset();
    next_state_ = next_cam_ = next_gt_ = next_clock_ = next_marker_ = 0;
    pace_wall0_ = PaceClock::now();
    pace_sim0_ = sim_->time();
    res.success = true;
    res.message = "simulation reset";
    return true;
  }

  bool pause(std_srvs::SetBool::Request& req, std_srvs::SetBool::Response& res) {
    std::lock_guard<std::mutex> lock(mutex_);
    paused_ = req.data;
    sim_stats_.setPaused(paused_);
    // pace from here on: the paused wall time is not simulated time to catch up
    pace_wall0_ = PaceClock::now();
    pace_sim0_ = sim_->time();
    res.success = true;
    res.message = paused_ ? "paused" : "running";
    return true;
  }

  bool step(std_srvs::Trigger::Request&, std_srvs::Trigger::Response& res) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!paused_) {
      res.success = false;
      res.message = "not paused: pause first (~pause true)";
      sim_stats_.refuseCall("step", res.message);
      return true;
    }
    pending_steps_ += static_cast<int>(std::lround(step_duration_ / sim_->params().dt));
    res.success = true;
    res.message = "stepping " + std::to_string(step_duration_) + " s";
    return true;
  }

  // Commands the joints through the mapping (as the bridge would, at once) and steps the
  // simulation synchronously for move_time + settle_time (the muscles' motors set the pace of
  // the move: at most motor_speed), then reports where the tip came to rest.
  bool moveAndSettle(tbnpb_msgs::MoveAndSettle::Request& req, tbnpb_msgs::MoveAndSettle::Response& res) {
    if (!(req.move_time > 0 && req.settle_time >= 0 && req.move_time + req.settle_time <= 30.0)) {
      res.success = false;
      res.message = "need move_time > 0, settle_time >= 0 and move_time + settle_time <= 30 s";
      sim_stats_.refuseCall("move_and_settle", res.message);
      return true;
    }
    std::lock_guard<std::mutex> lock(mutex_);
    std::string why;
    if (!sim_->commandJoints(req.joint_names, req.positions, why)) {
      res.success = false;
      res.message = "cannot move: " + why;
      sim_stats_.refuseCall("move_and_settle", res.message);
      return true;
    }
    const SettleReport settle = stepAndSettle(*sim_, req.move_time + req.settle_time, [&] {
      sim_stats_.setTime(sim_->time());
      if (!req.quiet) publishAll(false, /*camera=*/false);
      return ros::ok();
    });
    if (!settle.settled) sim_stats_.moveNotSettled();
    publishAll(/*force=*/true, /*camera=*/false);
    pace_wall0_ = PaceClock::now();
    pace_sim0_ = sim_->time();
    res.tip.header.stamp = stamp();
    res.tip.header.frame_id = sim_->params().model_frame;
    res.tip.point.x = settle.tip.x();
    res.tip.point.y = settle.tip.y();
    res.tip.point.z = settle.tip.z();
    res.residual_motion = settle.residual_motion;
    res.grasp = toMsg(sim_->grasp());
    res.grasp.header.stamp = res.tip.header.stamp;
    res.clamped = false;  // out-of-limit targets are refused by the mapping, not clamped
    res.success = true;
    res.message = settleMessage(settle);
    return true;
  }

  ros::NodeHandle nh_, pnh_;
  std::unique_ptr<MusashiSim> sim_;
  std::unique_ptr<DepthCamera> camera_;
  std::unique_ptr<lcm::LCM> lcm_;
  std::thread lcm_thread_;
  std::atomic<bool> running_{true};
  std::atomic<unsigned long> dropped_commands_{0};
  std::string command_channel_, state_channel_, initial_grasp_name_;
  DepthImage image_;
  std::mutex mutex_;
  bool sim_time_ = false, paused_ = false, camera_noise_ = true;
  int pending_steps_ = 0;
  double rtf_ = 1.0, state_period_ = 0.005, cam_period_ = 1.0 / 15, gt_period_ = 0.02, step_duration_ = 0.1;
  double clock_period_ = 0.001, next_clock_ = 0, next_state_ = 0;
  using PaceClock = std::chrono::steady_clock;
  PaceClock::time_point pace_wall0_;
  double pace_sim0_ = 0;
  double next_cam_ = 0, next_gt_ = 0, next_marker_ = 0;
  ros::Publisher cloud_pub_, tip_pub_, grasp_pub_, clock_pub_, marker_pub_, muscle_pub_;
  std::vector<ros::ServiceServer> srvs_;
  std::unique_ptr<tbnpb_common::LockStepLink> gate_;  // lock step (null: simulated time waits for nobody)
  bool was_pushing_ = false;                          // the tool was pushed in the last step (run loop only)
  // lock step: the last messages, for republish()
  tbnpb_lcm::muscle_state_t last_state_{};
  sensor_msgs::PointCloud2Ptr last_cloud_;
  geometry_msgs::PointStamped last_tip_;
  tbnpb_msgs::GraspState last_grasp_;

  // ---- diagnostics (a spinner thread, on a wall timer; never under mutex_) ----

  void diagnoseCommands(diagnostic_updater::DiagnosticStatusWrapper& stat) {
    const tbnpb_common::InputStats::Window w = commands_.window();
    using diagnostic_msgs::DiagnosticStatus;
    if (commands_.summarizeRefusals(stat, w, "dropped")) {
      // the refusals are the summary
    } else if (w.total_received == 0) {
      stat.summaryf(DiagnosticStatus::OK, "no muscle command on %s yet: holding the initial posture",
                    command_channel_.c_str());
    } else {
      stat.summaryf(DiagnosticStatus::OK, "muscle commands at %.1f Hz", w.rate);
    }
    stat.add("channel", command_channel_);
    commands_.add(stat, w);
  }

  void diagnoseSimulation(diagnostic_updater::DiagnosticStatusWrapper& stat) {
    using Status = diagnostic_updater::DiagnosticStatusWrapper;
    const uint64_t states = states_sent_.load();
    sim_stats_.report(
        stat, rtf_, [&](Status& s) { return tbnpb_common::lockStepWarning(gate_.get(), diag_lock_step_timeouts_, s); },
        [&](Status& s, double wall) {
          s.add("state channel", state_channel_);
          s.add("muscle state rate [Hz]", static_cast<double>(states - diag_states_) / wall);
          s.add("muscle states published", states);
          tbnpb_common::addLockStepValues(gate_.get(), s);
        });
    diag_states_ = states;
  }

  // diagnostics: counted without mutex_ (a synchronous move holds it for seconds)
  diagnostic_updater::Updater diag_;
  ros::WallTimer diag_timer_;
  tbnpb_common::InputStats commands_{"muscle command", {"undecodable", "counts disagree", "invalid"}};
  SimulationStats sim_stats_;
  std::atomic<uint64_t> states_sent_{0};
  uint64_t diag_states_ = 0, diag_lock_step_timeouts_ = 0;  // at the last report (the diagnostics' thread only)
};

}  // namespace tbnpb_sim

int main(int argc, char** argv) {
  ros::init(argc, argv, "musashi_sim");
  try {
    tbnpb_sim::MusashiSimNode node(ros::NodeHandle(), ros::NodeHandle("~"));
    ros::AsyncSpinner spinner(2);
    spinner.start();
    node.run();
  } catch (const std::exception& e) {
    ROS_FATAL("musashi_sim: %s", e.what());
    std::fprintf(stderr, "musashi_sim: %s\n", e.what());
    return 1;
  }
  return 0;
}
