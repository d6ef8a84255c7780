#!/usr/bin/python3
"""The whole graph adapts to a grasp change and a push, reaches targets, and survives bad goals
and a perception restart (whole_graph.test).

The graph runs in lock step (whole_graph.test): simulated time waits for the controller, the
learning node and perception to process each joint state and frame, so a node starved by a loaded
machine is not left behind (before, a reach could end in EXECUTION_FAILED when the simulator ran on
without the camera, test_5) and every frame is processed, as on a robot running in real time.

Bounds (the small test model: 5 states x 300 samples, 3 hidden layers of 100):
- estimation error after >= 20 samples: mean over the last 5 s below 60 mm, and below half the
  error in the 5 s after the change (after a push, which moves the tip less, only the first
  bound). Measured in lock step: 55.9, 56.3 and (under a one-core hog) 52.0 mm after the grasp
  change (from about 256 mm), 20.5-26.6 mm after the push. Free-running (lock_step:=false), where
  perception drops the frames it cannot keep up with so that the 20 samples spread over more
  reaches: 34-47 mm with this fixture, 49 mm with 200 samples per state. Which 20 samples the
  motion gives decides the figure. (The full stage-1 model reaches about 20 mm in the same motion,
  results/online_update.) A first bound of 40 mm, set before the free-running runs, was under
  their spread.
- control error |true tip - target| below 70 mm: the adapted estimation error (about 40 mm)
  plus the controller's goal tolerance (30 mm, tbnpb_control/config/controller.yaml).
"""
import math
import subprocess
import time
import unittest

import actionlib
import rospy
import rostest
import rosnode
from geometry_msgs.msg import PointStamped, Vector3

from launch_scripts.experiments.common import load_profile
from launch_scripts.experiments.session import Session
from tbnpb_msgs.msg import ReachToolTipGoal, ReachToolTipResult
from tbnpb_msgs.srv import ApplyDisturbance, EstimateToolTip, GetModelInfo

ESTIMATION_BOUND = 0.060  # [m]
CONTROL_BOUND = 0.070  # [m]
PERCEPTION_BOUND = 0.040  # [m] test_5, see there
SAMPLES = 20
TRUE_GRASP, INITIAL_PB = 'l500_phi60', 'l500_phi30'  # whole_graph.test: the tool held, where p starts


