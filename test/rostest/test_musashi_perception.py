#!/usr/bin/python3
"""Perception, the controller and the learning node on the simulated MusashiLarm (musashi_perception.test).

The graph is launch_scripts/launch/musashi_graph.launch on wall time: the musculoskeletal arm
(muscles over LCM), the tip perception on the Astra S cloud, the learning node reading
/musashi/command, the controller in the geometric mode (/tbnpb/controller) and, beside it, one in
the TBNPB mode (/tbnpb/controller_tbnpb) with tbnpb_control's test model of the MusashiLarm.

Bounds, from what was measured here (7 grasps x 3 postures, each the mean of ~10 frames):
- perception, /tool_tip/measured against /tbnpb_sim/ground_truth/tool_tip: 4-13 mm in 19 of the 21
  cases (median 7-8 mm), 24-27 mm in two (l500_phi60_psi30 at the lifted and the other posture:
  the cloth hangs low and near, its lowest part below the image's bottom edge, so the centroid
  of what is seen sits above the true one). Each case below PERCEPTION_BOUND (45 mm: the camera
  looks at the duster task's height, tbnpb_description/urdf/musashi_larm.urdf; at the working posture
  itself l500_phi60_psi30 hangs mostly out of view, 87 mm, and is not a case), the median below
  PERCEPTION_MEDIAN_BOUND (15 mm). At the duster task's corners 4-5 mm. The PR2's perception
  alone: a few mm to ~2 cm.
- the geometric baseline (a rigid stick at phi 30 deg on the URDF, the wrist straight) against the
  simulated tip: 70-125 mm, mostly down: the flexible hand sags ~5 deg under the stick, the
  springy wrist ~4 deg; below GEOMETRIC_BOUND (200 mm). A wrong tool frame or a flipped phi would
  put it ~0.5 m off.
"""
import math
import statistics
import time
import unittest

import actionlib
import rospy
import rostest
import yaml
from geometry_msgs.msg import PointStamped
from sensor_msgs.msg import JointState
from trajectory_msgs.msg import JointTrajectory, JointTrajectoryPoint

from launch_scripts import duster_motion, timeseries
from tbnpb_common.goal_client import GoalClient
from tbnpb_msgs.grasp_label import grasp_label
from tbnpb_msgs.msg import GraspingState, ReachToolTipAction, ReachToolTipGoal, ReachToolTipResult
from tbnpb_msgs.srv import EstimateToolTip, GetModelInfo, MoveAndSettle, SetGraspState

WAIT = 30.0  # [s] for the graph's start-up and every single wait below
JOINTS = ['l_shoulder_p_joint', 'l_shoulder_r_joint', 'l_shoulder_y_joint', 'l_elbow_p_joint', 'l_elbow_y_joint']
WORKING = [-0.6, 0.15, 0.0, -0.9, 0.0]  # tbnpb_sim/config/musashi_sim.yaml
# The working posture with the upper arm lifted 0.1 rad, the arm stretched further out (the tip
# at (1.0, 0.25, -0.15) m with the tool at phi 30) and the profile's other posture
# (launch_scripts/config/profiles/musashi.yaml): the tip in view for every grasp below.
POSTURES = {'lifted': [-0.7, 0.15, 0.0, -0.9, 0.0], 'forward': [-0.84, 0.15, -0.22, -0.93, 0.05],
            'other': [-0.5, 0.5, -0.4, -1.4, 0.5]}
GRASPS = [dict(grasp_name=g) for g in ('grasp1', 'grasp2', 'grasp3', 'grasp4')] + [
    dict(l_tool=0.5, phi_tool=math.radians(30), psi_tool=0.0),
    dict(l_tool=0.5, phi_tool=math.radians(60), psi_tool=math.radians(30)),
    dict(l_tool=0.5, phi_tool=0.0, psi_tool=math.radians(-30))]
# Each case's mean is over COLLECT s of frames after the cloth has settled, and at least FRAMES
# of them (the 5 Hz camera gives 10 in COLLECT s; on a loaded machine perception may fall
# behind, and the case waits longer for its frames, up to WAIT). That FRAMES arrive within
# COLLECT s is the timing tests' (MusashiPerceptionRate, test/timing/musashi_perception_rate.test).
FRAMES = 5
COLLECT = 2.0  # [s]
PERCEPTION_BOUND = 0.045  # [m] see the docstring
PERCEPTION_MEDIAN_BOUND = 0.015  # [m]
GEOMETRIC_BOUND = 0.200  # [m]
GOAL_TOLERANCE = 0.03  # [m] the controller's goal_tolerance (tbnpb_control/config/controller.yaml)
IK_TOLERANCE = 0.005  # [m] the geometric IK on targets the arm reaches: 0.1 mm measured
ARRIVAL = 0.07  # [rad] the controllers' arrival_tolerance in this graph


