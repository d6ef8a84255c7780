#!/usr/bin/python3
"""pr2_sim's /diagnostics (pr2_sim_diagnostics.test): its status under its node name, the arm
commands it refuses counted by reason, refused service calls counted by service, a move that did
not settle counted, and the simulation's time and real-time factor as it runs (their bounds in
the timing tests: Pr2SimRates, pr2_sim_diagnostics_rate.test)."""
import math
import time
import unittest

import rospy
import rostest
from std_srvs.srv import Trigger
from trajectory_msgs.msg import JointTrajectory, JointTrajectoryPoint

from tbnpb_common.diagnostics_reader import OK, WARN, DiagnosticsReader
from tbnpb_msgs.srv import MoveAndSettle, SetGraspState

WAIT = 15.0  # [s] wall per wait: reports every ~diagnostic_period (0.25 s)
COMMANDS, SIMULATION = 'pr2_sim: arm commands', 'pr2_sim: simulation'
ARM = ['r_shoulder_pan_joint', 'r_shoulder_lift_joint', 'r_upper_arm_roll_joint', 'r_elbow_flex_joint',
       'r_forearm_roll_joint', 'r_wrist_flex_joint', 'r_wrist_roll_joint']


class Pr2SimDiagnostics(unittest.TestCase):

    @classmethod
    def setUpClass(cls):
        cls.diag = DiagnosticsReader(WAIT)
        cls.cmd = rospy.Publisher('/r_arm_controller/command', JointTrajectory, queue_size=10)
        for s in ('set_grasp_state', 'move_and_settle', 'step', 'reset'):
            rospy.wait_for_service('/pr2_sim/' + s, timeout=WAIT)
        cls.set_grasp = rospy.ServiceProxy('/pr2_sim/set_grasp_state', SetGraspState)
        cls.move = rospy.ServiceProxy('/pr2_sim/move_and_settle', MoveAndSettle)
        cls.step = rospy.ServiceProxy('/pr2_sim/step', Trigger)
        deadline = time.monotonic() + WAIT
        while cls.cmd.get_num_connections() == 0 and time.monotonic() < deadline:
            time.sleep(0.05)

    def send(self, joints, positions, t=1.0):
        msg = JointTrajectory(joint_names=joints)
        msg.points = [JointTrajectoryPoint(positions=positions, time_from_start=rospy.Duration(t))]
        self.cmd.publish(msg)

    def test_status_under_the_node_name(self):
        for name in (COMMANDS, SIMULATION):
            s = self.diag.first(name, lambda s: True)
            self.assertIsNotNone(s, 'no %r on /diagnostics' % name)
            self.assertEqual(s.hardware_id, '/pr2_sim')

    def test_refused_commands_counted_by_reason(self):
        for key, joints, positions in (
                ('arm commands refused: NaN or Inf', ARM, [float('nan')] + [0.0] * 6),
                ('arm commands refused: unknown joint', ['r_elbow_joint'], [0.0]),
                ('arm commands refused: sizes', ARM, [0.0] * 3)):
            before = self.diag.count(COMMANDS, 'arm commands refused')
            s = self.diag.expect_counted(self, COMMANDS, key, lambda: self.send(joints, positions), levels=(WARN,))
            self.assertEqual(int(self.diag.value(s, 'arm commands refused')), before + 1, key)
            self.assertIn(key.split(': ')[1], self.diag.value(s, 'last refused arm command'))

    def test_good_commands_counted_and_aged(self):
        before = self.diag.count(COMMANDS, 'arm commands received')
        start = time.monotonic()
        self.send(['r_elbow_flex_joint'], [-0.4])
        s = self.diag.first(COMMANDS, lambda s: int(self.diag.value(s, 'arm commands received')) > before,
                            after=start)
        self.assertIsNotNone(s, 'the command was not counted')
        self.assertLess(float(self.diag.value(s, 'age of the last arm command [s]')), WAIT)
        self.assertGreaterEqual(float(self.diag.value(s, 'age of the last arm command [s]')), 0.0)
        # a window with no refusal is OK
        s = self.diag.first(COMMANDS, lambda s: s.level == OK, after=time.monotonic())
        self.assertIsNotNone(s, 'arm commands never back to OK')

    def test_refused_service_calls_counted_by_service(self):
        def bad_grasp():
            self.assertFalse(self.set_grasp(tool_type='normal', l_tool=5.0, phi_tool=0.0, psi_tool=0.0).success)

        def not_paused():
            self.assertFalse(self.step().success)

        def bad_move():
            self.assertFalse(self.move(joint_names=ARM[:1], positions=[0.0], move_time=0.0, settle_time=0.0).success)

        for service, action in (('set_grasp_state', bad_grasp), ('step', not_paused), ('move_and_settle', bad_move)):
            s = self.diag.expect_counted(self, SIMULATION, 'service calls refused: ' + service, action,
                                         levels=(WARN,))
            self.assertIn(service, self.diag.value(s, 'last refused service call'))

    def test_a_move_that_did_not_settle_is_counted(self):
        def fast_move():
            # a large move in 0.1 s and no wait: the cloth still swings at the end
            r = self.move(joint_names=['r_shoulder_pan_joint', 'r_elbow_flex_joint'], positions=[-0.8, -1.2],
                          move_time=0.1, settle_time=0.0)
            self.assertTrue(r.success, r.message)
            self.assertTrue(r.message.startswith('not settled'), r.message)

        before = self.diag.count(SIMULATION, 'moves not settled')
        start = time.monotonic()
        fast_move()
        s = self.diag.first(SIMULATION, lambda s: int(self.diag.value(s, 'moves not settled')) > before, after=start)
        self.assertIsNotNone(s, 'the move that did not settle was not counted')
        self.assertEqual(int(self.diag.value(s, 'moves not settled')), before + 1)
        # a move with time to settle is not counted
        r = self.move(joint_names=['r_shoulder_pan_joint', 'r_elbow_flex_joint'], positions=[-0.3, -0.6],
                      move_time=1.0, settle_time=4.0)
        self.assertTrue(r.success and r.message.startswith('settled after'), r.message)
        # the second report to arrive after the call returned was made after it
        returned = time.monotonic()
        first = self.diag.first(SIMULATION, lambda s: True, after=returned)
        self.assertIsNotNone(first)
        s = self.diag.first(SIMULATION, lambda s: s is not first, after=returned)
        self.assertIsNotNone(s)
        self.assertEqual(int(self.diag.value(s, 'moves not settled')), before + 1)

    def test_simulation_time_and_rate(self):
        # the behaviour: simulated time runs (a later report shows more of it, within the wait),
        # the factor and the joint state rate are reported, finite and positive; their bounds are
        # the timing tests' (Pr2SimRates below, pr2_sim_diagnostics_rate.test)
        a = self.diag.first(SIMULATION, lambda s: True, after=time.monotonic())
        self.assertIsNotNone(a)
        ta = float(self.diag.value(a, 'simulated time [s]'))
        b = self.diag.first(SIMULATION, lambda s: float(self.diag.value(s, 'simulated time [s]')) > ta,
                            after=time.monotonic())
        self.assertIsNotNone(b, 'simulated time stands still at %.3f s' % ta)
        factor = float(self.diag.value(b, 'real-time factor'))
        self.assertTrue(math.isfinite(factor) and factor > 0.0, 'real-time factor %r' % factor)
        rate = float(self.diag.value(b, 'joint state rate [Hz]'))
        self.assertTrue(math.isfinite(rate) and rate > 0.0, 'joint state rate %r Hz' % rate)
        self.assertEqual(self.diag.value(b, 'paused'), 'False')

    def test_the_loop_profile(self):
        # the run loop's wall time by part, summed since the start (lock_step_profile reads the
        # differences): every part there and never decreasing; the loop's steps are the simulated
        # time that passed between two reports (nothing else steps it meanwhile), to 50 ms (the
        # diagnostics thread reads the two a moment apart and may be preempted between them; a
        # miscount would show as the whole window, > 0.5 s); and the parts cannot add up to more
        # wall time than passed (0.5 s: the reports' transport)
        parts = ('physics', 'publish state', 'render', 'publish cloud', 'publish ground truth', 'publish markers',
                 'wait state', 'wait cloud', 'wait ground truth', 'wait disturbance', 'pacing')
        a = self.diag.first(SIMULATION, lambda s: True, after=time.monotonic())
        self.assertIsNotNone(a)
        ta = float(self.diag.value(a, 'simulated time [s]'))
        b = self.diag.first(SIMULATION, lambda s: float(self.diag.value(s, 'simulated time [s]')) > ta + 0.5,
                            after=time.monotonic())
        self.assertIsNotNone(b, 'simulated time stands still at %.3f s' % ta)
        arrivals = {id(s): t for t, s in list(self.diag.reports[SIMULATION])}
        wall = arrivals[id(b)] - arrivals[id(a)]

        def profile(s, part, what='[s]'):
            return float(self.diag.value(s, 'profile %s %s' % (part, what)))
        spent = 0.0
        for part in parts:
            for what in ('[s]', 'count'):
                self.assertGreaterEqual(profile(b, part, what), profile(a, part, what), part + ' ' + what)
            spent += profile(b, part) - profile(a, part)
        self.assertLessEqual(spent, wall + 0.5, 'the parts took %.2f s of %.2f s' % (spent, wall))
        self.assertGreater(profile(b, 'physics', 'count'), profile(a, 'physics', 'count'))
        self.assertGreater(profile(b, 'publish state', 'count'), profile(a, 'publish state', 'count'))
        simulated = float(self.diag.value(b, 'simulated time [s]')) - ta
        self.assertAlmostEqual(profile(b, 'simulated') - profile(a, 'simulated'), simulated, delta=0.05)


