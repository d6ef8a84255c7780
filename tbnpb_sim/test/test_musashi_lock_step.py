#!/usr/bin/python3
"""The MusashiLarm's low level in lock step (musashi_lock_step.test): musashi_sim, the conversion
service and musashi_bridge with /tbnpb/lock_step true, simulated time as fast as it runs. The test
is the graph's node that takes the joint states.

1. A slow node holds simulated time: acknowledging each joint state 30 ms of wall time late, it
   never sees a state more than one state period (5 ms) after the last one it acknowledged (once
   its first acknowledgement has reached the simulator), and no state is skipped.
2. A trajectory is commanded step by step: the bridge acknowledges it on receipt, then sends one
   muscle command per ~command_rate period of the states' time, each stamped with the time of the
   muscle state it was sampled at (not the wall clock's), and the arm follows it.
3. A node that goes silent is given up after ~lock_step_timeout of wall time: simulated time goes
   on, and the simulator's diagnostics say so (WARN, lock-step time-outs counted).

Every wait is on the wall clock: simulated time stands while the test holds it.
"""
import os
import statistics
import sys
import threading
import time
import unittest

import rospy
import rostest
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus
from sensor_msgs.msg import JointState
from trajectory_msgs.msg import JointTrajectory, JointTrajectoryPoint

from tbnpb_lcm import muscle_command_t
from tbnpb_msgs.msg import LockStepAck

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from test_musashi_graph import JOINTS, TARGET_A, LcmUdpm  # noqa: E402 (the test's LCM transport)

WAIT = 20.0  # [s] wall
STATE_PERIOD = 0.005  # [s] musashi_sim's state_rate 200 Hz
COMMAND_PERIOD = 0.01  # [s] musashi_bridge's ~command_rate 100 Hz
EPS = 1e-6  # [s] stamps are whole microseconds


class Taker:
    """A node that takes the joint states in lock step: acknowledges each `delay` s of wall time
    after it arrived (in arrival order), while `acking`. Like the controller, it can send a
    trajectory at a joint state, stamped with its time, and pass it on in its acknowledgement: the
    simulator then stands until the bridge has it."""

    def __init__(self, name, delay):
        self.name, self.delay = name, delay
        self.pub = rospy.Publisher('/lock_step/ack', LockStepAck, queue_size=100, tcp_nodelay=True)
        deadline = time.monotonic() + WAIT
        while self.pub.get_num_connections() == 0 and time.monotonic() < deadline:
            time.sleep(0.05)  # (rospy drops what is published before the simulator is connected)
        self.lock = threading.Lock()
        self.acking = True
        self.acked = 0.0  # the last stamp acknowledged [s]
        self.to_send = None  # (publisher, JointTrajectory) to send at the next joint state
        self.seen = []  # (stamp [s], the last stamp acknowledged when it arrived, wall time)
        # (one at a time is all lock step lets through; before its first acknowledgement the
        # simulator runs free, and a longer queue would hold those states)
        self.sub = rospy.Subscriber('/musashi/joint_states', JointState, self.on_state, queue_size=1,
                                    tcp_nodelay=True)

    def on_state(self, msg):
        t = msg.header.stamp.to_sec()
        with self.lock:
            if not self.acking:
                return
            self.seen.append((t, self.acked, time.monotonic()))
        time.sleep(self.delay)
        with self.lock:
            if not self.acking:
                return
            self.acked = max(self.acked, t)
            send, self.to_send = self.to_send, None
        passed_on = []
        if send:
            send[1].header.stamp = msg.header.stamp
            send[0].publish(send[1])
            passed_on = ['command']
        self.pub.publish(LockStepAck(node=self.name, input='joint_states', stamp=msg.header.stamp,
                                     passed_on=passed_on))

    def send_at_next_state(self, publisher, trajectory):
        with self.lock:
            self.to_send = (publisher, trajectory)

    def holding(self, n=5):
        """The simulator waits for it: its last n states came one period after what it acknowledged."""
        with self.lock:
            last = self.seen[-n:]
        return len(last) == n and all(t - acked <= STATE_PERIOD + EPS for t, acked, _ in last)

    def stop(self):
        with self.lock:
            self.acking = False
        self.sub.unregister()


