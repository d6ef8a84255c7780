#!/usr/bin/python3
"""The demo writes its CSVs, plots and summary; the duster task moved the tip; the push slipped the grasp."""
import csv
import os
import time
import unittest

import rospy
import rostest

TIMEOUT = 80.0  # [s]: the graph records for 24 s; start-up under load takes a few more


class DemoOutputs(unittest.TestCase):

    def test_outputs(self):
        out = rospy.get_param('~results_dir')
        summary = os.path.join(out, 'summary.md')
        # The recorder writes the summary last, atomically; wait for one newer than this test.
        started = time.time()
        while not (os.path.exists(summary) and os.path.getmtime(summary) >= started):
            self.assertLess(time.time() - started, TIMEOUT, 'no new %s within %.0f s' % (summary, TIMEOUT))
            time.sleep(0.2)
        with open(os.path.join(out, 'tip.csv')) as f:
            rows = list(csv.DictReader(f))
        # ground truth at 50 Hz for 24 s, minus start-up
        self.assertGreater(len(rows), 600, 'only %d samples recorded' % len(rows))
        xs = [float(r['x']) for r in rows]
        zs = [float(r['z']) for r in rows]
        self.assertGreater(max(xs) - min(xs) + max(zs) - min(zs), 0.05, 'the arm did not move the tip')
        phi = [float(r['phi_tool']) for r in rows]
        early = [p for r, p in zip(rows, phi) if float(r['t']) < 9.0]
        late = [p for r, p in zip(rows, phi) if float(r['t']) > 16.0]
        self.assertTrue(early and late, 'the recording does not span the push')
        # the 8 N push at 12 s turns the stick in the gripper by more than 0.05 rad
        self.assertGreater(abs(late[-1] - early[0]), 0.05, 'the push did not slip the grasp')
        with open(summary) as f:
            text = f.read()
        self.assertIn('slipped', text)
        # perception ran on the camera and tracked the tip: the mean error is stated in mm;
        # bound 40 mm (measured about 10-13 mm with the arm moving, tbnpb_perception/README.md)
        self.assertIn('perception: ', text)
        self.assertNotIn('no tips', text)
        mean = float(text.split('mean ')[1].split(' mm')[0])
        self.assertLess(mean, 40.0, text)
        for png in ('tip.png', 'errors.png', 'pb.png'):
            self.assertGreater(os.path.getsize(os.path.join(out, png)), 1000, png)
        # the duster task reached targets through the controller (a target every ~3 s), and the
        # learning node estimated the tip and published its grasping state
        with open(os.path.join(out, 'control.csv')) as f:
            control = list(csv.DictReader(f))
        self.assertGreaterEqual(len(control), 3, 'only %d targets reached' % len(control))
        with open(os.path.join(out, 'estimation.csv')) as f:
            # at least 5 s of the 10 Hz estimates: the learning node starts last (it loads the model)
            self.assertGreater(len(list(csv.DictReader(f))), 50)
        with open(os.path.join(out, 'pb.csv')) as f:
            self.assertGreater(len(list(csv.DictReader(f))), 1)
        self.assertIn('| estimation |', text)


if __name__ == '__main__':
    rospy.init_node('test_demo_outputs')
    rostest.rosrun('tbnpb_test', 'demo_outputs', DemoOutputs)
