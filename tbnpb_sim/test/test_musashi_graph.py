#!/usr/bin/python3
"""The MusashiLarm's graph (musashi_graph.test): musashi_sim, musashi_muscle_conversion and
musashi_bridge on simulated time, the simulator respawned when it dies.

1. The conversion service refuses bad input (NaN, an unknown or repeated joint, an angle out of
   its limits, sizes that differ, no joint) with success false, a message and empty muscle fields.
2. A JointTrajectory on /musashi/command moves the arm along it (half way at half time, not in a
   jump) and /musashi/joint_states reaches it to ~tolerance; tf has the hand from the model.
3. Bad trajectories (an unknown joint, NaN, sizes, beyond a limit, times not increasing, no
   points) are dropped and counted by the bridge, and move nothing.
4. /musashi/muscle_states names the model's muscles in the service's order, tensions >= 0, and
   commanded_length is the service's lengths of the final posture, which the bridge keeps
   sending on LCM once the trajectory has ended (at ~10 Hz: MusashiGraphRates, the timing
   tests' musashi_graph_rate.test).
5. Malformed LCM is survived: garbage bytes and states with a wrong n, a NaN, an unknown joint or
   counts that lie are dropped and counted by the bridge; garbage bytes and commands naming an
   unknown muscle or with a NaN are dropped by the simulator; every node keeps running (same pid)
   and the arm still follows a new command.
6. A muscle command whose counts lie (the generated decode() throws or allocates tens of GB on
   them) does not take the simulator down.
7. The simulator paused: the bridge reports the state stale, and sees it resume. Killed (SIGKILL)
   and respawned: the bridge sees the state resume, sends the last command again (the new
   simulator goes back to the posture last commanded, with no new trajectory), and a new command
   moves the arm.

Every wait is on the wall clock (bounded by WAIT): simulated time stops with the simulator.
"""
import math
import os
import random
import signal
import socket
import struct
import threading
import time
import unittest
import urllib.parse
import xmlrpc.client

import numpy as np

import rosgraph
import rosnode
import rospy
import rostest
import tf2_ros
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus
from sensor_msgs.msg import JointState
from std_srvs.srv import SetBool
from trajectory_msgs.msg import JointTrajectory, JointTrajectoryPoint

from tbnpb_lcm import muscle_command_t, muscle_state_t
from tbnpb_msgs.msg import MuscleStates
from tbnpb_msgs.srv import JointToMuscle

import urdf_chain  # tbnpb_sim/test/urdf_chain.py

NAME = '/test_musashi_graph'
WAIT = 20.0  # [s] wall: start-up, a motion and its settling, the simulator's respawn
SERVICE = '/musashi_muscle_conversion/joint_to_muscle'
STATE_CHANNEL = 'MUSASHI_MUSCLE_STATE'
COMMAND_CHANNEL = 'MUSASHI_MUSCLE_COMMAND'
JOINTS = ['l_shoulder_p_joint', 'l_shoulder_r_joint', 'l_shoulder_y_joint', 'l_elbow_p_joint', 'l_elbow_y_joint']
ALL_JOINTS = JOINTS + ['l_wrist_r_joint', 'l_wrist_p_joint']
# within the limits, 0.2-0.4 rad from musashi_sim's initial posture (-0.6, 0.15, 0, -0.9, 0) and
# from each other, none outstretched
TARGET_A = [-0.9, 0.35, 0.3, -1.3, 0.4]
TARGET_B = [-0.4, 0.25, -0.25, -0.7, -0.3]
TARGET_C = [-0.7, 0.2, 0.15, -1.1, 0.2]
STATE_DIAG = 'musashi_bridge: muscle state'
COMMAND_DIAG = 'musashi_bridge: muscle command'


