"""launch_scripts.robot_arm: what the robot collection decides without ROS (soft limits, move
times, wrapping, at rest, the working posture), against the URDF the stack ships."""
import math
import os
import sys
import unittest

import yaml

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, '..', 'src'))

from launch_scripts import grasps, robot_arm  # noqa: E402
from launch_scripts.robot_model import ARM_JOINTS, urdf_joints  # noqa: E402

ROOT = os.path.join(HERE, '..', '..')
with open(os.path.join(ROOT, 'tbnpb_description', 'urdf', 'pr2_arm.urdf')) as _f:
    JOINTS = urdf_joints(_f.read())
ARM = [JOINTS[j] for j in ARM_JOINTS]
with open(os.path.join(ROOT, 'launch_scripts', 'config', 'pr2_working_posture.yaml')) as _f:
    WORKING = robot_arm.working_posture(yaml.safe_load(_f))


class SoftLimits(unittest.TestCase):

    def test_the_urdf_carries_the_pr2_safety_limits(self):
        # pr2_description's safety controllers (the values the issue names)
        self.assertEqual(JOINTS['r_elbow_flex_joint'].soft_upper, -0.15)
        self.assertEqual(JOINTS['r_shoulder_lift_joint'].soft_lower, -0.3536)
        self.assertEqual(JOINTS['r_shoulder_pan_joint'].soft_upper, 0.5646)
        self.assertEqual(JOINTS['r_upper_arm_roll_joint'].soft_upper, 0.65)
        for j in ARM:
            self.assertGreater(j.velocity, 0, j.name)
            if not j.continuous:
                self.assertTrue(j.lower <= j.soft_lower < j.soft_upper <= j.upper, j.name)
        self.assertTrue(JOINTS['r_wrist_roll_joint'].continuous)

    def test_postures_beyond_them_are_named(self):
        q = [WORKING['arm'][j] for j in ARM_JOINTS]
        self.assertEqual(robot_arm.within_soft_limits(ARM, q), [])
        q[3] = -0.1  # elbow flex beyond -0.15
        q[4] = 40.0  # a continuous joint has none
        self.assertEqual(robot_arm.within_soft_limits(ARM, q), ['r_elbow_flex_joint'])

    def test_the_working_posture_is_within_them(self):
        q = [WORKING['arm'][j] for j in ARM_JOINTS]
        self.assertEqual(robot_arm.within_soft_limits(ARM, q), [])


class Moves(unittest.TestCase):

    def test_the_slowest_joint_and_the_tip_set_the_duration(self):
        start = [0.0] * 7
        goal = [0.0, 0.0, 0.0, -1.0, 0.0, 0.0, 0.0]
        # elbow flex: 3.3 rad/s in the URDF, at 0.3 of it 1 rad takes 1.01 s
        self.assertAlmostEqual(robot_arm.move_duration(ARM, start, goal, 0.3), 1.0 / (0.3 * 3.3))
        self.assertEqual(robot_arm.move_duration(ARM, start, start, 0.3, shortest=0.5), 0.5)
        # 0.5 m of tip travel at 0.25 m/s: 2 s, longer than the joints need
        self.assertAlmostEqual(robot_arm.move_duration(ARM, start, goal, 0.3, 0.5, 0.25), 2.0)
        with self.assertRaises(ValueError):
            robot_arm.move_duration(ARM, start, goal, 0.0)

    def test_continuous_joints_go_the_shortest_way(self):
        start = [0.0] * 7
        goal = list(start)
        goal[6] = 2 * math.pi + 0.1  # the wrist roll unwrapped: 0.1 rad away
        self.assertAlmostEqual(robot_arm.joint_errors(ARM, start, goal)[6], 0.1)
        self.assertAlmostEqual(robot_arm.wrap_to(2 * math.pi + 0.1, 0.0), 0.1)
        self.assertAlmostEqual(robot_arm.wrap_to(-3.0, 3.0), 2 * math.pi - 3.0)

    def test_the_workspace_box(self):
        self.assertTrue(robot_arm.in_box((0.8, 0.15, 1.6), (0.3, -0.7, 0.9), (1.3, 0.7, 2.0)))
        self.assertFalse(robot_arm.in_box((0.8, 0.15, 2.1), (0.3, -0.7, 0.9), (1.3, 0.7, 2.0)))


