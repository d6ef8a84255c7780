#include "tbnpb_sim/sim_node.h"

#include <rosgraph_msgs/Clock.h>

#include <cmath>
#include <stdexcept>
#include <thread>
#include <tuple>
#include <utility>

#include "tbnpb_common/wall_diagnostics.h"
#include "tbnpb_sim/settle.h"
#include "tbnpb_sim/sim_ros.h"

namespace tbnpb_sim {

SimNode::SimNode(ros::NodeHandle nh, ros::NodeHandle pnh, Options options)
    : nh_(nh), pnh_(pnh), options_(std::move(options)), diag_(nh, pnh) {
  if (!pnh_.getParam("robot_description", urdf_) && !nh_.getParam("robot_description", urdf_)) {
    throw std::runtime_error("need the URDF on 'robot_description' (or '~robot_description')");
  }
  pnh_.param("real_time_factor", rtf_, 1.0);
  nh_.param("/use_sim_time", sim_time_, false);
  if (rtf_ < 0) throw std::runtime_error("'~real_time_factor' must be >= 0 (0 = as fast as possible)");
  if (rtf_ == 0 && !sim_time_) {
    ROS_WARN("%s: ~real_time_factor 0 needs /use_sim_time; running in real time", options_.name.c_str());
    rtf_ = 1.0;
  }
  double clock_rate = 1000, state_rate = options_.state_rate, cam_rate = 15, gt_rate = 50;
  pnh_.param("clock_rate", clock_rate, 1000.0);
  pnh_.param(options_.state_rate_param, state_rate, options_.state_rate);
  pnh_.param("camera_rate", cam_rate, 15.0);
  pnh_.param("ground_truth_rate", gt_rate, 50.0);
  if (!(clock_rate > 0 && state_rate > 0 && cam_rate > 0 && gt_rate > 0)) {
    throw std::runtime_error("publish rates must be > 0");
  }
  clock_period_ = 1.0 / clock_rate;
  state_period_ = 1.0 / state_rate;
  cam_period_ = 1.0 / cam_rate;
  gt_period_ = 1.0 / gt_rate;
  pnh_.param("camera_width", width_, 640);
  pnh_.param("camera_height", height_, 480);
  if (!((width_ == 640 && height_ == 480) || (width_ == 320 && height_ == 240))) {
    throw std::runtime_error("camera: 640x480 or 320x240");
  }
  pnh_.param("camera_noise", camera_noise_, true);
  pnh_.param("seed", seed_, 1);
  pnh_.param("step_duration", step_duration_, 0.1);
}

void SimNode::start(Simulation& sim, CameraParams camera) {
  sim_ = &sim;
  camera.seed = static_cast<uint64_t>(seed_);
  camera_ = std::make_unique<DepthCamera>(camera.scaled(width_, height_));
  cloud_pub_ = nh_.advertise<sensor_msgs::PointCloud2>(options_.cloud_topic, 2);
  tip_pub_ = nh_.advertise<geometry_msgs::PointStamped>("tbnpb_sim/ground_truth/tool_tip", 10);
  grasp_pub_ = nh_.advertise<tbnpb_msgs::GraspState>("tbnpb_sim/ground_truth/grasp_state", 10, true);
  marker_pub_ = nh_.advertise<visualization_msgs::MarkerArray>("tbnpb_sim/tool_markers", 2);
  if (sim_time_) clock_pub_ = nh_.advertise<rosgraph_msgs::Clock>("/clock", 10);
  serve("set_grasp_state", &SimNode::setGraspState);
  serve("apply_disturbance", &SimNode::disturb);
  serve("reset", &SimNode::reset);
  serve("pause", &SimNode::pause);
  serve("step", &SimNode::step);
  serve("move_and_settle", &SimNode::moveAndSettle);
  gate_ = tbnpb_common::LockStepLink::fromParams(nh_, pnh_, sim_time_, options_.takes);
  if (gate_) {
    // the graph's nodes make themselves known by acknowledging the first state while it waits
    paused_ = gate_->startPaused();
    sim_stats_.setPaused(paused_);
  }
  diag_.add("simulation", this, &SimNode::diagnoseSimulation);
  sim_stats_.start();
  diag_timer_ = tbnpb_common::reportOnWallClock(nh_, pnh_, diag_);
}

const char* SimNode::clockName() const {
  return sim_time_ ? (gate_ ? "simulated time in lock step" : "simulated time") : "wall time";
}

void SimNode::run() {
  restartPacing();
  publishAll(true);
  while (ros::ok()) {
    bool paused, push_ended = false;
    Due due;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      paused = paused_ && pending_steps_ == 0;
      if (!paused) {
        {
          tbnpb_common::WallProfile::Section s(profile_, kPhysics);
          sim_->step();
        }
        sim_stats_.setTime(sim_->time());
        if (pending_steps_ > 0) --pending_steps_;
        due = dueNow(false, true);
        const bool pushing = sim_->pushing();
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
      // pace simulated time against the wall clock
      double ahead;
      {
        std::lock_guard<std::mutex> lock(mutex_);
        ahead =
            (sim_->time() - pace_sim0_) / rtf_ - std::chrono::duration<double>(PaceClock::now() - pace_wall0_).count();
      }
      if (ahead > 0.002) {
        tbnpb_common::WallProfile::Section s(profile_, kPacing);
        std::this_thread::sleep_for(std::chrono::duration<double>(ahead));
      }
    }
  }
}

void SimNode::restartPacing() {
  pace_wall0_ = PaceClock::now();
  pace_sim0_ = sim_->time();
}

SimNode::Due SimNode::dueNow(bool force, bool camera) const {
  const double t = sim_->time();
  Due d;
  d.clock = sim_time_ && (force || t >= next_clock_ - 1e-9);
  d.state = force || t >= next_state_ - options_.state_early;
  d.ground_truth = force || t >= next_gt_;
  d.markers = (force || t >= next_marker_) && markersWanted();
  d.cloud = camera && (force || t >= next_cam_) && cloud_pub_.getNumSubscribers() > 0;
  // lock step: a frame goes out with a state (at most a state period late), so that the tf of its
  // time is there when the detector looks: simulated time does not move on to the next state
  // before the frame is processed
  if (gate_ && !d.state) d.cloud = false;
  return d;
}

// Lock step: what is due goes out in the order the graph consumes it, and simulated time stands
// until the graph has processed each part: the end of a push (its caller goes on from there), the
// state (the controller's arrival test on it, whose result the experiment takes; the MusashiLarm's
// bridge passes it on as the joint state and sends the step's muscle command), the frame (the
// tip, and p updated from it), then the ground truth (the experiment's decisions, and the
// commands of the goals it sends, which so act from the next step on).
void SimNode::publishInLockStep(const Due& due, bool push_ended) {
  if (push_ended) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      gate_->published("disturbance", stamp());
    }
    tbnpb_common::WallProfile::Section s(profile_, kWaitDisturbance);
    gate_->wait("disturbance");
  }
  Due state, cloud, truth, markers;
  state.clock = due.clock;
  state.state = due.state;
  cloud.cloud = due.cloud;
  truth.ground_truth = due.ground_truth;
  markers.markers = due.markers;
  const std::tuple<const char*, Due, ProfilePart> parts[] = {{options_.state.c_str(), state, kWaitState},
                                                             {"cloud", cloud, kWaitCloud},
                                                             {"ground_truth", truth, kWaitGroundTruth}};
  for (const auto& [input, what, waiting] : parts) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      publishDue(what);
    }
    if (what.state || what.cloud || what.ground_truth) {
      tbnpb_common::WallProfile::Section s(profile_, waiting);
      gate_->wait(input);
    }
  }
  std::lock_guard<std::mutex> lock(mutex_);
  publishDue(markers);
}

