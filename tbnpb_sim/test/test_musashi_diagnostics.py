#!/usr/bin/python3
"""The MusashiLarm's nodes on /diagnostics (musashi_diagnostics.test): each status under its node
name; musashi_sim counts the muscle commands it receives over LCM and drops undecodable ones by
reason, counts refused service calls and reports its simulated time; musashi_muscle_conversion
counts refused conversions by reason; musashi_geometric_sim counts refused calls and moves. The
rates and the real-time factor are bounded in the timing tests (MusashiRates,
musashi_diagnostics_rate.test)."""
import math
import socket
import struct
import time
import unittest
import urllib.parse

import rospy
import rostest
from std_srvs.srv import Trigger
from trajectory_msgs.msg import JointTrajectory, JointTrajectoryPoint

from tbnpb_common.diagnostics_reader import OK, WARN, DiagnosticsReader
from tbnpb_msgs.srv import JointToMuscle, MoveAndSettle, SetGraspState

WAIT = 15.0  # [s] wall per wait
SIM_COMMANDS, SIM = 'musashi_sim: muscle commands', 'musashi_sim: simulation'
CONVERSION = 'musashi_muscle_conversion: conversions'
GEOMETRIC = 'musashi_geometric_sim: simulator'
JOINTS = ['l_shoulder_p_joint', 'l_shoulder_r_joint', 'l_shoulder_y_joint', 'l_elbow_p_joint', 'l_elbow_y_joint']
POSTURE = [-0.6, 0.15, 0.0, -0.9, 0.0]  # musashi_sim's initial posture
LCM_SHORT_MAGIC = 0x4c433032  # "LC02": an LCM datagram holding a whole message


def lcm_datagram(url, channel, payload, seq=0):
    """Sends `payload` as one LCM message on `channel` (UDP multicast: the magic and a sequence
    number, big-endian, the channel's name and a NUL, then the message's bytes)."""
    u = urllib.parse.urlparse(url)
    ttl = int(urllib.parse.parse_qs(u.query).get('ttl', ['0'])[0])
    s = socket.socket(socket.AF_INET, socket.SOCK_DGRAM, socket.IPPROTO_UDP)
    try:
        s.setsockopt(socket.IPPROTO_IP, socket.IP_MULTICAST_TTL, ttl)
        s.setsockopt(socket.IPPROTO_IP, socket.IP_MULTICAST_LOOP, 1)
        s.sendto(struct.pack('>II', LCM_SHORT_MAGIC, seq) + channel.encode() + b'\0' + payload, (u.hostname, u.port))
    finally:
        s.close()


def command_and_count(diag, cmd):
    """Commands the arm to POSTURE; musashi_sim's report once it counted 10 more muscle commands
    (the bridge sends at ~command_rate, 100 Hz, along the trajectory, then again at 10 Hz), or None."""
    before = diag.count(SIM_COMMANDS, 'muscle commands received')
    start = time.monotonic()
    t = JointTrajectory(joint_names=JOINTS)
    t.points = [JointTrajectoryPoint(positions=POSTURE, time_from_start=rospy.Duration(0.5))]
    cmd.publish(t)
    return diag.first(SIM_COMMANDS, lambda s: int(diag.value(s, 'muscle commands received')) >= before + 10,
                      after=start)


