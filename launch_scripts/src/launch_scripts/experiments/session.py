"""The ROS side of an experiment: recorders of the graph's topics and the calls that drive it."""
import bisect
import math
import threading

import actionlib
import dynamic_reconfigure.client
import rospy
from geometry_msgs.msg import PointStamped

from launch_scripts import grasps, timeseries
from launch_scripts.duster_motion import DusterTask, task_targets
from tbnpb_msgs.msg import GraspingState, GraspState
from tbnpb_msgs.srv import SetGraspState, SetParametricBias

from .common import Series


class TipHistory:
    """Stamped points of one topic, looked up by time."""

    def __init__(self, topic, keep=60000):
        self.t, self.x, self.keep = [], [], keep
        self.lock = threading.Lock()
        self.sub = rospy.Subscriber(topic, PointStamped, self.on, queue_size=100)

    def on(self, msg):
        with self.lock:
            self.t.append(msg.header.stamp.to_sec())
            self.x.append((msg.point.x, msg.point.y, msg.point.z))
            if len(self.t) > self.keep:
                del self.t[:1000], self.x[:1000]

    def at(self, t, tolerance=0.05):
        """The point nearest to time t within tolerance [s], or None."""
        with self.lock:
            i = timeseries.nearest(self.t, t, tolerance)
            return self.x[i] if i is not None else None

    def latest(self):
        with self.lock:
            return (self.t[-1], self.x[-1]) if self.t else None

    def between(self, t0, t1):
        """(times, points) stamped within [t0, t1], copies."""
        with self.lock:
            i, j = bisect.bisect_left(self.t, t0), bisect.bisect_right(self.t, t1)
            return self.t[i:j], self.x[i:j]


