#!/usr/bin/python3
"""With /use_sim_time and ~real_time_factor 0, simulated time runs faster than the wall clock;
~pause stops it and ~step advances it by ~step_duration."""
import time
import unittest

import rospy
import rostest
from rosgraph_msgs.msg import Clock
from std_srvs.srv import SetBool, Trigger
from visualization_msgs.msg import MarkerArray

TIMEOUT = 15.0  # [s] wall


class FastSim(unittest.TestCase):

    def setUp(self):
        self.clock = None
        rospy.Subscriber('/clock', Clock, lambda m: setattr(self, 'clock', m.clock.to_sec()))
        start = time.time()
        while self.clock is None:
            self.assertLess(time.time() - start, TIMEOUT, 'no /clock')
            time.sleep(0.05)

    def test_faster_than_real_time(self):
        t0, w0 = self.clock, time.time()
        time.sleep(2.0)
        rate = (self.clock - t0) / (time.time() - w0)
        # physics alone runs at ~90x real time on this machine (tbnpb_sim bench); the node's
        # publishing costs some of that: 5x is a floor with margin for a loaded CI machine
        self.assertGreater(rate, 5.0, 'simulated time ran at only %.1fx the wall clock' % rate)

    def test_pause_and_step(self):
        pause = rospy.ServiceProxy('/pr2_sim/pause', SetBool)
        step = rospy.ServiceProxy('/pr2_sim/step', Trigger)
        rospy.wait_for_service('/pr2_sim/pause', timeout=TIMEOUT)
        self.assertFalse(step().success, 'stepping while running should be refused')
        self.assertTrue(pause(True).success)
        time.sleep(0.3)
        t0 = self.clock
        time.sleep(0.5)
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
