#!/usr/bin/python3
"""The paper's real-robot workflow end to end on the robot interface (robot_workflow.test).

The simulator stands behind what a real PR2 offers (pr2_sim.launch interface:=robot: its services
and ground truth under /simulator/, the wall clock, no /clock) and test_operator plays the person
who regrasps the tool. The test then does what a PR2 owner does:

1. a short stage-2 collection: `roslaunch launch_scripts pr2_collect_data.launch interface:=robot`,
   STATES x SAMPLES postures of the duster motion planned with the small stage-1 test model, each
   grasp set by the test operator; after HALT_AFTER samples the motors halt (the run-stop,
   /pr2_ethercat/halt_motors, which the simulator offers as a PR2's pr2_ethercat does; its
   /pr2_ethercat/motors_halted turns true): the collection must stop and hold the arm (an empty
   trajectory, counted by the simulator), and after /pr2_ethercat/reset_motors the same command,
   run again, must resume where it stopped;
2. the fine-tune: `rosrun tbnpb_learning train --fine-tune-from` the stage-1 model, the PB table
   alone (W kept): 40 samples are too few for W (train_models' stage-2 recipe, 100 epochs of the
   PB table then 100 of both at batch 30, fits them to 6 mm and then misses the task's targets by
   about 100 mm on the true tip; the PB table alone, 1000 epochs at lr 1e-2, fits them to 10 mm);
3. the method on the robot: `roslaunch launch_scripts pr2_robot.launch duster_task:=true` with
   the fine-tuned model, p starting at the other collected state than the grasp held, the paper's
   updater, for TARGETS targets, and `record:=true`: demo_recorder scored on the perceived tip,
   told of a push by hand (/demo_recorder/pushed) after PUSH_AFTER targets, written when the
   launch is stopped.

It asserts that no node but the test operator called a simulator service (the simulator counts its
callers; no /pr2_sim service exists), that no /clock was published, that every recorded posture was
at rest (the simulator's true tip had moved less than 3 mm over the 0.3 s before the sample's stamp:
the stack's one rest rule, launch_scripts.timeseries), that the fine-tuned model loads in the
learning node, and that the control error on the true tip at rest, over the last LAST targets, is
within CONTROL_BOUND. Of the recorder: that it logged the push when it was told (within
PUSH_DELAY), scored at least half the targets at rest, and that each target's error on the perceived
tip lies within PERCEPTION_BOUND of the true tip's at the time it scored it.

CONTROL_BOUND, 70 mm: the whole-graph test's bound for the same small model (its adapted estimation
error, about 40 mm, plus the controller's goal tolerance, 30 mm); here the model is fine-tuned on
2 x 20 perceived samples, where stage 2 learns perception's offset of 8-11 mm against the true tip
(docs/RESULTS.md), within that margin.
"""
import csv as csv_module
import json
import math
import os
import shutil
import subprocess
import tempfile
import threading
import time
import unittest

import rosbag
import rospy
import rostest
import rosgraph
from diagnostic_msgs.msg import DiagnosticArray
from geometry_msgs.msg import PointStamped
from std_msgs.msg import Bool
from std_msgs.msg import Empty as EmptyMsg
from std_srvs.srv import Empty

from launch_scripts import timeseries
from tbnpb_msgs.srv import GetModelInfo

STATES = ['l300_phi30', 'l500_phi60']  # collected; the graph then holds the last one
SAMPLES = 20  # per state
TARGETS = 30  # of the duster task with the fine-tuned model and the updater
LAST = 10  # scored: the targets after the updater had its samples
PUSH_AFTER = 10  # targets, then the test says the tool was pushed (on /demo_recorder/pushed)
PUSH_DELAY = 0.5  # [s] from the message sent to the push logged (a message on the loopback: milliseconds)
# [m] |error on the perceived tip - error on the true tip| of a target, for the same tip: at most
# perception's error against the true tip, 8-11 mm on average at rest (docs/RESULTS.md) with frames up to
# about twice that off; 25 mm leaves that room
PERCEPTION_BOUND = 0.025
CONTROL_BOUND = 0.070  # [m]
SIMULATOR = '/simulator/pr2_sim'
GROUND_TRUTH = '/simulator/tbnpb_sim/ground_truth/tool_tip'
ALLOWED_CALLERS = {'/test_operator'}
HALT_AFTER = 5  # samples, then the motors halt once
HALT_TIMEOUT = 10.0  # [s] the collection has to stop in (it checks every 20 ms; roslaunch's shutdown takes seconds)
COLLECT_TIMEOUT = 600.0  # [s] of wall time for 40 postures at real time (about 3 s each here)
TRAIN_TIMEOUT = 300.0
GRAPH_TIMEOUT = 600.0