class Pr2SimRates(unittest.TestCase):
    """The timing tests' part (launch_scripts/timing_tests, pr2_sim_diagnostics_rate.test: ~timing
    true): the factor and the rate pr2_sim reports, against bounds a loaded machine may miss."""

    @classmethod
    def setUpClass(cls):
        cls.diag = DiagnosticsReader(WAIT)

    def test_simulation_rate(self):
        a = self.diag.first(SIMULATION, lambda s: True, after=time.monotonic())
        self.assertIsNotNone(a)
        time.sleep(1.0)
        b = self.diag.first(SIMULATION, lambda s: True, after=time.monotonic())
        self.assertIsNotNone(b)
        ta, tb = (float(self.diag.value(s, 'simulated time [s]')) for s in (a, b))
        self.assertGreater(tb, ta, 'simulated time stands still')
        factor = float(self.diag.value(b, 'real-time factor'))
        # ~real_time_factor 1: paced against the wall clock (never ahead of it; behind on a loaded machine)
        self.assertTrue(0.1 < factor < 1.5, 'real-time factor %.2f' % factor)
        self.assertGreater(float(self.diag.value(b, 'joint state rate [Hz]')), 10.0)


if __name__ == '__main__':
    rospy.init_node('test_pr2_sim_diagnostics')
    if rospy.get_param('~timing', False):
        rostest.rosrun('tbnpb_sim', 'pr2_sim_diagnostics_rate', Pr2SimRates)
    else:
        rostest.rosrun('tbnpb_sim', 'pr2_sim_diagnostics', Pr2SimDiagnostics)
