#!/usr/bin/python3
"""The demo graph writes its trajectory CSV, plot and summary, and the tool frame moved."""
import csv
import os
import time
import unittest

import rospy
import rostest

TIMEOUT = 40.0  # [s]: the graph records for 6 s; start-up under load takes a few more


class DemoOutputs(unittest.TestCase):

    def test_outputs(self):
        out = rospy.get_param('~results_dir')
        summary = os.path.join(out, 'summary.md')
        # The recorder writes the summary last, atomically; wait for one newer than this test.
        started = time.time()
        while not (os.path.exists(summary) and os.path.getmtime(summary) >= started):
            self.assertLess(time.time() - started, TIMEOUT, 'no new %s within %.0f s' % (summary, TIMEOUT))
            time.sleep(0.2)
        with open(os.path.join(out, 'trajectory.csv')) as f:
            rows = list(csv.DictReader(f))
        # 10 Hz for 6 s, minus start-up while tf fills
        self.assertGreater(len(rows), 30, 'only %d samples recorded' % len(rows))
        xs = [float(r['x']) for r in rows]
        zs = [float(r['z']) for r in rows]
        # the sweep moves every arm joint; the tool frame travels more than 5 cm
        self.assertGreater(max(xs) - min(xs) + max(zs) - min(zs), 0.05, 'tool frame did not move')
        # it stays within the arm's reach from the shoulder (1.001 m + torso)
        for r in rows:
            self.assertLess(abs(float(r['y']) + 0.188), 1.1, r)
        self.assertGreater(os.path.getsize(os.path.join(out, 'trajectory.png')), 1000)


if __name__ == '__main__':
    rospy.init_node('test_demo_outputs')
    rostest.rosrun('tbnpb_test', 'demo_outputs', DemoOutputs)
