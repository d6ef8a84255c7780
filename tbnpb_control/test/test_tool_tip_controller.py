#!/usr/bin/python3
"""The ReachToolTip action server against the simulated PR2 holding the duster the model knows."""
import math
import os
import threading
import time
import unittest

import actionlib
import rospy
import rostest
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus
import tf2_ros
from geometry_msgs.msg import Point, PointStamped
from sensor_msgs.msg import JointState
from std_msgs.msg import Bool
from std_srvs.srv import SetBool, Trigger
from trajectory_msgs.msg import JointTrajectory

from launch_scripts import timeseries
from launch_scripts.robot_model import CONTINUOUS_RANGE, joint_limits, urdf_joints
from tbnpb_common.goal_client import GoalClient
from tbnpb_msgs.msg import ReachToolTipAction, ReachToolTipGoal, ReachToolTipResult
from tbnpb_msgs.srv import EstimateToolTip, GetModelInfo, SetParametricBias

TIMEOUT = 20.0  # [s]
# The model's own error near the posture is ~2 mm (build-time training), the optimiser with
# refine stops within the server's 3 cm goal tolerance; the cloth swings a little after the
# move: 4 cm on the ground-truth tip.
TRUTH_TOLERANCE = 0.04
GRASP = 'l500_phi30'  # the simulator's duster (controller.test), the learning node's initial_label
NODE = '/tbnpb/controller'  # its diagnostics: "tbnpb/controller: goals", ": inputs", ": model"
# [s] the longest a test waits for the tip to come to rest after a move (the experiments' rule,
# launch_scripts.timeseries: the true tip moved less than 3 mm in 0.3 s; the cloth comes to rest
# within about 1.5 s of a move here), and for a streamed target to be reached
REST_WAIT = 10.0
STREAM_WAIT = 30.0


