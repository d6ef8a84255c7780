#!/usr/bin/python3
"""With /use_sim_time and ~real_time_factor 0, simulated time runs faster than the wall clock;
~pause stops it and ~step advances it by ~step_duration; ~move_and_settle moves and settles the
tool synchronously, quietly or not, with the same physics."""
import time
import unittest

import math

import rospy
import rostest
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import JointState
from std_srvs.srv import SetBool, Trigger
from tbnpb_msgs.srv import MoveAndSettle
from visualization_msgs.msg import MarkerArray

TIMEOUT = 15.0  # [s] wall


class FastSim(unittest.TestCase):

    def setUp(self):
        # each test from a running simulator, whichever test ran before it
        rospy.wait_for_service('/pr2_sim/pause', timeout=TIMEOUT)
        self.assertTrue(rospy.ServiceProxy('/pr2_sim/pause', SetBool)(False).success)
        self.clock = None
        rospy.Subscriber('/clock', Clock, lambda m: setattr(self, 'clock', m.clock.to_sec()))
        start = time.time()
        while self.clock is None:
            self.assertLess(time.time() - start, TIMEOUT, 'no /clock')
            time.sleep(0.05)

    def test_faster_than_real_time(self):
        # The default tests (pr2_sim_fast.test): simulated time runs, a second of it within a
        # generous wall limit whatever the load. The timing tests (pr2_sim_fast_rate.test,
        # ~min_real_time_factor 5: physics alone runs at ~90x on this machine, tbnpb_sim bench,
        # publishing costs some of it): the factor over 2 s of wall time.
        floor = rospy.get_param('~min_real_time_factor', None)
        t0, w0 = self.clock, time.time()
        if floor is None:
            while self.clock < t0 + 1.0:
                self.assertLess(time.time() - w0, TIMEOUT, 'simulated time ran only %.3f s in %.0f s of wall time' % (
                    self.clock - t0, TIMEOUT))
                time.sleep(0.02)
            return
        time.sleep(2.0)
        rate = (self.clock - t0) / (time.time() - w0)
        self.assertGreater(rate, floor, 'simulated time ran at only %.1fx the wall clock' % rate)

    def test_move_and_settle(self):
        joints = ['r_shoulder_pan_joint', 'r_shoulder_lift_joint', 'r_upper_arm_roll_joint', 'r_elbow_flex_joint',
                  'r_forearm_roll_joint', 'r_wrist_flex_joint', 'r_wrist_roll_joint']
        target = [0.0, 0.3, 0.5, -0.6, -0.7, -1.5, 0.2]
        for s in ('pause', 'reset', 'move_and_settle'):
            rospy.wait_for_service('/pr2_sim/' + s, timeout=TIMEOUT)
        pause = rospy.ServiceProxy('/pr2_sim/pause', SetBool)
        reset = rospy.ServiceProxy('/pr2_sim/reset', Trigger)
        move = rospy.ServiceProxy('/pr2_sim/move_and_settle', MoveAndSettle)
        states = []
        rospy.Subscriber('/joint_states', JointState, states.append)
        self.assertTrue(pause(True).success)
        try:
            tips = {}
            for quiet in (False, True):
                self.assertTrue(reset().success)
                time.sleep(0.3)
                del states[:]
                res = move(joint_names=joints, positions=target, move_time=0.4, settle_time=1.2, quiet=quiet)
                self.assertTrue(res.success, res.message)
                time.sleep(0.5)  # the last messages of the call arrive
                # publishing does not touch the physics: from the same start, the same tip (to 1 um)
                tips[quiet] = (res.tip.point.x, res.tip.point.y, res.tip.point.z)
                # joint states at 100 Hz on the way (1.6 s: 160), or only the end when quiet. The
                # simulator outruns the transport here and roscpp keeps the newest 10 of a burst
                # (the publisher's queue), so how many of the 160 arrive varies: at least 10, and
                # they are stamped along the way, not all at the end.
                if quiet:
                    self.assertLessEqual(len(states), 1, 'a quiet call published %d joint states' % len(states))
                else:
                    self.assertGreaterEqual(len(states), 10)
                    stamps = sorted(m.header.stamp.to_sec() for m in states)
                    self.assertGreaterEqual(sum(t < stamps[-1] - 0.005 for t in stamps), 9, stamps)
                self.assertEqual(res.tip.header.frame_id, 'base_link')
                self.assertLess(res.residual_motion, 0.01)  # settled: under 1 cm in its last 0.1 s
            self.assertLess(math.dist(tips[False], tips[True]), 1e-6, tips)
            # bad requests are refused and move nothing
            for bad in (dict(positions=[float('nan')] + target[1:], move_time=0.4, settle_time=1.0),
                        dict(positions=target[:3], move_time=0.4, settle_time=1.0),
                        dict(positions=target, move_time=0.0, settle_time=1.0),
                        dict(positions=target, move_time=0.4, settle_time=40.0)):
                res = move(joint_names=joints, **bad)
                self.assertFalse(res.success, bad)
                self.assertTrue(res.message)
        finally:
            pause(False)

    def test_pause_and_step(self):
        pause = rospy.ServiceProxy('/pr2_sim/pause', SetBool)
        step = rospy.ServiceProxy('/pr2_sim/step', Trigger)
        rospy.wait_for_service('/pr2_sim/pause', timeout=TIMEOUT)
        self.assertFalse(step().success, 'stepping while running should be refused')
        self.assertTrue(pause(True).success)
        time.sleep(0.3)
        t0 = self.clock
        time.sleep(0.5)
        # (the simulator publishes nothing while paused: the step below is the positive control,
        # the clock after it exactly one step past t0 shows no time passed in the pause)
        self.assertEqual(self.clock, t0, 'time moved while paused')
        self.assertTrue(step().success)
        start = time.time()
        while self.clock < t0 + 0.099 and time.time() - start < TIMEOUT:
            time.sleep(0.02)
        time.sleep(0.3)
        self.assertAlmostEqual(self.clock - t0, 0.1, delta=0.0015)  # ~step_duration 0.1 s
        self.assertTrue(pause(False).success)

    def test_tool_markers(self):
        m = rospy.wait_for_message('/tbnpb_sim/tool_markers', MarkerArray, timeout=TIMEOUT)
        self.assertEqual(len(m.markers), 1 + 8)  # the stick and 8 cloth balls
        self.assertEqual(m.markers[0].header.frame_id, 'base_footprint')


if __name__ == '__main__':
    rospy.init_node('test_pr2_sim_fast')
    rostest.rosrun('tbnpb_sim', 'pr2_sim_fast', FastSim)