class Session:
    """Drives the graph of tbnpb_graph.launch and records what an experiment plots."""

    def __init__(self, profile):
        self.profile = profile
        # the simulator's services and parameters (the profile's; the PR2's by default)
        self.sim = profile.get('simulator', '/pr2_sim').rstrip('/')
        self.truth = TipHistory('/tbnpb_sim/ground_truth/tool_tip')
        self.estimated = TipHistory('/tbnpb/estimated_tool_tip')
        # what a real robot can score itself with: the tip perception measures
        self.perceived = TipHistory('/tool_tip/measured')
        self.perceived_error = None  # |perceived tip - target| [m] after the last reach(), None if unseen
        self.grasp = None  # the simulator's ground-truth grasp (for the summaries)
        rospy.Subscriber('/tbnpb_sim/ground_truth/grasp_state', GraspState, self.on_grasp, queue_size=5)
        self.state = None
        self.states = Series(['t', 'p0', 'p1', 'nearest', 'buffered', 'updates', 'mode', 'collected'])
        # samples the learning node collected (GraspingState.samples_collected; the node also
        # publishes the state on set_parametric_bias, reconfigure and model swaps)
        self.collected = 0
        # |estimate - true tip| at every estimate, and whether the true tip was at rest then
        # (timeseries.at_rest: the one rule the control figures are scored by)
        self.estimation = Series(['t', 'error_m', 'at_rest'])
        # every reach(): the target, the model's tip h(u, p) for the command u it sent, the true
        # and the perceived tip once arrived (NaN when unseen), the controller's verdict and u
        # (true: at rest, timeseries.at_rest; in_motion_error: |true tip - target| when the action returned)
        self.reaches = Series(['t', 'target_x', 'target_y', 'target_z', 'model_x', 'model_y', 'model_z',
                               'true_x', 'true_y', 'true_z', 'seen_x', 'seen_y', 'seen_z', 'success', 'message',
                               'command', 'at_rest', 'in_motion_error_m'])
        self.in_motion_error = None  # |true tip - target| [m] when the last reach() returned
        rospy.Subscriber('/tbnpb/grasping_state', GraspingState, self.on_state, queue_size=50)
        rospy.Subscriber('/tbnpb/estimated_tool_tip', PointStamped, self.on_estimate, queue_size=50)

    def on_state(self, msg):
        self.state = msg
        self.collected = msg.samples_collected
        p = list(msg.p) + [float('nan')] * 2
        self.states.add(msg.header.stamp.to_sec(), p[0], p[1], msg.nearest_label, msg.buffered_samples,
                        msg.update_count, msg.update_mode, msg.samples_collected)

    def on_grasp(self, msg):
        self.grasp = msg

    def grasp_label(self):
        return self.grasp.label if self.grasp else '?'

    def on_estimate(self, msg):
        t = msg.header.stamp.to_sec()
        truth = self.truth.at(t)
        if truth is not None:
            rest = timeseries.at_rest_at(*self.truth.between(t - timeseries.REST_WINDOW - 0.05, t + 0.05), t)
            self.estimation.add(t, math.dist(truth, (msg.point.x, msg.point.y, msg.point.z)), int(rest))

    def wait_ready(self, timeout=90.0):
        for srv in (self.sim + '/set_grasp_state', '/tbnpb/learning/set_parametric_bias'):
            rospy.wait_for_service(srv, timeout=timeout)
        init = rospy.get_param(self.sim + '/initial_positions')
        self.reference_posture = [float(init[j]) for j in self.profile['joints']]
        self.task = DusterTask(reference_posture=self.reference_posture, alpha=self.profile['task']['alpha'])
        self.task.wait(timeout)
        self.reconf = dynamic_reconfigure.client.Client('/tbnpb/learning', timeout=timeout)
        deadline = rospy.Time.now() + rospy.Duration(timeout)
        while self.truth.latest() is None and rospy.Time.now() < deadline:
            rospy.sleep(0.1)

    def set_grasp(self, label, tool_type=''):
        """A geometric grasp (l500_phi30, l500_phi30_psi-30) or a free one (grasp1 ..) on the simulator."""
        srv = rospy.ServiceProxy(self.sim + '/set_grasp_state', SetGraspState)
        if grasps.is_free(label):
            res = srv(grasp_name=label)
        else:
            l_tool, phi, psi = grasps.parse_label(label, with_psi=True)
            res = srv(tool_type=tool_type, l_tool=l_tool, phi_tool=phi, psi_tool=psi)
        if not res.success:
            raise RuntimeError('set_grasp_state %s: %s' % (label, res.message))

    def set_pb(self, label, clear_buffer=True):
        res = rospy.ServiceProxy('/tbnpb/learning/set_parametric_bias', SetParametricBias)(
            label=label, clear_buffer=clear_buffer)
        if not res.success:
            raise RuntimeError('set_parametric_bias %s: %s' % (label, res.message))
        return list(res.p)

    def configure(self, **values):
        self.reconf.update_configuration(values)

    def targets(self, cycles=1):
        return task_targets(self.profile['task'], cycles=cycles)

    def reach(self, target, settle=0.3):
        """Send one target and wait; then (actionlib state, result, |true tip - target| [m] or None).

        settle > 0: the error is scored with the tool at rest (launch_scripts.timeseries: the first
        time after the action returned that the true tip moved less than 3 mm in 0.3 s), waiting
        for it at most max(settle, timeseries.REST_MAX_WAIT) seconds (unsettled: the tip
        then); the error when the action returned is kept as in_motion_error. settle 0: at once
        (the tasks that only keep the arm moving)."""
        state, res = self.task.reach(target)
        t_arrived = rospy.Time.now().to_sec()
        i = None
        if settle > 0:
            deadline = t_arrived + max(settle, timeseries.REST_MAX_WAIT)
            while i is None and rospy.Time.now().to_sec() < deadline and not rospy.is_shutdown():
                rospy.sleep(0.05)
                now = rospy.Time.now().to_sec()
                times, points = self.truth.between(t_arrived - timeseries.REST_WINDOW - 0.1, now)
                i = timeseries.first_rest(times, points, t_arrived, now)
        at_rest = i is not None
        latest = (times[i], points[i]) if at_rest else self.truth.latest()
        err = math.dist(latest[1], target) if latest else None
        motion = self.truth.at(t_arrived, tolerance=0.1)
        self.in_motion_error = math.dist(motion, target) if motion else None
        seen = self.perceived.latest()
        # a tip measured once the arm had arrived, or none
        seen = seen[1] if seen and seen[0] >= t_arrived else None
        self.perceived_error = math.dist(seen, target) if seen else None
        nan3 = (float('nan'),) * 3
        est = (res.estimated_tip.point.x, res.estimated_tip.point.y, res.estimated_tip.point.z) if res else nan3
        self.reaches.add(rospy.Time.now().to_sec(), *target, *est, *(latest[1] if latest else nan3),
                         *(seen or nan3), bool(res and res.success), res.message if res else 'no result',
                         ' '.join('%.5f' % v for v in res.command) if res else '', at_rest,
                         self.in_motion_error if self.in_motion_error is not None else float('nan'))
        return state, res, err

    def succeeded(self, state):
        return state == actionlib.GoalStatus.SUCCEEDED
