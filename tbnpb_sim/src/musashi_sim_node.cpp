// musashi_sim: the MusashiLarm simulator as a ROS node: SimNode (sim_node.h: the loop, the camera,
// the ground truth, lock step, the services, the "simulation" diagnostics) over
// tbnpb_sim::MusashiSim, and its muscles, which speak LCM only, as the real robot's boards do:
//
// LCM         subscribes ~command_channel (tbnpb_lcm.muscle_command_t: target muscle lengths by
//             name; malformed or inconsistent ones, undecodable, unknown names, NaN, lengths <= 0,
//             dropped and counted, never applied); publishes ~state_channel (the state:
//             tbnpb_lcm.muscle_state_t, wire lengths and tensions in the model's muscle order, the
//             joint modules' measured angles) at ~state_rate [Hz] (200), on its own thread
// Publishes   head_camera/depth_registered/points, tbnpb_sim/muscle_markers (lines from yellow to
//             red with tension)
// Services    ~set_grasp_state takes a free grasp (grasp1..grasp4) too; ~move_and_settle commands
//             the joints through the mapping
// Parameters  ~lcm_url, ~grasp_name (a free grasp at the start and after ~reset), ~free_grasp_seed,
//             ~muscle_stiffness, ~muscle_margin, ~wrist_stiffness, ~initial_positions
// Diagnostics "muscle commands" (rate, age, dropped by reason); in "simulation", the state channel
//             and the muscle-state rate
// Lock step   the bridge acknowledges a muscle state once its joint state is out and the step's
//             muscle command sent (stamped with the state's time, which the simulator
//             acknowledges on receipt: "muscle_command")
#include <ros/ros.h>
#include <visualization_msgs/MarkerArray.h>
#include <lcm/lcm-cpp.hpp>
#include <tbnpb_lcm/muscle_command_t.hpp>
#include <tbnpb_lcm/muscle_state_t.hpp>

#include <atomic>
#include <memory>
#include <thread>

#include "tbnpb_common/input_stats.h"
#include "tbnpb_musashi/lcm_codec.h"
#include "tbnpb_sim/musashi_sim.h"
#include "tbnpb_sim/sim_node.h"
#include "tbnpb_sim/sim_params.h"
#include "tbnpb_sim/sim_ros.h"

namespace tbnpb_sim {

class MusashiSimNode : public SimNode {
 public:
  MusashiSimNode(ros::NodeHandle nh, ros::NodeHandle pnh) : SimNode(nh, pnh, options()) {
    const MusashiSimConfig config = readMusashiSimConfig(pnh);
    grasp_name_ = config.grasp_name;
    try {
      sim_ = std::make_unique<MusashiSim>(urdf(), config.sim, musashiDusterParams(), config.grasp);
      std::string why;
      if (!grasp_name_.empty() && !sim_->setFreeGrasp(grasp_name_, why)) throw std::invalid_argument(why);
    } catch (const std::exception& e) {
      throw std::runtime_error(std::string("cannot build the simulation: ") + e.what());
    }
    const std::string url = pnh.param<std::string>("lcm_url", "udpm://239.255.76.67:7667?ttl=0");
    pnh.param<std::string>("command_channel", command_channel_, "MUSASHI_MUSCLE_COMMAND");
    pnh.param<std::string>("state_channel", state_channel_, "MUSASHI_MUSCLE_STATE");
    lcm_ = std::make_unique<lcm::LCM>(url);
    if (!lcm_->good()) throw std::runtime_error("cannot open LCM at '" + url + "'");
    lcm_->subscribe(command_channel_, &MusashiSimNode::onCommand, this);
    muscle_pub_ = nh.advertise<visualization_msgs::MarkerArray>("tbnpb_sim/muscle_markers", 2);
    diagnostics().add("muscle commands", this, &MusashiSimNode::diagnoseCommands);
    start(*sim_, astraSCamera());
    ROS_INFO(
        "musashi_sim: %zu muscles over LCM %s (command %s, state %s at %.0f Hz), grasp %s, camera %dx%d at %.0f Hz, %s",
        sim_->muscles().size(), url.c_str(), command_channel_.c_str(), state_channel_.c_str(),
        pnh.param("state_rate", 200.0), sim_->grasp().label().c_str(), camera().params().width,
        camera().params().height, cameraRate(), clockName());
  }

  ~MusashiSimNode() override {
    running_ = false;
    if (lcm_thread_.joinable()) lcm_thread_.join();
  }

  // SimNode::run with the muscle commands handled on an LCM thread of their own.
  void run() {
    lcm_thread_ = std::thread([this] {
      while (running_ && ros::ok()) lcm_->handleTimeout(50);
    });
    SimNode::run();
    running_ = false;
  }

 private:
  // Its state is the muscle state on LCM, at 200 Hz, due from 1 ns before its time; a push
  // slips the grasp by 0.02 rad about either axis; every move_and_settle ends with the state.
  static Options options() {
    Options o("musashi_sim", "muscle_state", "state_rate", "head_camera/depth_registered/points",
              {"muscle_command", "push"});
    o.state_rate = 200;
    o.state_early = 1e-9;
    o.slip_phi = o.slip_psi = 0.02;
    o.publish_after_move = true;
    return o;
  }