class LockStep(unittest.TestCase):

    @classmethod
    def setUpClass(cls):
        cls.lcm = LcmUdpm(rospy.get_param('~lcm_url'))
        cls.timeout = rospy.get_param('~lock_step_timeout')
        cls.acks = []
        cls.acks_lock = threading.Lock()
        rospy.Subscriber('/lock_step/ack', LockStepAck, cls.on_ack, queue_size=1000)
        cls.diag = []
        rospy.Subscriber('/diagnostics', DiagnosticArray,
                         lambda m: cls.diag.extend((time.monotonic(), s) for s in m.status
                                                   if s.name == 'musashi_sim: simulation'), queue_size=50)
        cls.command = rospy.Publisher('/musashi/command', JointTrajectory, queue_size=1, latch=True)
        rospy.wait_for_message('/musashi/joint_states', JointState, timeout=WAIT)
        deadline = time.monotonic() + WAIT
        while cls.command.get_num_connections() == 0 and time.monotonic() < deadline:
            time.sleep(0.05)

    @classmethod
    def on_ack(cls, msg):
        with cls.acks_lock:
            cls.acks.append(msg)

    def latest_state(self):
        return rospy.wait_for_message('/musashi/joint_states', JointState, timeout=WAIT)

    def test_1_a_slow_node_holds_simulated_time(self):
        taker = Taker('/test_slow_1', delay=0.03)
        try:
            deadline = time.monotonic() + WAIT
            while len(taker.seen) < 80 and time.monotonic() < deadline:
                time.sleep(0.05)
        finally:
            taker.stop()
        # until its first acknowledgement reaches the simulator, the simulator runs free (states
        # far ahead of it); from the first state one period after what it acknowledged, every one
        ahead = [t - acked > STATE_PERIOD + EPS for t, acked, _ in taker.seen]
        self.assertIn(False, ahead[:30], 'the simulator never waited for the slow node')
        seen = taker.seen[ahead.index(False):]
        self.assertGreaterEqual(len(seen), 30, 'too few joint states in %.0f s' % WAIT)
        for t, acked, _ in seen:
            self.assertLessEqual(t - acked, STATE_PERIOD + EPS,
                                 'a state at %.6f s, the last acknowledged %.6f s' % (t, acked))
        gaps = [b[0] - a[0] for a, b in zip(seen, seen[1:])]
        self.assertAlmostEqual(max(gaps), STATE_PERIOD, delta=EPS, msg='a state was skipped')
        self.assertAlmostEqual(min(gaps), STATE_PERIOD, delta=EPS)
        # the simulator waited for it: a state every 30 ms of wall time, not every few
        wall = [b[2] - a[2] for a, b in zip(seen, seen[1:])]
        self.assertGreater(statistics.median(wall), 0.025)

    def test_2_a_trajectory_is_commanded_step_by_step(self):
        taker = Taker('/test_taker_2', delay=0.0)
        heard = []
        listener = threading.Thread(target=lambda: heard.extend(self.lcm.listen('MUSASHI_MUSCLE_COMMAND', 12.0)))
        try:
            msg = JointTrajectory(joint_names=JOINTS)
            msg.points = [JointTrajectoryPoint(positions=TARGET_A, time_from_start=rospy.Duration(1.0))]
            with self.acks_lock:
                first = len(self.acks)
            listener.start()
            time.sleep(0.2)  # listening before the trajectory goes out
            # sent once the simulator waits for the taker (as for the controller, which is known
            # from the first joint state on): then the step stands until the bridge has it
            deadline = time.monotonic() + WAIT
            while not taker.holding() and time.monotonic() < deadline:
                time.sleep(0.01)
            self.assertTrue(taker.holding(), 'the simulator does not wait for the taker')
            taker.send_at_next_state(self.command, msg)
            deadline = time.monotonic() + WAIT
            while taker.to_send is not None and time.monotonic() < deadline:
                time.sleep(0.01)
            self.assertIsNone(taker.to_send, 'no joint state to send the trajectory at')
            t0 = msg.header.stamp.to_sec()
            reached = None
            while time.monotonic() < deadline:
                js = self.latest_state()
                if js.header.stamp.to_sec() > t0 + 2.0:
                    reached = [js.position[js.name.index(j)] for j in JOINTS]
                    break
            self.assertIsNotNone(reached, 'simulated time did not reach the end of the motion')
            with self.acks_lock:
                acks = self.acks[first:]
        finally:
            taker.stop()
            listener.join()
        bridge = [a for a in acks if a.node == '/musashi_bridge']
        received = [a for a in bridge if a.input == 'command']
        self.assertTrue(received, 'the bridge did not acknowledge the trajectory')
        self.assertAlmostEqual(received[0].stamp.to_sec(), t0, delta=EPS)
        # one command per command period of the states' time while the trajectory runs, each
        # passed on with its muscle state
        sampled = [a.stamp.to_sec() for a in bridge if a.input == 'muscle_state' and 'muscle_command' in a.passed_on]
        during = [t for t in sampled if t0 < t <= t0 + 1.0 + COMMAND_PERIOD]
        self.assertGreaterEqual(len(during), 99, 'commands at %s (t0 %.6f; all: %d, %s; bridge: %s)' % (
            during[:5], t0, len(sampled), sampled[:5], sorted({(a.input, tuple(a.passed_on)) for a in bridge})))
        self.assertLessEqual(len(during), 102)
        gaps = [b - a for a, b in zip(during, during[1:])]
        self.assertAlmostEqual(statistics.median(gaps), COMMAND_PERIOD, delta=EPS)
        self.assertTrue(all(t <= t0 + 1.0 + 2 * COMMAND_PERIOD for t in sampled),
                        'commands after the trajectory ended: %s' % [t for t in sampled if t > t0 + 1.02][:5])
        # on LCM, stamped with those states' times [us] (not the wall clock's)
        stamps = [muscle_command_t.decode(b).utime for b in heard]
        self.assertTrue(stamps, 'no muscle command heard on LCM')
        sampled_us = {round(t * 1e6) for t in sampled}
        self.assertTrue(all(u in sampled_us for u in stamps),
                        'LCM commands not at a sampled state: %s' % [u for u in stamps if u not in sampled_us][:5])
        for q, want in zip(reached, TARGET_A):
            self.assertAlmostEqual(q, want, delta=0.035)  # test_musashi_graph's tolerance (2 deg)

    def test_3_a_silent_node_is_given_up(self):
        taker = Taker('/test_silent_3', delay=0.0)
        deadline = time.monotonic() + WAIT
        while len(taker.seen) < 20 and time.monotonic() < deadline:
            time.sleep(0.05)
        self.assertGreaterEqual(len(taker.seen), 20)
        # silent from now on, but still subscribed: the simulator waits ~lock_step_timeout, then goes on
        with taker.lock:
            taker.acking = False
            silent_at = taker.acked
        went_silent = time.monotonic()
        resumed = None
        while time.monotonic() < went_silent + self.timeout + WAIT:
            js = self.latest_state()
            if js.header.stamp.to_sec() > silent_at + 0.5:
                resumed = time.monotonic() - went_silent
                break
        taker.sub.unregister()
        self.assertIsNotNone(resumed, 'simulated time did not go on without the silent node')
        self.assertGreater(resumed, 0.8 * self.timeout, 'it did not wait for the node first')
        # the simulator's diagnostics: a WARN naming the time-out, the count in the values
        deadline = time.monotonic() + WAIT
        while time.monotonic() < deadline:
            late = [(t, s) for t, s in self.diag if t > went_silent and s.level == DiagnosticStatus.WARN and
                    'did not acknowledge' in s.message]
            if late:
                values = {kv.key: kv.value for kv in late[0][1].values}
                self.assertEqual(values['lock step'], 'True')
                self.assertGreaterEqual(int(values['lock-step time-outs']), 1)
                return
            time.sleep(0.1)
        self.fail('no lock-step warning in the simulator\'s diagnostics')


if __name__ == '__main__':
    rospy.init_node('test_musashi_lock_step')
    rostest.rosrun('tbnpb_sim', 'musashi_lock_step', LockStep)