class LcmUdpm:
    """LCM's UDP multicast transport, as far as the test needs it. Debian 12 packages no Python
    binding of LCM (liblcm-dev is C and C++), so the test speaks LCM's short-message datagrams
    itself: magic "LC02" and a sequence number (big-endian uint32 each), the channel and a NUL,
    then the message's bytes (fingerprint first), as tbnpb_lcm's types encode() them."""

    MAGIC_SHORT = 0x4c433032

    def __init__(self, url):
        u = urllib.parse.urlparse(url)
        self.group = (u.hostname, u.port)
        ttl = int(urllib.parse.parse_qs(u.query).get('ttl', ['0'])[0])
        self.tx = socket.socket(socket.AF_INET, socket.SOCK_DGRAM, socket.IPPROTO_UDP)
        self.tx.setsockopt(socket.IPPROTO_IP, socket.IP_MULTICAST_TTL, ttl)
        self.tx.setsockopt(socket.IPPROTO_IP, socket.IP_MULTICAST_LOOP, 1)
        self.seq = 0

    def publish(self, channel, data):
        packet = struct.pack('>II', self.MAGIC_SHORT, self.seq) + channel.encode() + b'\0' + data
        self.seq += 1
        self.tx.sendto(packet, self.group)
        time.sleep(0.005)  # a burst of datagrams could overflow a receiver's socket buffer

    def listen(self, channel, duration, count=None):
        """The messages' bytes on `channel` over `duration` s of wall time (or until `count` arrived)."""
        rx = socket.socket(socket.AF_INET, socket.SOCK_DGRAM, socket.IPPROTO_UDP)
        rx.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)  # beside the nodes' LCM sockets
        if hasattr(socket, 'SO_REUSEPORT'):
            rx.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEPORT, 1)
        rx.bind(('', self.group[1]))
        rx.setsockopt(socket.IPPROTO_IP, socket.IP_ADD_MEMBERSHIP,
                      struct.pack('4s4s', socket.inet_aton(self.group[0]), socket.inet_aton('0.0.0.0')))
        prefix = channel.encode() + b'\0'
        out = []
        deadline = time.monotonic() + duration
        try:
            while time.monotonic() < deadline and (count is None or len(out) < count):
                rx.settimeout(max(0.01, deadline - time.monotonic()))
                try:
                    packet = rx.recv(65536)
                except socket.timeout:
                    break
                if len(packet) > 8 and struct.unpack('>I', packet[:4])[0] == self.MAGIC_SHORT and \
                        packet[8:8 + len(prefix)] == prefix:
                    out.append(packet[8 + len(prefix):])
        finally:
            rx.close()
        return out


def lie_about_count(data, value):
    """An encoded message with the int32 count after fingerprint and utime (n) replaced."""
    return data[:16] + struct.pack('>i', value) + data[20:]


def pid_of(node):
    """The pid of a running node, None when it is not (registered and answering)."""
    try:
        api = rosnode.get_api_uri(rosgraph.Master(NAME), node, skip_cache=True)
        if not api:
            return None
        code, _, pid = xmlrpc.client.ServerProxy(api).getPid(NAME)
    except (OSError, xmlrpc.client.Error, rosnode.ROSNodeIOException):
        return None
    return pid if code == 1 else None