def label(g):
    if 'grasp_name' in g:
        return g['grasp_name']
    return grasp_label(g['l_tool'], g['phi_tool'], g['psi_tool'])


class PerceptionFixture(unittest.TestCase):
    """What the cases share: the subscriptions, the simulator's services, the helpers (no test)."""

    @classmethod
    def setUpClass(cls):
        cls.measured, cls.truth, cls.estimated, cls.states = [], [], [], []
        rospy.Subscriber('/tool_tip/measured', PointStamped, cls.measured.append, queue_size=50)
        rospy.Subscriber('/tbnpb_sim/ground_truth/tool_tip', PointStamped, cls.truth.append, queue_size=50)
        rospy.Subscriber('/tbnpb/estimated_tool_tip', PointStamped, cls.estimated.append, queue_size=50)
        rospy.Subscriber('/tbnpb/grasping_state', GraspingState, cls.states.append, queue_size=50)
        for srv in ('/musashi_sim/move_and_settle', '/musashi_sim/set_grasp_state'):
            rospy.wait_for_service(srv, timeout=WAIT)
        cls.move = rospy.ServiceProxy('/musashi_sim/move_and_settle', MoveAndSettle)
        cls.set_grasp = rospy.ServiceProxy('/musashi_sim/set_grasp_state', SetGraspState)
        cls.command = rospy.Publisher('/musashi/command', JointTrajectory, queue_size=1)

    # helpers

    def grasp(self, g):
        r = self.set_grasp(**g)
        self.assertTrue(r.success, '%s: %s' % (label(g), r.message))

    def hold_at_the_bridge(self, q):
        """Make the bridge's last command q, its trajectory over. Once any command has been sent (by
        a test before this one), the bridge re-sends it at 10 Hz and would pull the arm back from
        where move_and_settle puts it; holding q, it keeps the arm there."""
        deadline = time.monotonic() + WAIT
        while self.command.get_num_connections() == 0:
            self.assertLess(time.monotonic(), deadline, 'the bridge does not subscribe to /musashi/command')
            rospy.sleep(0.05)
        self.command.publish(JointTrajectory(joint_names=JOINTS, points=[
            JointTrajectoryPoint(positions=q, time_from_start=rospy.Duration(0.2))]))
        rospy.sleep(0.5)  # the 0.2 s trajectory is over: the bridge holds q

    def joints(self):
        js = rospy.wait_for_message('/musashi/joint_states', JointState, timeout=WAIT)
        q = dict(zip(js.name, js.position))
        return [q[j] for j in JOINTS]

    def latest_truth(self):
        deadline = time.monotonic() + WAIT
        while not self.truth and time.monotonic() < deadline:
            rospy.sleep(0.05)
        self.assertTrue(self.truth, 'no ground truth on /tbnpb_sim/ground_truth/tool_tip')
        p = self.truth[-1].point
        return (p.x, p.y, p.z)

    def wait_tip_at_rest(self):
        """Waits (up to WAIT) until the true tip has come to rest after now (the experiments' rule,
        launch_scripts.timeseries: it moved less than 3 mm in 0.3 s)."""
        since = rospy.get_time()
        deadline = time.monotonic() + WAIT
        while True:
            truth = [m for m in list(self.truth) if m.header.stamp.to_sec() >= since]
            times = [m.header.stamp.to_sec() for m in truth]
            points = [(m.point.x, m.point.y, m.point.z) for m in truth]
            if timeseries.last_rest(times, points, since + timeseries.REST_WINDOW, float('inf')) is not None:
                return
            self.assertLess(time.monotonic(), deadline, 'the tip not at rest within %.0f s' % WAIT)
            rospy.sleep(0.05)

    def frames_since(self, start):
        return [m.point for m in list(self.measured) if m.header.stamp > start]

    def perceived_error(self):
        """Mean |measured - true| [m] over the frames seen from now: COLLECT s of them and at least
        FRAMES (waiting for them up to WAIT); and their count."""
        start = rospy.Time.now()
        rospy.sleep(COLLECT)
        deadline = time.monotonic() + WAIT
        while len(self.frames_since(start)) < FRAMES and time.monotonic() < deadline:
            rospy.sleep(0.05)
        truth = self.latest_truth()
        errors = [math.dist((p.x, p.y, p.z), truth) for p in self.frames_since(start)]
        return (sum(errors) / len(errors) if errors else float('inf')), len(errors)

    def reach(self, client, target, execute=True, timeout=60.0):
        g = ReachToolTipGoal(execute=execute)
        g.target.header.frame_id = 'base_link'
        g.target.point.x, g.target.point.y, g.target.point.z = target
        goal = client.call(g, timeout)
        self.assertFalse(goal.timed_out, 'no result for %s within %.0f s' % (target, timeout))
        return goal

    def settle_at(self, q, what):
        """q held at the bridge too (whichever test ran before), then move_and_settle."""
        self.hold_at_the_bridge(q)
        r = self.move(joint_names=JOINTS, positions=q, move_time=1.5, settle_time=1.5)
        self.assertTrue(r.success, r.message)
        self.assertFalse(r.clamped, '%s is within the limits' % what)
        rospy.sleep(0.3)  # the camera renders again after the call