class Controller(unittest.TestCase):

    @classmethod
    def setUpClass(cls):
        cls.client = GoalClient('/tbnpb/controller/reach', ReachToolTipAction)
        assert cls.client.wait_for_server(TIMEOUT), 'no /tbnpb/controller/reach'
        rospy.wait_for_service('/tbnpb/learning/estimate', timeout=TIMEOUT)
        cls.estimate = rospy.ServiceProxy('/tbnpb/learning/estimate', EstimateToolTip)
        cls.info = rospy.ServiceProxy('/tbnpb/learning/get_model_info', GetModelInfo)()
        cls.truth = None
        cls.truth_lock = threading.Lock()
        cls.truth_times, cls.truth_points = [], []  # the true tip's recent history
        rospy.Subscriber('/tbnpb_sim/ground_truth/tool_tip', PointStamped, cls.on_truth, queue_size=50)
        for name in ('/pr2_sim/reset', '/tbnpb/learning/set_parametric_bias'):
            rospy.wait_for_service(name, timeout=TIMEOUT)
        cls.reset_sim = rospy.ServiceProxy('/pr2_sim/reset', Trigger)
        cls.set_pb = rospy.ServiceProxy('/tbnpb/learning/set_parametric_bias', SetParametricBias)
        cls.tf_buffer = tf2_ros.Buffer()
        cls.tf_listener = tf2_ros.TransformListener(cls.tf_buffer)
        cls.halted_pub = rospy.Publisher('/pr2_ethercat/motors_halted', Bool, queue_size=1, latch=True)
        cls.traj_lock = threading.Lock()
        cls.trajectories = []  # (wall time of arrival, JointTrajectory) sent to the arm
        rospy.Subscriber('/r_arm_controller/command', JointTrajectory, cls.on_trajectory, queue_size=50)
        cls.failing_trajectories = []  # (wall time, JointTrajectory) of controller_failing (controller.test)
        rospy.Subscriber('/test/failing_command', JointTrajectory,
                         lambda m: cls.failing_trajectories.append((time.time(), m)), queue_size=50)
        cls.diag_lock = threading.Lock()
        cls.diag = []  # (wall time of arrival, DiagnosticStatus) of the controller's statuses
        rospy.Subscriber('/diagnostics', DiagnosticArray, cls.on_diagnostics, queue_size=50)

    def setUp(self):
        # Each test from the same start, whichever ran before it (unittest runs them in name order;
        # each must pass alone): the simulator reset (the arm at its initial posture, the duster
        # re-seated), p of the duster, and the arm at rest there.
        r = self.reset_sim()
        self.assertTrue(r.success, r.message)
        r = self.set_pb(p=[], label=GRASP, clear_buffer=True)
        self.assertTrue(r.success, r.message)
        after = rospy.Time.now()
        deadline = after + rospy.Duration(TIMEOUT)
        while rospy.Time.now() < deadline:
            js = rospy.wait_for_message('/joint_states', JointState, timeout=TIMEOUT)
            if js.header.stamp > after and max(abs(v) for v in js.velocity) < 0.01:
                break
        else:
            self.fail('the arm not at rest within %.0f s of the reset' % TIMEOUT)
        while self.truth is None or self.truth.header.stamp <= after:
            self.assertLess(rospy.Time.now(), deadline, 'no ground-truth tip after the reset')
            rospy.sleep(0.05)

    @classmethod
    def on_truth(cls, msg):
        with cls.truth_lock:
            cls.truth = msg
            cls.truth_times.append(msg.header.stamp.to_sec())
            cls.truth_points.append((msg.point.x, msg.point.y, msg.point.z))
            del cls.truth_times[:-2000], cls.truth_points[:-2000]

    def tip_at_rest(self, since):
        """The true tip (x, y, z) at its last rest after `since` [s, ROS time], or None."""
        with self.truth_lock:
            times, points = list(self.truth_times), list(self.truth_points)
        i = timeseries.last_rest(times, points, since + timeseries.REST_WINDOW, float('inf'))
        return points[i] if i is not None else None

    def wait_tip_at_rest(self, since=None):
        """The true tip (x, y, z) once it has come to rest after `since` [s, ROS time; now by default]."""
        since = rospy.get_time() if since is None else since
        deadline = time.monotonic() + REST_WAIT
        while True:
            tip = self.tip_at_rest(since)
            if tip is not None:
                return tip
            self.assertLess(time.monotonic(), deadline, 'the tip not at rest within %.0f s' % REST_WAIT)
            rospy.sleep(0.05)

    @classmethod
    def on_trajectory(cls, msg):
        with cls.traj_lock:
            cls.trajectories.append((time.time(), msg))

    def trajectories_since(self, since):
        with self.traj_lock:
            return [m for t, m in self.trajectories if t >= since]

    def wait_until_at_rest(self, bound, speed=0.02):
        """The first joint state whose every joint is slower than `speed` [rad/s], within `bound` [s, simulated]."""
        deadline = rospy.Time.now() + rospy.Duration(bound)
        while True:
            js = rospy.wait_for_message('/joint_states', JointState, timeout=TIMEOUT)
            if max(abs(v) for v in js.velocity) < speed:
                return js
            self.assertLess(js.header.stamp, deadline, 'the arm still moves %.0f s later: %r' % (bound, js.velocity))

    def position_of(self, js):
        return [js.position[js.name.index(n)] for n in self.info.joint_names]

    @classmethod
    def on_diagnostics(cls, msg):
        with cls.diag_lock:
            cls.diag.extend((time.time(), s) for s in msg.status if s.name.startswith(NODE[1:] + ':'))

    def wait_status(self, task, predicate, since, timeout=TIMEOUT):
        """The first status of the controller's `task` that arrived after `since` (wall time) and satisfies
        predicate(status, values)."""
        name = '%s: %s' % (NODE[1:], task)
        deadline = time.time() + timeout
        last = None
        while time.time() < deadline:
            with self.diag_lock:
                seen = [s for t, s in self.diag if t >= since and s.name == name]
            for s in seen:
                last = s
                if predicate(s, {kv.key: kv.value for kv in s.values}):
                    return s, {kv.key: kv.value for kv in s.values}
            time.sleep(0.1)
        self.fail('no %r status as expected within %.0f s; the last: %r' % (name, timeout, last))

    def current_u(self):
        js = rospy.wait_for_message('/joint_states', JointState, timeout=TIMEOUT)
        return [js.position[js.name.index(n)] for n in self.info.joint_names]

    def goal(self, point, frame='base_link', **kw):
        g = ReachToolTipGoal(target=PointStamped(point=point), **kw)
        g.target.header.frame_id = frame
        return g

    def run_goal(self, g, timeout=60.0, client=None):
        goal = (client or self.client).call(g, timeout)
        self.assertFalse(goal.timed_out, 'no result within %.0f s' % timeout)
        return goal.status, goal.result, goal.text

    def reachable_target(self, offsets):
        u = [a + b for a, b in zip(self.current_u(), offsets)]
        r = self.estimate(u=u, p=[])
        self.assertTrue(r.success, r.message)
        return r.tip

    def test_1_reaches_and_executes(self):
        target = self.reachable_target([0.15, -0.1, 0.1, 0.15, 0.0, 0.1, 0.0])
        state, res, _ = self.run_goal(self.goal(target, execute=True, iterations=30))
        self.assertEqual(state, actionlib.GoalStatus.SUCCEEDED, res.message)
        self.assertEqual(res.error_code, ReachToolTipResult.SUCCESS)
        self.assertLess(res.tip_error, 0.03, res.message)
        tip = self.wait_tip_at_rest()  # the cloth settles
        err = math.dist(tip, (target.x, target.y, target.z))
        self.assertLess(err, TRUTH_TOLERANCE, 'the simulated tip ended %.1f mm from the target' % (1e3 * err))

    def test_2_target_in_another_frame(self):
        target = self.reachable_target([-0.1, 0.05, -0.1, -0.1, 0.0, 0.0, 0.0])
        # the same point in base_footprint (base_link is 0.051 m above it)
        g = self.goal(Point(target.x, target.y, target.z + 0.051), frame='base_footprint', iterations=30)
        state, res, _ = self.run_goal(g)
        self.assertEqual(state, actionlib.GoalStatus.SUCCEEDED, res.message)
        self.assertEqual(res.estimated_tip.header.frame_id, 'base_link')
        err = math.dist((res.estimated_tip.point.x, res.estimated_tip.point.y, res.estimated_tip.point.z),
                        (target.x, target.y, target.z))
        self.assertLess(err, 0.03, 'the estimated tip ended %.1f mm from the target' % (1e3 * err))

    def test_3_preemption(self):
        # cancelled while the arm moves (the trajectory takes at least 1 s here): the arm is held
        # where it was, it does not go on to the goal's command
        start = self.current_u()
        target = self.reachable_target([0.3, 0.2, 0.0, -0.2, 0.0, 0.2, 0.0])
        goal = self.client.send(self.goal(target, execute=True, iterations=30))
        rospy.sleep(0.5)
        goal.cancel()
        self.assertTrue(goal.wait(TIMEOUT), 'no result after the cancel')
        at_cancel = self.current_u()
        self.assertEqual(goal.status, actionlib.GoalStatus.PREEMPTED, goal.text)
        self.assertEqual(goal.result.error_code, ReachToolTipResult.PREEMPTED)
        self.assertIn('preempted', goal.text)
        self.assertIn('holding', goal.text)
        command = goal.result.command
        self.assertEqual(len(command), len(start))
        stopped = self.position_of(self.wait_until_at_rest(2.0))
        travel = max(abs(c - s) for c, s in zip(command, start))
        moved_on = max(abs(a - b) for a, b in zip(stopped, at_cancel))
        left = max(abs(a - b) for a, b in zip(stopped, command))
        self.assertGreater(travel, 0.05, 'the move is too short to be cut')
        self.assertLess(moved_on, 0.05, 'the arm went on %.3f rad after the preemption' % moved_on)
        self.assertGreater(left, 0.25 * travel,
                           'the arm went on to the command: %.3f rad from it (the move %.3f rad)' % (left, travel))

    def test_4_bad_goals(self):
        p = Point(0.8, -0.1, 1.6)
        cases = [
            (self.goal(Point(float('nan'), 0, 0)), ReachToolTipResult.INVALID_GOAL, 'NaN'),
            (self.goal(p, frame='no_such_frame'), ReachToolTipResult.TF_ERROR, 'no_such_frame'),
            (self.goal(p, constraint='sideways'), ReachToolTipResult.INVALID_GOAL, 'sideways'),
            (self.goal(p, constraint='near_reference'), ReachToolTipResult.INVALID_GOAL, 'reference'),
            (self.goal(p, constraint='fixed_joints', joint_weights=[1.0]), ReachToolTipResult.INVALID_GOAL,
             'joint_weights'),
            # checked against the model's dim(u), not a fixed 7
            (self.goal(p, constraint='near_reference', reference_command=[0.0] * (len(self.info.joint_names) + 1)),
             ReachToolTipResult.INVALID_GOAL, 'dim(u) = %d values' % len(self.info.joint_names)),
        ]
        for g, code, text in cases:
            state, res, status_text = self.run_goal(g)
            self.assertEqual(state, actionlib.GoalStatus.ABORTED, text)
            self.assertEqual(res.error_code, code, res.message)
            self.assertIn(text, status_text)
        # far outside the workspace box: refused as such
        state, res, text = self.run_goal(self.goal(Point(5.0, 5.0, 5.0)))
        self.assertEqual(state, actionlib.GoalStatus.ABORTED)
        self.assertEqual(res.error_code, ReachToolTipResult.INVALID_GOAL, res.message)
        self.assertIn('outside the workspace box', text)
        # in the box but out of reach (its far corner): best effort, or a plan refused beyond the
        # trust region; never a command outside the joint limits
        state, res, text = self.run_goal(self.goal(Point(1.29, -0.59, 0.91)))
        self.assertEqual(state, actionlib.GoalStatus.ABORTED)
        self.assertEqual(res.error_code, ReachToolTipResult.UNREACHABLE, res.message)
        self.assertTrue('best effort' in text or 'trust region' in text, text)
        # the limits of the URDF the controller runs on (continuous joints: none)
        limits = joint_limits(rospy.get_param('/robot_description'), joints=res.joint_names)
        self.assertEqual(len(res.command), len(res.joint_names))
        for name, q in zip(res.joint_names, res.command):
            if limits[name] != CONTINUOUS_RANGE:
                self.assertGreaterEqual(q, limits[name][0] - 1e-9, name)
                self.assertLessEqual(q, limits[name][1] + 1e-9, name)
        # and the server still serves
        target = self.reachable_target([0.05, 0.0, 0.0, 0.05, 0.0, 0.0, 0.0])
        state, res, _ = self.run_goal(self.goal(target, iterations=30))
        self.assertEqual(state, actionlib.GoalStatus.SUCCEEDED, res.message)

    def test_5_geometric_baseline(self):
        # (this server reads the joint states with the continuous joints unwrapped by whole turns,
        # as a real PR2 reports them: it arrives only if it wraps them, controller.test)
        client = GoalClient('/tbnpb/controller_geometric/reach', ReachToolTipAction)
        self.assertTrue(client.wait_for_server(TIMEOUT))
        target = self.reachable_target([-0.1, 0.1, 0.1, -0.1, 0.0, 0.1, 0.0])
        state, res, _ = self.run_goal(self.goal(target, execute=True), client=client)
        self.assertEqual(state, actionlib.GoalStatus.SUCCEEDED, res.message)
        self.assertIn('geometric', res.message)
        tip = self.wait_tip_at_rest()
        # the rigid tool is the simulator's duster at rest: the cloth's swing and the learned
        # model's ~2 mm (the target came from it) remain
        err = math.dist(tip, (target.x, target.y, target.z))
        self.assertLess(err, TRUTH_TOLERANCE, 'the geometric baseline ended %.1f mm from the target' % (1e3 * err))

    def test_6_streaming_target(self):
        # targets on ~target are tracked at ~stream_rate while no goal is active, once streaming
        # is enabled (~enable_streaming false by default: any publisher would move the arm)
        pub = rospy.Publisher('/tbnpb/controller/target', PointStamped, queue_size=1)
        deadline = rospy.Time.now() + rospy.Duration(TIMEOUT)
        while pub.get_num_connections() == 0 and rospy.Time.now() < deadline:
            rospy.sleep(0.05)
        enable = rospy.ServiceProxy('/tbnpb/controller/enable_streaming', SetBool)
        self.assertFalse(rospy.get_param(NODE + '/enable_streaming'), 'streaming must be off by default')
        target = self.reachable_target([0.1, 0.1, -0.1, 0.1, 0.0, -0.1, 0.0])
        msg = PointStamped(point=target)
        msg.header.frame_id = 'base_link'
        start = self.truth.point
        d0 = math.dist((start.x, start.y, start.z), (target.x, target.y, target.z))
        self.assertGreater(d0, 0.05, 'the target is too near the start to tell')
        self.stream(pub, msg, duration=3.0)
        t = self.truth.point
        still = math.dist((t.x, t.y, t.z), (start.x, start.y, start.z))
        self.assertLess(still, 0.01, 'streaming off, the tip still moved %.1f mm' % (1e3 * still))
        r = enable(True)
        self.assertTrue(r.success, r.message)
        self.addCleanup(lambda: enable(False))
        # the paper's 10 x 30 per cycle, re-solved from wherever the arm is: it closes in, the tip
        # at rest within this of the target (streamed until then, up to STREAM_WAIT)
        bound = min(0.5 * d0, TRUTH_TOLERANCE + 0.02)
        tip = self.stream(pub, msg, bound)
        self.assertIsNotNone(tip, 'streaming: the tip not at rest within %.1f mm of the target in %.0f s '
                             '(started %.1f mm; now %s)' % (1e3 * bound, STREAM_WAIT, 1e3 * d0, self.truth.point))
        # once the target is no longer streamed (~target_timeout 1 s), the arm is left where a
        # goal puts it: a goal elsewhere is reached and kept, not pulled back to the old target
        other = self.reachable_target([-0.1, 0.0, 0.1, -0.1, 0.0, 0.1, 0.0])
        state, res, _ = self.run_goal(self.goal(other, execute=True, iterations=30))
        self.assertEqual(state, actionlib.GoalStatus.SUCCEEDED, res.message)
        # several stream periods (5 Hz) after the timeout: a pull back to the old target would have
        # begun; then the tip at rest
        rospy.sleep(3.0)
        t = self.wait_tip_at_rest(rospy.get_time() - 3.0)
        d_other = math.dist(t, (other.x, other.y, other.z))
        # (as test_1: the target reached within TRUTH_TOLERANCE on the true tip)
        self.assertLess(d_other, TRUTH_TOLERANCE,
                        'the arm left the goal for the old streamed target: %.1f mm from the goal' % (1e3 * d_other))
        # the positive control: the stream was alive through that wait, the same target streamed
        # again is tracked at once (the arm closes in on it, away from the goal)
        d_before = math.dist(t, (target.x, target.y, target.z))
        tip = self.stream(pub, msg, 0.5 * d_before)  # under the same limit as the first stream above
        self.assertIsNotNone(tip, 'streamed again: the tip not at rest within %.1f mm of the target in %.0f s '
                             '(was %.1f mm)' % (0.5e3 * d_before, STREAM_WAIT, 1e3 * d_before))

    def stream(self, pub, msg, bound=None, duration=STREAM_WAIT):
        """Publishes msg on ~target at 5 Hz, stamped now each time, for `duration` [s], or with a
        `bound` [m] until the true tip has come to rest within it of msg's point after the stream
        began. Returns that tip, or None."""
        start = rospy.get_time()
        end = rospy.Time.now() + rospy.Duration(duration)
        goal = (msg.point.x, msg.point.y, msg.point.z)
        while rospy.Time.now() < end:
            msg.header.stamp = rospy.Time.now()
            pub.publish(msg)
            rospy.sleep(0.2)
            if bound is not None:
                tip = self.tip_at_rest(start)
                if tip is not None and math.dist(tip, goal) < bound:
                    return tip
        return None

    def test_7_diagnostics(self):
        # /diagnostics: a refused NaN goal counts once and turns the goals' status to WARN for one report
        start = time.time()
        _, before = self.wait_status('goals', lambda s, v: True, start)
        refused = int(before['refused: NaN target'])
        sent = time.time()
        state, res, _ = self.run_goal(self.goal(Point(float('nan'), 0, 0)))
        self.assertEqual(state, actionlib.GoalStatus.ABORTED, res.message)
        status, values = self.wait_status('goals', lambda s, v: int(v['refused: NaN target']) > refused, sent)
        self.assertEqual(int(values['refused: NaN target']), refused + 1, values)
        self.assertEqual(status.level, DiagnosticStatus.WARN, status.message)
        self.assertEqual(int(values['refused since the last report']), 1, values)
        self.assertEqual(int(values['not executed since the last report']), 0, values)
        self.assertIn('NaN', values['last refusal'])
        self.assertEqual(status.hardware_id, NODE)
        # nothing refused since: the next report is OK again, the count stays
        after = time.time()
        status, values = self.wait_status('goals', lambda s, v: True, after + 0.1)
        self.assertEqual(status.level, DiagnosticStatus.OK, status.message)
        self.assertEqual(int(values['refused: NaN target']), refused + 1, values)
        self.assertEqual(int(values['refused since the last report']), 0, values)
        # the inputs: joint states arriving and fresh, a grasping state received
        status, values = self.wait_status('inputs', lambda s, v: True, after)
        self.assertEqual(status.level, DiagnosticStatus.OK, status.message)
        self.assertGreater(int(values['joint states used']), 0)
        self.assertGreaterEqual(float(values['joint state age [s]']), 0.0)
        self.assertLess(float(values['joint state age [s]']), 1.0)
        self.assertGreater(int(values['grasping states used']), 0)
        # the model: the file the node loaded, its dim(u) that of the learning node's model
        status, values = self.wait_status('model', lambda s, v: True, after)
        self.assertEqual(status.level, DiagnosticStatus.OK, status.message)
        self.assertEqual(int(values['dim(u)']), len(self.info.joint_names))
        self.assertGreater(float(values['file age [s]']), 0.0)
        self.assertEqual(values['reload failures'], '0')

    def test_8_model_reloaded_at_goal_start(self):
        # The model file is checked when a goal starts, not only on the wall-clock timer
        # (controller.test sets ~model_check_period to an hour): a goal after the file changed runs
        # on the new file, so in lock step the weights a goal uses do not depend on the timer.
        path = rospy.get_param(NODE + '/model_path')
        start = time.time()
        _, before = self.wait_status('model', lambda s, v: True, start)
        reloads = int(before['reloads'])
        st = os.stat(path)
        os.utime(path, ns=(st.st_atime_ns, st.st_mtime_ns + 1000))  # the same model, a new mtime
        sent = time.time()
        _, values = self.wait_status('model', lambda s, v: True, sent + 0.1)
        self.assertEqual(int(values['reloads']), reloads, 'reloaded without a goal: the timer is not off')
        state, res, _ = self.run_goal(self.goal(self.reachable_target([0.05, 0, 0, 0, 0, 0, 0])))
        self.assertEqual(state, actionlib.GoalStatus.SUCCEEDED, res.message)
        after = time.time()
        _, values = self.wait_status('model', lambda s, v: True, after)
        self.assertEqual(int(values['reloads']), reloads + 1, values)
        self.assertEqual(values['reload failures'], '0')

    def test_9_trajectory_ends_at_rest_within_the_speed_limits(self):
        # one point, zero velocities; its duration the largest of ~trajectory_duration (1 s here),
        # what the joints' velocity limits (x 0.5) need and what the tip's 0.25 m/s needs along the
        # model's estimate of its path (9 postures on the straight joint path)
        start = self.current_u()
        target = self.reachable_target([0.3, 0.2, 0.0, -0.2, 0.0, 0.2, 0.0])
        sent = time.time()
        state, res, text = self.run_goal(self.goal(target, execute=True, iterations=30))
        self.assertEqual(state, actionlib.GoalStatus.SUCCEEDED, text)
        mine = [m for m in self.trajectories_since(sent) if list(m.points[-1].positions) == list(res.command)]
        self.assertEqual(len(mine), 1, 'the goal\'s trajectory, once')
        traj = mine[0]
        self.assertEqual(len(traj.points), 1)
        self.assertEqual(list(traj.joint_names), list(self.info.joint_names))
        self.assertEqual(list(traj.points[0].velocities), [0.0] * len(start), 'it ends at rest')
        joints = urdf_joints(rospy.get_param('/robot_description'))
        need_joints = max(abs(c - s) / (0.5 * joints[n].velocity) for n, c, s in zip(self.info.joint_names,
                                                                                     res.command, start))
        tips = []
        for i in range(9):
            r = self.estimate(u=[s + i / 8.0 * (c - s) for s, c in zip(start, res.command)], p=[])
            self.assertTrue(r.success, r.message)
            tips.append((r.tip.x, r.tip.y, r.tip.z))
        need_tip = sum(math.dist(a, b) for a, b in zip(tips, tips[1:])) / 0.25
        self.assertGreater(need_tip, 1.0, 'the move is too short for the tip\'s limit to matter')
        expected = max(1.0, need_joints, need_tip)
        d = traj.points[0].time_from_start.to_sec()
        # (the controller's start posture is its last joint state, ours one read before: the arm rests)
        self.assertAlmostEqual(d, expected, delta=0.02 * expected,
                               msg='duration %.3f s, expected %.3f s (joints %.3f, tip %.3f)' % (
                                   d, expected, need_joints, need_tip))
        self.assertIn('tip speed', text)

    def test_10_plans_within_the_soft_limits(self):
        # the optimum at a posture with the elbow beyond its soft limit (-0.15 rad; hard 0): the
        # model's tip there, and a heavy pull to that posture (near_reference); with the hard limits
        # the plan goes there, with the soft ones (the default) it stops at the soft limit
        joints = urdf_joints(rospy.get_param('/robot_description'))
        elbow = joints['r_elbow_flex_joint']
        self.assertLess(elbow.soft_upper, elbow.upper - 0.1, 'robot_description has no soft limit on the elbow')
        u0 = self.current_u()
        i = list(self.info.joint_names).index('r_elbow_flex_joint')
        offsets = [0.0] * len(u0)
        offsets[i] = -0.03 - u0[i]
        target = self.reachable_target(offsets)
        ref = [a + b for a, b in zip(u0, offsets)]
        state, res, text = self.run_goal(self.goal(target, constraint='near_reference', reference_command=ref,
                                                   alpha=2.0, iterations=30))
        self.assertIn(res.error_code, (ReachToolTipResult.SUCCESS, ReachToolTipResult.UNREACHABLE), text)
        self.assertEqual(len(res.command), len(u0))
        for name, q in zip(res.joint_names, res.command):
            j = joints[name]
            if not j.continuous:
                self.assertGreaterEqual(q, j.soft_lower - 1e-9, '%s at %.4f, soft limits %r' % (
                    name, q, (j.soft_lower, j.soft_upper)))
                self.assertLessEqual(q, j.soft_upper + 1e-9, '%s at %.4f, soft limits %r' % (
                    name, q, (j.soft_lower, j.soft_upper)))
        # (and the soft limit is what stopped it: the elbow at it, not short of it)
        self.assertGreater(res.command[i], elbow.soft_upper - 0.02, 'the elbow stopped at %.3f' % res.command[i])

    def set_halted(self, halted):
        self.halted_pub.publish(Bool(data=halted))
        self.wait_status('safety', lambda s, v: v['motors halted'] == str(halted), time.time())

    def test_11_motors_halted(self):
        # /pr2_ethercat/motors_halted true: a goal that would move the arm is refused with the reason
        # (and the safety status is an ERROR); planning alone is still served; false again: it moves
        self.addCleanup(self.set_halted, False)
        target = self.reachable_target([0.05, 0.0, 0.0, 0.05, 0.0, 0.0, 0.0])
        self.set_halted(True)
        state, res, text = self.run_goal(self.goal(target, execute=True, iterations=30))
        self.assertEqual(state, actionlib.GoalStatus.ABORTED, text)
        self.assertEqual(res.error_code, ReachToolTipResult.EXECUTION_FAILED, text)
        self.assertIn('motors are halted', text)
        status, values = self.wait_status('safety', lambda s, v: True, time.time())
        self.assertEqual(status.level, DiagnosticStatus.ERROR, status.message)
        self.assertEqual(values['motors halted'], 'True', values)
        state, res, text = self.run_goal(self.goal(target, iterations=30))
        self.assertEqual(state, actionlib.GoalStatus.SUCCEEDED, text)
        self.set_halted(False)
        state, res, text = self.run_goal(self.goal(target, execute=True, iterations=30))
        self.assertEqual(state, actionlib.GoalStatus.SUCCEEDED, text)

    def test_12_failures_in_a_row_and_the_hold(self):
        # controller_failing's arm never moves (controller.test): each executed goal times out and
        # the hold is sent (the current posture, at rest, in ~hold_duration); after
        # ~max_consecutive_failures (2) goals that would move the arm are refused until ~reset_failures
        client = GoalClient('/tbnpb/controller_failing/reach', ReachToolTipAction)
        self.assertTrue(client.wait_for_server(TIMEOUT))
        reset = rospy.ServiceProxy('/tbnpb/controller_failing/reset_failures', Trigger)
        r = reset()  # (whatever ran before)
        self.assertTrue(r.success, r.message)
        target = self.reachable_target([0.05, 0.0, 0.0, 0.05, 0.0, 0.0, 0.0])
        for attempt in range(2):
            sent = time.time()
            state, res, text = self.run_goal(self.goal(target, execute=True, iterations=30), client=client)
            self.assertEqual(state, actionlib.GoalStatus.ABORTED, text)
            self.assertEqual(res.error_code, ReachToolTipResult.EXECUTION_FAILED, text)
            self.assertIn('did not reach', text)
            now = self.current_u()
            time.sleep(0.2)  # (the hold goes out just before the result)
            trajs = [m for t, m in list(self.failing_trajectories) if t >= sent]
            self.assertEqual(len(trajs), 2, 'the command, then the hold: %r' % trajs)
            self.assertEqual(list(trajs[0].points[-1].positions), list(res.command))
            hold = trajs[1].points
            self.assertEqual(len(hold), 1)
            self.assertAlmostEqual(hold[0].time_from_start.to_sec(), 0.25, places=6)
            self.assertEqual(list(hold[0].velocities), [0.0] * len(now))
            self.assertLess(max(abs(a - b) for a, b in zip(hold[0].positions, now)), 0.05,
                            'the hold is not where the arm is')
        state, res, text = self.run_goal(self.goal(target, execute=True), client=client)
        self.assertEqual(state, actionlib.GoalStatus.ABORTED, text)
        self.assertEqual(res.error_code, ReachToolTipResult.EXECUTION_FAILED, text)
        self.assertIn('2 executed goals in a row failed', text)
        state, res, text = self.run_goal(self.goal(target, iterations=30), client=client)
        self.assertEqual(state, actionlib.GoalStatus.SUCCEEDED, 'planning alone is served: ' + text)
        r = reset()
        self.assertTrue(r.success, r.message)
        state, res, text = self.run_goal(self.goal(target, execute=True, iterations=30), client=client)
        self.assertIn('did not reach', text, 'after the reset it moves again')
        reset()

    def test_13_keep_out_and_trust_region(self):
        # a target inside the keep-out about the head's camera (0.25 m) is refused as such: by the
        # default box already (it starts 0.3 m ahead of the camera), by the keep-out itself where the
        # box reaches the head (controller_failing's, controller.test)
        tf = self.tf_buffer.lookup_transform('base_link', 'head_mount_kinect_rgb_link', rospy.Time(0),
                                             rospy.Duration(TIMEOUT))
        c = tf.transform.translation
        point = Point(c.x + 0.15, c.y, c.z)
        state, res, text = self.run_goal(self.goal(point))
        self.assertEqual(state, actionlib.GoalStatus.ABORTED, text)
        self.assertEqual(res.error_code, ReachToolTipResult.INVALID_GOAL, text)
        self.assertIn('outside the workspace box', text)
        client = GoalClient('/tbnpb/controller_failing/reach', ReachToolTipAction)
        self.assertTrue(client.wait_for_server(TIMEOUT))
        state, res, text = self.run_goal(self.goal(point), client=client)
        self.assertEqual(state, actionlib.GoalStatus.ABORTED, text)
        self.assertEqual(res.error_code, ReachToolTipResult.INVALID_GOAL, text)
        self.assertIn("keep-out 'head_mount_kinect_rgb_link'", text)
        # (just outside the sphere, the same server plans)
        state, res, text = self.run_goal(self.goal(Point(c.x + 0.3, c.y, c.z)), client=client)
        self.assertNotIn('keep-out', text)
        # a plan pulled beyond the training postures (a reference 1.1 rad up the shoulder lift, a
        # heavy weight on it): refused, the joint named
        u0 = self.current_u()
        ref = list(u0)
        i = list(self.info.joint_names).index('r_shoulder_lift_joint')
        ref[i] += 1.1
        target = self.reachable_target([0.05, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0])
        state, res, text = self.run_goal(self.goal(target, constraint='near_reference', reference_command=ref,
                                                   alpha=2.0, iterations=30))
        self.assertEqual(state, actionlib.GoalStatus.ABORTED, text)
        self.assertEqual(res.error_code, ReachToolTipResult.UNREACHABLE, text)
        self.assertIn('trust region', text)
        self.assertIn('r_shoulder_lift_joint', text)

    def test_14_stale_joint_states(self):
        # the simulator paused: no joint states; after ~joint_state_timeout (0.5 s, wall clock) a
        # goal is refused with the reason (simulated time stands: wall-clock waits here)
        pause = rospy.ServiceProxy('/pr2_sim/pause', SetBool)
        target = self.reachable_target([0.05, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0])
        r = pause(True)
        self.assertTrue(r.success, r.message)
        self.addCleanup(lambda: pause(False))
        time.sleep(1.0)
        state, res, text = self.run_goal(self.goal(target, iterations=30))
        self.assertEqual(state, actionlib.GoalStatus.ABORTED, text)
        self.assertEqual(res.error_code, ReachToolTipResult.INVALID_GOAL, text)
        self.assertIn('stale joint states', text)
        r = pause(False)
        self.assertTrue(r.success, r.message)
        time.sleep(0.5)
        state, res, text = self.run_goal(self.goal(target, iterations=30))
        self.assertEqual(state, actionlib.GoalStatus.SUCCEEDED, text)

    def test_15_learning_node_wraps_its_joint_states(self):
        # the learning node reads the joint states unwrapped by whole turns (controller.test) and
        # wraps its ~continuous_joints about the model's training mean: the tip it estimates from
        # them is the model's at the simulator's own (wrapped) angles
        u = self.current_u()
        r = self.estimate(u=u, p=[])
        self.assertTrue(r.success, r.message)
        after = rospy.Time.now()
        deadline = after + rospy.Duration(TIMEOUT)
        while True:
            est = rospy.wait_for_message('/tbnpb/estimated_tool_tip', PointStamped, timeout=TIMEOUT)
            if est.header.stamp > after:
                break
            self.assertLess(rospy.Time.now(), deadline, 'no estimate from the joint states')
        err = math.dist((est.point.x, est.point.y, est.point.z), (r.tip.x, r.tip.y, r.tip.z))
        self.assertLess(err, 1e-3, 'the estimate from the unwrapped joint states is %.1f mm off' % (1e3 * err))
        # (the positive control: the model's tip a turn away is elsewhere, or the test shows nothing)
        i = list(self.info.joint_names).index('r_wrist_roll_joint')
        turned = list(u)
        turned[i] -= 4 * math.pi
        far = self.estimate(u=turned, p=[])
        self.assertGreater(math.dist((far.tip.x, far.tip.y, far.tip.z), (r.tip.x, r.tip.y, r.tip.z)), 0.01)


if __name__ == '__main__':
    rospy.init_node('test_tool_tip_controller')
    rostest.rosrun('tbnpb_control', 'tool_tip_controller', Controller)
