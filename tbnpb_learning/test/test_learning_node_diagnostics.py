#!/usr/bin/python3
"""The learning node with ~command_source: command (learning_node_diagnostics.test), and its
/diagnostics.

1. A tip is paired with the command in effect when it was seen (the one due last before it, or
   due within ~pairing_tolerance after it), not with the command nearest in time: a tip placed
   exactly where the model puts the command in effect leaves a residual of zero.
2. Tips are refused and counted: NaN, not newer than the last paired one, and with no command due
   before them; each refusal raises its counter and the report that shows it is WARN or ERROR.
3. Commands are refused and counted: no points, NaN, a joint missing, sizes that differ.
4. Service calls refused (an update of an empty buffer, an unknown label) are counted and
   reported WARN; the model's status names the model file and its age.
5. With no refusal in a report's window the statuses go back to OK.
6. The state file the test wrote cut short (learning_node_diagnostics.test, before the node
   started) was refused at start-up with the reason, reported WARN, and p started from the
   initial label; the node then writes a whole file over it.

Each test starts from an empty buffer (set_parametric_bias with clear_buffer) and stamps its
tips after every tip sent before (the node refuses a tip not newer than the last paired one).
"""
import math
import os
import threading
import time
import unittest

import rospy
import rostest
from geometry_msgs.msg import PointStamped
from std_srvs.srv import Trigger
from trajectory_msgs.msg import JointTrajectory, JointTrajectoryPoint

from tbnpb_common.diagnostics_reader import OK, WARN, DiagnosticsReader
from tbnpb_msgs.msg import GraspingState
from tbnpb_msgs.srv import EstimateToolTip, GetModelInfo, SetParametricBias, UpdateGraspingState

WAIT = 10.0  # [s] wall, per wait: reports come every ~diagnostic_period (0.25 s)
INITIAL_LABEL = 'l500_phi0'
# the node's float32 network against the same network evaluated at the same input: rounding only
RESIDUAL_TOLERANCE = 1e-5  # [m]