class Recorder:
    """The simulator's true tip and the duster task's targets, with their stamps (wall time)."""

    def __init__(self):
        self.lock = threading.Lock()
        self.tip_t, self.tip = [], []
        self.targets = []  # (stamp, xyz)
        self.callers = {}
        self.holds = 0  # the simulator's count of trajectories without points
        rospy.Subscriber(GROUND_TRUTH, PointStamped, self.on_tip, queue_size=100)
        rospy.Subscriber('/duster_task/target', PointStamped, self.on_target, queue_size=10)
        rospy.Subscriber('/diagnostics', DiagnosticArray, self.on_diagnostics, queue_size=50)

    def on_tip(self, msg):
        with self.lock:
            self.tip_t.append(msg.header.stamp.to_sec())
            self.tip.append((msg.point.x, msg.point.y, msg.point.z))

    def on_target(self, msg):
        with self.lock:
            self.targets.append((msg.header.stamp.to_sec(), (msg.point.x, msg.point.y, msg.point.z)))

    def on_diagnostics(self, msg):
        for st in msg.status:
            for kv in st.values:
                if kv.key.startswith('service calls by '):
                    with self.lock:
                        self.callers[kv.key[len('service calls by '):]] = kv.value
                elif kv.key == 'holds (empty trajectories)':
                    with self.lock:
                        self.holds = int(kv.value)


def moved(times, tips, t, window=timeseries.REST_WINDOW):
    """[m] how far the true tip strayed from where it was at t over the window before t."""
    i = timeseries.nearest(times, t, 0.05)
    if i is None:
        return float('nan')
    return max((math.dist(tips[k], tips[i]) for k in range(len(times)) if t - window <= times[k] <= t),
               default=float('nan'))


def samples_in(csv):
    """The complete sample lines of a collection CSV so far (0 before it exists)."""
    if not os.path.exists(csv):
        return 0
    with open(csv) as f:
        return max(0, f.read().count('\n') - 1)


def run(cmd, timeout, log):
    """Runs a command against this test's master; its output into `log`; the exit code."""
    with open(log, 'w') as out:
        p = subprocess.Popen(cmd, stdout=out, stderr=subprocess.STDOUT)
        try:
            return p.wait(timeout=timeout)
        except subprocess.TimeoutExpired:
            p.terminate()
            p.wait(timeout=30)
            return None


def tail(path, n=30):
    with open(path) as f:
        return ''.join(f.readlines()[-n:])