// Lock step, paused: the state it stands at goes out again (the same messages: a state drawn
// again would use up the PR2 encoders' noise, and the run would depend on how long it waited);
// what has not gone out yet goes out now.
void SimNode::republish() {
  if (sim_time_) {
    rosgraph_msgs::Clock c;
    c.clock = stamp();
    clock_pub_.publish(c);
  }
  Due first;
  first.state = !republishState();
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

void SimNode::publishDue(const Due& due) {
  const double t = sim_->time();
  const ros::Time now = stamp();
  if (due.clock) {
    next_clock_ = t + clock_period_;
    rosgraph_msgs::Clock c;
    c.clock = now;
    clock_pub_.publish(c);
  }
  if (due.state) {
    tbnpb_common::WallProfile::Section s(profile_, kPublishState);
    next_state_ = t + state_period_;
    const ros::Time sent = publishState(now);
    ++states_sent_;
    if (gate_) gate_->published(options_.state, sent);
  }
  if (due.ground_truth) {
    tbnpb_common::WallProfile::Section s(profile_, kPublishGroundTruth);
    next_gt_ = t + gt_period_;
    geometry_msgs::PointStamped tip;
    tip.header.stamp = now;
    tip.header.frame_id = sim_->modelFrame();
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
    tbnpb_common::WallProfile::Section s(profile_, kPublishMarkers);
    next_marker_ = t + 1.0 / 30;
    publishMarkers(now);
  }
  if (due.cloud) {
    next_cam_ = t + cam_period_;
    publishCloud(now);
  }
}

void SimNode::publishMarkers(const ros::Time& now) {
  if (marker_pub_.getNumSubscribers() > 0) {
    marker_pub_.publish(toolMarkers(sim_->toolShapes(), sim_->rootFrame(), now));
  }
}

void SimNode::publishCloud(const ros::Time& now) {
  // lock step: frame k's noise whether or not frames went out before the detector subscribed
  if (gate_) camera_->seedFrame(static_cast<uint64_t>(std::llround(sim_->time() / cam_period_)));
  {
    tbnpb_common::WallProfile::Section s(profile_, kRender);
    sim_->render(*camera_, image_, camera_noise_);
  }
  tbnpb_common::WallProfile::Section s(profile_, kPublishCloud);
  sensor_msgs::PointCloud2Ptr c = sendCloud(image_, now);
  if (gate_) {
    last_cloud_ = c;
    gate_->published("cloud", now);
  }
}

sensor_msgs::PointCloud2Ptr SimNode::sendCloud(const DepthImage& image, const ros::Time& stamp) {
  sensor_msgs::PointCloud2Ptr c = boost::make_shared<sensor_msgs::PointCloud2>();
  toCloud(image, sim_->cameraFrame(), stamp, *c);
  cloud_pub_.publish(c);
  return c;
}

// Advertises ~name with `cb`, counting each call under its caller's name for the diagnostics
// (behind a robot's interface, the test checks that no node of the stack called one).
template <class Req, class Res>
void SimNode::serve(const std::string& name, bool (SimNode::*cb)(const Req&, Res&)) {
  using Event = ros::ServiceEvent<Req, Res>;
  srvs_.push_back(pnh_.advertiseService<Event>(name, boost::function<bool(Event&)>([this, name, cb](Event& e) {
                                                 sim_stats_.called(name, e.getCallerName());
                                                 return (this->*cb)(e.getRequest(), e.getResponse());
                                               })));
}

bool SimNode::setGraspState(const tbnpb_msgs::SetGraspState::Request& req, tbnpb_msgs::SetGraspState::Response& res) {
  std::lock_guard<std::mutex> lock(mutex_);
  res.success = applyGrasp(req, res.message);
  if (!res.success) sim_stats_.refuseCall("set_grasp_state", res.message);
  return true;
}

bool SimNode::disturb(const tbnpb_msgs::ApplyDisturbance::Request& req, tbnpb_msgs::ApplyDisturbance::Response& res) {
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
    // The force may be given in any link of the robot (e.g. the PR2's r_gripper_tool_frame: -z
    // pushes the stick down in the hand, turning phi_tool); empty = the model frame.
    const std::string frame = req.frame_id.empty() ? sim_->modelFrame() : req.frame_id;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (!sim_->hasLink(frame)) {
        res.success = false;
        res.message = "unknown frame '" + frame + "' (give the force in a link of the robot, e.g. base_link)";
        sim_stats_.refuseCall("apply_disturbance", res.message);
        applied();
        return true;
      }
      const Eigen::Vector3d f = sim_->linkPose(frame).linear() * Eigen::Vector3d(req.force.x, req.force.y, req.force.z);
      res.success = sim_->push(f, req.duration, why);
      applied();
    }
    // Answer once the push is over (the run loop steps it), with the grasp it left.
    if (res.success && waitUntil(
                           mutex_, [this] { return pushOver(*sim_, paused_); }, pushWaitTimeout(req.duration, rtf_),
                           [] { return ros::ok(); }) == WaitOutcome::kTimedOut) {
      sim_stats_.pushTimedOut();
      ROS_WARN("%s: the push of %.2f s is not over after %.1f s of wall time%s; answering with the grasp now",
               options_.name.c_str(), req.duration, pushWaitTimeout(req.duration, rtf_),
               sim_stats_.paused() ? " (paused)" : "");
    }
  }
  if (!res.success) sim_stats_.refuseCall("apply_disturbance", why);
  std::lock_guard<std::mutex> lock(mutex_);
  const GraspState after = sim_->grasp();
  res.slipped = std::abs(after.l_tool - before.l_tool) > options_.slip_l ||
                std::abs(after.phi_tool - before.phi_tool) > options_.slip_phi ||
                std::abs(after.psi_tool - before.psi_tool) > options_.slip_psi;
  res.grasp_after = toMsg(after);
  res.grasp_after.header.stamp = stamp();
  res.message = res.success ? pushMessage(before, after, res.slipped) : why;
  return true;
}

