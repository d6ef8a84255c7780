#!/usr/bin/python3
"""pr2_sim against a real master: tf, commands, grasp changes, pushes and bad input."""
import collections
import math
import threading
import unittest

import numpy as np
import rospy
import rostest
import tf2_ros
from geometry_msgs.msg import PointStamped, Vector3
from sensor_msgs.msg import JointState, PointCloud2
from std_srvs.srv import Trigger
from trajectory_msgs.msg import JointTrajectory, JointTrajectoryPoint

from tbnpb_msgs.msg import GraspState
from tbnpb_msgs.srv import ApplyDisturbance, SetGraspState

import urdf_chain  # tbnpb_sim/test/urdf_chain.py

TIMEOUT = 15.0  # [s]
INITIAL_GRASP = 'l500_phi30'  # pr2_sim.launch's l_tool and phi_tool, where reset puts the tool back
# The ground-truth tip read with the cloth at rest (it moved less than REST_MOTION in REST_WINDOW)
# agrees with the stick's geometry to 1e-7 m (measured); the bound is the rest criterion's order.
REST_WINDOW = 0.5  # [s]
REST_MOTION = 5e-4  # [m]
GEOMETRY_TOLERANCE = 1e-3  # [m]
ARM = ['r_shoulder_pan_joint', 'r_shoulder_lift_joint', 'r_upper_arm_roll_joint', 'r_elbow_flex_joint',
       'r_forearm_roll_joint', 'r_wrist_flex_joint', 'r_wrist_roll_joint']