class MusashiPerception(PerceptionFixture):

    @classmethod
    def setUpClass(cls):
        super().setUpClass()
        rospy.wait_for_service('/tbnpb/learning/estimate', timeout=WAIT)
        cls.estimate = rospy.ServiceProxy('/tbnpb/learning/estimate', EstimateToolTip)
        cls.geometric = GoalClient('/tbnpb/controller/reach', ReachToolTipAction)
        cls.tbnpb = GoalClient('/tbnpb/controller_tbnpb/reach', ReachToolTipAction)
        assert cls.geometric.wait_for_server(WAIT), 'no /tbnpb/controller/reach'
        assert cls.tbnpb.wait_for_server(WAIT), 'no /tbnpb/controller_tbnpb/reach'
        with open(rospy.get_param('~task')) as f:
            cls.task = duster_motion.task_parameters(yaml.safe_load(f))

    # tests

    def test_1_perception_against_ground_truth(self):
        # each posture held at the bridge too (whichever test ran before), then move_and_settle
        errors = {}
        for g in GRASPS:
            self.grasp(g)
            for name, q in POSTURES.items():
                self.settle_at(q, name)
                e, n = self.perceived_error()
                self.assertGreaterEqual(n, FRAMES, '%s at %s: %d measured tips in %.0f s (the tip out of view?)' % (
                    label(g), name, n, COLLECT + WAIT))
                errors[(label(g), name)] = e
        for (g, name), e in sorted(errors.items()):
            rospy.loginfo('musashi_perception: %s at %s: %.1f mm', g, name, 1e3 * e)
        worst = max(errors, key=errors.get)
        median = statistics.median(errors.values())
        rospy.loginfo('musashi_perception: %d cases, median %.1f mm, worst %.1f mm (%s at %s)', len(errors),
                      1e3 * median, 1e3 * errors[worst], *worst)
        self.assertLess(errors[worst], PERCEPTION_BOUND, 'perception: %.1f mm off at %s, %s' % (
            1e3 * errors[worst], *worst))
        self.assertLess(median, PERCEPTION_MEDIAN_BOUND, 'perception: median %.1f mm' % (1e3 * median))

    def test_2_geometric_baseline_moves_the_arm(self):
        self.grasp(dict(l_tool=0.5, phi_tool=math.radians(30), psi_tool=0.0))  # the baseline's own tool
        before = self.joints()
        target = (1.0, 0.25, -0.15)  # the arm stretched forward (POSTURES['forward'])
        goal = self.reach(self.geometric, target)
        res = goal.result
        self.assertEqual(goal.status, actionlib.GoalStatus.SUCCEEDED, goal.text)
        self.assertEqual(res.error_code, ReachToolTipResult.SUCCESS, res.message)
        self.assertIn('geometric', res.message)
        self.assertEqual(list(res.joint_names), JOINTS, 'the model names the 5 commanded joints')
        self.assertLess(res.tip_error, IK_TOLERANCE, res.message)
        self.wait_tip_at_rest()  # the arm and the cloth settle
        after = self.joints()
        moved = max(abs(a - b) for a, b in zip(after, before))
        self.assertGreater(moved, 0.1, 'the arm moved only %.3f rad' % moved)
        off = max(abs(a - c) for a, c in zip(after, res.command))
        self.assertLess(off, ARRIVAL, 'the arm is %.1f deg from the command' % math.degrees(off))
        err = math.dist(self.latest_truth(), target)
        rospy.loginfo('musashi_perception: geometric baseline at %s: the simulated tip %.1f mm off, the arm %.2f deg '
                      'from the command', target, 1e3 * err, math.degrees(off))
        self.assertLess(err, GEOMETRIC_BOUND, 'the geometric baseline ended %.1f mm from the target' % (1e3 * err))

    def test_3_duster_task_reachable_and_in_view(self):
        # every target of the task (launch_scripts/config/musashi_duster_task.yaml), planned by the
        # geometric mode from the working posture's neighbourhood
        worst_ik, worst_dev = 0.0, 0.0
        for target in sorted(set(duster_motion.task_targets(self.task))):
            goal = self.reach(self.geometric, target, execute=False)
            res = goal.result
            self.assertEqual(goal.status, actionlib.GoalStatus.SUCCEEDED, '%s: %s' % (target, goal.text))
            worst_ik = max(worst_ik, res.tip_error)
            worst_dev = max(worst_dev, max(abs(a - b) for a, b in zip(res.command, WORKING)))
        rospy.loginfo('musashi_perception: the task\'s targets planned within %.2f mm, at most %.2f rad from the '
                      'working posture', 1e3 * worst_ik, worst_dev)
        self.assertLess(worst_ik, IK_TOLERANCE, 'a task target is %.1f mm out of reach' % (1e3 * worst_ik))
        # executed at the extremes of the motion, the tip stays in the camera's view
        x0, y0, z0 = self.task['reference']
        dy = self.task['y_direction'] * self.task['y_span']
        dx, dz = self.task['dxz']
        for target in [(x0, y0, z0), (x0, y0 + dy, z0), (x0 + dx, y0 + dy, z0 + dz), (x0 + dx, y0, z0 + dz)]:
            goal = self.reach(self.geometric, target)
            self.assertEqual(goal.status, actionlib.GoalStatus.SUCCEEDED, '%s: %s' % (target, goal.text))
            self.wait_tip_at_rest()  # the cloth settles
            e, n = self.perceived_error()
            rospy.loginfo('musashi_perception: task target (%.2f, %.2f, %.2f) executed: perception %.1f mm off '
                          '(%d frames)', *target, 1e3 * e, n)
            where = '(%.2f, %.2f, %.2f)' % target
            self.assertGreaterEqual(n, FRAMES, 'the tip at the task target %s out of view' % where)
            self.assertLess(e, PERCEPTION_BOUND, 'perception %.1f mm off at the task target %s' % (1e3 * e, where))

    def test_4_tbnpb_mode_and_the_learning_node(self):
        info = rospy.ServiceProxy('/tbnpb/learning/get_model_info', GetModelInfo)()
        self.assertTrue(info.success, info.message)
        self.assertEqual(list(info.joint_names), JOINTS)
        self.assertEqual(info.dim_u, 5)
        # a target the model says the arm reaches near the working posture
        r = self.estimate(u=[a + b for a, b in zip(WORKING, [-0.15, 0.1, -0.1, 0.1, 0.1])], p=[])
        self.assertTrue(r.success, r.message)
        target = (r.tip.x, r.tip.y, r.tip.z)
        before = self.joints()
        n_estimates = len(self.estimated)
        goal = self.reach(self.tbnpb, target)
        res = goal.result
        self.assertEqual(goal.status, actionlib.GoalStatus.SUCCEEDED, goal.text)
        self.assertLess(res.tip_error, GOAL_TOLERANCE, res.message)
        moved = max(abs(a - b) for a, b in zip(self.joints(), before))
        self.assertGreater(moved, 0.05, 'the TBNPB mode moved the arm only %.3f rad' % moved)
        # the learning node took the controller's command as u: estimates of it in the model frame
        deadline = time.monotonic() + WAIT
        while len(self.estimated) == n_estimates and time.monotonic() < deadline:
            rospy.sleep(0.1)
        self.assertGreater(len(self.estimated), n_estimates, 'no /tbnpb/estimated_tool_tip after a command')
        est = self.estimated[-1]
        self.assertEqual(est.header.frame_id, 'base_link')
        d = math.dist((est.point.x, est.point.y, est.point.z), (res.estimated_tip.point.x, res.estimated_tip.point.y,
                                                                res.estimated_tip.point.z))
        # the learning node's p (the same initial state) and the controller's: the same estimate
        self.assertLess(d, 1e-3, 'the learning node estimates %.1f mm from the controller' % (1e3 * d))


class MusashiPerceptionRate(PerceptionFixture):
    """The timing tests' part (test/timing/musashi_perception_rate.test: ~timing true): with the
    tip in view and the arm still, FRAMES measured tips within COLLECT s of the 5 Hz camera."""

    def test_frames_in_time(self):
        self.grasp(GRASPS[4])  # l500_phi30: in view at every posture (test_1)
        self.settle_at(POSTURES['lifted'], 'lifted')
        start = rospy.Time.now()
        rospy.sleep(COLLECT)
        n = len(self.frames_since(start))
        self.assertGreaterEqual(n, FRAMES, '%d measured tips in %.1f s of the 5 Hz camera' % (n, COLLECT))


if __name__ == '__main__':
    rospy.init_node('test_musashi_perception')
    if rospy.get_param('~timing', False):
        rostest.rosrun('tbnpb_test', 'musashi_perception_rate', MusashiPerceptionRate)
    else:
        rostest.rosrun('tbnpb_test', 'musashi_perception', MusashiPerception)
