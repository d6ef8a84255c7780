#!/usr/bin/python3
"""tf of r_gripper_tool_frame in base_link matches hand-computed forward kinematics."""
import math
import unittest

import rospy
import rostest
import tf2_ros
from sensor_msgs.msg import JointState

ARM = ['r_shoulder_pan_joint', 'r_shoulder_lift_joint', 'r_upper_arm_roll_joint', 'r_elbow_flex_joint',
       'r_forearm_roll_joint', 'r_wrist_flex_joint', 'r_wrist_roll_joint']
TIMEOUT = 10.0  # [s]
TOL = 1e-6  # [m]: tf carries the URDF's offsets exactly; only float rounding remains

# PR2 offsets: torso lift joint (-0.05, 0, 0.739675) from base_link; shoulder (0, -0.188, 0);
# upper arm 0.1, forearm 0.4, wrist 0.321, tool frame 0.18 along x.
REACH = 0.1 + 0.4 + 0.321 + 0.18


class RobotModelTf(unittest.TestCase):

    @classmethod
    def setUpClass(cls):
        cls.buf = tf2_ros.Buffer()
        cls.listener = tf2_ros.TransformListener(cls.buf)
        cls.pub = rospy.Publisher('joint_states', JointState, queue_size=10)

    def tool_at(self, arm, torso):
        """Publish a posture until tf reflects it; return the tool frame's position."""
        js = JointState(name=ARM + ['torso_lift_joint', 'head_pan_joint', 'head_tilt_joint'],
                        position=list(arm) + [torso, 0.0, 0.0])
        deadline = rospy.Time.now() + rospy.Duration(TIMEOUT)
        while rospy.Time.now() < deadline:
            js.header.stamp = rospy.Time.now()
            self.pub.publish(js)
            rospy.sleep(0.1)
            try:
                tr = self.buf.lookup_transform('base_link', 'r_gripper_tool_frame', rospy.Time(0))
            except tf2_ros.TransformException:
                continue
            if tr.header.stamp >= js.header.stamp:
                t = tr.transform.translation
                return (t.x, t.y, t.z)
        self.fail('no transform base_link -> r_gripper_tool_frame for the posture within %.0f s' % TIMEOUT)

    def check(self, got, want):
        for g, w, axis in zip(got, want, 'xyz'):
            self.assertAlmostEqual(g, w, delta=TOL, msg='%s: got %.6f, want %.6f' % (axis, g, w))

    def test_zero_posture(self):
        self.check(self.tool_at([0.0] * 7, 0.0), (-0.05 + REACH, -0.188, 0.739675))

    def test_torso_lift(self):
        self.check(self.tool_at([0.0] * 7, 0.2), (-0.05 + REACH, -0.188, 0.939675))

    def test_shoulder_pan(self):
        # pan -90 deg about z: the straight arm points along -y
        self.check(self.tool_at([-math.pi / 2, 0, 0, 0, 0, 0, 0], 0.0), (-0.05, -0.188 - REACH, 0.739675))

    def test_elbow_flex(self):
        # elbow -90 deg about y: the forearm points up from the elbow at x = -0.05 + 0.1 + 0.4
        self.check(self.tool_at([0, 0, 0, -math.pi / 2, 0, 0, 0], 0.0),
                   (0.45, -0.188, 0.739675 + 0.321 + 0.18))


if __name__ == '__main__':
    rospy.init_node('test_robot_model_tf')
    rostest.rosrun('tbnpb_test', 'robot_model_tf', RobotModelTf)
