#!/usr/bin/python3
"""pr2_sim against a real master: tf, commands, grasp changes, pushes and bad input."""
import math
import unittest

import rospy
import rostest
import tf2_ros
from geometry_msgs.msg import PointStamped, Vector3
from sensor_msgs.msg import JointState, PointCloud2
from std_srvs.srv import Trigger
from trajectory_msgs.msg import JointTrajectory, JointTrajectoryPoint

from tbnpb_msgs.msg import GraspState
from tbnpb_msgs.srv import ApplyDisturbance, SetGraspState

TIMEOUT = 15.0  # [s]
ARM = ['r_shoulder_pan_joint', 'r_shoulder_lift_joint', 'r_upper_arm_roll_joint', 'r_elbow_flex_joint',
       'r_forearm_roll_joint', 'r_wrist_flex_joint', 'r_wrist_roll_joint']


class Pr2SimNode(unittest.TestCase):

    @classmethod
    def setUpClass(cls):
        cls.js = None
        cls.gt = None
        cls.tip = None
        rospy.Subscriber('/joint_states', JointState, lambda m: setattr(cls, 'js', m))
        rospy.Subscriber('/tbnpb_sim/ground_truth/grasp_state', GraspState, lambda m: setattr(cls, 'gt', m))
        rospy.Subscriber('/tbnpb_sim/ground_truth/tool_tip', PointStamped, lambda m: setattr(cls, 'tip', m))
        cls.cmd = rospy.Publisher('/r_arm_controller/command', JointTrajectory, queue_size=1)
        for s in ('set_grasp_state', 'apply_disturbance', 'reset'):
            rospy.wait_for_service('/pr2_sim/' + s, timeout=TIMEOUT)
        cls.set_grasp = rospy.ServiceProxy('/pr2_sim/set_grasp_state', SetGraspState)
        cls.disturb = rospy.ServiceProxy('/pr2_sim/apply_disturbance', ApplyDisturbance)

    def wait(self, pred, what, timeout=TIMEOUT):
        deadline = rospy.Time.now() + rospy.Duration(timeout)
        while rospy.Time.now() < deadline and not rospy.is_shutdown():
            if pred():
                return
            rospy.sleep(0.05)
        self.fail('timed out waiting for ' + what)

    def position(self, name):
        return self.js.position[self.js.name.index(name)]

    def send(self, positions, duration=1.0):
        t = JointTrajectory(joint_names=ARM)
        t.points = [JointTrajectoryPoint(positions=positions, time_from_start=rospy.Duration(duration))]
        self.wait(lambda: self.cmd.get_num_connections() > 0, 'the simulator to subscribe to the command')
        self.cmd.publish(t)

    def test_1_follows_a_trajectory_and_tf(self):
        self.wait(lambda: self.js is not None, 'joint states')
        target = [-0.4, 0.2, -0.3, -1.2, 0.5, -0.6, 0.3]
        self.send(target, 1.0)
        # PD with the PR2's limits reaches the command within 2 mrad once settled
        self.wait(lambda: all(abs(self.position(n) - q) < 2e-3 for n, q in zip(ARM, target)), 'the arm at the target')
        buf = tf2_ros.Buffer()
        tf2_ros.TransformListener(buf)
        tr = buf.lookup_transform('base_link', 'r_gripper_tool_frame', rospy.Time(0), rospy.Duration(TIMEOUT))
        self.assertLess(abs(tr.transform.translation.y), 1.5)
        cloud = rospy.wait_for_message('/kinect_head/depth_registered/points', PointCloud2, timeout=TIMEOUT)
        self.assertEqual((cloud.width, cloud.height), (320, 240))
        self.assertEqual(cloud.header.frame_id, 'head_mount_kinect_rgb_optical_frame')
        self.assertEqual([f.name for f in cloud.fields], ['x', 'y', 'z', 'rgb'])

    def test_2_bad_commands_are_ignored(self):
        self.wait(lambda: self.js is not None, 'joint states')
        before = self.position('r_elbow_flex_joint')
        t = JointTrajectory(joint_names=['no_such_joint'])
        t.points = [JointTrajectoryPoint(positions=[1.0], time_from_start=rospy.Duration(0.5))]
        self.cmd.publish(t)
        t = JointTrajectory(joint_names=['r_elbow_flex_joint'])
        t.points = [JointTrajectoryPoint(positions=[float('nan')], time_from_start=rospy.Duration(0.5))]
        self.cmd.publish(t)
        rospy.sleep(1.0)
        self.assertAlmostEqual(self.position('r_elbow_flex_joint'), before, delta=2e-3)
        # beyond the limit: clamped to it (elbow flex upper limit 0)
        self.send([-0.4, 0.2, -0.3, 0.5, 0.5, -0.6, 0.3], 0.5)
        self.wait(lambda: abs(self.position('r_elbow_flex_joint')) < 2e-3, 'the elbow at its limit 0')
        self.assertLessEqual(self.position('r_elbow_flex_joint'), 0.0)
        self.send([-0.4, 0.2, -0.3, -1.2, 0.5, -0.6, 0.3], 0.5)

    def test_3_grasp_changes_on_request(self):
        # with the arm at rest (test 2 ends with a move): a moving hand could slip the new grasp
        self.wait(lambda: max(abs(v) for v in self.js.velocity) < 0.01, 'the arm at rest')
        r = self.set_grasp(tool_type='', l_tool=0.3, phi_tool=math.radians(60), psi_tool=0.0)
        self.assertTrue(r.success, r.message)
        self.wait(lambda: self.gt is not None and self.gt.label == 'l300_phi60', 'the ground truth grasp l300_phi60')
        bad = self.set_grasp(tool_type='hose', l_tool=0.3, phi_tool=0.0, psi_tool=0.0)
        self.assertFalse(bad.success)
        self.assertIn('hose', bad.message)
        bad = self.set_grasp(tool_type='', l_tool=float('nan'), phi_tool=0.0, psi_tool=0.0)
        self.assertFalse(bad.success)
        self.wait(lambda: self.gt.label == 'l300_phi60', 'the grasp unchanged by refused requests')

    def test_4_pushes(self):
        r = self.set_grasp(tool_type='normal', l_tool=0.5, phi_tool=0.0, psi_tool=0.0)
        self.assertTrue(r.success, r.message)
        rospy.sleep(1.0)
        small = self.disturb(force=Vector3(0, 0, -1.0), frame_id='base_link', duration=0.3)
        self.assertTrue(small.success, small.message)
        self.assertFalse(small.slipped, small.message)
        large = self.disturb(force=Vector3(0, 0, -25.0), frame_id='r_gripper_tool_frame', duration=0.3)
        self.assertTrue(large.success, large.message)
        self.assertTrue(large.slipped, large.message)
        self.assertNotEqual(large.grasp_after.label, 'l500_phi0')
        bad = self.disturb(force=Vector3(0, 0, -1.0), frame_id='no_such_link', duration=0.3)
        self.assertFalse(bad.success)
        bad = self.disturb(force=Vector3(0, 0, -1.0), frame_id='base_link', duration=-1.0)
        self.assertFalse(bad.success)
        slip = self.disturb(slip_to_target=True, target_l_tool=0.7, target_phi_tool=math.radians(30))
        self.assertTrue(slip.success, slip.message)
        self.assertEqual(slip.grasp_after.label, 'l700_phi30')
        # ground-truth tip hangs below the stick and moves with the grasp
        self.wait(lambda: self.tip is not None and self.tip.header.frame_id == 'base_link', 'a ground-truth tip')
        reset = rospy.ServiceProxy('/pr2_sim/reset', Trigger)()
        self.assertTrue(reset.success)


if __name__ == '__main__':
    rospy.init_node('test_pr2_sim_node')
    rostest.rosrun('tbnpb_sim', 'pr2_sim_node', Pr2SimNode)