class WholeGraph(unittest.TestCase):

    @classmethod
    def setUpClass(cls):
        cls.s = Session(load_profile('pr2'))
        cls.s.wait_ready(timeout=120.0)
        cls.targets = cls.s.targets(cycles=20)
        cls.perception = None  # the perception test_5 started in place of the graph's

    @classmethod
    def tearDownClass(cls):
        if cls.perception is not None:
            cls.perception.terminate()
            cls.perception.wait(30)

    def setUp(self):
        # Each test from the graph's start, whichever ran before it (unittest runs them in name
        # order; each must pass alone): the tool re-seated at the grasp whole_graph.test holds
        # (a push may have slipped it), p back where the learning node starts, an empty buffer,
        # and the duster task from its first target.
        self.s.set_grasp(TRUE_GRASP)
        self.s.set_pb(INITIAL_PB)
        self.k = 0

    def run_until_samples(self, n, timeout=400.0):
        """Run the duster task until n more samples were collected; the time it started [s]."""
        start, t0 = self.s.collected, rospy.Time.now().to_sec()
        deadline = time.monotonic() + timeout
        while self.s.collected - start < n:
            self.assertLess(time.monotonic(), deadline, 'only %d of %d samples in %.0f s' % (
                self.s.collected - start, n, timeout))
            self.s.reach(self.targets[self.k % len(self.targets)], settle=0.0)
            self.k += 1
        return t0

    def errors_between(self, t0, t1):
        # every estimate, at rest or not (Session.estimation rows: t, error, tip at rest)
        return [r[1] for r in self.s.estimation.snapshot() if t0 <= r[0] <= t1]

    def assert_adapts(self, t_change, what, must_halve=True):
        self.run_until_samples(SAMPLES)
        first = self.errors_between(t_change, t_change + 5.0)
        now = rospy.Time.now().to_sec()
        last = self.errors_between(now - 5.0, now)
        self.assertTrue(first and last, 'no estimates to compare')
        e0, e1 = sum(first) / len(first), sum(last) / len(last)
        rospy.loginfo('whole_graph: %s: estimation error %.1f mm -> %.1f mm after %d samples', what, 1e3 * e0,
                      1e3 * e1, SAMPLES)
        self.assertLess(e1, ESTIMATION_BOUND, '%s: %.1f mm after %d samples' % (what, 1e3 * e1, SAMPLES))
        if must_halve:
            self.assertLess(e1, 0.5 * e0, '%s: the error did not fall (%.1f -> %.1f mm)' % (what, 1e3 * e0, 1e3 * e1))

    def test_1_estimation_recovers_after_a_grasp_change(self):
        # p starts at l500_phi30, the tool is held at l500_phi60 (setUp)
        self.assert_adapts(rospy.Time.now().to_sec(), 'grasp l500_phi30 -> l500_phi60')

    def test_2_the_action_moves_the_tip_to_targets(self):
        # with p adapted to the grasp held (as in test_1, here from setUp's start)
        self.run_until_samples(SAMPLES)
        for x in self.targets[:4]:
            state, res, err = self.s.reach(x, settle=0.5)
            self.assertEqual(state, actionlib.GoalStatus.SUCCEEDED, res.message if res else 'no result')
            self.assertLess(err, CONTROL_BOUND, 'target %s: the tip is %.1f mm away' % (x, 1e3 * err))

    def test_3_a_push_is_recovered_from(self):
        # re-seat the tool at l500_phi30 (p there too), then push it: 8 N down in the gripper
        # frame for 0.1 s turns the stick in the hand (the demo's push: 30 -> about 39 deg)
        self.s.set_grasp('l500_phi30')
        self.s.set_pb('l500_phi30')
        self.run_until_samples(3)
        res = rospy.ServiceProxy('/pr2_sim/apply_disturbance', ApplyDisturbance)(
            force=Vector3(0, 0, -8.0), frame_id='r_gripper_tool_frame', duration=0.1)
        self.assertTrue(res.success and res.slipped, res.message)
        self.assertGreater(abs(math.degrees(res.grasp_after.phi_tool) - 30.0), 5.0, res.message)
        self.assert_adapts(rospy.Time.now().to_sec(), 'push (%s)' % res.message, must_halve=False)

    def test_4_bad_goals_are_refused_and_the_graph_goes_on(self):
        for target, frame, extra, code in (
                ((float('nan'), 0.0, 1.5), 'base_link', {}, ReachToolTipResult.INVALID_GOAL),
                ((0.8, 0.0, 1.5), 'no_such_frame', {}, ReachToolTipResult.TF_ERROR),
                ((0.8, 0.0, 1.5), 'base_link', {'constraint': 'near_reference', 'reference_command': [0.0]},
                 ReachToolTipResult.INVALID_GOAL)):
            goal = ReachToolTipGoal(target=PointStamped(), execute=True, **extra)
            goal.target.header.frame_id = frame
            goal.target.point.x, goal.target.point.y, goal.target.point.z = target
            g = self.s.task.client.call(goal, 30.0)
            res = g.result
            self.assertIsNotNone(res, 'no result for a bad goal')
            self.assertEqual(g.status, actionlib.GoalStatus.ABORTED)
            self.assertEqual(res.error_code, code, res.message)
        bad = rospy.ServiceProxy('/tbnpb/learning/estimate', EstimateToolTip)(u=[0.1, 0.2])
        self.assertFalse(bad.success)
        state, res, err = self.s.reach(self.targets[0], settle=0.5)
        self.assertEqual(state, actionlib.GoalStatus.SUCCEEDED, res.message if res else 'no result')

    def test_4b_plans_in_quick_succession_are_all_answered(self):
        # goals the server finishes at once (no execution), back to back, as collect_data sends
        # them: every one answered (tbnpb_common.goal_client; SimpleActionClient could lose them)
        for k in range(60):
            goal = ReachToolTipGoal(target=PointStamped(), execute=False, iterations=2)
            goal.target.header.frame_id = 'base_link'
            goal.target.point.x, goal.target.point.y, goal.target.point.z = self.targets[k % len(self.targets)]
            res = self.s.task.client.call(goal, 5.0).result
            self.assertIsNotNone(res, 'plan %d was not answered within 5 s' % k)
            self.assertEqual(len(res.command), 7)

    def test_5_perception_restarted_mid_run(self):
        # the whole of perception: the manager and the detector's loader (a loader left behind
        # would unload the new detector from the new manager of the same name when it goes)
        nodes = ['/tool_tip_perception_manager', '/tool_tip/detector']
        for n in nodes:
            self.assertIn(n, rosnode.get_node_names())
        # the detector's parameters as the graph set them (pr2_graph.launch): the restart gets
        # the same, and leaves it running for whatever test comes next
        params = rospy.get_param('/tool_tip/detector')
        rosnode.kill_nodes(nodes)
        deadline = time.monotonic() + 20
        while set(nodes) & set(rosnode.get_node_names()):
            self.assertLess(time.monotonic(), deadline, 'perception did not stop')
            time.sleep(0.5)
        # the rest of the graph keeps answering without perception
        info = rospy.ServiceProxy('/tbnpb/learning/get_model_info', GetModelInfo)()
        self.assertTrue(info.success, info.message)
        state, res, err = self.s.reach(self.targets[1], settle=0.5)
        self.assertEqual(state, actionlib.GoalStatus.SUCCEEDED, res.message if res else 'no result')
        args = ['%s:=%s' % (a, params[a]) for a in ('surface_offset', 'target_frame', 'tf_timeout')]
        args.append('lazy:=%s' % str(params['lazy']).lower())
        if self.perception is not None:  # (the test run again in the same session)
            self.perception.terminate()
            self.perception.wait(30)
        type(self).perception = subprocess.Popen(['roslaunch', 'tbnpb_perception', 'tool_tip_perception.launch'] +
                                                 args, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        tips = []
        sub = rospy.Subscriber('/tool_tip/measured', PointStamped, tips.append)
        try:
            # the duster task goes on (the tip in and out of view) until the learning node has
            # collected again from the restarted perception
            self.run_until_samples(3, timeout=120.0)
            self.assertTrue(tips, 'no tip from the restarted perception')
            # and it tracks the true tip as the graph's own did: the median error of its tips below
            # 40 mm (demo_outputs' bound on perception's mean; measured about 8 mm in the demo graph,
            # 10-13 mm with the arm moving, tbnpb_perception/README.md)
            errors = [math.dist((m.point.x, m.point.y, m.point.z), truth) for m in tips
                      for truth in [self.s.truth.at(m.header.stamp.to_sec())] if truth is not None]
            self.assertTrue(errors, 'no true tip at the stamps of the restarted perception\'s %d tips' % len(tips))
            median = sorted(errors)[len(errors) // 2]
            self.assertLess(median, PERCEPTION_BOUND, 'the restarted perception: median %.1f mm off the true tip (%d '
                            'tips)' % (1e3 * median, len(errors)))
        finally:
            sub.unregister()
        # the restarted detector runs with the graph's parameters, every one of them
        restarted = rospy.get_param('/tool_tip/detector')
        differ = {k: (params.get(k), restarted.get(k)) for k in set(params) | set(restarted)
                  if params.get(k) != restarted.get(k)}
        self.assertEqual(differ, {}, 'the restarted detector\'s parameters (graph, restart)')
        self.assertIsNone(self.perception.poll(), 'the restarted perception stopped')


if __name__ == '__main__':
    rospy.init_node('test_whole_graph')
    rostest.rosrun('tbnpb_test', 'whole_graph', WholeGraph)