class Pr2SimNode(unittest.TestCase):

    @classmethod
    def setUpClass(cls):
        cls.js = None
        cls.gt = None
        cls.tip = None
        cls.lock = threading.Lock()
        cls.tips = collections.deque(maxlen=200)  # (stamp [s], tip [m]) of the last 4 s at 50 Hz
        cls.js_recent = collections.deque(maxlen=500)  # the last 5 s of joint states at 100 Hz
        rospy.Subscriber('/joint_states', JointState, cls.on_joint_state)
        rospy.Subscriber('/tbnpb_sim/ground_truth/grasp_state', GraspState, lambda m: setattr(cls, 'gt', m))
        rospy.Subscriber('/tbnpb_sim/ground_truth/tool_tip', PointStamped, cls.on_tip)
        # a queue for a burst of commands (the simulator's subscriber keeps 10 too): none dropped
        cls.cmd = rospy.Publisher('/r_arm_controller/command', JointTrajectory, queue_size=10)
        for s in ('set_grasp_state', 'apply_disturbance', 'reset'):
            rospy.wait_for_service('/pr2_sim/' + s, timeout=TIMEOUT)
        cls.set_grasp = rospy.ServiceProxy('/pr2_sim/set_grasp_state', SetGraspState)
        cls.disturb = rospy.ServiceProxy('/pr2_sim/apply_disturbance', ApplyDisturbance)
        cls.reset = rospy.ServiceProxy('/pr2_sim/reset', Trigger)
        cls.tf = tf2_ros.Buffer()
        cls.tf_listener = tf2_ros.TransformListener(cls.tf)

    @classmethod
    def on_joint_state(cls, msg):
        cls.js = msg
        cls.js_recent.append(msg)

    @classmethod
    def on_tip(cls, msg):
        with cls.lock:
            cls.tip = msg
            cls.tips.append((msg.header.stamp.to_sec(), np.array([msg.point.x, msg.point.y, msg.point.z])))

    def setUp(self):
        # Each test starts from the simulator's start (unittest runs them in name order; each
        # must pass alone): the arm at the initial posture, at rest, the initial grasp.
        r = self.reset()
        self.assertTrue(r.success, r.message)
        after = rospy.Time.now()
        self.wait(lambda: self.js is not None and self.js.header.stamp > after and self.gt is not None and
                  self.gt.header.stamp > after, 'joint states and the ground truth after the reset')
        self.assertEqual(self.gt.label, INITIAL_GRASP)
        self.wait(lambda: max(abs(v) for v in self.js.velocity) < 0.01, 'the arm at rest after the reset')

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
        # tf has the gripper from the simulator's joint states: robot_state_publisher's transform at
        # a joint state's stamp is the URDF's chain at that state's positions (the torso's too), to
        # 1 mm (float rounding only; a wrong joint, axis or origin is centimetres off)
        urdf = rospy.get_param('/robot_description')
        # (to 1 us: tf2's Python side carries the stamp as a double)
        same = [m for m in list(self.js_recent) if abs((m.header.stamp - tr.header.stamp).to_sec()) < 1e-6]
        self.assertTrue(same, 'no joint state stamped as the gripper\'s transform (%.3f s)' % tr.header.stamp.to_sec())
        q = dict(zip(same[-1].name, same[-1].position))
        t = tr.transform.translation
        off = math.dist((t.x, t.y, t.z), urdf_chain.position(urdf, 'base_link', 'r_gripper_tool_frame', q))
        self.assertLess(off, 1e-3, 'tf and the URDF at the same joint state: %.1f mm apart' % (1e3 * off))
        # and where the target puts it: each of the 7 joints within 2 mrad of the target moves the
        # tool frame at most 2 mrad x 1.0 m (shoulder to tool frame: 0.1 + 0.4 + 0.321 + 0.18 m),
        # 14 mm for the seven; the torso as it is (the arm's command does not move it)
        q.update(zip(ARM, target))
        want = urdf_chain.position(urdf, 'base_link', 'r_gripper_tool_frame', q)
        off = math.dist((t.x, t.y, t.z), want)
        self.assertLess(off, 0.014, 'the gripper %.1f mm from where the target puts it (%s)' % (
            1e3 * off, np.round(want, 3)))
        cloud = rospy.wait_for_message('/kinect_head/depth_registered/points', PointCloud2, timeout=TIMEOUT)
        self.assertEqual((cloud.width, cloud.height), (320, 240))
        self.assertEqual(cloud.header.frame_id, 'head_mount_kinect_rgb_optical_frame')
        self.assertEqual([f.name for f in cloud.fields], ['x', 'y', 'z', 'rgb'])

    def test_2_bad_commands_are_ignored(self):
        self.wait(lambda: self.cmd.get_num_connections() > 0, 'the simulator to subscribe to the command')
        before = self.position('r_elbow_flex_joint')
        pan = self.position('r_shoulder_pan_joint')
        t = JointTrajectory(joint_names=['no_such_joint'])
        t.points = [JointTrajectoryPoint(positions=[1.0], time_from_start=rospy.Duration(0.5))]
        self.cmd.publish(t)
        t = JointTrajectory(joint_names=['r_elbow_flex_joint'])
        t.points = [JointTrajectoryPoint(positions=[float('nan')], time_from_start=rospy.Duration(0.5))]
        self.cmd.publish(t)
        # a good command after the bad ones, on the same topic: once it has been followed, the
        # simulator has taken in the bad ones before it (in order, none dropped: queues of 10)
        t = JointTrajectory(joint_names=['r_shoulder_pan_joint'])
        t.points = [JointTrajectoryPoint(positions=[pan - 0.2], time_from_start=rospy.Duration(0.5))]
        self.cmd.publish(t)
        self.wait(lambda: abs(self.position('r_shoulder_pan_joint') - (pan - 0.2)) < 2e-3 and
                  max(abs(v) for v in self.js.velocity) < 0.01, 'the pan joint at the good command, at rest')
        self.assertAlmostEqual(self.position('r_elbow_flex_joint'), before, delta=2e-3)
        # beyond the limit: clamped to it (elbow flex upper limit 0)
        self.send([-0.4, 0.2, -0.3, 0.5, 0.5, -0.6, 0.3], 0.5)
        self.wait(lambda: abs(self.position('r_elbow_flex_joint')) < 2e-3, 'the elbow at its limit 0')
        self.assertLessEqual(self.position('r_elbow_flex_joint'), 0.0)

    def test_3_grasp_changes_on_request(self):
        # with the arm at rest (setUp): a moving hand could slip the new grasp
        r = self.set_grasp(tool_type='', l_tool=0.3, phi_tool=math.radians(60), psi_tool=0.0)
        self.assertTrue(r.success, r.message)
        self.wait(lambda: self.gt is not None and self.gt.label == 'l300_phi60', 'the ground truth grasp l300_phi60')
        bad = self.set_grasp(tool_type='hose', l_tool=0.3, phi_tool=0.0, psi_tool=0.0)
        self.assertFalse(bad.success)
        self.assertIn('hose', bad.message)
        bad = self.set_grasp(tool_type='', l_tool=float('nan'), phi_tool=0.0, psi_tool=0.0)
        self.assertFalse(bad.success)
        # the ground truth published after the refused requests (not one from before them)
        after = rospy.Time.now()
        self.wait(lambda: self.gt.header.stamp > after, 'the ground-truth grasp after the refused requests')
        self.assertEqual(self.gt.label, 'l300_phi60', 'a refused request changed the grasp')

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

    def rest_tip(self):
        """The ground-truth tip once it moved less than REST_MOTION in REST_WINDOW (the cloth at rest)."""
        deadline = rospy.Time.now() + rospy.Duration(TIMEOUT)
        start = rospy.Time.now().to_sec()
        while rospy.Time.now() < deadline:
            with self.lock:
                recent = [(t, x) for t, x in self.tips if t > start]
            if recent and recent[-1][0] - recent[0][0] > REST_WINDOW:
                window = [x for t, x in recent if t >= recent[-1][0] - REST_WINDOW]
                if max(np.linalg.norm(x - window[-1]) for x in window) < REST_MOTION:
                    return window[-1]
            rospy.sleep(0.05)
        self.fail('the ground-truth tip did not come to rest within %.0f s' % TIMEOUT)

    def hand(self):
        """r_gripper_tool_frame (the grasp point) in base_link: origin and rotation matrix."""
        tr = self.tf.lookup_transform('base_link', 'r_gripper_tool_frame', rospy.Time(0),
                                      rospy.Duration(TIMEOUT)).transform
        x, y, z, w = tr.rotation.x, tr.rotation.y, tr.rotation.z, tr.rotation.w
        rot = np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
                        [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
                        [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]])
        return np.array([tr.translation.x, tr.translation.y, tr.translation.z]), rot

    def test_5_ground_truth_tip_moves_with_the_grasp(self):
        # The tip is the centre of the cloth hanging straight down from the stick's end; the end
        # is l_tool from the grasp point along the stick, R_y(phi_tool) x in the gripper frame.
        # With the arm still, each grasp puts the tip at hand + l d + the same hang below it.
        hangs = {}
        for l_tool, phi_deg in ((0.3, 0), (0.7, 0), (0.7, 60)):
            label = 'l%d_phi%d' % (round(1000 * l_tool), phi_deg)
            r = self.set_grasp(tool_type='normal', l_tool=l_tool, phi_tool=math.radians(phi_deg), psi_tool=0.0)
            self.assertTrue(r.success, r.message)
            after = rospy.Time.now()
            self.wait(lambda: self.gt.header.stamp > after and self.gt.label == label, 'the grasp ' + label)
            tip = self.rest_tip()
            self.assertEqual(self.tip.header.frame_id, 'base_link')
            self.assertEqual(self.gt.label, label, 'the grasp slipped while the cloth came to rest')
            origin, rot = self.hand()
            phi = math.radians(phi_deg)
            end = origin + l_tool * rot.dot([math.cos(phi), 0.0, -math.sin(phi)])
            hangs[label] = tip - end
        first = hangs['l300_phi0']
        # straight down, by as much for every grasp (half the cloth's length)
        self.assertLess(np.linalg.norm(first[:2]), GEOMETRY_TOLERANCE, 'the cloth does not hang straight down: %s'
                        % first)
        self.assertLess(first[2], -0.05, 'the tip is not below the stick end: %s' % first)
        for label, hang in hangs.items():
            self.assertLess(np.linalg.norm(hang - first), GEOMETRY_TOLERANCE,
                            '%s: the tip is %s from the stick end, %s at l300_phi0' % (label, hang, first))


if __name__ == '__main__':
    rospy.init_node('test_pr2_sim_node')
    rostest.rosrun('tbnpb_sim', 'pr2_sim_node', Pr2SimNode)