class AtRest(unittest.TestCase):

    def test_arm_then_tip(self):
        command = [0.0] * 7
        rest = robot_arm.RestTest(ARM, command, tolerance=0.02, rest_velocity=0.02, frames=3, spread=0.003,
                                  window=0.1)
        self.assertFalse(rest.joint_state(1.0, [0.05] + [0.0] * 6, [0.0] * 7))  # not there yet
        self.assertIsNone(rest.tip(1.0, (1, 0, 0)))  # a tip before rest does not count
        self.assertFalse(rest.joint_state(1.1, [0.0] * 7, [0.1] + [0.0] * 6))  # there, too fast
        self.assertTrue(rest.joint_state(1.2, [0.01] * 7, [0.0] * 7))
        self.assertIsNone(rest.tip(1.19, (1, 0, 0)))  # stamped before rest
        self.assertIsNone(rest.tip(1.25, (1.0, 0, 0)))
        self.assertIsNone(rest.tip(1.28, (1.01, 0, 0)))  # swinging: 1 cm
        self.assertIsNone(rest.tip(1.31, (1.0, 0, 0)))
        self.assertIsNone(rest.tip(1.34, (1.001, 0, 0)))  # the 1 cm frame is still in the window
        self.assertIsNone(rest.tip(1.37, (1.0, 0, 0)))
        self.assertIsNone(rest.tip(1.40, (1.0, 0, 0)))  # the window (1.30-1.40) reaches back to 1.28's frame
        steady = rest.tip(1.43, (1.0, 0, 0))  # 1.31 .. 1.43
        self.assertIsNotNone(steady)
        self.assertAlmostEqual(steady[0], 1.0002, places=5)  # (3 frames are fewer than the window holds)
        # moving again starts over
        self.assertFalse(rest.joint_state(1.5, [0.1] * 7, [0.0] * 7))
        self.assertIsNone(rest.tip(1.51, (1.0, 0, 0)))

    def test_a_swings_turning_point_is_not_rest(self):
        # the cloth as a 0.9 s pendulum with 2 cm of amplitude, seen at 30 Hz: a few frames about a
        # turning point lie within 3 mm, the default window of 0.6 s never does
        rest = robot_arm.RestTest(ARM, [0.0] * 7)
        rest.joint_state(0.0, [0.0] * 7, [0.0] * 7)
        for k in range(1, 90):
            t = k / 30.0
            self.assertIsNone(rest.tip(t, (0.02 * math.cos(2 * math.pi * t / 0.9), 0, 0)), t)
        few = robot_arm.RestTest(ARM, [0.0] * 7, frames=3, window=0.05)
        few.joint_state(0.0, [0.0] * 7, [0.0] * 7)
        found = [few.tip(k / 30.0, (0.02 * math.cos(2 * math.pi * (k / 30.0) / 0.9), 0, 0)) for k in range(1, 40)]
        self.assertTrue(any(f is not None for f in found), 'a short window takes a turning point for rest')

    def test_a_slow_camera_needs_its_frames_not_only_the_window(self):
        # at 3 Hz a 0.6 s window holds 2 or 3 frames: 5 frames (1.33 s) must lie within the spread
        rest = robot_arm.RestTest(ARM, [0.0] * 7, frames=5, window=0.6, spread=0.003)
        rest.joint_state(0.0, [0.0] * 7, [0.0] * 7)
        xs = [0.0, 0.02, 0.0, 0.0, 0.0, 0.0, 0.0]  # a swing in the second frame
        out = [rest.tip(k / 3.0, (x, 0, 0)) for k, x in enumerate(xs, start=1)]
        self.assertEqual([o is not None for o in out], [False] * 6 + [True])

    def test_bad_settings_are_refused(self):
        with self.assertRaises(ValueError):
            robot_arm.RestTest(ARM, [0.0] * 7, frames=1)
        with self.assertRaises(ValueError):
            robot_arm.RestTest(ARM, [0.0] * 7, spread=0.0)


class WorkingPosture(unittest.TestCase):

    def test_it_is_the_simulators_initial_posture(self):
        # one posture: the models' data were sampled around the simulator's start
        with open(os.path.join(ROOT, 'tbnpb_sim', 'config', 'pr2_sim.yaml')) as f:
            initial = yaml.safe_load(f)['initial_positions']
        self.assertEqual(dict(WORKING['arm'], **WORKING['fixed']), {k: float(v) for k, v in initial.items()})

    def test_the_torso_and_the_head_are_checked(self):
        ok = dict(WORKING['fixed'])
        self.assertEqual(robot_arm.fixed_joints_off(WORKING, ok), [])
        low = dict(ok, torso_lift_joint=0.1)
        wrong = robot_arm.fixed_joints_off(WORKING, low)
        self.assertEqual(len(wrong), 1)
        self.assertIn('torso_lift_joint is at 0.100, the models know 0.300', wrong[0])
        self.assertIn('head_tilt_joint is not in /joint_states',
                      robot_arm.fixed_joints_off(WORKING, {'torso_lift_joint': 0.3, 'head_pan_joint': -0.15})[0])

    def test_malformed_ones_are_refused(self):
        with self.assertRaisesRegex(ValueError, 'tolerance lacks head_pan_joint'):
            robot_arm.working_posture({'arm': {}, 'fixed': {'head_pan_joint': 0.0}})
        with self.assertRaisesRegex(ValueError, 'not a number'):
            robot_arm.working_posture({'arm': {'r_elbow_flex_joint': 'up'}})


class Prompt(unittest.TestCase):

    def test_a_grasp_in_words(self):
        self.assertEqual(grasps.describe('l300_phi30'), 'hold the duster 300 mm from its end, tilted 30 deg')
        self.assertIn('connected duster 700 mm', grasps.describe('l700_phi0', 'connected'))
        self.assertIn('free grasp grasp2', grasps.describe('grasp2'))


if __name__ == '__main__':
    unittest.main()