bool SimNode::reset(const std_srvs::Trigger::Request&, std_srvs::Trigger::Response& res) {
  std::lock_guard<std::mutex> lock(mutex_);
  sim_->reset();
  sim_stats_.setTime(sim_->time());
  afterReset();
  if (gate_) gate_->reset();
  next_state_ = next_cam_ = next_gt_ = next_clock_ = next_marker_ = 0;
  restartPacing();
  res.success = true;
  res.message = "simulation reset";
  return true;
}

bool SimNode::pause(const std_srvs::SetBool::Request& req, std_srvs::SetBool::Response& res) {
  std::lock_guard<std::mutex> lock(mutex_);
  paused_ = req.data;
  sim_stats_.setPaused(paused_);
  restartPacing();  // the paused wall time is not simulated time to catch up
  res.success = true;
  res.message = paused_ ? "paused" : "running";
  return true;
}

bool SimNode::step(const std_srvs::Trigger::Request&, std_srvs::Trigger::Response& res) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (!paused_) {
    res.success = false;
    res.message = "not paused: pause first (~pause true)";
    sim_stats_.refuseCall("step", res.message);
    return true;
  }
  pending_steps_ += static_cast<int>(std::lround(step_duration_ / sim_->dt()));
  res.success = true;
  res.message = "stepping " + std::to_string(step_duration_) + " s";
  return true;
}

