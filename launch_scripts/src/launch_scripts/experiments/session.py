"""The ROS side of an experiment: recorders of the graph's topics and the calls that drive it."""
import bisect
import collections
import math
import threading
import time

import actionlib
import dynamic_reconfigure.client
import rospy
from geometry_msgs.msg import PointStamped, Vector3
from std_srvs.srv import SetBool

from launch_scripts import grasps, timeseries
from launch_scripts.duster_motion import DusterTask, task_targets
from tbnpb_common.lock_step import LockStepClock
from tbnpb_msgs.msg import GraspingState, GraspState
from tbnpb_msgs.srv import ApplyDisturbance, SetGraspState, SetParametricBias

from .common import Series


class TipHistory:
    """Stamped points of one topic, looked up by time; `received(stamp)` is told of each once recorded."""

    def __init__(self, topic, keep=60000, received=None):
        self.t, self.x, self.keep = [], [], keep
        self.received = received
        self.lock = threading.Lock()
        self.sub = rospy.Subscriber(topic, PointStamped, self.on, queue_size=100, tcp_nodelay=True)

    def on(self, msg):
        with self.lock:
            self.t.append(msg.header.stamp.to_sec())
            self.x.append((msg.point.x, msg.point.y, msg.point.z))
            if len(self.t) > self.keep:
                del self.t[:1000], self.x[:1000]
        if self.received:
            self.received(msg.header.stamp.to_sec())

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
    """Drives the graph of pr2_graph.launch and records what an experiment plots.

    lock_step: the experiment takes part in the graph's lock step (tbnpb_common.lock_step), so
    that the same seed gives the same run: simulated time stands while it decides, its waits are
    counted in the ground truth's stamps, and it starts the simulator, which waits paused for it."""

    def __init__(self, profile, lock_step=False):
        self.profile = profile
        # the simulator's services and parameters (the profile's; the PR2's by default)
        self.sim = profile.get('simulator', '/pr2_sim').rstrip('/')
        self.clock = None
        if lock_step:
            from tbnpb_msgs.msg import LockStepAck
            self._ack_pub = rospy.Publisher('/lock_step/ack', LockStepAck, queue_size=100, tcp_nodelay=True)
            name = rospy.get_name()

            def publish(input_name, stamp, passed_on, processing):
                self._ack_pub.publish(LockStepAck(node=name, input=input_name, stamp=rospy.Time.from_sec(stamp),
                                                  passed_on=list(passed_on), processing=processing))
            self.clock = LockStepClock(publish)
        # the estimates wait for the true tip to pass them by 0.05 s before they are scored
        self._estimates = collections.deque()
        self._estimates_lock = threading.Lock()
        self.truth = TipHistory('/tbnpb_sim/ground_truth/tool_tip', received=self._on_truth)
        # what a real robot can score itself with: the tip perception measures
        self.perceived = TipHistory('/tool_tip/measured',
                                    received=(lambda t: self.clock.on_input('tip', t)) if self.clock else None)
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
        rospy.Subscriber('/tbnpb/grasping_state', GraspingState, self.on_state, queue_size=50, tcp_nodelay=True)
        rospy.Subscriber('/tbnpb/estimated_tool_tip', PointStamped, self.on_estimate, queue_size=50)

    def on_state(self, msg):
        self.state = msg
        self.collected = msg.samples_collected
        p = list(msg.p) + [float('nan')] * 2
        self.states.add(msg.header.stamp.to_sec(), p[0], p[1], msg.nearest_label, msg.buffered_samples,
                        msg.update_count, msg.update_mode, msg.samples_collected)
        if self.clock:
            self.clock.on_input('grasping_state', msg.header.stamp.to_sec())

    def now(self):
        """Simulated time [s]: in lock step, the stamp it stands at for the experiment."""
        return self.clock.now() if self.clock else rospy.Time.now().to_sec()

    def sleep(self, duration):
        """Lets `duration` seconds of simulated time pass (in lock step, stamp by stamp)."""
        if not self.clock:
            rospy.sleep(duration)
            return
        end = self.clock.now() + duration
        while self.clock.now() < end - 1e-9 and not rospy.is_shutdown():
            self.clock.step()

    def push(self, force, frame, duration):
        """The simulator's push (apply_disturbance); its answer's message. In lock step it starts at the
        stamp the experiment stands at, and the experiment goes on from the step it ended."""
        srv = rospy.ServiceProxy(self.sim + '/apply_disturbance', ApplyDisturbance)
        if not self.clock:
            return srv(force=Vector3(*force), frame_id=frame, duration=duration).message
        with self.clock.free(passed_on=['push']):
            res = srv(force=Vector3(*force), frame_id=frame, duration=duration)
        if res.success:
            self.clock.ack('disturbance', res.grasp_after.header.stamp.to_sec())
        return res.message

    def on_grasp(self, msg):
        self.grasp = msg

    def grasp_label(self):
        return self.grasp.label if self.grasp else '?'

    def on_estimate(self, msg):
        t = msg.header.stamp.to_sec()
        with self._estimates_lock:
            self._estimates.append((t, (msg.point.x, msg.point.y, msg.point.z)))
        if self.clock:
            self.clock.on_input('estimated_tip', t)

    def _on_truth(self, stamp):
        # the estimates the true tip has passed: scored on the whole window around them
        while True:
            with self._estimates_lock:
                if not self._estimates or self._estimates[0][0] + 0.05 > stamp:
                    break
                t, x = self._estimates.popleft()
            truth = self.truth.at(t)
            if truth is not None:
                rest = timeseries.at_rest_at(*self.truth.between(t - timeseries.REST_WINDOW - 0.05, t + 0.05), t)
                self.estimation.add(t, math.dist(truth, x), int(rest))
        if self.clock:
            self.clock.on_clock(stamp)

    def wait_ready(self, timeout=90.0):
        for srv in (self.sim + '/set_grasp_state', '/tbnpb/learning/set_parametric_bias'):
            rospy.wait_for_service(srv, timeout=timeout)
        init = rospy.get_param(self.sim + '/initial_positions')
        self.reference_posture = [float(init[j]) for j in self.profile['joints']]
        self.task = DusterTask(reference_posture=self.reference_posture, alpha=self.profile['task']['alpha'])
        self.task.wait(timeout)
        self.reconf = dynamic_reconfigure.client.Client('/tbnpb/learning', timeout=timeout)
        if self.clock:
            self._start_in_lock_step(timeout)
            return
        deadline = rospy.Time.now() + rospy.Duration(timeout)
        while self.truth.latest() is None and rospy.Time.now() < deadline:
            rospy.sleep(0.1)

    def _start_in_lock_step(self, timeout, settled=3.0, start_after=2.0):
        """The simulator waits paused (~lock_step_start_paused), republishing its first state, until
        every node of the graph has acknowledged it: once no new node has for `settled` seconds of wall
        time, the experiment announces itself and starts it; it takes hold `start_after` seconds of
        simulated time later."""
        from tbnpb_msgs.msg import LockStepAck
        seen, last_new = set(), [time.monotonic()]

        def on_ack(msg):
            if (msg.node, msg.input) not in seen:
                seen.add((msg.node, msg.input))
                last_new[0] = time.monotonic()
        sub = rospy.Subscriber('/lock_step/ack', LockStepAck, on_ack, queue_size=200)
        deadline = time.monotonic() + timeout
        while (self._ack_pub.get_num_connections() == 0 or not any(i == 'joint_states' for _, i in seen)
               or time.monotonic() - last_new[0] < settled):
            if time.monotonic() > deadline:
                raise RuntimeError('lock step: the graph did not acknowledge the paused simulator within %.0f s '
                                   '(seen: %s)' % (timeout, sorted(seen)))
            time.sleep(0.1)
        sub.unregister()
        self.clock.announce()
        time.sleep(0.5)  # the announcements in before simulated time moves
        first = self.truth.latest()
        if first is None:
            raise RuntimeError('lock step: no ground truth from the paused simulator')
        self.clock.hold(from_stamp=first[0] + start_after)
        res = rospy.ServiceProxy(self.sim + '/pause', SetBool)(False)
        if not res.success:
            raise RuntimeError('lock step: cannot start the simulator: %s' % res.message)
        self.clock.now()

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
        if self.clock:
            # sent at the stamp simulated time stands at; it runs while the arm moves, and stands
            # again where the controller decided the arrival, until the result is taken
            sent = self.clock.now()
            with self.clock.free(passed_on=[self.task.client.name + '/goal']):
                state, res = self.task.reach(target, stamp=rospy.Time.from_sec(sent))
            t_arrived = res.estimated_tip.header.stamp.to_sec() if res else self.truth.latest()[0]
            if res:
                self.clock.ack(self.task.client.name + '/result', t_arrived)
        else:
            state, res = self.task.reach(target)
            t_arrived = rospy.Time.now().to_sec()
        i = None
        if settle > 0:
            deadline = t_arrived + max(settle, timeseries.REST_MAX_WAIT)
            while i is None and self.now() < deadline and not rospy.is_shutdown():
                if self.clock:
                    self.clock.step()  # every stamp: the same rest whatever the machine's speed
                else:
                    rospy.sleep(0.05)
                now = self.now()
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
        self.reaches.add(self.now(), *target, *est, *(latest[1] if latest else nan3),
                         *(seen or nan3), bool(res and res.success), res.message if res else 'no result',
                         ' '.join('%.5f' % v for v in res.command) if res else '', at_rest,
                         self.in_motion_error if self.in_motion_error is not None else float('nan'))
        return state, res, err

    def succeeded(self, state):
        return state == actionlib.GoalStatus.SUCCEEDED
