#!/usr/bin/python3
"""musashi.rviz shows the MusashiLarm: the arm follows a command and rviz draws it, its muscles and the duster.

The graph (musashi_rviz.test): musashi_sim, musashi_muscle_conversion and musashi_bridge on wall
time. The test sends a JointTrajectory on /musashi/command, waits until /musashi/joint_states
is there, then runs rviz_screenshot with musashi.rviz under Xvfb and checks the PNG.
"""
import shutil
import unittest

import matplotlib
import numpy as np
import rospy
import rostest
from sensor_msgs.msg import JointState
from trajectory_msgs.msg import JointTrajectory, JointTrajectoryPoint

import rviz_shot  # test/rostest/rviz_shot.py
from rviz_shot import colour_mask

matplotlib.use('Agg')
import matplotlib.image  # noqa: E402 (after the backend)

WAIT = 20.0  # [s] for the graph's start-up (the bridge asks the conversion service first)
SCREENSHOT_TIMEOUT = 60.0  # [s] Xvfb + rviz start-up under load
SETTLE = 3.0  # [s] after the displays came up
BACKGROUND = np.array([48, 48, 48]) / 255.0  # musashi.rviz's Background Color
JOINTS = ['l_shoulder_p_joint', 'l_shoulder_r_joint', 'l_shoulder_y_joint', 'l_elbow_p_joint', 'l_elbow_y_joint']
POSTURE = [-0.7, 0.2, 0.1, -1.0, 0.2]  # [rad] the forearm forward and a little out: arm, stick and cloth in view


class MusashiRviz(unittest.TestCase):

    @classmethod
    def setUpClass(cls):
        rospy.init_node('test_musashi_rviz')

    def test_screenshot(self):
        cmd = rospy.Publisher('/musashi/command', JointTrajectory, queue_size=1, latch=True)
        rospy.wait_for_message('/musashi/joint_states', JointState, WAIT)
        t = JointTrajectory(joint_names=JOINTS)
        t.points = [JointTrajectoryPoint(positions=POSTURE, time_from_start=rospy.Duration(1.0))]
        cmd.publish(t)
        # the arm gets there: the bridge's measured angles within 2 deg of the command (the
        # settled arm is within 1 deg unloaded, < 0.1 deg more under the duster; 2 s of wall time
        # for the 1 s move and the settling)
        deadline = rospy.Time.now() + rospy.Duration(WAIT)
        err = float('inf')
        while rospy.Time.now() < deadline and err > np.radians(2.0):
            js = rospy.wait_for_message('/musashi/joint_states', JointState, WAIT)
            q = dict(zip(js.name, js.position))
            err = max(abs(q[j] - p) for j, p in zip(JOINTS, POSTURE))
        self.assertLess(err, np.radians(2.0), 'the arm did not reach the command: %.2f deg off' % np.degrees(err))

        r, png, errors, tmp = rviz_shot.screenshot(rospy.get_param('~config'), 'musashi', SETTLE, SCREENSHOT_TIMEOUT)
        self.assertEqual(r.returncode, 0, 'rviz_screenshot failed:\n%s%s' % (r.stdout, r.stderr))
        self.assertEqual(errors, [], 'rviz logged errors')
        img = matplotlib.image.imread(png)[..., :3]
        self.assertEqual(img.shape, (800, 1200, 3))
        view = img[80:760, 380:1180]  # the 3-D view, right of the Displays panel
        differ = np.abs(view - BACKGROUND).max(axis=-1) > 0.05
        self.assertGreater(differ.mean(), 0.10, 'the 3-D view is mostly background')
        # The robot model's light grey body (0.82, 0.82, 0.85, alpha 0.8 over the background):
        # ~1300 pixels seen; at least 300.
        grey = colour_mask(view, (0.6, 0.6, 0.6), (0.95, 0.95, 0.97))
        # The duster's cloth (1.0, 0.08, 0.35, shaded): ~1600 pixels seen; at least 300.
        pink = colour_mask(view, (0.45, 0.0, 0.12), (1.0, 0.25, 0.6)) & (view[..., 0] > 2.0 * view[..., 2])
        # The muscles, yellow to red with tension (~32 N at rest: (1, 0.8, 0)); nothing else in the
        # scene is that colour (the table's wood is 0.6, 0.45, 0.3). At least 100.
        muscle = colour_mask(view, (0.7, 0.35, 0.0), (1.0, 1.0, 0.2))
        for name, mask, least in (('robot grey', grey, 300), ('duster pink', pink, 300), ('muscle', muscle, 100)):
            self.assertGreater(int(mask.sum()), least, 'too few %s pixels in %s' % (name, png))
        shutil.rmtree(tmp)  # kept when an assertion failed: the PNG and rviz's log are what to look at


if __name__ == '__main__':
    rostest.rosrun('tbnpb_test', 'test_musashi_rviz', MusashiRviz)