class RobotWorkflow(unittest.TestCase):

    @classmethod
    def setUpClass(cls):
        rospy.init_node('robot_workflow_test')
        cls.rec = Recorder()
        cls.model = rospy.get_param('~model_path')
        # the collection's, the fine-tune's and the graph's logs and files stay beside the test's logs
        cls.tmp = os.path.join(os.environ.get('ROS_LOG_DIR', tempfile.gettempdir()), 'robot_workflow')
        shutil.rmtree(cls.tmp, ignore_errors=True)
        os.makedirs(cls.tmp)
        rospy.wait_for_service(SIMULATOR + '/set_grasp_state', timeout=60.0)

    def assert_interface_is_a_robots(self):
        master = rosgraph.Master('/robot_workflow_test')
        publishers, _, services = master.getSystemState()
        names = [s for s, _ in services]
        self.assertFalse([s for s in names if s.startswith('/pr2_sim/')], 'a simulator service outside /simulator/')
        clock = [nodes for topic, nodes in publishers if topic == '/clock']
        self.assertFalse(clock, 'someone publishes /clock: %s' % clock)
        self.assertFalse(rospy.get_param('/use_sim_time', False), '/use_sim_time is set')
        return names

    def test_workflow(self):
        self.assert_interface_is_a_robots()
        csv = os.path.join(self.tmp, 'stage2.csv')
        bag = os.path.join(self.tmp, 'stage2.bag')
        # 1. the stage-2 collection, a person (the test operator) regrasping; the motors halted
        # after HALT_AFTER samples (the collection must stop and hold the arm), then released and
        # the same command run again (it must resume)
        t0 = time.monotonic()
        cmd = ['roslaunch', '--skip-log-check', 'launch_scripts', 'pr2_collect_data.launch', 'interface:=robot',
               'out_csv:=' + csv, 'out_bag:=' + bag, 'states:=' + ','.join(STATES), 'samples_per_state:=%d' % SAMPLES,
               'plan_model_path:=' + self.model, 'references:=1', 'seed:=2']
        # the robot's run-stop (pr2_ethercat's services, which the simulator offers behind the interface)
        rospy.wait_for_service('/pr2_ethercat/halt_motors', timeout=10.0)
        halt = rospy.ServiceProxy('/pr2_ethercat/halt_motors', Empty)
        reset = rospy.ServiceProxy('/pr2_ethercat/reset_motors', Empty)
        self.assertFalse(rospy.wait_for_message('/pr2_ethercat/motors_halted', Bool, timeout=5.0).data)
        log = os.path.join(self.tmp, 'collect_halted.log')
        with open(log, 'w') as out:
            first = subprocess.Popen(cmd, stdout=out, stderr=subprocess.STDOUT)
            deadline = time.monotonic() + COLLECT_TIMEOUT
            while time.monotonic() < deadline and first.poll() is None and samples_in(csv) < HALT_AFTER:
                time.sleep(0.2)
            self.assertGreaterEqual(samples_in(csv), HALT_AFTER, 'no %d samples in time:\n%s' % (HALT_AFTER, tail(log)))
            with self.rec.lock:
                holds_before = self.rec.holds
            halt()
            try:
                first.wait(timeout=HALT_TIMEOUT)
            except subprocess.TimeoutExpired:
                first.terminate()
                first.wait(timeout=30)
                self.fail('the collection did not stop within %.0f s of the motors halting' % HALT_TIMEOUT)
        stopped_at = samples_in(csv)
        self.assertIn('the motors are halted', open(log).read(), tail(log))
        self.assertLess(stopped_at, len(STATES) * SAMPLES)
        time.sleep(1.5)  # the simulator's next diagnostics report
        with self.rec.lock:
            self.assertGreater(self.rec.holds, holds_before, 'the arm was not told to hold (no empty trajectory)')
        self.assertTrue(rospy.wait_for_message('/pr2_ethercat/motors_halted', Bool, timeout=5.0).data)
        reset()
        self.assertFalse(rospy.wait_for_message('/pr2_ethercat/motors_halted', Bool, timeout=5.0).data)
        log = os.path.join(self.tmp, 'collect.log')
        rc = run(cmd, COLLECT_TIMEOUT, log)
        collect_s = time.monotonic() - t0
        # (roslaunch ends with 0 when its required collect_data ends, whatever its exit code)
        self.assertTrue(rc == 0 and os.path.exists(bag), 'the collection failed or timed out:\n' + tail(log))
        self.assertIn('resuming %s with %d of %d samples' % (csv, stopped_at, len(STATES) * SAMPLES), open(log).read())
        with rosbag.Bag(bag) as b:
            samples = [m for _, m, _ in b.read_messages(topics=['/tbnpb/samples'])]
        self.assertEqual(len(samples), len(STATES) * SAMPLES)
        self.assertEqual(sorted({s.grasp_label for s in samples}), sorted(STATES))
        with self.rec.lock:
            times, tips = list(self.rec.tip_t), list(self.rec.tip)
        not_at_rest = [s.header.stamp.to_sec() for s in samples
                       if not timeseries.at_rest_at(times, tips, s.header.stamp.to_sec())]
        self.assertFalse(not_at_rest, '%d of %d samples were recorded with the true tip in motion: it moved %s mm '
                         'over the 0.3 s before them' % (len(not_at_rest), len(samples), ', '.join(
                             '%.1f' % (1000 * moved(times, tips, t)) for t in not_at_rest[:8])))
        rospy.loginfo('robot workflow: %d samples in %.0f s; %s', len(samples), collect_s,
                      [ln for ln in open(log) if 'skipped' in ln][-1:] or '')

        # 2. the fine-tune: the PB table alone, W kept (see the docstring)
        tuned = os.path.join(self.tmp, 'stage2.tbnpb')
        log = os.path.join(self.tmp, 'train.log')
        rc = run(['rosrun', 'tbnpb_learning', 'train', '--quiet', '--out', tuned, '--data', bag,
                  '--fine-tune-from', self.model, '--epochs', '1000', '--pb-only-epochs', '1000', '--lr', '1e-2',
                  '--batch', '30', '--seed', '1'], TRAIN_TIMEOUT, log)
        self.assertEqual(rc, 0, 'the fine-tune failed:\n' + tail(log))

        # 3. the method on the robot with the fine-tuned model: the grasp held is the last state
        # collected, p starts at the other one
        with self.rec.lock:
            self.rec.targets = []
        log = os.path.join(self.tmp, 'graph.log')
        results = os.path.join(self.tmp, 'recorder')
        graph = subprocess.Popen(['roslaunch', '--skip-log-check', 'launch_scripts', 'pr2_robot.launch',
                                  'model_path:=' + tuned, 'initial_label:=' + STATES[0], 'duster_task:=true',
                                  'record:=true', 'results_dir:=' + results],
                                 stdout=open(log, 'w'), stderr=subprocess.STDOUT)
        pushed = rospy.Publisher('/demo_recorder/pushed', EmptyMsg, queue_size=1)
        push_sent = None
        try:
            rospy.wait_for_service('/tbnpb/learning/get_model_info', timeout=60.0)
            info = rospy.ServiceProxy('/tbnpb/learning/get_model_info', GetModelInfo)()
            self.assertTrue(info.success, info.message)
            self.assertEqual(sorted(info.labels), sorted(STATES), 'the fine-tuned model did not load')
            deadline = time.monotonic() + GRAPH_TIMEOUT
            while time.monotonic() < deadline and graph.poll() is None:
                with self.rec.lock:
                    if len(self.rec.targets) > TARGETS:
                        break
                    if push_sent is None and len(self.rec.targets) > PUSH_AFTER and pushed.get_num_connections():
                        # the person says they pushed (no push here: the recorder only logs it)
                        pushed.publish(EmptyMsg())
                        push_sent = rospy.get_time()
                time.sleep(0.5)
            self.assertIsNone(graph.poll(), 'the graph ended early:\n' + tail(log))
            with self.rec.lock:
                targets, times, tips = list(self.rec.targets), list(self.rec.tip_t), list(self.rec.tip)
            self.assertGreater(len(targets), TARGETS, 'only %d targets in %.0f s:\n%s' % (
                len(targets), GRAPH_TIMEOUT, tail(log)))
            self.assertIsNotNone(push_sent, 'the recorder never subscribed to /demo_recorder/pushed')
        finally:
            graph.terminate()  # as Ctrl-C: the recorder writes what it recorded
            graph.wait(timeout=60)
        # each target scored at its last rest before the next one was sent (after the dwell)
        errors = []
        for (t, target), (t_next, _) in zip(targets[:-1], targets[1:]):
            i = timeseries.last_rest(times, tips, t, t_next)
            errors.append(math.dist(tips[i], target) if i is not None else float('nan'))
        last = errors[-LAST:]
        rospy.loginfo('robot workflow: control errors at rest [mm]: %s', ' '.join('%.0f' % (1000 * e) for e in errors))
        self.assertFalse([e for e in last if e != e], 'a target of the last %d was never at rest' % LAST)
        mean = sum(last) / len(last)
        self.assertLess(mean, CONTROL_BOUND, 'control error at rest over the last %d targets: %.1f mm' % (
            LAST, 1000 * mean))

        # the recorder's figures, on the perceived tip: the push logged when it was said, and each
        # target's error within PERCEPTION_BOUND of the true tip's
        summary_json = os.path.join(results, 'summary.json')
        self.assertTrue(os.path.exists(summary_json), 'demo_recorder wrote no summary:\n' + tail(log))
        with open(summary_json) as f:
            summary = json.load(f)
        self.assertEqual(summary['scored_on'], 'perceived tip')
        self.assertEqual(len(summary['pushes_by_hand_s']), 1, summary['pushes_by_hand_s'])
        with open(os.path.join(results, 'control.csv')) as f:
            scored = [r for r in csv_module.DictReader(f) if r['at_rest'] == '1']
        self.assertGreaterEqual(len(scored), TARGETS // 2, 'only %d targets scored at rest' % len(scored))
        first_tip = summary['start_stamp_s']  # the recorder's clock starts at its first perceived tip
        self.assertAlmostEqual(summary['pushes_by_hand_s'][0], push_sent - first_tip, delta=PUSH_DELAY,
                               msg='the push was logged at the wrong time')
        differences = []
        for r in scored:
            target = (float(r['target_x']), float(r['target_y']), float(r['target_z']))
            t = float(r['t_scored']) + first_tip
            i = timeseries.nearest(times, t, 0.05)
            if i is not None:
                differences.append(abs(float(r['error_m']) - math.dist(tips[i], target)))
        self.assertGreaterEqual(len(differences), len(scored) // 2, 'the recorder\'s times match no true tip')
        worst = max(differences)
        self.assertLess(worst, PERCEPTION_BOUND, 'the recorder\'s error on the perceived tip is %.1f mm off the '
                        'true tip\'s' % (1000 * worst))

        # nobody but the test operator used the simulator
        self.assert_interface_is_a_robots()
        time.sleep(1.5)  # one more diagnostics report of the calls
        with self.rec.lock:
            callers = dict(self.rec.callers)
        self.assertIn('/test_operator', callers, 'the test operator never set a grasp')
        self.assertEqual(set(callers) - ALLOWED_CALLERS, set(), 'simulator services called by %s' % callers)


if __name__ == '__main__':
    rostest.rosrun('tbnpb_test', 'robot_workflow', RobotWorkflow)
