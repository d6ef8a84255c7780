// pr2_sim: the PR2 + duster simulator as a ROS node (a thin shell over tbnpb_sim::Pr2Sim).
//
// Subscribes  r_arm_controller/command (trajectory_msgs/JointTrajectory; one without points
//             holds the arm where it is, as a PR2's trajectory controller does), ~joint_command
//             (sensor_msgs/JointState: direct position targets)
// Publishes   joint_states, kinect_head/depth_registered/points (organised XYZRGB, lazily),
//             tbnpb_sim/ground_truth/tool_tip (PointStamped, base_link),
//             tbnpb_sim/ground_truth/grasp_state (tbnpb_msgs/GraspState), tbnpb_sim/tool_markers
//             (the duster for rviz), /clock with use_sim_time
// Services    ~set_grasp_state, ~apply_disturbance, ~reset, ~pause (std_srvs/SetBool), ~step,
//             ~move_and_settle; each call is counted under its caller in the diagnostics
// Parameters  (beyond the physics') ~soft_limits: commands held within the URDF's
//             <safety_controller> soft limits, as a real PR2's safety controllers hold the arm;
//             ~camera_thread (wall clock only): the camera renders in a thread of its own, so the
//             physics keeps real time whatever rendering costs, frames it cannot keep up with are
//             dropped (counted), and each is stamped when sent, as a Kinect's driver does
//             (pr2_sim.launch interface:=robot sets both)
// Diagnostics /diagnostics every ~diagnostic_period [s, wall] (1): the arm commands (rate, age,
//             refused by reason, clamped, holds) and the simulation (simulated time, the real-time factor
//             reached, joint-state rate, refused service calls, moves that did not settle, push
//             waits timed out, lock-step time-outs, the service calls by caller)
// Lock step   with /use_sim_time and /tbnpb/lock_step true, joint_states and the cloud go out only
//             when the nodes acknowledging them on /lock_step/ack have processed the last ones
//             (tbnpb_common/lock_step_gate.h; ~lock_step_timeout [s, wall] bounds the wait for one node)
#include <diagnostic_updater/diagnostic_updater.h>
#include <geometry_msgs/PointStamped.h>
#include <ros/ros.h>
#include <rosgraph_msgs/Clock.h>
#include <sensor_msgs/JointState.h>
#include <sensor_msgs/PointCloud2.h>
#include <std_msgs/Bool.h>
#include <std_srvs/Empty.h>
#include <std_srvs/SetBool.h>
#include <std_srvs/Trigger.h>
#include <tbnpb_msgs/ApplyDisturbance.h>
#include <tbnpb_msgs/GraspState.h>
#include <tbnpb_msgs/MoveAndSettle.h>
#include <tbnpb_msgs/SetGraspState.h>
#include <trajectory_msgs/JointTrajectory.h>
#include <visualization_msgs/MarkerArray.h>

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <memory>
#include <mutex>
#include <thread>

#include "tbnpb_common/input_stats.h"
#include "tbnpb_common/lock_step_link.h"
#include "tbnpb_sim/pr2_sim.h"
#include "tbnpb_sim/settle.h"
#include "tbnpb_sim/sim_diagnostics.h"
#include "tbnpb_sim/sim_ros.h"

