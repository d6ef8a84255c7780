"""launch_scripts.robot_model reads joint limits from the URDF the stack ships."""
import os
import sys
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, '..', 'src'))

from launch_scripts.robot_model import ARM_JOINTS, CONTINUOUS_RANGE, joint_limits  # noqa: E402

URDF = os.path.join(HERE, '..', '..', 'tbnpb_description', 'urdf', 'pr2_arm.urdf')


class RobotModel(unittest.TestCase):

    def test_pr2_limits(self):
        with open(URDF) as f:
            limits = joint_limits(f.read())
        # the PR2's right-arm limits (pr2_description)
        self.assertEqual(limits['r_shoulder_pan_joint'], (-2.2854, 0.7146))
        self.assertEqual(limits['r_shoulder_lift_joint'], (-0.5236, 1.3963))
        self.assertEqual(limits['r_upper_arm_roll_joint'], (-3.9, 0.8))
        self.assertEqual(limits['r_elbow_flex_joint'], (-2.3213, 0.0))
        self.assertEqual(limits['r_wrist_flex_joint'], (-2.18, 0.0))
        self.assertEqual(limits['r_forearm_roll_joint'], CONTINUOUS_RANGE)
        self.assertEqual(limits['r_wrist_roll_joint'], CONTINUOUS_RANGE)
        for name in ARM_JOINTS:
            self.assertLess(limits[name][0], limits[name][1], name)

    def test_musashi_limits(self):
        with open(os.path.join(HERE, '..', '..', 'tbnpb_description', 'urdf', 'musashi_larm.urdf')) as f:
            xml = f.read()
        joints = ['l_shoulder_p_joint', 'l_shoulder_r_joint', 'l_shoulder_y_joint', 'l_elbow_p_joint',
                  'l_elbow_y_joint']
        limits = joint_limits(xml, joints)
        self.assertEqual(limits['l_elbow_p_joint'], (-2.3, 0.0))
        self.assertEqual(len(limits), 7)  # the wrist too, though not in u
        with self.assertRaisesRegex(ValueError, 'lacks the arm joints r_shoulder_pan_joint'):
            joint_limits(xml)  # the PR2's joints by default

    def test_bad_descriptions_are_refused(self):
        with self.assertRaisesRegex(ValueError, 'not valid XML'):
            joint_limits('<robot')
        with self.assertRaisesRegex(ValueError, 'expected <robot>'):
            joint_limits('<model/>')
        with self.assertRaisesRegex(ValueError, 'lacks the arm joints'):
            joint_limits('<robot name="x"/>')
        with self.assertRaisesRegex(ValueError, 'has no <limit'):
            joint_limits('<robot name="x"><joint name="j" type="revolute"/></robot>')