class MusashiDiagnostics(unittest.TestCase):

    @classmethod
    def setUpClass(cls):
        cls.lcm_url = rospy.get_param('~lcm_url')
        cls.diag = DiagnosticsReader(WAIT)
        services = ('/musashi_sim/set_grasp_state', '/musashi_sim/step', '/musashi_muscle_conversion/joint_to_muscle',
                    '/musashi_geometric_sim/set_grasp_state', '/musashi_geometric_sim/move_and_settle')
        for s in services:
            rospy.wait_for_service(s, timeout=WAIT)
        cls.sim_grasp = rospy.ServiceProxy('/musashi_sim/set_grasp_state', SetGraspState)
        cls.sim_step = rospy.ServiceProxy('/musashi_sim/step', Trigger)
        cls.convert = rospy.ServiceProxy('/musashi_muscle_conversion/joint_to_muscle', JointToMuscle)
        cls.geo_grasp = rospy.ServiceProxy('/musashi_geometric_sim/set_grasp_state', SetGraspState)
        cls.geo_move = rospy.ServiceProxy('/musashi_geometric_sim/move_and_settle', MoveAndSettle)
        cls.cmd = rospy.Publisher('/musashi/command', JointTrajectory, queue_size=10)
        deadline = time.monotonic() + WAIT
        while cls.cmd.get_num_connections() == 0 and time.monotonic() < deadline:
            time.sleep(0.05)

    def test_statuses_under_the_node_names(self):
        for name, node in ((SIM_COMMANDS, '/musashi_sim'), (SIM, '/musashi_sim'),
                           (CONVERSION, '/musashi_muscle_conversion'), (GEOMETRIC, '/musashi_geometric_sim')):
            s = self.diag.first(name, lambda s: True)
            self.assertIsNotNone(s, 'no %r on /diagnostics' % name)
            self.assertEqual(s.hardware_id, node)

    # ---- musashi_sim ----

    def test_sim_counts_undecodable_muscle_commands(self):
        s = self.diag.expect_counted(self, SIM_COMMANDS, 'muscle commands refused: undecodable',
                                     lambda: lcm_datagram(self.lcm_url, 'MUSASHI_MUSCLE_COMMAND', b'\x00\x01garbage'),
                                     levels=(WARN,))
        self.assertIn('undecodable', self.diag.value(s, 'last refused muscle command'))

    def test_sim_counts_the_bridges_muscle_commands(self):
        s = command_and_count(self.diag, self.cmd)
        self.assertIsNotNone(s, 'musashi_sim did not count the bridge\'s muscle commands; the last: %s' %
                             self.diag.latest(SIM_COMMANDS))
        # reported, finite and positive; their bounds are the timing tests' (MusashiRates below)
        age = float(self.diag.value(s, 'age of the last muscle command [s]'))
        self.assertTrue(0.0 <= age < WAIT, 'age of the last muscle command %r s' % age)
        rate = float(self.diag.value(s, 'muscle command rate [Hz]'))
        self.assertTrue(math.isfinite(rate) and rate > 0.0, 'muscle command rate %r Hz' % rate)

    def test_sim_counts_refused_service_calls(self):
        def connected():
            self.assertFalse(self.sim_grasp(tool_type='connected', l_tool=0.5, phi_tool=0.5, psi_tool=0.0).success)

        def not_paused():
            self.assertFalse(self.sim_step().success)

        for service, action in (('set_grasp_state', connected), ('step', not_paused)):
            s = self.diag.expect_counted(self, SIM, 'service calls refused: ' + service, action, levels=(WARN,))
            self.assertIn(service, self.diag.value(s, 'last refused service call'))

    def test_sim_reports_its_time(self):
        # simulated time runs (a later report shows more of it, within the wait); the factor and
        # the muscle state rate are reported, finite and positive (their bounds: MusashiRates)
        a = self.diag.first(SIM, lambda s: True, after=time.monotonic())
        self.assertIsNotNone(a)
        ta = float(self.diag.value(a, 'simulated time [s]'))
        b = self.diag.first(SIM, lambda s: float(self.diag.value(s, 'simulated time [s]')) > ta,
                            after=time.monotonic())
        self.assertIsNotNone(b, 'simulated time stands still at %.3f s' % ta)
        factor = float(self.diag.value(b, 'real-time factor'))
        self.assertTrue(math.isfinite(factor) and factor > 0.0, 'real-time factor %r' % factor)
        rate = float(self.diag.value(b, 'muscle state rate [Hz]'))
        self.assertTrue(math.isfinite(rate) and rate > 0.0, 'muscle state rate %r Hz' % rate)

    # ---- musashi_muscle_conversion ----

    def test_conversion_counts_refusals_by_reason(self):
        for key, names, angles in (('NaN or Inf', JOINTS, [float('nan')] + POSTURE[1:]),
                                   ('unknown or repeated joint', ['l_knee_joint'], [0.0]),
                                   ('beyond the limits', JOINTS, [10.0] + POSTURE[1:]),
                                   ('sizes', JOINTS, POSTURE[:2])):
            s = self.diag.expect_counted(self, CONVERSION, 'conversions refused: ' + key,
                                         lambda: self.assertFalse(self.convert(joint_names=names,
                                                                               joint_angles=angles).success),
                                         levels=(WARN,))
            self.assertIn(key, self.diag.value(s, 'last refused conversion'))
        before = self.diag.count(CONVERSION, 'conversions received')
        start = time.monotonic()
        self.assertTrue(self.convert(joint_names=JOINTS, joint_angles=POSTURE).success)
        s = self.diag.first(CONVERSION, lambda s: int(self.diag.value(s, 'conversions received')) > before and
                            s.level == OK, after=start)
        self.assertIsNotNone(s, 'a good conversion was not counted, or the status not OK: %s' %
                             self.diag.latest(CONVERSION))

    # ---- musashi_geometric_sim ----

    def test_geometric_sim_counts_refusals_and_moves(self):
        s = self.diag.expect_counted(self, GEOMETRIC, 'service calls refused: set_grasp_state',
                                     lambda: self.assertFalse(self.geo_grasp(grasp_name='grasp1').success),
                                     levels=(WARN,))
        self.assertIn('free grasps', self.diag.value(s, 'last refused service call'))
        before = self.diag.count(GEOMETRIC, 'moves')
        start = time.monotonic()
        r = self.geo_move(joint_names=JOINTS, positions=POSTURE, move_time=1.0, settle_time=0.0)
        self.assertTrue(r.success, r.message)
        s = self.diag.first(GEOMETRIC, lambda s: int(self.diag.value(s, 'moves')) == before + 1, after=start)
        self.assertIsNotNone(s, 'the move was not counted')
        self.diag.expect_counted(self, GEOMETRIC, 'service calls refused: move_and_settle',
                                 lambda: self.assertFalse(self.geo_move(joint_names=JOINTS, positions=POSTURE[:2],
                                                                        move_time=1.0, settle_time=0.0).success),
                                 levels=(WARN,))