namespace tbnpb_sim {

class Pr2SimNode {
 public:
  Pr2SimNode(ros::NodeHandle nh, ros::NodeHandle pnh) : nh_(nh), pnh_(pnh), diag_(nh, pnh) {
    std::string urdf;
    if (!pnh_.getParam("robot_description", urdf) && !nh_.getParam("robot_description", urdf)) {
      throw std::runtime_error("need the URDF on 'robot_description' (or '~robot_description')");
    }
    SimParams sp;
    pnh_.param("control_mode", sp.control_mode, sp.control_mode);
    pnh_.param("dt", sp.dt, sp.dt);
    pnh_.param("scene_objects", sp.scene_objects, true);
    pnh_.param("backlash", sp.backlash, 0.0);
    pnh_.param("soft_limits", sp.soft_limits, false);
    std::map<std::string, double> m;
    if (pnh_.getParam("initial_positions", m)) sp.initial = m;
    if (!sp.initial.count("torso_lift_joint")) sp.initial["torso_lift_joint"] = 0.3;
    if (!sp.initial.count("head_tilt_joint")) sp.initial["head_tilt_joint"] = 0.5;
    m.clear();
    if (pnh_.getParam("joint_offsets", m)) sp.joint_offsets = m;
    readRealRobotErrors(sp);
    DusterParams dp;
    pnh_.param("cloth_length", dp.cloth_length, dp.cloth_length);
    pnh_.param("cloth_mass", dp.cloth_mass, dp.cloth_mass);
    pnh_.param("stick_flexural_rigidity", dp.stick_flexural_rigidity, dp.stick_flexural_rigidity);
    pnh_.param("stick_bend_damping", dp.stick_bend_damping, dp.stick_bend_damping);
    pnh_.param("grasp_torque", dp.grasp_torque, dp.grasp_torque);
    pnh_.param("grasp_force", dp.grasp_force, dp.grasp_force);
    GraspState g;
    pnh_.param<std::string>("tool_type", g.tool_type, "normal");
    pnh_.param("l_tool", g.l_tool, 0.5);
    pnh_.param("phi_tool", g.phi_tool, 0.0);
    pnh_.param("psi_tool", g.psi_tool, 0.0);
    pnh_.param("real_time_factor", rtf_, 1.0);
    nh_.param("/use_sim_time", sim_time_, false);
    if (rtf_ < 0) throw std::runtime_error("'~real_time_factor' must be >= 0 (0 = as fast as possible)");
    if (rtf_ == 0 && !sim_time_) {
      ROS_WARN("pr2_sim: ~real_time_factor 0 needs /use_sim_time; running in real time");
      rtf_ = 1.0;
    }
    double js_rate = 100, cam_rate = 15, gt_rate = 50, clock_rate = 1000;
    pnh_.param("clock_rate", clock_rate, 1000.0);
    pnh_.param("joint_state_rate", js_rate, 100.0);
    pnh_.param("camera_rate", cam_rate, 15.0);
    pnh_.param("ground_truth_rate", gt_rate, 50.0);
    if (!(js_rate > 0 && cam_rate > 0 && gt_rate > 0 && clock_rate > 0))
      throw std::runtime_error("publish rates must be > 0");
    clock_period_ = 1.0 / clock_rate;
    js_period_ = 1.0 / js_rate;
    cam_period_ = 1.0 / cam_rate;
    gt_period_ = 1.0 / gt_rate;
    CameraParams cp;
    int w = 640, h = 480, seed = 1;
    pnh_.param("camera_width", w, 640);
    pnh_.param("camera_height", h, 480);
    pnh_.param("camera_noise", camera_noise_, true);
    pnh_.param("camera_thread", camera_thread_, false);
    pnh_.param("seed", seed, 1);
    if (!((w == 640 && h == 480) || (w == 320 && h == 240))) throw std::runtime_error("camera: 640x480 or 320x240");
    if (camera_thread_ && sim_time_)
      throw std::runtime_error("'~camera_thread' is for the wall clock (no /use_sim_time)");
    cp.seed = static_cast<uint64_t>(seed);
    pnh_.param("depth_step_at_1m", cp.depth_step_at_1m, 0.0);
    if (!(cp.depth_step_at_1m >= 0 && cp.depth_step_at_1m < 0.1)) {
      throw std::runtime_error("'~depth_step_at_1m' must be within [0, 0.1) m");
    }
    camera_ = std::make_unique<DepthCamera>(cp.scaled(w, h));
    pnh_.param("joint_noise", sp.joint_noise, 0.0);
    sp.noise_seed = static_cast<uint64_t>(seed);
    try {
      model_ = std::make_unique<RobotModel>(urdf);
      sim_ = std::make_unique<Pr2Sim>(*model_, sp, dp, g);
    } catch (const std::exception& e) {
      throw std::runtime_error(std::string("cannot build the simulation: ") + e.what());
    }

    js_pub_ = nh_.advertise<sensor_msgs::JointState>("joint_states", 10);
    cloud_pub_ = nh_.advertise<sensor_msgs::PointCloud2>("kinect_head/depth_registered/points", 2);
    tip_pub_ = nh_.advertise<geometry_msgs::PointStamped>("tbnpb_sim/ground_truth/tool_tip", 10);
    grasp_pub_ = nh_.advertise<tbnpb_msgs::GraspState>("tbnpb_sim/ground_truth/grasp_state", 10, true);
    marker_pub_ = nh_.advertise<visualization_msgs::MarkerArray>("tbnpb_sim/tool_markers", 2);
    if (sim_time_) clock_pub_ = nh_.advertise<rosgraph_msgs::Clock>("/clock", 10);
    traj_sub_ = nh_.subscribe("r_arm_controller/command", 10, &Pr2SimNode::onTrajectory, this);
    target_sub_ = pnh_.subscribe("joint_command", 10, &Pr2SimNode::onTargets, this);
    serve("set_grasp_state", &Pr2SimNode::setGrasp);
    serve("apply_disturbance", &Pr2SimNode::disturb);
    serve("reset", &Pr2SimNode::reset);
    serve("pause", &Pr2SimNode::pause);
    serve("step", &Pr2SimNode::step);
    serve("move_and_settle", &Pr2SimNode::moveAndSettle);
    pnh_.param("motors", motors_, false);
    if (motors_) {
      // what a PR2's pr2_ethercat offers (the run-stop and its reset): the robot's, not the
      // simulator's, so uncounted; behind the robot interface remapped to /pr2_ethercat/
      halted_pub_ = nh_.advertise<std_msgs::Bool>("pr2_ethercat/motors_halted", 1, true);
      motor_srvs_.push_back(nh_.advertiseService("pr2_ethercat/halt_motors", &Pr2SimNode::haltMotors, this));
      motor_srvs_.push_back(nh_.advertiseService("pr2_ethercat/reset_motors", &Pr2SimNode::resetMotors, this));
      publishHalted();
      halted_timer_ =
          nh_.createWallTimer(ros::WallDuration(1.0), [this](const ros::WallTimerEvent&) { publishHalted(); });
    }
    pnh_.param("step_duration", step_duration_, 0.1);
    // it takes the commands and the pushes passed on to it
    gate_ = tbnpb_common::LockStepLink::fromParams(nh_, pnh_, sim_time_, {"command", "push"});
    if (gate_) {
      // the graph's nodes make themselves known by acknowledging the first state while it waits
      paused_ = gate_->startPaused();
      sim_stats_.setPaused(paused_);
    }
    diag_.add("arm commands", this, &Pr2SimNode::diagnoseCommands);
    diag_.add("simulation", this, &Pr2SimNode::diagnoseSimulation);
    sim_stats_.start();
    diag_timer_ = tbnpb_common::reportOnWallClock(nh_, pnh_, diag_);
    if (camera_thread_) render_thread_ = std::thread([this] { renderLoop(); });  // last: nothing throws after it
    ROS_INFO("pr2_sim: %s control, %s duster (l %.2f m, phi %.0f deg), camera %dx%d at %.0f Hz, %s",
             sp.control_mode.c_str(), g.tool_type.c_str(), g.l_tool, g.phi_tool * 180 / M_PI, w, h, cam_rate,
             sim_time_ ? (gate_ ? "simulated time in lock step" : "simulated time") : "wall time");
  }