// Moves the arm and steps the simulation synchronously (holding the lock, so the run loop waits)
// for move_time + settle_time, then reports where the tip came to rest; every topic but the
// camera keeps being published on the way, unless the request is quiet (then only the state at
// the end is).
bool SimNode::moveAndSettle(const tbnpb_msgs::MoveAndSettle::Request& req, tbnpb_msgs::MoveAndSettle::Response& res) {
  if (!(req.move_time > 0 && req.settle_time >= 0 && req.move_time + req.settle_time <= 30.0)) {
    res.success = false;
    res.message = "need move_time > 0, settle_time >= 0 and move_time + settle_time <= 30 s";
    sim_stats_.refuseCall("move_and_settle", res.message);
    return true;
  }
  std::lock_guard<std::mutex> lock(mutex_);
  std::string why;
  bool clamped = false;
  if (!sim_->moveJoints(req.joint_names, req.positions, req.move_time, why, &clamped)) {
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
  if (req.quiet || options_.publish_after_move) publishAll(/*force=*/true, /*camera=*/false);
  restartPacing();  // the call ran ahead of the wall clock on purpose: not back to the old schedule
  res.tip.header.stamp = stamp();
  res.tip.header.frame_id = sim_->modelFrame();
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

// The diagnostics' thread, on a wall timer; never under mutex_.
void SimNode::diagnoseSimulation(Status& stat) {
  report_states_ = states_sent_.load();
  sim_stats_.report(
      stat, rtf_, [&](Status& s) { return tbnpb_common::lockStepWarning(gate_.get(), diag_lock_step_timeouts_, s); },
      [&](Status& s, double wall) {
        simulationValues(s, wall);
        tbnpb_common::addLockStepValues(gate_.get(), s);
        const std::vector<tbnpb_common::WallProfile::Part> parts = profile_.totals();  // one snapshot
        for (const auto& part : parts) {
          s.add("profile " + part.name + " [s]", part.seconds);
          s.add("profile " + part.name + " count", part.count);
        }
        s.add("profile simulated [s]", static_cast<double>(parts[kPhysics].count) * sim_->dt());
      });
  diag_states_ = report_states_;
}

}  // namespace tbnpb_sim