  static ros::Time fromMicroseconds(int64_t utime) { return ros::Time().fromNSec(static_cast<uint64_t>(utime) * 1000); }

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
      std::lock_guard<std::mutex> lock(mutex());
      ok = cmd.n >= 0 && static_cast<size_t>(cmd.n) == cmd.names.size() &&
           sim_->setMuscleTargets(cmd.names, cmd.lengths, why);
    }
    if (!ok) {
      ++dropped_commands_;
      const std::string reason = why.empty() ? "counts disagree" : "invalid";
      commands_.refused(reason, why.empty() ? reason : why);
      ROS_WARN_THROTTLE(2.0, "musashi_sim: dropped a muscle command on %s: %s (%lu dropped so far)", channel.c_str(),
                        why.empty() ? reason.c_str() : why.c_str(), dropped_commands_.load());
    }
    // lock step: the step's command (stamped with its muscle state's time) is in, applied or not
    if (lockStep() && cmd.utime > 0) lockStep()->ack("muscle_command", fromMicroseconds(cmd.utime));
  }

  // The muscle state at `now`, on LCM. Its time is in microseconds: the stamp the bridge passes on.
  ros::Time publishState(const ros::Time& now) override {
    const tbnpb_lcm::muscle_state_t s = muscleState(*sim_, static_cast<int64_t>(now.toNSec() / 1000));
    lcm_->publish(state_channel_, &s);
    if (lockStep()) last_state_ = s;
    return fromMicroseconds(s.utime);
  }

  bool republishState() override {
    if (last_state_.n <= 0) return false;
    lcm_->publish(state_channel_, &last_state_);
    return true;
  }

  // the markers' schedule runs whoever listens; each kind goes out only to its subscribers
  bool markersWanted() const override { return true; }

  // The tool's, and the muscles' (sim_ros.h: red at half the maximum tension).
  void publishMarkers(const ros::Time& now) override {
    SimNode::publishMarkers(now);
    if (muscle_pub_.getNumSubscribers() == 0) return;
    muscle_pub_.publish(muscleMarkers(sim_->musclePaths(), sim_->tensions(), 0.5 * sim_->params().muscle.max_tension,
                                      sim_->rootFrame(), now));
  }

  bool applyGrasp(const tbnpb_msgs::SetGraspState::Request& req, std::string& message) override {
    if (!req.grasp_name.empty()) {
      if (!sim_->setFreeGrasp(req.grasp_name, message)) return false;
    } else if (!req.tool_type.empty() && req.tool_type != "normal") {
      message = "the MusashiLarm holds the normal duster only, not '" + req.tool_type + "'";
      return false;
    } else {
      GraspState g;
      g.l_tool = req.l_tool;
      g.phi_tool = req.phi_tool;
      g.psi_tool = req.psi_tool;
      if (!sim_->setGrasp(g, message)) return false;
    }
    message = "grasp set to " + sim_->grasp().label();
    return true;
  }

  std::string pushMessage(const GraspState& before, const GraspState& after, bool slipped) const override {
    return slipped ? "the grasp moved from " + before.describe() + " to " + after.describe()
                   : "the grasp held: " + after.describe();
  }

  void afterReset() override {
    std::string why;
    if (!grasp_name_.empty()) sim_->setFreeGrasp(grasp_name_, why);
  }

  // ---- diagnostics (a spinner thread, on a wall timer; never under mutex()) ----

  void diagnoseCommands(Status& stat) {
    const tbnpb_common::InputStats::Window w = commands_.window();
    if (commands_.summarizeRefusals(stat, w, "dropped")) {
      // the refusals are the summary
    } else if (w.total_received == 0) {
      stat.summaryf(diagnostic_msgs::DiagnosticStatus::OK, "no muscle command on %s yet: holding the initial posture",
                    command_channel_.c_str());
    } else {
      stat.summaryf(diagnostic_msgs::DiagnosticStatus::OK, "muscle commands at %.1f Hz", w.rate);
    }
    stat.add("channel", command_channel_);
    commands_.add(stat, w);
  }

  void simulationValues(Status& s, double wall) override {
    s.add("state channel", state_channel_);
    s.add("muscle state rate [Hz]", stateRate(wall));
    s.add("muscle states published", statesSent());
  }

  std::unique_ptr<MusashiSim> sim_;
  std::unique_ptr<lcm::LCM> lcm_;
  std::thread lcm_thread_;
  std::atomic<bool> running_{true};
  std::atomic<unsigned long> dropped_commands_{0};
  std::string command_channel_, state_channel_, grasp_name_;
  ros::Publisher muscle_pub_;
  tbnpb_lcm::muscle_state_t last_state_{};  // lock step: for republishState()
  tbnpb_common::InputStats commands_{"muscle command", {"undecodable", "counts disagree", "invalid"}};
};

}  // namespace tbnpb_sim

int main(int argc, char** argv) {
  return tbnpb_sim::runSimNode<tbnpb_sim::MusashiSimNode>(argc, argv, "musashi_sim", 2);
}