class GraphFixture(unittest.TestCase):
    """What the cases share: the subscriptions, the LCM transport, the helpers (no test)."""

    @classmethod
    def setUpClass(cls):
        cls.lock = threading.RLock()  # helpers that take it are called with it held
        cls.js = None
        cls.js_count = 0
        cls.js_log = []  # (stamp [s], commanded joints' angles) of every joint state
        cls.js_recent = []  # the last joint states, whole
        cls.ms = None
        cls.diag = {}  # the bridge's statuses by name
        rospy.Subscriber('/musashi/joint_states', JointState, cls.on_joint_state, queue_size=50)
        rospy.Subscriber('/musashi/muscle_states', MuscleStates, cls.on_muscle_state, queue_size=1)
        rospy.Subscriber('/diagnostics', DiagnosticArray, cls.on_diagnostics, queue_size=10)
        cls.cmd = rospy.Publisher('/musashi/command', JointTrajectory, queue_size=1)
        cls.lcm = LcmUdpm(rospy.get_param('~lcm_url'))
        cls.tolerance = rospy.get_param('~tolerance')
        cls.muscles = rospy.get_param('~muscles')
        rospy.wait_for_service(SERVICE, WAIT)
        cls.convert = rospy.ServiceProxy(SERVICE, JointToMuscle, persistent=False)

    @classmethod
    def on_joint_state(cls, m):
        with cls.lock:
            cls.js = m
            cls.js_count += 1
            cls.js_recent.append(m)
            del cls.js_recent[:-1000]
            if set(JOINTS) <= set(m.name):
                cls.js_log.append((m.header.stamp.to_sec(), [m.position[m.name.index(n)] for n in JOINTS]))
                del cls.js_log[:-5000]

    @classmethod
    def on_muscle_state(cls, m):
        with cls.lock:
            cls.ms = m

    @classmethod
    def on_diagnostics(cls, m):
        with cls.lock:
            for s in m.status:
                if s.name.startswith('musashi_bridge'):
                    cls.diag[s.name] = s

    # ---- helpers ----

    def wait_for(self, pred, what, timeout=WAIT):
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline and not rospy.is_shutdown():
            with self.lock:
                if pred():
                    return
            time.sleep(0.05)
        self.fail('timed out after %.0f s waiting for %s' % (timeout, what))

    def posture(self):
        """The commanded joints' measured angles (lock held)."""
        return [self.js.position[self.js.name.index(n)] for n in JOINTS]

    def errors_deg(self, target):
        with self.lock:
            return ['%s %+.2f' % (n, math.degrees(q - t)) for n, q, t in zip(JOINTS, self.posture(), target)]

    def diag_value(self, status, key):
        for v in self.diag[status].values:
            if v.key == key:
                return v.value
        self.fail('no %r in the bridge diagnostics %r' % (key, status))

    def diag_count(self, status, key):
        with self.lock:
            return int(self.diag_value(status, key)) if status in self.diag else 0

    def send(self, target, duration):
        self.wait_for(lambda: self.cmd.get_num_connections() > 0, 'the bridge to subscribe to /musashi/command')
        t = JointTrajectory(joint_names=JOINTS)
        t.points = [JointTrajectoryPoint(positions=target, time_from_start=rospy.Duration(duration))]
        self.cmd.publish(t)

    def at(self, target):
        return self.js is not None and all(abs(q - t) < self.tolerance for q, t in zip(self.posture(), target))

    def move_to(self, target, duration=1.5, what='the arm at the target'):
        self.send(target, duration)
        try:
            self.wait_for(lambda: self.at(target), what)
        except AssertionError as e:
            raise AssertionError('%s (errors [deg]: %s)' % (e, ', '.join(self.errors_deg(target))))

    def wait_ready(self):
        self.wait_for(lambda: self.js is not None and self.ms is not None, 'joint and muscle states from the bridge')
        self.wait_for(lambda: STATE_DIAG in self.diag and COMMAND_DIAG in self.diag, 'the bridge diagnostics')

    def convert_ok(self, angles):
        res = self.convert(joint_names=JOINTS, joint_angles=angles)
        self.assertTrue(res.success, 'the conversion refused %s: %s' % (angles, res.message))
        return res