class LearningNodeDiagnostics(unittest.TestCase):

    @classmethod
    def setUpClass(cls):
        rospy.init_node('test_learning_node_diagnostics')
        node = rospy.get_param('~node')
        cls.ns = node + '/'
        prefix = node.lstrip('/') + ': '
        cls.TIPS, cls.COMMANDS, cls.MODEL = (prefix + 'tool tips', prefix + 'commands',
                                             prefix + 'model and grasping state')
        cls.lock = threading.Lock()
        cls.diag = DiagnosticsReader(WAIT)
        cls.state = None
        cls.first_state = None  # the latched one the node published at start-up
        rospy.Subscriber('/tbnpb/grasping_state', GraspingState, cls.on_state, queue_size=50)
        cls.command_pub = rospy.Publisher('/tbnpb/command', JointTrajectory, queue_size=50)
        cls.tip_pub = rospy.Publisher('/tbnpb/tool_tip/measured', PointStamped, queue_size=50)
        for s in ('estimate', 'update', 'set_parametric_bias', 'get_model_info', 'save_state'):
            rospy.wait_for_service(cls.ns + s, timeout=WAIT)
        cls.state_path = rospy.get_param('~state_path')
        # before any call that persists p (set_parametric_bias in setUp): the start-up's report
        cls.startup_model = cls.diag.first(cls.MODEL, lambda s: True)
        deadline = time.monotonic() + WAIT
        while time.monotonic() < deadline and cls.first_state is None:
            time.sleep(0.05)
        cls.update = rospy.ServiceProxy(cls.ns + 'update', UpdateGraspingState)
        cls.estimate = rospy.ServiceProxy(cls.ns + 'estimate', EstimateToolTip)
        cls.set_pb = rospy.ServiceProxy(cls.ns + 'set_parametric_bias', SetParametricBias)
        cls.save_state = rospy.ServiceProxy(cls.ns + 'save_state', Trigger)
        cls.info = rospy.ServiceProxy(cls.ns + 'get_model_info', GetModelInfo)()
        cls.joints = list(cls.info.joint_names)
        cls.frame = cls.info.frame_id
        cls.next_stamp = 0.0  # every tip is stamped after this [s, ROS time]
        deadline = time.monotonic() + WAIT
        while time.monotonic() < deadline and (cls.command_pub.get_num_connections() == 0 or
                                               cls.tip_pub.get_num_connections() == 0):
            time.sleep(0.05)

    @classmethod
    def on_state(cls, msg):
        with cls.lock:
            cls.state = msg
            if cls.first_state is None:
                cls.first_state = msg

    def setUp(self):
        r = self.set_pb(p=[], label=INITIAL_LABEL, clear_buffer=True)
        self.assertTrue(r.success, r.message)
        self.p = list(r.p)
        # stamps of this test's tips and commands: after every tip sent so far
        self.t0 = max(rospy.get_time(), self.next_stamp) + 1.0
        type(self).next_stamp = self.t0 + 10.0

    # ---- helpers ----

    def command(self, positions, due, stamp=None):
        """A trajectory whose last point is `positions`, due at `due` [s] (header + time_from_start)."""
        t = JointTrajectory()
        t.header.stamp = rospy.Time.from_sec(due if stamp is None else stamp)
        t.joint_names = self.joints
        pt = JointTrajectoryPoint(positions=list(positions))
        pt.time_from_start = rospy.Duration.from_sec(0.0 if stamp is None else due - stamp)
        t.points = [pt]
        self.command_pub.publish(t)

    def commands_received(self):
        return self.diag.count(self.COMMANDS, 'received')

    def wait_commands_in(self, before, n):
        """Waits until the node has taken in `n` commands more than `before` (its count of received
        commands): a tip sent after that arrives after them (the two topics are separate
        connections, so publishing in order does not order their arrival)."""
        self.diag.expect(self, self.COMMANDS, lambda c: int(self.diag.value(c, 'received')) >= before + n,
                         '%d more commands received than %d' % (n, before))

    def tip(self, x, stamp):
        m = PointStamped()
        m.header.stamp = rospy.Time.from_sec(stamp)
        m.header.frame_id = self.frame
        m.point.x, m.point.y, m.point.z = x
        self.tip_pub.publish(m)

    def model_tip(self, u):
        r = self.estimate(u=list(u), p=self.p)
        self.assertTrue(r.success, r.message)
        return (r.tip.x, r.tip.y, r.tip.z)

    def wait_buffered(self, n):
        deadline = time.monotonic() + WAIT
        while time.monotonic() < deadline:
            with self.lock:
                s = self.state
            if s is not None and s.buffered_samples == n:
                return s
            time.sleep(0.02)
        self.fail('the buffer did not reach %d samples within %.0f s: %s' % (n, WAIT, self.state))

    def posture(self, k):
        """A posture of the model's joints, different for every k (the collection rule needs it)."""
        return [0.1 * k + 0.05 * j for j in range(len(self.joints))]

    def pair_one_tip(self, k):
        """Commands posture(k) and sends the tip the model puts there; waits until it is the one
        sample in the buffer. Returns the posture."""
        u = self.posture(k)
        before = self.commands_received()
        self.command(u, due=self.t0)
        self.wait_commands_in(before, 1)
        self.tip(self.model_tip(u), self.t0 + 0.5)
        self.wait_buffered(1)
        return u

    # ---- 1. pairing with the command in effect ----

    def test_tip_paired_with_the_command_in_effect(self):
        a, b = self.posture(1), self.posture(4)
        x_a, x_b = self.model_tip(a), self.model_tip(b)
        self.assertGreater(math.dist(x_a, x_b), 0.05, 'the two postures must put the tip apart')
        before = self.commands_received()
        self.command(a, due=self.t0)
        self.command(b, due=self.t0 + 3.0, stamp=self.t0)  # sent at t0, due 3 s later
        self.wait_commands_in(before, 2)
        # 2 s after a: b is nearer in time (1 s) but not yet due: a is in effect
        self.tip(x_a, self.t0 + 2.0)
        s = self.wait_buffered(1)
        self.assertLess(s.mean_residual, RESIDUAL_TOLERANCE,
                        'the tip was not paired with the command in effect (residual %.4f m; %.4f m to b)' %
                        (s.mean_residual, math.dist(x_a, x_b)))
        # 0.05 s before b is due (within ~pairing_tolerance): b
        self.tip(x_b, self.t0 + 2.95)
        s = self.wait_buffered(2)
        self.assertLess(s.mean_residual, RESIDUAL_TOLERANCE,
                        'the second tip was not paired with b (residual %.4f m)' % s.mean_residual)
        # both counted as paired on /diagnostics, their age fresh
        r = self.diag.expect(self, self.TIPS, lambda r: int(self.diag.value(r, 'paired')) >= 2, '2 paired tips')
        self.assertGreaterEqual(float(self.diag.value(r, 'age of the last tip [s]')), 0.0)
        self.assertLess(float(self.diag.value(r, 'age of the last tip [s]')), WAIT)
        c = self.diag.expect(self, self.COMMANDS, lambda c: int(self.diag.value(c, 'used')) >= 2, '2 used commands')
        self.assertEqual(self.diag.value(c, 'source'), 'command')
        self.assertLess(float(self.diag.value(c, 'age of the last command [s]')), WAIT)

    # ---- 2. refused tips ----

    def test_nan_tip_refused_and_counted(self):
        self.command(self.posture(2), due=self.t0)
        s = self.diag.expect_counted(self, self.TIPS, 'refused: NaN or Inf',
                                     lambda: self.tip((float('nan'), 0.5, 0.8), self.t0 + 0.5))
        self.assertIn('NaN', self.diag.value(s, 'last refusal'))

    def test_tip_not_newer_refused_and_counted(self):
        u = self.pair_one_tip(3)
        s = self.diag.expect_counted(self, self.TIPS, 'refused: not newer than the last',
                                     lambda: self.tip(self.model_tip(u), self.t0 + 0.2))
        self.assertIn('not newer', self.diag.value(s, 'last refusal'))
        # a report of the model made after the refusal was counted: still the one sample
        counted = time.monotonic()
        m = self.diag.expect(self, self.MODEL, lambda m: True, 'a report', after=counted)
        m = self.diag.expect(self, self.MODEL, lambda r: r is not m, 'a second report', after=counted)
        self.assertEqual(int(self.diag.value(m, 'buffered samples')), 1, 'the refused tip went into the buffer')
        with self.lock:
            self.assertEqual(self.state.buffered_samples, 1, 'the refused tip went into the buffer')

    def test_tip_before_every_command_refused_as_unpaired(self):
        # the only commands kept are due long after the tip (older ones are dropped 10 s behind
        # the newest, keeping two): nothing was in effect when it was seen
        far = self.t0 + 1000.0
        before = self.commands_received()
        self.command(self.posture(5), due=far)
        self.command(self.posture(6), due=far + 1.0)
        self.command(self.posture(7), due=far + 2.0)
        self.wait_commands_in(before, 3)
        s = self.diag.expect_counted(self, self.TIPS, 'refused: unpaired',
                                     lambda: self.tip(self.model_tip(self.posture(5)), self.t0 + 0.5))
        self.assertIn('no command within 0.100 s', self.diag.value(s, 'last refusal'))

    # ---- 3. refused commands ----

    def test_bad_commands_refused_and_counted(self):
        def empty():
            t = JointTrajectory()
            t.header.stamp = rospy.Time.from_sec(self.t0)
            t.joint_names = self.joints
            self.command_pub.publish(t)

        def nan():
            self.command([float('nan')] + self.posture(1)[1:], due=self.t0)

        def missing():
            t = JointTrajectory()
            t.joint_names = self.joints[1:]
            t.points = [JointTrajectoryPoint(positions=self.posture(1)[1:])]
            self.command_pub.publish(t)

        def sizes():
            t = JointTrajectory()
            t.joint_names = self.joints
            t.points = [JointTrajectoryPoint(positions=self.posture(1)[1:])]
            self.command_pub.publish(t)

        for key, action in (('refused: no points', empty), ('refused: NaN or Inf', nan),
                            ('refused: a joint missing', missing), ('refused: wrong sizes', sizes)):
            before = self.diag.count(self.COMMANDS, 'refused')
            s = self.diag.expect_counted(self, self.COMMANDS, key, action, levels=(WARN,))
            self.assertEqual(int(self.diag.value(s, 'refused')), before + 1, key)

    # ---- 4. refused service calls, the model file ----

    def test_refused_service_calls_counted(self):
        def update_nothing():
            r = self.update(samples=[], reset=False, run_update=True)
            self.assertFalse(r.success, 'an update of an empty buffer succeeded')
            self.assertIn('buffer is empty', r.message)

        s = self.diag.expect_counted(self, self.MODEL, 'refused service calls', update_nothing, levels=(WARN,))
        self.assertIn('update', self.diag.value(s, 'last refused call'))

        def unknown_label():
            r = self.set_pb(p=[], label='no_such_grasp', clear_buffer=False)
            self.assertFalse(r.success)

        s = self.diag.expect_counted(self, self.MODEL, 'refused service calls', unknown_label, levels=(WARN,))
        self.assertIn('set_parametric_bias', self.diag.value(s, 'last refused call'))

    def test_model_status_names_the_file_and_its_age(self):
        s = self.diag.expect(self, self.MODEL, lambda s: True, 'any report')
        path = self.diag.value(s, 'model file')
        self.assertEqual(path, self.info.model_path)
        age = float(self.diag.value(s, 'age of the model file [s]'))
        self.assertAlmostEqual(age, time.time() - os.path.getmtime(path), delta=3.0)
        self.assertEqual(int(self.diag.value(s, 'dim(u)')), len(self.joints))
        self.assertEqual(self.diag.value(s, 'state file'), self.state_path)
        self.assertEqual(s.hardware_id, self.ns.rstrip('/'), 'hardware id = node name')

    # ---- 5. back to OK ----

    def test_statuses_return_to_ok(self):
        self.pair_one_tip(8)
        start = time.monotonic() + 0.3  # after the window holding the tip's report
        for name in (self.TIPS, self.COMMANDS, self.MODEL):
            s = self.diag.expect(self, name, lambda s: s.level == OK, 'level OK', after=start)
            self.assertTrue(s.message, name)

    # ---- 6. the state file cut short ----

    def test_cut_short_state_file_refused_at_start_up(self):
        s = self.startup_model
        self.assertIsNotNone(s, 'no report of %r at start-up' % self.MODEL)
        self.assertEqual(s.level, WARN, s.message)
        self.assertEqual(self.diag.value(s, 'state file outcome at start-up'), 'refused')
        self.assertEqual(self.diag.value(s, 'state file'), self.state_path)
        # the reason names what is wrong with the file (StateFile's sentence for a truncated one)
        self.assertIn('cut short', self.diag.value(s, 'state file refusal at start-up'))
        # p started from the initial label (setUp's answer), not from the file's 0.25, -0.7...
        self.assertIsNotNone(self.first_state)
        self.assertEqual(list(self.first_state.p), self.p)
        # setUp's set_parametric_bias persisted p: a whole file now, which the node reads back
        r = self.save_state()
        self.assertTrue(r.success, r.message)
        with open(self.state_path) as f:
            text = f.read()
        self.assertTrue(text.endswith(']\n'), text)
        line = next(x for x in text.splitlines() if x.startswith('p:'))
        self.assertEqual([float(v) for v in line[line.index('[') + 1:line.index(']')].split(',')], self.p)
        # and the model's status no longer reports the refused file
        after = self.diag.expect(self, self.MODEL, lambda r: r.level == OK, 'the refusal cleared (level OK)',
                                 after=time.monotonic())
        self.assertEqual(self.diag.value(after, 'state file outcome at start-up'), 'refused', 'kept for the record')


if __name__ == '__main__':
    rostest.rosrun('tbnpb_learning', 'learning_node_diagnostics', LearningNodeDiagnostics)
