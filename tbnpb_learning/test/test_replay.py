#!/usr/bin/python3
"""Record once, study offline: a bag of the running learning nodes' inputs and outputs, replayed by
`rosrun tbnpb_learning replay`, gives the nodes' p after every collected sample and every estimate
they published, to 1e-6.

The stream is deterministic: the stamps are made up (a base, then 0.25 s a step) and each message
goes out only once both nodes have acknowledged the last one on /lock_step/ack (replay.test sets
/tbnpb/lock_step), and their outputs have come. The test writes the bag itself (rosbag's Python
API), each input stamped in the bag with the time it was published, each output with the time it
came: the order the nodes saw, which `rosbag record` cannot promise for messages on two topics that
come within a millisecond of each other. `rosbag record` records the same run beside it (test_4):
with the acknowledgements between the messages its order is the nodes' too."""
import csv
import json
import math
import os
import shutil
import signal
import subprocess
import tempfile
import threading
import time
import unittest

import rosbag
import rosgraph
import roslib.packages
import rospkg
import rospy
import rostest
from geometry_msgs.msg import PointStamped
from sensor_msgs.msg import JointState

from tbnpb_msgs.msg import GraspingState, LockStepAck
from tbnpb_msgs.srv import GetModelInfo

TIMEOUT = 10.0  # [s] per wait: each answer comes in milliseconds
TOLERANCE = 1e-6  # p (unitless) and estimated tips [m]: the replay runs the nodes' own code
NODES = {'/tbnpb/learning': '/tbnpb', '/tbnpb_gn/learning': '/tbnpb_gn'}
MAX_TIP_AGE = 3600.0  # [s] the nodes' and the replay's: the made-up stamps are never stale ...
STALE_AGE = 7200.0  # [s] ... but for one tip this old
STEP = 0.25  # [s] between the stream's joint states
CONTINUOUS = ['r_forearm_roll_joint', 'r_wrist_roll_joint']  # the /tbnpb node's ~continuous_joints (replay.test)
CONTINUOUS_ARG = ['--continuous_joints', '[%s]' % ', '.join(CONTINUOUS)]
RECORDER = 'replay_test_record'
RECORDED = ['/joint_states', '/tool_tip/measured', '/tbnpb/grasping_state', '/tbnpb/estimated_tool_tip',
            '/tbnpb_gn/grasping_state', '/tbnpb_gn/estimated_tool_tip']


def load_samples(path):
    with open(path) as f:
        rows = list(csv.reader(f))
    header, rows = rows[0], rows[1:]
    n_u = len(header) - 4
    return [(r[0], [float(v) for v in r[1:1 + n_u]], [float(v) for v in r[1 + n_u:]]) for r in rows]


def read_csv(path):
    with open(path) as f:
        return list(csv.DictReader(f))


def stamp_text(t):
    return '%d.%09d' % (t.secs, t.nsecs)