class MusashiGraph(GraphFixture):

    # ---- cases ----

    def test_1_conversion_refuses_bad_input(self):
        res = self.convert_ok(TARGET_A)
        self.assertEqual(len(res.muscle_names), self.muscles, res.muscle_names)
        self.assertEqual(len(res.muscle_lengths), self.muscles)
        self.assertTrue(all(0 < v < 1 for v in res.muscle_lengths), 'lengths [m] %s' % list(res.muscle_lengths))
        nan = float('nan')
        bad = {
            'NaN': (JOINTS, [nan] + TARGET_A[1:]),
            'Inf': (JOINTS, TARGET_A[:3] + [float('inf')] + TARGET_A[4:]),
            'unknown joint': (JOINTS[:4] + ['no_such_joint'], TARGET_A),
            'repeated joint': (JOINTS[:4] + [JOINTS[0]], TARGET_A),
            'beyond the upper limit': (['l_elbow_p_joint'], [0.5]),  # the elbow's range is [-2.3, 0]
            'beyond the lower limit': (['l_shoulder_p_joint'], [-2.5]),  # [-2.0, 0.8]
            'sizes': (JOINTS, TARGET_A[:4]),
            'no joint': ([], []),
        }
        for what, (names, angles) in bad.items():
            res = self.convert(joint_names=names, joint_angles=angles)
            self.assertFalse(res.success, '%s was accepted' % what)
            self.assertTrue(res.message, 'no message for %s' % what)
            self.assertEqual((len(res.muscle_names), len(res.muscle_lengths)), (0, 0),
                             'muscle fields not empty for %s' % what)
        self.assertIsNotNone(pid_of('/musashi_muscle_conversion'), 'the conversion node died on bad input')
        self.convert_ok(TARGET_B)

    def test_2_follows_a_trajectory(self):
        self.wait_ready()
        with self.lock:
            start = self.posture()
        duration = 2.0
        t0 = rospy.get_rostime().to_sec()  # the bridge starts the trajectory on receipt (header stamp 0)
        self.move_to(TARGET_A, duration)
        # half way at half time: the bridge interpolates (a jump would be done in ~0.3 s, the
        # motors' speed limit); measured at the joint that moves most
        j = max(range(len(JOINTS)), key=lambda k: abs(TARGET_A[k] - start[k]))
        with self.lock:
            mid = [q for t, q in self.js_log if t >= t0 + duration / 2]
        self.assertTrue(mid, 'no joint state after half the trajectory')
        fraction = (mid[0][j] - start[j]) / (TARGET_A[j] - start[j])
        self.assertTrue(0.25 < fraction < 0.75, '%s was %.0f%% of the way at half time' % (JOINTS[j], 100 * fraction))
        with self.lock:
            self.assertEqual(sorted(self.js.name), sorted(ALL_JOINTS), 'joint_states names every joint')
        # tf has the hand from the model: robot_state_publisher's transform at a joint state's
        # stamp is the URDF's chain at that joint state's angles (all seven, the wrist's too), to
        # 1 mm (float rounding only; a wrong joint, axis or origin is centimetres off: the
        # smallest link, the wrist's, is 45 mm)
        buf = tf2_ros.Buffer()
        tf2_ros.TransformListener(buf)
        tr = buf.lookup_transform('base_link', 'l_hand_tool_frame', rospy.Time(0), rospy.Duration(WAIT))
        with self.lock:
            # (to 1 us: tf2's Python side carries the stamp as a double)
            same = [m for m in self.js_recent if abs((m.header.stamp - tr.header.stamp).to_sec()) < 1e-6]
        self.assertTrue(same, 'no joint state stamped as the hand\'s transform (%.3f s)' % tr.header.stamp.to_sec())
        expected = urdf_chain.position(rospy.get_param('/robot_description'), 'base_link', 'l_hand_tool_frame',
                                       dict(zip(same[-1].name, same[-1].position)))
        t = tr.transform.translation
        off = math.dist((t.x, t.y, t.z), expected)
        self.assertLess(off, 0.001, 'tf puts the hand at (%.3f, %.3f, %.3f) m, the URDF at %s: %.1f mm off' % (
            t.x, t.y, t.z, np.round(expected, 3), 1e3 * off))
        # and where TARGET_A puts it: the URDF has the tool frame at y 0.435 m there (the wrist
        # straight); each commanded joint within ~tolerance moves it at most 0.035 rad x 0.61 m
        # (shoulder to tool frame), 0.11 m for the five, the springy wrist's few degrees x 0.07 m
        # less than 0.01 m: above 0.3 m (a mirrored arm or a flipped joint would put it near or
        # right of base_link's 0)
        self.assertGreater(t.y, 0.3, 'the left hand at y %.3f m (0.435 m at TARGET_A by the URDF)' % t.y)

    def test_3_bad_trajectories_dropped(self):
        self.wait_ready()
        self.move_to(TARGET_C)
        dropped = self.diag_count(COMMAND_DIAG, 'trajectories dropped')
        point = JointTrajectoryPoint
        second = rospy.Duration(1.0)
        bad = {
            'unknown joint': (JOINTS[:4] + ['no_such_joint'], [point(positions=TARGET_A, time_from_start=second)]),
            'NaN': (JOINTS, [point(positions=[float('nan')] + TARGET_A[1:], time_from_start=second)]),
            'sizes': (JOINTS, [point(positions=TARGET_A[:4], time_from_start=second)]),
            'beyond a limit': (['l_elbow_p_joint'], [point(positions=[0.4], time_from_start=second)]),
            'times not increasing': (JOINTS, [point(positions=TARGET_A, time_from_start=second),
                                              point(positions=TARGET_B, time_from_start=second)]),
            'no points': (JOINTS, []),
        }
        self.wait_for(lambda: self.cmd.get_num_connections() > 0, 'the bridge to subscribe to /musashi/command')
        for names, points in bad.values():
            self.cmd.publish(JointTrajectory(joint_names=names, points=points))
            time.sleep(0.1)  # the publisher's queue holds one
        self.wait_for(lambda: int(self.diag_value(COMMAND_DIAG, 'trajectories dropped')) >= dropped + len(bad),
                      'the bridge to count %d dropped trajectories' % len(bad))
        time.sleep(1.0)
        with self.lock:
            self.assertTrue(self.at(TARGET_C), 'a dropped trajectory moved the arm: %s' % self.errors_deg(TARGET_C))
            self.assertTrue(self.diag_value(COMMAND_DIAG, 'last trajectory drop'), 'no reason for the last drop')
        # the arm was free to move: a good trajectory after the bad ones moves it within the wait
        self.move_to(TARGET_A, what='the arm to follow a good trajectory after the dropped ones')

    def test_4_muscle_states(self):
        self.wait_ready()
        self.move_to(TARGET_B)
        expected = self.convert_ok(TARGET_B)

        def final(ms):  # commanded_length: the final posture's lengths once the trajectory has ended
            return ms is not None and len(ms.commanded_length) == len(expected.muscle_lengths) and all(
                abs(c - e) < 1e-9 for c, e in zip(ms.commanded_length, expected.muscle_lengths))

        try:
            self.wait_for(lambda: final(self.ms), 'commanded_length to be the final posture\'s muscle lengths')
        except AssertionError as e:
            commanded = list(self.ms.commanded_length) if self.ms else None
            wanted = list(expected.muscle_lengths)
            raise AssertionError('%s (commanded %s, the service says %s)' % (e, commanded, wanted))
        with self.lock:
            ms = self.ms
        self.assertEqual(len(ms.name), self.muscles, ms.name)
        self.assertEqual(list(ms.name), list(expected.muscle_names), 'the muscles in the service order')
        for field in ('length', 'tension', 'commanded_length'):
            self.assertEqual(len(getattr(ms, field)), self.muscles, field)
        self.assertTrue(all(math.isfinite(f) and f >= 0 for f in ms.tension), 'tensions [N] %s' % list(ms.tension))
        self.assertTrue(all(0 < v < 1 for v in ms.length), 'lengths [m] %s' % list(ms.length))
        # the trajectory has ended: the final command sent again (at ~resend_rate, 10 Hz of wall
        # time: its rate is the timing tests', MusashiGraphRates), 3 of them within the wait
        got = self.lcm.listen(COMMAND_CHANNEL, WAIT, count=3)
        self.assertEqual(len(got), 3, '%d muscle commands re-sent in %.0f s' % (len(got), WAIT))
        for data in got:
            c = muscle_command_t.decode(data)
            self.assertEqual(list(c.names), list(expected.muscle_names))
            for v, e in zip(c.lengths, expected.muscle_lengths):
                self.assertAlmostEqual(v, e, delta=1e-9, msg='a re-sent command is not the final one')

    def test_5_malformed_lcm_is_survived(self):
        self.wait_ready()
        nodes = ['/musashi_sim', '/musashi_bridge', '/musashi_muscle_conversion']
        pids = {n: pid_of(n) for n in nodes}
        self.assertTrue(all(pids.values()), 'nodes not running before the test: %s' % pids)
        undecodable = self.diag_count(STATE_DIAG, 'dropped undecodable')
        invalid = self.diag_count(STATE_DIAG, 'dropped invalid')
        rng = random.Random(4)
        garbage = [bytes(rng.randrange(256) for _ in range(rng.randrange(1, 300))) for _ in range(10)]
        for g in garbage:
            self.lcm.publish(STATE_CHANNEL, g)
            self.lcm.publish(COMMAND_CHANNEL, g)
        names = list(self.convert_ok(TARGET_C).muscle_names)

        def state(n=self.muscles, joints=ALL_JOINTS, tension=20.0):
            s = muscle_state_t()
            s.utime = int(time.time() * 1e6)
            s.n = n
            s.lengths = [0.2] * n
            s.tensions = [tension] * n
            s.n_joints = len(joints)
            s.joint_names = joints
            s.joint_angles = [0.0] * len(joints)
            return s.encode()

        self.lcm.publish(STATE_CHANNEL, state(n=self.muscles - 1))  # the model has self.muscles
        self.lcm.publish(STATE_CHANNEL, state(tension=float('nan')))
        self.lcm.publish(STATE_CHANNEL, state(joints=ALL_JOINTS[:-1] + ['no_such_joint']))
        self.lcm.publish(STATE_CHANNEL, lie_about_count(state(), -1))
        self.lcm.publish(STATE_CHANNEL, lie_about_count(state(), 0x7fffffff))
        c = muscle_command_t()
        c.utime = int(time.time() * 1e6)
        c.n = 2
        c.names = ['no_such_muscle', names[0]]
        c.lengths = [0.2, 0.2]
        self.lcm.publish(COMMAND_CHANNEL, c.encode())
        c.n = len(names)
        c.names = names
        c.lengths = [0.2] * len(names)
        c.lengths[3] = float('nan')
        self.lcm.publish(COMMAND_CHANNEL, c.encode())
        # the bridge saw and counted every malformed state (so the bytes above did reach it)
        self.wait_for(lambda: int(self.diag_value(STATE_DIAG, 'dropped undecodable')) >= undecodable + 12 and int(
            self.diag_value(STATE_DIAG, 'dropped invalid')) >= invalid + 3, 'the bridge to count 15 malformed states')
        time.sleep(1.0)
        after = {n: pid_of(n) for n in nodes}
        self.assertEqual(after, pids, 'a node died or restarted on malformed LCM messages')
        # the simulator has taken in the malformed commands once it follows one sent after them
        # (one socket, in order): still the same processes then
        with self.lock:
            target = TARGET_A if self.at(TARGET_C) else TARGET_C  # a move, not a command it already holds
        self.move_to(target, what='the arm to follow a command after malformed LCM')
        after = {n: pid_of(n) for n in nodes}
        self.assertEqual(after, pids, 'a node died or restarted on malformed LCM messages')

    def test_6_lying_command_count_is_survived(self):
        self.wait_ready()
        pid = pid_of('/musashi_sim')
        self.assertIsNotNone(pid, 'musashi_sim not running')
        c = muscle_command_t()
        c.utime = int(time.time() * 1e6)
        c.n = 1
        c.names = ['biceps']
        c.lengths = [0.2]
        for lie in (-1, 0x7fffffff):
            self.lcm.publish(COMMAND_CHANNEL, lie_about_count(c.encode(), lie))
        time.sleep(2.0)
        why = ('musashi_sim died on a muscle_command_t whose n lies (-1 or 2^31 - 1): the generated decode() '
               'resizes its arrays before checking the bytes (tbnpb_sim::decodeMuscleCommand checks them first)')
        self.assertEqual(pid_of('/musashi_sim'), pid, why)
        # the simulator has taken in the lying commands once it follows one sent after them (one
        # socket, in order; a respawned simulator would follow it too, with another pid)
        with self.lock:
            target = TARGET_B if self.at(TARGET_A) else TARGET_A  # a move, not a command it already holds
        self.move_to(target, what='the arm to follow a command after a lying command')
        self.assertEqual(pid_of('/musashi_sim'), pid, why)

    def test_7_stale_and_restarted_simulator(self):
        self.wait_ready()
        self.move_to(TARGET_B)  # the last command: the restarted simulator must hear it again
        resumed = self.diag_count(STATE_DIAG, 'resumed after a gap')
        # paused, the simulator sends no state (and no /clock): stale, reported on the wall clock
        rospy.wait_for_service('/musashi_sim/pause', WAIT)
        pause = rospy.ServiceProxy('/musashi_sim/pause', SetBool)
        self.assertTrue(pause(True).success, 'pausing the simulator')
        try:
            self.wait_for(lambda: self.diag[STATE_DIAG].level == DiagnosticStatus.ERROR,
                          'the bridge to report the muscle state stale')
            # stale, not "none yet": states received, the last older than ~stale_after (0.5 s)
            with self.lock:
                received = int(self.diag_value(STATE_DIAG, 'received'))
                age = float(self.diag_value(STATE_DIAG, 'age [s]'))
            self.assertGreater(received, 0)
            self.assertGreater(age, rospy.get_param('/musashi_bridge/stale_after', 0.5))
        finally:
            self.assertTrue(pause(False).success, 'resuming the simulator')
        self.wait_for(lambda: self.diag[STATE_DIAG].level == DiagnosticStatus.OK and int(
            self.diag_value(STATE_DIAG, 'resumed after a gap')) > resumed, 'the bridge to see the state resume')
        # killed and respawned (the time it takes varies: the bridge's stale report may fall between two
        # diagnostics, its count of resumptions does not)
        pid = pid_of('/musashi_sim')
        self.assertIsNotNone(pid, 'musashi_sim not running')
        resumed = self.diag_count(STATE_DIAG, 'resumed after a gap')
        os.kill(pid, signal.SIGKILL)
        self.wait_for(lambda: pid_of('/musashi_sim') not in (None, pid), 'musashi_sim to be respawned', 2 * WAIT)
        with self.lock:
            count = self.js_count
        self.wait_for(lambda: self.js_count > count + 50, 'joint states to resume')
        self.wait_for(lambda: int(self.diag_value(STATE_DIAG, 'resumed after a gap')) > resumed,
                      'the bridge to see the state resume after the restart')
        # the new simulator starts at its initial posture; the bridge's re-sent command takes it back
        try:
            self.wait_for(lambda: self.at(TARGET_B), 'the restarted simulator at the last command (re-sent)')
        except AssertionError as e:
            raise AssertionError('%s (errors [deg]: %s)' % (e, ', '.join(self.errors_deg(TARGET_B))))
        self.move_to(TARGET_C, what='the arm to follow a new command after the restart')
        self.assertIsNotNone(pid_of('/musashi_bridge'), 'the bridge died')


class MusashiGraphRates(GraphFixture):
    """The timing tests' part (launch_scripts/timing_tests, musashi_graph_rate.test: ~timing true):
    the bridge re-sends the final command at ~resend_rate (10 Hz) of wall time once a trajectory
    has ended."""

    def test_resend_rate(self):
        self.wait_ready()
        self.move_to(TARGET_B)
        final = list(self.convert_ok(TARGET_B).muscle_lengths)
        # the trajectory over: the bridge's muscle state says it commands the final lengths
        self.wait_for(lambda: self.ms is not None and len(self.ms.commanded_length) == len(final) and all(
            abs(c - e) < 1e-9 for c, e in zip(self.ms.commanded_length, final)), 'the final command')
        got = self.lcm.listen(COMMAND_CHANNEL, 1.0)
        self.assertTrue(5 <= len(got) <= 20, '%d muscle commands in 1 s (10 Hz expected)' % len(got))


if __name__ == '__main__':
    rospy.init_node(NAME[1:])
    if rospy.get_param('~timing', False):
        rostest.rosrun('tbnpb_sim', 'musashi_graph_rate', MusashiGraphRates)
    else:
        rostest.rosrun('tbnpb_sim', 'musashi_graph', MusashiGraph)