  ~Pr2SimNode() {
    if (render_thread_.joinable()) {
      {
        std::lock_guard<std::mutex> lock(frame_mutex_);
        stop_rendering_ = true;
      }
      frame_cv_.notify_all();
      render_thread_.join();
    }
  }

  void run() {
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
          push_ended = was_pushing_ && !sim_->duster().pushing();
          was_pushing_ = sim_->duster().pushing();
        }
      }
      if (!paused && gate_) {
        publishInLockStep(due, push_ended);
      } else if (!paused) {
        std::lock_guard<std::mutex> lock(mutex_);
        publishDue(due);
      }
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
        // pace simulated time against the wall clock
        double ahead;
        {
          std::lock_guard<std::mutex> lock(mutex_);
          ahead = (sim_->time() - pace_sim0_) / rtf_ -
                  std::chrono::duration<double>(PaceClock::now() - pace_wall0_).count();
        }
        if (ahead > 0.002) std::this_thread::sleep_for(std::chrono::duration<double>(ahead));
      }
    }
  }

 private:
  ros::Time stamp() const { return sim_time_ ? ros::Time(1.0 + sim_->time()) : ros::Time::now(); }

  // Advertises ~name with `cb`, counting each call under its caller's name for the diagnostics
  // (behind a robot's interface, the test checks that no node of the stack called one).
  template <class Req, class Res>
  void serve(const std::string& name, bool (Pr2SimNode::*cb)(const Req&, Res&)) {
    using Event = ros::ServiceEvent<Req, Res>;
    srvs_.push_back(pnh_.advertiseService<Event>(name, boost::function<bool(Event&)>([this, name, cb](Event& e) {
                                                   sim_stats_.called(name, e.getCallerName());
                                                   return (this->*cb)(e.getRequest(), e.getResponse());
                                                 })));
  }

  // What is due at the current simulated time.
  struct Due {
    bool clock = false, joint_states = false, ground_truth = false, markers = false, cloud = false;
  };

  // camera = false skips the head camera (move_and_settle: frames of a moving tool are not wanted
  // and rendering would dominate the call).
  Due dueNow(bool force, bool camera) const {
    const double t = sim_->time();
    Due d;
    d.clock = sim_time_ && (force || t >= next_clock_ - 1e-9);
    d.joint_states = force || t >= next_js_;
    d.ground_truth = force || t >= next_gt_;
    d.markers = (force || t >= next_marker_) && marker_pub_.getNumSubscribers() > 0;
    d.cloud = camera && (force || t >= next_cam_) && cloud_pub_.getNumSubscribers() > 0;
    // lock step: a frame goes out with a joint state (at most a joint-state period late), so that
    // the tf of its time is there when the detector looks: simulated time does not move on
    // to the next joint state before the frame is processed
    if (gate_ && !d.joint_states) d.cloud = false;
    return d;
  }

  void publishAll(bool force, bool camera = true) { publishDue(dueNow(force, camera)); }

  // Lock step: what is due goes out in the order the graph consumes it, and simulated time stands
  // until the graph has processed each part: the end of a push (its caller goes on from there),
  // the joint states (the controller's arrival test, whose result the experiment takes), the
  // frame (the tip, and p updated from it), then the ground truth (the experiment's decisions,
  // and the commands of the goals it sends, which so act from the next step on).
  void publishInLockStep(const Due& due, bool push_ended) {
    if (push_ended) {
      {
        std::lock_guard<std::mutex> lock(mutex_);
        gate_->published("disturbance", stamp());
      }
      gate_->wait("disturbance");
    }
    Due part;
    part.clock = due.clock;
    part.joint_states = due.joint_states;
    const std::pair<const char*, Due> parts[] = {
        {"joint_states", part}, {"cloud", only(due, &Due::cloud)}, {"ground_truth", only(due, &Due::ground_truth)}};
    for (const auto& [input, what] : parts) {
      {
        std::lock_guard<std::mutex> lock(mutex_);
        publishDue(what);
      }
      if (what.joint_states || what.cloud || what.ground_truth) gate_->wait(input);
    }
    Due markers;
    markers.markers = due.markers;
    std::lock_guard<std::mutex> lock(mutex_);
    publishDue(markers);
  }

  static Due only(const Due& due, bool Due::*flag) {
    Due d;
    d.*flag = due.*flag;
    return d;
  }

  // The real robot's profile beyond the joint offsets (tbnpb_sim/config/real_profile.yaml):
  // ~pid_gains {joint: {p, i, i_clamp}}, ~counterbalance_residual {joint: N m} and
  // ~camera_mount_error {joint, xyz [m], rpy [rad]}. A malformed entry stops the node with why.
  void readRealRobotErrors(SimParams& sp) {
    XmlRpc::XmlRpcValue v;
    auto number = [](XmlRpc::XmlRpcValue& x, const std::string& what) {
      if (x.getType() == XmlRpc::XmlRpcValue::TypeDouble) return static_cast<double>(x);
      if (x.getType() == XmlRpc::XmlRpcValue::TypeInt) return static_cast<double>(static_cast<int>(x));
      throw std::runtime_error(what + " must be a number");
    };
    if (pnh_.getParam("pid_gains", v)) {
      if (v.getType() != XmlRpc::XmlRpcValue::TypeStruct) throw std::runtime_error("'~pid_gains' must be a dictionary");
      for (auto& kv : v) {
        if (kv.second.getType() != XmlRpc::XmlRpcValue::TypeStruct) {
          throw std::runtime_error("'~pid_gains/" + kv.first + "' must be {p, i, i_clamp}");
        }
        SimParams::PidGains g;
        for (const char* key : {"p", "i", "i_clamp"}) {
          if (!kv.second.hasMember(key)) throw std::runtime_error("'~pid_gains/" + kv.first + "' has no " + key);
        }
        g.p = number(kv.second["p"], "'~pid_gains/" + kv.first + "/p'");
        g.i = number(kv.second["i"], "'~pid_gains/" + kv.first + "/i'");
        g.i_clamp = number(kv.second["i_clamp"], "'~pid_gains/" + kv.first + "/i_clamp'");
        sp.pid[kv.first] = g;
      }
    }
    std::map<std::string, double> m;
    if (pnh_.getParam("counterbalance_residual", m)) sp.counterbalance_residual = m;
    if (pnh_.getParam("camera_mount_error", v)) {
      if (v.getType() != XmlRpc::XmlRpcValue::TypeStruct || !v.hasMember("joint") || !v.hasMember("xyz") ||
          !v.hasMember("rpy") || v["joint"].getType() != XmlRpc::XmlRpcValue::TypeString) {
        throw std::runtime_error("'~camera_mount_error' must be {joint, xyz: [x, y, z], rpy: [r, p, y]}");
      }
      sp.camera_mount_joint = static_cast<std::string>(v["joint"]);
      for (const char* key : {"xyz", "rpy"}) {
        XmlRpc::XmlRpcValue& a = v[key];
        if (a.getType() != XmlRpc::XmlRpcValue::TypeArray || a.size() != 3) {
          throw std::runtime_error(std::string("'~camera_mount_error/") + key + "' must be a list of 3 numbers");
        }
        Eigen::Vector3d& out = std::string(key) == "xyz" ? sp.camera_mount_xyz : sp.camera_mount_rpy;
        for (int i = 0; i < 3; ++i) out[i] = number(a[i], std::string("'~camera_mount_error/") + key + "'");
      }
    }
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
    if (due.joint_states) {
      next_js_ = t + js_period_;
      sensor_msgs::JointState js;
      js.header.stamp = now;
      for (const auto& kv : sim_->jointReadings()) {
        js.name.push_back(kv.first);
        js.position.push_back(kv.second);
        js.velocity.push_back(sim_->velocities().at(kv.first));
      }
      js_pub_.publish(js);
      ++joint_states_sent_;
      if (gate_) {
        last_js_ = js;
        gate_->published("joint_states", now);
      }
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
      const GraspState g = sim_->grasp();
      tbnpb_msgs::GraspState gs = toMsg(g);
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
      publishToolMarkers(now);
    }
    if (due.cloud) {
      next_cam_ = t + cam_period_;
      publishCloud(now);
      if (gate_) gate_->published("cloud", now);
    }
  }

  void publishToolMarkers(const ros::Time& now) {
    marker_pub_.publish(toolMarkers(sim_->duster().shapes(), sim_->model().rootLink(), now));
  }

  void publishCloud(const ros::Time& now) {
    if (camera_thread_) {
      // the scene as it is now, rendered beside the physics; a frame due while the last one is
      // still being rendered is dropped, as a camera's driver drops what it cannot send
      std::lock_guard<std::mutex> lock(frame_mutex_);
      if (frame_pending_ || rendering_) {
        ++frames_dropped_;
        return;
      }
      frame_scene_ = sim_->scene();
      frame_pose_ = sim_->cameraPose();
      frame_pending_ = true;
      frame_cv_.notify_one();
      return;
    }
    // lock step: frame k's noise whether or not frames went out before the detector subscribed
    if (gate_) camera_->seedFrame(static_cast<uint64_t>(std::llround(sim_->time() / cam_period_)));
    sim_->render(*camera_, image_, camera_noise_);
    sensor_msgs::PointCloud2Ptr c = boost::make_shared<sensor_msgs::PointCloud2>();
    toCloud(image_, sim_->params().camera_frame, now, *c);
    cloud_pub_.publish(c);
    if (gate_) last_cloud_ = c;
  }

  // ~camera_thread: renders the frames publishCloud hands over, outside the simulation's lock, and
  // stamps each when it is sent (a Kinect's driver stamps a frame on arrival, after its exposure).
  void renderLoop() {
    std::vector<Primitive> scene;
    Eigen::Isometry3d pose;
    while (true) {
      {
        std::unique_lock<std::mutex> lock(frame_mutex_);
        frame_cv_.wait(lock, [this] { return frame_pending_ || stop_rendering_; });
        if (stop_rendering_) return;
        scene.swap(frame_scene_);
        pose = frame_pose_;
        frame_pending_ = false;
        rendering_ = true;
      }
      camera_->render(scene, pose, image_, camera_noise_);
      sensor_msgs::PointCloud2Ptr c = boost::make_shared<sensor_msgs::PointCloud2>();
      toCloud(image_, sim_->params().camera_frame, ros::Time::now(), *c);
      cloud_pub_.publish(c);
      ++frames_sent_;
      std::lock_guard<std::mutex> lock(frame_mutex_);
      rendering_ = false;
    }
  }

  // Lock step, paused: the state it stands at goes out again (the same messages: a joint state
  // drawn again would use up the encoders' noise, and the run would depend on how long it waited).
  void republish() {
    if (sim_time_) {
      rosgraph_msgs::Clock c;
      c.clock = stamp();
      clock_pub_.publish(c);
    }
    if (!last_cloud_ && cloud_pub_.getNumSubscribers() > 0) {
      Due d;
      d.cloud = true;
      publishDue(d);  // the first frame (its noise is its own: seedFrame)
    } else if (last_cloud_) {
      cloud_pub_.publish(last_cloud_);
    }
    js_pub_.publish(last_js_);
    grasp_pub_.publish(last_grasp_);
    tip_pub_.publish(last_tip_);
  }

  // ---- the motors (~motors): halted, the arm stops where it is and takes no command until reset ----

  void publishHalted() {
    std_msgs::Bool b;
    b.data = halted_;
    halted_pub_.publish(b);
  }

  bool haltMotors(std_srvs::Empty::Request&, std_srvs::Empty::Response&) {
    if (!halted_.exchange(true)) {
      {
        std::lock_guard<std::mutex> lock(mutex_);
        sim_->hold();
      }
      ROS_WARN(
          "pr2_sim: the motors are halted: the arm holds where it is and takes no command until "
          "pr2_ethercat/reset_motors");
    }
    publishHalted();
    return true;
  }

  bool resetMotors(std_srvs::Empty::Request&, std_srvs::Empty::Response&) {
    if (halted_.exchange(false)) ROS_INFO("pr2_sim: the motors are reset");
    publishHalted();
    return true;
  }

  void onTrajectory(const trajectory_msgs::JointTrajectory::ConstPtr& msg) {
    if (halted_ && !msg->points.empty()) {
      commands_.received();
      commands_.refused("motors halted", "the motors are halted");
      ROS_WARN_THROTTLE(2.0, "pr2_sim: ignoring a trajectory: the motors are halted");
      if (gate_) gate_->ack("command", msg->header.stamp);
      return;
    }
    if (msg->points.empty()) {
      // a PR2 trajectory controller's stop: the arm holds where it is
      commands_.received();
      {
        std::lock_guard<std::mutex> lock(mutex_);
        sim_->hold();
      }
      ++holds_;
      if (gate_) gate_->ack("command", msg->header.stamp);
      return;
    }
    Trajectory t;
    t.joints = msg->joint_names;
    for (const auto& p : msg->points) {
      t.times.push_back(p.time_from_start.toSec());
      t.positions.push_back(p.positions);
    }
    apply(t, "trajectory");
    // lock step: a command passed on by the controller (stamped with the goal's time) has arrived
    if (gate_) gate_->ack("command", msg->header.stamp);
  }

  void onTargets(const sensor_msgs::JointState::ConstPtr& msg) {
    Trajectory t;
    t.joints = msg->name;
    t.times = {0.0};
    t.positions = {msg->position};
    apply(t, "joint command");
  }

  void apply(const Trajectory& t, const char* what) {
    commands_.received();
    std::lock_guard<std::mutex> lock(mutex_);
    std::string why;
    bool clamped = false;
    if (!sim_->setTrajectory(t, why, &clamped)) {
      commands_.refused(refusalReason(why), why);
      ROS_WARN_THROTTLE(2.0, "pr2_sim: ignoring a %s: %s", what, why.c_str());
    } else if (clamped) {
      ++clamped_;
      ROS_WARN_THROTTLE(2.0, "pr2_sim: a %s beyond the joint limits was clamped to them", what);
    }
  }

  // The reason counted for one of Pr2Sim::setTrajectory's sentences.
  static std::string refusalReason(const std::string& why) {
    if (why.find("unknown joint") != std::string::npos) return "unknown joint";
    if (why.find("NaN") != std::string::npos) return "NaN or Inf";
    if (why.find("time_from_start") != std::string::npos) return "times";
    return "sizes";
  }

  // ---- diagnostics (a spinner thread, on a wall timer; never under mutex_) ----

  void diagnoseCommands(diagnostic_updater::DiagnosticStatusWrapper& stat) {
    const tbnpb_common::InputStats::Window w = commands_.window();
    using diagnostic_msgs::DiagnosticStatus;
    if (commands_.summarizeRefusals(stat, w)) {
      // the refusals are the summary
    } else if (w.total_received == 0) {
      stat.summary(DiagnosticStatus::OK, "no arm command yet: holding the initial posture");
    } else {
      stat.summaryf(DiagnosticStatus::OK, "%llu arm commands, the last %.1f s ago",
                    static_cast<unsigned long long>(w.total_received), w.age);
    }
    commands_.add(stat, w);
    stat.add("clamped to the joint limits", clamped_.load());
    stat.add("holds (empty trajectories)", holds_.load());
  }

  void diagnoseSimulation(diagnostic_updater::DiagnosticStatusWrapper& stat) {
    using Status = diagnostic_updater::DiagnosticStatusWrapper;
    const uint64_t js = joint_states_sent_.load();
    sim_stats_.report(
        stat, rtf_, [&](Status& s) { return tbnpb_common::lockStepWarning(gate_.get(), diag_lock_step_timeouts_, s); },
        [&](Status& s, double wall) {
          s.add("joint state rate [Hz]", static_cast<double>(js - diag_joint_states_) / wall);
          s.add("joint states published", js);
          if (camera_thread_) {
            const uint64_t sent = frames_sent_.load();
            s.add("camera rate [Hz]", static_cast<double>(sent - diag_frames_) / wall);
            s.add("camera frames dropped (rendering behind)", frames_dropped_.load());
            diag_frames_ = sent;
          }
          tbnpb_common::addLockStepValues(gate_.get(), s);
        });
    diag_joint_states_ = js;
  }

  bool setGrasp(const tbnpb_msgs::SetGraspState::Request& req, tbnpb_msgs::SetGraspState::Response& res) {
    std::lock_guard<std::mutex> lock(mutex_);
    GraspState g = sim_->grasp();
    if (!req.tool_type.empty()) g.tool_type = req.tool_type;
    g.l_tool = req.l_tool;
    g.phi_tool = req.phi_tool;
    g.psi_tool = req.psi_tool;
    std::string why;
    res.success = sim_->setGrasp(g, why);
    res.message = res.success ? "grasp set to " + g.label() + " (" + g.tool_type + ")" : why;
    if (!res.success) sim_stats_.refuseCall("set_grasp_state", why);
    return true;
  }

  bool disturb(const tbnpb_msgs::ApplyDisturbance::Request& req, tbnpb_msgs::ApplyDisturbance::Response& res) {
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
      GraspState g = before;
      g.l_tool = req.target_l_tool;
      g.phi_tool = req.target_phi_tool;
      g.psi_tool = req.target_psi_tool;
      std::lock_guard<std::mutex> lock(mutex_);
      res.success = sim_->setGrasp(g, why);
      applied();
    } else {
      // The force may be given in any link of the robot (e.g. r_gripper_tool_frame: -z pushes
      // the stick down in the hand, turning phi_tool); empty = base_link.
      const std::string frame = req.frame_id.empty() ? sim_->params().model_frame : req.frame_id;
      {
        std::lock_guard<std::mutex> lock(mutex_);
        if (!sim_->model().hasLink(frame)) {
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
        ROS_WARN("pr2_sim: the push of %.2f s is not over after %.1f s of wall time%s; answering with the grasp now",
                 req.duration, pushWaitTimeout(req.duration, rtf_), sim_stats_.paused() ? " (paused)" : "");
      }
    }
    if (!res.success) sim_stats_.refuseCall("apply_disturbance", why);
    std::lock_guard<std::mutex> lock(mutex_);
    const GraspState after = sim_->grasp();
    res.slipped = std::abs(after.l_tool - before.l_tool) > 0.005 || std::abs(after.phi_tool - before.phi_tool) > 0.01;
    res.grasp_after = toMsg(after);
    res.grasp_after.header.stamp = stamp();
    res.message = res.success ? (res.slipped ? "the grasp slipped to " + after.label() : "the grasp held") : why;
    return true;
  }

  bool reset(const std_srvs::Trigger::Request&, std_srvs::Trigger::Response& res) {
    std::lock_guard<std::mutex> lock(mutex_);
    sim_->reset();
    sim_stats_.setTime(sim_->time());
    if (gate_) gate_->reset();
    next_js_ = next_cam_ = next_gt_ = next_clock_ = 0;
    pace_wall0_ = PaceClock::now();
    pace_sim0_ = sim_->time();
    res.success = true;
    res.message = "simulation reset";
    return true;
  }

  bool pause(const std_srvs::SetBool::Request& req, std_srvs::SetBool::Response& res) {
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

  bool step(const std_srvs::Trigger::Request&, std_srvs::Trigger::Response& res) {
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

  // Moves the arm and steps the simulation synchronously (holding the lock, so the run loop
  // waits) until the tool has settled; every topic keeps being published on the way, unless
  // the request is quiet (then only the state at the end is).
  bool moveAndSettle(const tbnpb_msgs::MoveAndSettle::Request& req, tbnpb_msgs::MoveAndSettle::Response& res) {
    if (!(req.move_time > 0 && req.settle_time >= 0 && req.move_time + req.settle_time <= 30.0)) {
      res.success = false;
      res.message = "need move_time > 0, settle_time >= 0 and move_time + settle_time <= 30 s";
      sim_stats_.refuseCall("move_and_settle", res.message);
      return true;
    }
    Trajectory t;
    t.joints = req.joint_names;
    t.times = {req.move_time};
    t.positions = {req.positions};
    std::lock_guard<std::mutex> lock(mutex_);
    std::string why;
    bool clamped = false;
    if (!sim_->setTrajectory(t, why, &clamped)) {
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
    if (req.quiet) publishAll(/*force=*/true, /*camera=*/false);
    // the call ran ahead of the wall clock on purpose: pace from here on, not back to the old schedule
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
    res.clamped = clamped;
    res.success = true;
    res.message = settleMessage(settle);
    return true;
  }

  ros::NodeHandle nh_, pnh_;
  std::unique_ptr<RobotModel> model_;
  std::unique_ptr<Pr2Sim> sim_;
  std::unique_ptr<DepthCamera> camera_;
  DepthImage image_;
  std::mutex mutex_;
  bool sim_time_ = false, paused_ = false, camera_noise_ = true, camera_thread_ = false;
  // ~camera_thread: the frame handed to the render thread (frame_mutex_), and the thread
  std::mutex frame_mutex_;
  std::condition_variable frame_cv_;
  std::vector<Primitive> frame_scene_;
  Eigen::Isometry3d frame_pose_ = Eigen::Isometry3d::Identity();
  bool frame_pending_ = false, rendering_ = false, stop_rendering_ = false;
  std::atomic<uint64_t> frames_sent_{0}, frames_dropped_{0};
  std::thread render_thread_;
  int pending_steps_ = 0;
  double rtf_ = 1.0, js_period_ = 0.01, cam_period_ = 1.0 / 15, gt_period_ = 0.02, step_duration_ = 0.1;
  double clock_period_ = 0.001, next_clock_ = 0;
  using PaceClock = std::chrono::steady_clock;
  PaceClock::time_point pace_wall0_;  // real_time_factor pacing: wall time and sim time it counts from
  double pace_sim0_ = 0;
  double next_js_ = 0, next_cam_ = 0, next_gt_ = 0, next_marker_ = 0;
  ros::Publisher js_pub_, cloud_pub_, tip_pub_, grasp_pub_, clock_pub_, marker_pub_;
  ros::Subscriber traj_sub_, target_sub_;
  std::vector<ros::ServiceServer> srvs_;
  bool motors_ = false;  // ~motors: pr2_ethercat's run-stop (halt_motors, reset_motors, motors_halted)
  std::atomic<bool> halted_{false};
  ros::Publisher halted_pub_;
  std::vector<ros::ServiceServer> motor_srvs_;
  ros::WallTimer halted_timer_;
  std::unique_ptr<tbnpb_common::LockStepLink> gate_;  // lock step (null: simulated time waits for nobody)
  bool was_pushing_ = false;                          // the tool was pushed in the last step (run loop only)
  // lock step: the last messages, for republish()
  sensor_msgs::JointState last_js_;
  sensor_msgs::PointCloud2Ptr last_cloud_;
  geometry_msgs::PointStamped last_tip_;
  tbnpb_msgs::GraspState last_grasp_;

  // diagnostics: counted without mutex_ (a synchronous move holds it for seconds)
  diagnostic_updater::Updater diag_;
  ros::WallTimer diag_timer_;
  tbnpb_common::InputStats commands_{"arm command", {"unknown joint", "NaN or Inf", "sizes", "times"}};
  SimulationStats sim_stats_;
  std::atomic<uint64_t> clamped_{0}, holds_{0}, joint_states_sent_{0};
  // at the last report (the diagnostics' thread only)
  uint64_t diag_joint_states_ = 0, diag_lock_step_timeouts_ = 0, diag_frames_ = 0;
};

}  // namespace tbnpb_sim

int main(int argc, char** argv) {
  ros::init(argc, argv, "pr2_sim");
  try {
    tbnpb_sim::Pr2SimNode node(ros::NodeHandle(), ros::NodeHandle("~"));
    ros::AsyncSpinner spinner(3);  // a push's caller waits in one; the acknowledgements need another
    spinner.start();
    node.run();
  } catch (const std::exception& e) {
    ROS_FATAL("pr2_sim: %s", e.what());
    std::fprintf(stderr, "pr2_sim: %s\n", e.what());
    return 1;
  }
  return 0;
}