class Replay(unittest.TestCase):

    @classmethod
    def setUpClass(cls):
        cls.data = rospy.get_param('~test_data')
        cls.model_path = os.path.join(cls.data, 'small.tbnpb')
        cls.params = os.path.join(rospkg.RosPack().get_path('tbnpb_learning'), 'config', 'updater.yaml')
        found = roslib.packages.find_node('tbnpb_learning', 'replay')
        assert found, 'no replay executable in tbnpb_learning'
        cls.replay_bin = found[0]
        cls.tmp = tempfile.mkdtemp(prefix='tbnpb_replay_test_')
        cls.bag_path = os.path.join(cls.tmp, 'run.bag')
        cls.lock = threading.Lock()
        cls.acks = []
        cls.states = {ns: [] for ns in NODES.values()}
        cls.estimates = {ns: [] for ns in NODES.values()}
        cls.bag = rosbag.Bag(cls.bag_path, 'w')
        rospy.Subscriber('/lock_step/ack', LockStepAck, cls.on_ack)
        for ns in NODES.values():
            rospy.Subscriber(ns + '/grasping_state', GraspingState, cls.on_output, (ns, 'grasping_state'))
            rospy.Subscriber(ns + '/estimated_tool_tip', PointStamped, cls.on_output, (ns, 'estimated_tool_tip'))
        rospy.wait_for_service('/tbnpb/learning/get_model_info', timeout=TIMEOUT)
        cls.joint_names = list(rospy.ServiceProxy('/tbnpb/learning/get_model_info', GetModelInfo)().joint_names)
        cls.js_pub = rospy.Publisher('/joint_states', JointState, queue_size=100)
        cls.tip_pub = rospy.Publisher('/tool_tip/measured', PointStamped, queue_size=100)
        # and `rosbag record`, as on a robot, beside the test's own bag
        cls.recorded_path = os.path.join(cls.tmp, 'recorded.bag')
        recorder = subprocess.Popen(['rosbag', 'record', '-O', cls.recorded_path] + RECORDED +
                                    ['__name:=' + RECORDER], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        try:
            deadline = time.time() + TIMEOUT
            while time.time() < deadline and (cls.js_pub.get_num_connections() < 2 or
                                              cls.tip_pub.get_num_connections() < 2 or
                                              not all(cls.states.values()) or not cls.recording()):
                time.sleep(0.05)
            assert cls.js_pub.get_num_connections() >= 2 and cls.tip_pub.get_num_connections() >= 2, \
                'the two learning nodes do not subscribe to /joint_states and /tool_tip/measured'
            assert all(cls.states.values()), 'no latched grasping state from %s' % cls.states
            assert cls.recording(), 'rosbag record does not subscribe to %s' % RECORDED
            time.sleep(0.5)  # (record's connections to the publishers: the master knows of them first)
            cls.record_stream()
        finally:
            recorder.send_signal(signal.SIGINT)
            try:
                recorder.wait(timeout=30)
            except subprocess.TimeoutExpired:
                recorder.kill()
                recorder.wait()
        with cls.lock:
            cls.bag.close()
            cls.bag = None

    @classmethod
    def recording(cls):
        """Whether rosbag record subscribes to every topic it is to record (the master's word)."""
        _, subscribers, _ = rosgraph.Master('/test_replay').getSystemState()
        subscribed = {topic for topic, nodes in subscribers if '/' + RECORDER in nodes}
        return set(RECORDED) <= subscribed

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.tmp, ignore_errors=True)

    @classmethod
    def on_ack(cls, msg):
        with cls.lock:
            cls.acks.append(msg)

    @classmethod
    def on_output(cls, msg, args):
        ns, name = args
        with cls.lock:
            (cls.states if name == 'grasping_state' else cls.estimates)[ns].append(msg)
            if cls.bag is not None:
                cls.bag.write(ns + '/' + name, msg, rospy.Time.now())

    @classmethod
    def send(cls, topic, pub, msg, name):
        """Publishes msg (written into the bag at the time it goes out), waits until both nodes
        acknowledged it and their outputs for it came; the outputs each node passed on."""
        with cls.lock:
            start = len(cls.acks)
            cls.bag.write(topic, msg, rospy.Time.now())
            pub.publish(msg)
        stamp = msg.header.stamp
        deadline = time.time() + TIMEOUT
        acked = {}
        while time.time() < deadline and len(acked) < len(NODES):
            with cls.lock:
                for a in cls.acks[start:]:
                    if a.node in NODES and a.input == name and a.stamp == stamp:
                        acked[a.node] = list(a.passed_on)
            time.sleep(0.002)
        assert len(acked) == len(NODES), 'not acknowledged by %s: %s %s' % (
            set(NODES) - set(acked), name, stamp.to_sec())
        for node, passed in acked.items():
            ns = NODES[node]
            for output, store in (('grasping_state', cls.states), ('estimated_tip', cls.estimates)):
                if output not in passed:
                    continue
                while time.time() < deadline:
                    with cls.lock:
                        if [m for m in store[ns] if m.header.stamp == stamp]:
                            break
                    time.sleep(0.002)
                else:
                    raise AssertionError('%s passed on %s for %s but it never came' % (node, output, stamp.to_sec()))
        return acked

    @classmethod
    def joint_state(cls, t, u, names=None):
        """A joint state of the model's joints and the head's (ignored), or of `names`."""
        if names is None:
            names, u = list(cls.joint_names) + ['head_pan_joint'], list(u) + [0.0]
        return cls.send('/joint_states', cls.js_pub,
                        JointState(header=rospy.Header(stamp=t), name=list(names), position=list(u)), 'joint_states')

    @classmethod
    def tip(cls, t, x, frame='base_link'):
        msg = PointStamped(header=rospy.Header(stamp=t, frame_id=frame))
        msg.point.x, msg.point.y, msg.point.z = x
        return cls.send('/tool_tip/measured', cls.tip_pub, msg, 'tip')

    @classmethod
    def record_stream(cls):
        samples = load_samples(os.path.join(cls.data, 'kinematic.csv'))
        # one grasp, then another whose tips are also 1.5 m higher: the test's small model is off by
        # 0.1-0.4 m over the joint range, which a grasp change of the kinematic data alone does not
        # stand out of; this one the Gauss-Newton updater's change test detects
        stream = [s for s in samples if s[0] == 'l500_phi0'][:16] + [
            (s[0], s[1], [s[2][0], s[2][1], s[2][2] + 1.5]) for s in samples if s[0] == 'l700_phi60'][:16]
        now = rospy.Time.now()
        base = now - rospy.Duration(1800.0)
        cls.tip(now - rospy.Duration(STALE_AGE), stream[0][2])  # refused: stale
        turns = [cls.joint_names.index(j) for j in CONTINUOUS]
        for k, (_, u, x) in enumerate(stream):
            t = base + rospy.Duration(k * STEP)
            if k % 4 == 1:  # a real PR2's continuous joints, whole turns away from the trained range
                u = list(u)
                u[turns[0]] += 2 * math.pi
                u[turns[1]] -= 4 * math.pi
            cls.joint_state(t, u)
            if k % 3 == 0:  # 60 ms later: throttled (10 Hz by the stamps), nearer to no tip
                cls.joint_state(t + rospy.Duration(0.06), [v + 0.002 for v in u])
            tip_t = t + rospy.Duration(0.02)
            if k == 5:
                cls.tip(t + rospy.Duration(0.2), x)  # 0.14 s after the nearest joint state: unpaired
            if k == 7:
                cls.tip(tip_t, [x[0], float('nan'), x[2]])  # refused: NaN
            if k == 9:
                cls.tip(tip_t, x, frame='no_such_frame')  # refused: tf
            if k == 11:
                cls.joint_state(t + rospy.Duration(0.01), [0.0], names=['head_tilt_joint'])  # foreign: ignored
                # refused: a joint missing
                cls.joint_state(t + rospy.Duration(0.012), u[:-1], names=cls.joint_names[:-1])
            cls.tip(tip_t, x)
            if k == 3:
                cls.tip(tip_t, x)  # refused: not newer
            if k in (13, 20):
                # 0.15 s later the arm has moved 0.01 rad a joint: paired, not collected (C_collect)
                cls.joint_state(t + rospy.Duration(0.15), [v + 0.01 for v in u])
                cls.tip(t + rospy.Duration(0.16), x)

    def run_replay(self, args, out, bag=None):
        cmd = [self.replay_bin, bag or self.bag_path, '--model', self.model_path, '--params', self.params,
               '--max_tip_age', str(MAX_TIP_AGE), '--out', out] + args
        return subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, universal_newlines=True,
                              timeout=120)

    def check_node(self, ns, args, bag=None):
        out = os.path.join(self.tmp, ns.strip('/') + ('_recorded' if bag else ''))
        r = self.run_replay(args, out, bag)
        self.assertEqual(r.returncode, 0, 'replay failed:\n%s\n%s' % (r.stdout, r.stderr))
        rospy.loginfo('replay for %s:\n%s', ns, r.stdout)
        self.assertIn('per recorded minute', r.stdout)
        rows = read_csv(os.path.join(out, 'trajectory.csv'))
        collected = [row for row in rows if row['collected'] == '1']
        with self.lock:
            # those of the collected samples (the node publishes p at its start too: samples_collected 0)
            states = [s for s in self.states[ns] if s.samples_collected > 0]
            estimates = list(self.estimates[ns])
        dim_p = len(states[0].p)
        # p after every collected sample: the node published one grasping state for each, stamped
        # with the tip's stamp
        self.assertGreaterEqual(len(states), 10, 'the stream collected too few samples')
        self.assertEqual([row['stamp'] for row in collected], [stamp_text(s.header.stamp) for s in states])
        changes = 0
        largest = {'p': 0.0, 'estimate': 0.0}
        for row, s in zip(collected, states):
            p = [float(row['p%d' % i]) for i in range(dim_p)]
            d = max(abs(a - b) for a, b in zip(p, s.p))
            largest['p'] = max(largest['p'], d)
            self.assertLess(d, TOLERANCE, 'p at %s: replay %s, node %s' % (row['stamp'], p, list(s.p)))
            self.assertEqual(int(row['update_count']), s.update_count, row['stamp'])
            self.assertEqual(int(row['buffered_samples']), s.buffered_samples, row['stamp'])
            self.assertEqual(int(row['samples_collected']), s.samples_collected, row['stamp'])
            changes += int(row['grasp_change'])
            self.assertEqual(changes, s.grasp_changes, row['stamp'])
        self.assertGreaterEqual(states[-1].update_count, 3, 'the stream ran too few updates')
        # every estimate the node published, at the same stamps
        est = read_csv(os.path.join(out, 'estimates.csv'))
        self.assertGreater(len(estimates), 10)
        self.assertEqual([e['stamp'] for e in est], [stamp_text(m.header.stamp) for m in estimates])
        for e, m in zip(est, estimates):
            d = max(abs(float(e['x']) - m.point.x), abs(float(e['y']) - m.point.y), abs(float(e['z']) - m.point.z))
            largest['estimate'] = max(largest['estimate'], d)
            self.assertLess(d, TOLERANCE, 'estimate at %s: %s against the node\'s %s' % (e['stamp'], e, m.point))
        rospy.loginfo('replay of %s (%s): %d samples, %d estimates; largest differences from the node: p %.3g, '
                      'estimate %.3g m', ns, bag or self.bag_path, len(states), len(estimates), largest['p'],
                      largest['estimate'])
        with open(os.path.join(out, 'summary.json')) as f:
            summary = json.load(f)
        # the refusals the stream was made with, each once
        self.assertEqual(summary['tips_refused'], {'stale': 1, 'unpaired': 1, 'nan': 1, 'tf': 1, 'not_newer': 1})
        self.assertEqual((summary['commands_refused'], summary['commands_foreign']), (1, 1))
        self.assertEqual(summary['samples_collected'], len(states))
        self.assertEqual(summary['estimates_published'], len(estimates))
        self.assertEqual(summary['tips_paired'], len(rows))
        self.assertEqual(summary['tips_paired'] - summary['samples_collected'], 2, 'the two tips of a still arm')
        self.assertTrue(math.isfinite(summary['error_mean_m']) and summary['error_mean_m'] > 0)
        return summary, states

    def test_1_paper_updater(self):
        summary, states = self.check_node('/tbnpb', ['--initial_label', 'l500_phi0'] + CONTINUOUS_ARG)
        self.assertEqual(states[-1].update_mode, 'p')

    def test_2_gauss_newton_with_change_detection(self):
        # p at the start from the bag's latched grasping state (the node's initial_label)
        args = ['--mode', 'gauss_newton', '--change_detection', 'true', '--initial-from-bag', '--state-topic',
                '/tbnpb_gn/grasping_state']
        summary, states = self.check_node('/tbnpb_gn', args)
        self.assertEqual(states[-1].update_mode, 'gauss_newton')
        self.assertGreaterEqual(summary['grasp_changes'], 1, 'the grasp change of the stream was not detected')

    def assert_refused(self, args, bag=None, message=''):
        out = os.path.join(self.tmp, 'refused')
        cmd = [self.replay_bin, bag or self.bag_path, '--model', self.model_path, '--out', out] + args
        r = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, universal_newlines=True, timeout=60)
        self.assertNotEqual(r.returncode, 0, 'replay %s succeeded:\n%s' % (args, r.stdout))
        self.assertIn(message, r.stderr)
        self.assertNotIn('Traceback', r.stderr)
        self.assertFalse(os.path.exists(out) and os.listdir(out), 'files written: %s' % (
            os.listdir(out) if os.path.exists(out) else None))

    def test_4_a_bag_of_rosbag_record(self):
        # the same run as `rosbag record` saw it: its receipt times for the nodes' clock, its order (each input
        # went out only after both nodes had taken the last, so no two came within the transport's delay)
        self.assertTrue(os.path.exists(self.recorded_path), 'rosbag record left no bag')
        for ns, args in (('/tbnpb', ['--initial_label', 'l500_phi0'] + CONTINUOUS_ARG),
                         ('/tbnpb_gn', ['--mode', 'gauss_newton', '--change_detection', 'true', '--initial-from-bag',
                                        '--state-topic', '/tbnpb_gn/grasping_state'])):
            self.check_node(ns, args, bag=self.recorded_path)

    def test_5_the_wrap_matters(self):
        # without the node's continuous joints the replay takes the unwrapped angles: other estimates
        out = os.path.join(self.tmp, 'unwrapped')
        r = self.run_replay(['--initial_label', 'l500_phi0'], out)
        self.assertEqual(r.returncode, 0, r.stderr)
        est = read_csv(os.path.join(out, 'estimates.csv'))
        with self.lock:
            node = list(self.estimates['/tbnpb'])
        self.assertEqual(len(est), len(node))
        worst = max(max(abs(float(e['x']) - m.point.x), abs(float(e['y']) - m.point.y), abs(float(e['z']) - m.point.z))
                    for e, m in zip(est, node))
        self.assertGreater(worst, 1e-3, 'the unwrapped angles gave the node\'s estimates: the stream tests no wrap')

    def test_3_bad_input_is_refused_with_the_reason(self):
        self.assert_refused([], bag=os.path.join(self.tmp, 'none.bag'), message='cannot read the bag')
        # cut short: the first half of the bag
        cut = os.path.join(self.tmp, 'cut.bag')
        with open(self.bag_path, 'rb') as f:
            data = f.read()
        with open(cut, 'wb') as f:
            f.write(data[:len(data) // 2])
        self.assert_refused([], bag=cut, message='bag')
        self.assert_refused(['--tip-topic', '/no/such/tip'], message='the bag has no /no/such/tip')
        self.assert_refused(['--joint-states-topic', '/tool_tip/measured'],
                            message='holds geometry_msgs/PointStamped')
        notamodel = os.path.join(self.data, 'kinematic.csv')
        out = os.path.join(self.tmp, 'refused')
        r = subprocess.run([self.replay_bin, self.bag_path, '--model', notamodel, '--out', out],
                           stdout=subprocess.PIPE, stderr=subprocess.PIPE, universal_newlines=True, timeout=60)
        self.assertEqual(r.returncode, 1, r.stderr)
        self.assertIn('cannot load the model', r.stderr)
        # another robot's model: none of the bag's joint states names its joints
        self.assert_refused(['--joint_names', '[%s]' % ', '.join('j%d' % i for i in range(7))],
                            message="names the model's joints")
        self.assert_refused(['--mode', 'sideways'], message='sideways')
        self.assert_refused(['--no-such-option', '1'], message='unknown option')
        self.assert_refused(['--initial_label', 'l1000_phi90'], message='not a trained state')


if __name__ == '__main__':
    rospy.init_node('test_replay')
    rostest.rosrun('tbnpb_learning', 'replay', Replay)