class MusashiRates(unittest.TestCase):
    """The timing tests' part (launch_scripts/timing_tests, musashi_diagnostics_rate.test: ~timing
    true): the rates and the factor musashi_sim reports, against bounds a loaded machine may miss."""

    @classmethod
    def setUpClass(cls):
        cls.diag = DiagnosticsReader(WAIT)
        cls.cmd = rospy.Publisher('/musashi/command', JointTrajectory, queue_size=10)
        deadline = time.monotonic() + WAIT
        while cls.cmd.get_num_connections() == 0 and time.monotonic() < deadline:
            time.sleep(0.05)

    def test_muscle_command_rate(self):
        s = command_and_count(self.diag, self.cmd)
        self.assertIsNotNone(s, 'musashi_sim did not count the bridge\'s muscle commands')
        self.assertLess(float(self.diag.value(s, 'age of the last muscle command [s]')), 1.0)
        self.assertGreater(float(self.diag.value(s, 'muscle command rate [Hz]')), 5.0)

    def test_simulation_rate(self):
        a = self.diag.first(SIM, lambda s: True, after=time.monotonic())
        time.sleep(1.0)
        b = self.diag.first(SIM, lambda s: True, after=time.monotonic())
        self.assertIsNotNone(a)
        self.assertIsNotNone(b)
        ta, tb = (float(self.diag.value(s, 'simulated time [s]')) for s in (a, b))
        self.assertGreater(tb, ta, 'simulated time stands still')
        factor = float(self.diag.value(b, 'real-time factor'))
        self.assertTrue(0.1 < factor < 1.5 and not math.isnan(factor), 'real-time factor %.2f' % factor)
        self.assertGreater(float(self.diag.value(b, 'muscle state rate [Hz]')), 10.0)


if __name__ == '__main__':
    rospy.init_node('test_musashi_diagnostics')
    if rospy.get_param('~timing', False):
        rostest.rosrun('tbnpb_sim', 'musashi_diagnostics_rate', MusashiRates)
    else:
        rostest.rosrun('tbnpb_sim', 'musashi_diagnostics', MusashiDiagnostics)
