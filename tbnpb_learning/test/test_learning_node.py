#!/usr/bin/python3
"""The learning node's services, online updater and error handling."""
import csv
import math
import os
import struct
import threading
import unittest
import zlib

import numpy as np
import rospy
import rostest
from dynamic_reconfigure.client import Client as ReconfigureClient
from geometry_msgs.msg import PointStamped
from sensor_msgs.msg import JointState
from std_srvs.srv import Trigger

from tbnpb_msgs.msg import GraspingState, ToolTipSample
from tbnpb_msgs.srv import EstimateToolTip, GetModelInfo, SetParametricBias, UpdateGraspingState
from visualization_msgs.msg import Marker, MarkerArray

TIMEOUT = 10.0  # [s] per wait: every answer comes in milliseconds
NS = '/tbnpb/learning/'
INITIAL_LABEL = 'l500_phi0'  # learning_node.test's initial_label: each test starts from its p
# The node's network runs in float32 (tbnpb_core/types.h), the test's below in float64 from
# the same float32 weights: they differ by rounding alone, measured at most 5.4e-7 m on the tip
# and 6e-7 m/rad on dx/du over 675 (u, p) of the test data; the bounds are ten times that
# (another model, another p or a wrong input differ by centimetres).
TIP_TOLERANCE = 1e-5  # [m]
JACOBIAN_TOLERANCE = 1e-5  # [m/rad]


def load_samples(path):
    with open(path) as f:
        rows = list(csv.reader(f))
    header, rows = rows[0], rows[1:]
    n_u = len(header) - 4
    return [(r[0], [float(v) for v in r[1:1 + n_u]], [float(v) for v in r[1 + n_u:]]) for r in rows]


def read_model(path):
    """A model file read independently of the node (the layout of tbnpb_core/src/model_io.cpp,
    little-endian): sizes, normalisation, float32 weights (column-major, out x in), the PB table
    and the metadata; the CRC-32 checked."""
    with open(path, 'rb') as f:
        data = f.read()
    assert data[:8] == b'TBNPBMDL', '%s: no TBNPBMDL magic' % path
    body = data[:-4]
    assert zlib.crc32(body) == struct.unpack('<I', data[-4:])[0], '%s: checksum mismatch' % path
    pos = [8]

    def take(fmt, n=1):
        v = struct.unpack_from('<%d%s' % (n, fmt), body, pos[0])
        pos[0] += struct.calcsize('<%d%s' % (n, fmt))
        return list(v)

    def text():
        n = take('I')[0]
        pos[0] += n
        return body[pos[0] - n:pos[0]].decode()

    m = {}
    m['version'], m['scalar_size'], m['dim_u'], m['dim_p'] = take('I', 4)
    assert m['scalar_size'] == 4, 'float32 weights expected'
    m['activation'] = text()
    m['layer_sizes'] = take('I', take('I')[0])
    m['frame_id'] = text()
    m['joint_names'] = [text() for _ in range(take('I')[0])]
    n_in = m['dim_u'] + m['dim_p']
    m['input_mean'], m['input_std'] = np.array(take('d', n_in)), np.array(take('d', n_in))
    m['output_mean'], m['output_std'] = np.array(take('d', 3)), np.array(take('d', 3))
    m['layers'] = []
    for n_from, n_to in zip(m['layer_sizes'][:-1], m['layer_sizes'][1:]):
        w = np.array(take('f', n_from * n_to), dtype=np.float64).reshape((n_to, n_from), order='F')
        m['layers'].append((w, np.array(take('f', n_to), dtype=np.float64)))
    m['labels'], m['pb_table'] = [], []
    for _ in range(take('I')[0]):
        m['labels'].append(text())
        m['pb_table'] += take('d', m['dim_p'])
    m['metadata'] = {text(): text() for _ in range(take('I')[0])}
    assert pos[0] == len(body), '%s: %d bytes after the metadata' % (path, len(body) - pos[0])
    return m


def state_file_p(path):
    """p in a learning node state file ('p: [a, b]'), None without one."""
    if not os.path.exists(path):
        return None
    with open(path) as f:
        for line in f:
            if line.startswith('p:'):
                return [float(v) for v in line[line.index('[') + 1:line.index(']')].split(',')]
    return None


def pb_of(model, label):
    k = model['labels'].index(label)
    return model['pb_table'][k * model['dim_p']:(k + 1) * model['dim_p']]


def predict(model, u, p):
    """h(u, p) [m] and dx/du (3 x dim u) [m/rad] of a read_model(): tanh hidden layers, a linear
    output, the input and output normalised as the model file says."""
    x = (np.concatenate([u, p]) - model['input_mean']) / model['input_std']
    d = np.diag(1.0 / model['input_std'])  # d(layer input) / d(u, p)
    for k, (w, b) in enumerate(model['layers']):
        x, d = w @ x + b, w @ d
        if k + 1 < len(model['layers']):
            x = np.tanh(x)
            d = (1.0 - x * x)[:, None] * d
    return x * model['output_std'] + model['output_mean'], (model['output_std'][:, None] * d)[:, :model['dim_u']]


def mean_residual(model, samples, p):
    """The updater's loss: the mean of |h(u, p) - x| over the samples [m]."""
    return float(np.mean([np.linalg.norm(predict(model, s[1], p)[0] - np.array(s[2])) for s in samples]))


class LearningNode(unittest.TestCase):

    @classmethod
    def setUpClass(cls):
        cls.data = rospy.get_param('~test_data')
        cls.samples = load_samples(os.path.join(cls.data, 'kinematic.csv'))
        for name in ('estimate', 'update', 'set_parametric_bias', 'get_model_info', 'save_state'):
            rospy.wait_for_service(NS + name, timeout=TIMEOUT)
        cls.estimate = rospy.ServiceProxy(NS + 'estimate', EstimateToolTip)
        cls.update = rospy.ServiceProxy(NS + 'update', UpdateGraspingState)
        cls.set_pb = rospy.ServiceProxy(NS + 'set_parametric_bias', SetParametricBias)
        cls.info = rospy.ServiceProxy(NS + 'get_model_info', GetModelInfo)()
        cls.model = read_model(os.path.join(cls.data, 'small.tbnpb'))
        # the node's starting p, where the update service's reset goes back to: the state file's
        # (learning_node.test's ~state_path, read at start-up; written again after online
        # updates, on save_state and at shutdown, none of which ran yet) or, without one, the
        # initial label's
        cls.state_path = os.path.join(cls.data, 'learning_node_test.state')
        cls.starting_p = state_file_p(cls.state_path) or pb_of(cls.model, INITIAL_LABEL)
        cls.state = None
        cls.state_event = threading.Event()
        rospy.Subscriber('/tbnpb/grasping_state', GraspingState, cls.on_state)
        # the updater's configuration the node started with, restored before each test
        cls.reconfigure = ReconfigureClient(NS.rstrip('/'), timeout=TIMEOUT)
        names = [d['name'] for d in cls.reconfigure.get_parameter_descriptions()]
        config = cls.reconfigure.get_configuration(timeout=TIMEOUT)
        cls.initial_config = {n: config[n] for n in names}

    def setUp(self):
        # Each test starts from the same state, whichever ran before it (unittest runs them in
        # name order; each must pass alone): the starting configuration, p of the initial label,
        # an empty buffer.
        self.reconfigure.update_configuration(self.initial_config)
        r = self.set_pb(p=[], label=INITIAL_LABEL, clear_buffer=True)
        self.assertTrue(r.success, r.message)
        self.assertEqual(list(r.p), pb_of(self.model, INITIAL_LABEL))

    @classmethod
    def on_state(cls, msg):
        cls.state = msg
        cls.state_event.set()

    def of_label(self, label, n):
        return [s for s in self.samples if s[0] == label][:n]

    def sample_msg(self, s, frame='base_link'):
        m = ToolTipSample()
        m.header.frame_id = frame
        m.joint_names = list(self.info.joint_names)
        m.u = list(s[1])  # a copy: tests modify it
        m.tip.x, m.tip.y, m.tip.z = s[2]
        return m

    def wait_state(self, pred, what):
        deadline = rospy.Time.now() + rospy.Duration(TIMEOUT)
        while rospy.Time.now() < deadline:
            if self.state is not None and pred(self.state):
                return self.state
            rospy.sleep(0.05)
        self.fail('grasping state never showed %s (last: %s)' % (what, self.state))

    def test_1_model_info(self):
        i = self.info
        self.assertTrue(i.success, i.message)
        self.assertEqual((i.dim_u, i.dim_p), (7, 2))
        self.assertEqual(list(i.layer_sizes), [9, 64, 64, 3])
        self.assertEqual(len(i.labels), 9)
        self.assertEqual(len(i.pb_table), 18)
        self.assertEqual(i.joint_names[0], 'r_shoulder_pan_joint')
        self.assertTrue(i.model_path.endswith('small.tbnpb'))
        # what the node reports is what the file holds
        m = self.model
        self.assertEqual((i.dim_u, i.dim_p, list(i.layer_sizes)), (m['dim_u'], m['dim_p'], m['layer_sizes']))
        self.assertEqual(list(i.labels), m['labels'])
        self.assertEqual(list(i.pb_table), m['pb_table'])
        self.assertEqual(list(i.joint_names), m['joint_names'])

    def test_2_estimate_and_bad_requests(self):
        u = self.samples[0][1]
        r = self.estimate(u=u, p=[])
        self.assertTrue(r.success, r.message)
        self.assertEqual(len(r.jacobian), 21)
        self.assertEqual(r.frame_id, 'base_link')
        self.assertTrue(all(math.isfinite(v) for v in r.jacobian))
        # the current p (the initial label's), and h(u, p) and dx/du of the model file at it
        self.assertEqual(list(r.p), pb_of(self.model, INITIAL_LABEL))
        tip, jac = predict(self.model, u, r.p)
        self.assertLess(np.abs(np.array([r.tip.x, r.tip.y, r.tip.z]) - tip).max(), TIP_TOLERANCE,
                        'estimate %s, the model file gives %s' % (r.tip, tip))
        self.assertLess(np.abs(np.array(r.jacobian).reshape(3, 7) - jac).max(), JACOBIAN_TOLERANCE)
        # a p of the request is used instead, and answered back
        other = pb_of(self.model, 'l700_phi60')
        r_other = self.estimate(u=u, p=other)
        self.assertTrue(r_other.success, r_other.message)
        self.assertEqual(list(r_other.p), other)
        tip_other = predict(self.model, u, other)[0]
        self.assertLess(np.abs(np.array([r_other.tip.x, r_other.tip.y, r_other.tip.z]) - tip_other).max(),
                        TIP_TOLERANCE)
        self.assertGreater(np.linalg.norm(tip_other - tip), 0.01, 'the two grasps give nearly the same tip')
        # the Jacobian predicts a small step (tolerance: the network's curvature over 1e-3 rad)
        du = [0.0] * 7
        du[1] = 1e-3
        r2 = self.estimate(u=[a + b for a, b in zip(u, du)], p=list(r.p))
        pred = [r.tip.x + r.jacobian[1] * 1e-3, r.tip.y + r.jacobian[8] * 1e-3, r.tip.z + r.jacobian[15] * 1e-3]
        for a, b in zip(pred, (r2.tip.x, r2.tip.y, r2.tip.z)):
            self.assertAlmostEqual(a, b, delta=1e-5)
        bad = self.estimate(u=u[:6], p=[])
        self.assertFalse(bad.success)
        self.assertIn('6 values', bad.message)
        bad = self.estimate(u=[float('nan')] + u[1:], p=[])
        self.assertFalse(bad.success)
        self.assertIn('NaN', bad.message)
        bad = self.estimate(u=u, p=[1.0])
        self.assertFalse(bad.success)

    def test_3_set_parametric_bias(self):
        k = list(self.info.labels).index('l700_phi30')
        r = self.set_pb(p=[], label='l700_phi30', clear_buffer=True)
        self.assertTrue(r.success, r.message)
        self.assertEqual(list(r.p), list(self.info.pb_table[2 * k:2 * k + 2]))
        bad = self.set_pb(p=[], label='l999_phi0', clear_buffer=False)
        self.assertFalse(bad.success)
        self.assertIn('l999_phi0', bad.message)
        self.assertEqual(list(bad.p), list(r.p), 'a refused request changed p')
        bad = self.set_pb(p=[0.0, float('inf')], label='', clear_buffer=False)
        self.assertFalse(bad.success)
        self.wait_state(lambda s: list(s.p) == list(r.p) and s.nearest_label == 'l700_phi30', 'p of l700_phi30')
        # estimates use it from now on
        u = self.samples[0][1]
        est = self.estimate(u=u, p=[])
        self.assertEqual(list(est.p), list(r.p))
        self.assertLess(np.abs(np.array([est.tip.x, est.tip.y, est.tip.z]) - predict(self.model, u, r.p)[0]).max(),
                        TIP_TOLERANCE)

    def test_4_update_service(self):
        truth = self.of_label('l500_phi60', 20)
        p0 = pb_of(self.model, INITIAL_LABEL)
        before = self.update(samples=[], reset=False, run_update=False)
        self.assertTrue(before.success, before.message)
        self.assertEqual(before.buffered_samples, 0)
        self.assertEqual(list(before.p), p0)
        self.assertTrue(math.isnan(before.loss_before), 'an empty buffer has no residual: %g' % before.loss_before)
        ok = self.update(samples=[self.sample_msg(s) for s in truth], reset=False, run_update=True)
        self.assertTrue(ok.success, ok.message)
        self.assertEqual(ok.buffered_samples, 20)
        self.assertLess(ok.loss_after, ok.loss_before)
        # the losses are the model file's mean residual over the 20 samples, at p0 and at the new p
        self.assertAlmostEqual(ok.loss_before, mean_residual(self.model, truth, p0), delta=TIP_TOLERANCE)
        self.assertAlmostEqual(ok.loss_after, mean_residual(self.model, truth, ok.p), delta=TIP_TOLERANCE)
        self.assertNotEqual(list(ok.p), p0)
        for _ in range(5):
            last = self.update(samples=[], reset=False, run_update=True)
        self.assertLess(last.loss_after, ok.loss_after, 'further updates did not lower the residual')
        # a bad sample anywhere refuses the whole request and changes nothing
        samples = [self.sample_msg(s) for s in truth[:3]]
        samples[1].u[2] = float('nan')
        bad = self.update(samples=samples, reset=False, run_update=True)
        self.assertFalse(bad.success)
        self.assertIn('sample 1', bad.message)
        self.assertEqual(bad.buffered_samples, 20)
        self.assertEqual(list(bad.p), list(last.p))
        unknown = self.update(samples=[self.sample_msg(truth[0], frame='no_such_frame')], reset=False, run_update=False)
        self.assertFalse(unknown.success)
        self.assertIn('no_such_frame', unknown.message)
        reset = self.update(samples=[], reset=True, run_update=False)
        self.assertTrue(reset.success)
        self.assertEqual(reset.buffered_samples, 0)
        self.assertEqual(list(reset.p), self.starting_p, 'reset did not go back to the starting p')
        self.assertNotEqual(list(reset.p), list(last.p), 'reset left the adapted p')

    def test_5_online_pairing(self):
        self.set_pb(p=[], label='l500_phi0', clear_buffer=True)
        first = self.wait_state(lambda s: s.buffered_samples == 0, 'an empty buffer')
        start, collected0 = first.update_count, first.samples_collected
        # the node publishes the state on set_parametric_bias too: that is no sample (read from the
        # state that call published, stamped after it was made)
        called = rospy.Time.now()
        self.set_pb(p=[], label='l500_phi0', clear_buffer=True)
        self.assertEqual(self.wait_state(lambda s: s.header.stamp >= called and s.buffered_samples == 0,
                                         'the state published by set_parametric_bias').samples_collected, collected0)
        js = rospy.Publisher('/joint_states', JointState, queue_size=10)
        tips = rospy.Publisher('/tool_tip/measured', PointStamped, queue_size=10)
        estimates = []
        rospy.Subscriber('/tbnpb/estimated_tool_tip', PointStamped, estimates.append)
        deadline = rospy.Time.now() + rospy.Duration(TIMEOUT)
        while (js.get_num_connections() == 0 or tips.get_num_connections() == 0) and rospy.Time.now() < deadline:
            rospy.sleep(0.05)
        self.assertGreater(tips.get_num_connections(), 0, 'the node does not subscribe to /tool_tip/measured')
        stream = self.of_label('l500_phi60', 14)
        for i, s in enumerate(stream):
            now = rospy.Time.now()
            js.publish(JointState(name=list(self.info.joint_names) + ['head_pan_joint'], position=s[1] + [0.0],
                                  header=rospy.Header(stamp=now)))
            rospy.sleep(0.05)
            tip = PointStamped(header=rospy.Header(stamp=now, frame_id='base_link'))
            tip.point.x, tip.point.y, tip.point.z = s[2]
            if i == 5:
                tip.header.frame_id = 'unknown_frame'  # refused with a warning, not collected
            tips.publish(tip)
            rospy.sleep(0.1)
        st = self.wait_state(lambda s: s.buffered_samples == 13, '13 buffered samples (one tip in an unknown frame)')
        # 13 > N_thre = 10: updates ran for samples 11..13
        self.assertTrue(st.updater_active)
        self.assertEqual(st.update_count - start, 3)
        self.assertEqual(st.samples_collected - collected0, 13)
        self.assertTrue(math.isfinite(st.mean_residual))
        self.assertGreater(len(estimates), 0, 'no estimated tip published')
        self.assertEqual(estimates[-1].header.frame_id, 'base_link')
        # the published estimate is h(u, p) of the model file at the last joint state and the
        # current p: one more joint state (after the 10 Hz throttle), with its own stamp
        current = self.estimate(u=stream[0][1], p=[])
        self.assertEqual(list(current.p), list(st.p), 'p moved after the stream ended')
        rospy.sleep(0.2)
        stamp = rospy.Time.now()
        js.publish(JointState(name=list(self.info.joint_names), position=stream[0][1],
                              header=rospy.Header(stamp=stamp)))
        deadline = rospy.Time.now() + rospy.Duration(TIMEOUT)
        while not [e for e in estimates if e.header.stamp == stamp] and rospy.Time.now() < deadline:
            rospy.sleep(0.05)
        mine = [e for e in estimates if e.header.stamp == stamp]
        self.assertEqual(len(mine), 1, 'no estimate for the joint state stamped %s' % stamp.to_sec())
        expected = predict(self.model, stream[0][1], st.p)[0]
        self.assertLess(np.abs(np.array([mine[0].point.x, mine[0].point.y, mine[0].point.z]) - expected).max(),
                        TIP_TOLERANCE, 'published %s, the model file gives %s' % (mine[0].point, expected))

    def test_6_reconfigure(self):
        client = ReconfigureClient(NS.rstrip('/'), timeout=TIMEOUT)
        client.update_configuration({'n_max': 7})
        self.wait_state(lambda s: s.buffer_capacity == 7 and s.buffered_samples <= 7, 'N_max 7')
        client.update_configuration({'mode': 'W'})
        self.wait_state(lambda s: s.update_mode == 'W', 'mode W')
        client.update_configuration({'n_max': 20, 'mode': 'p'})
        self.wait_state(lambda s: s.buffer_capacity == 20 and s.update_mode == 'p', 'N_max 20, mode p')

    def test_6b_gauss_newton_mode_gives_the_confidence_of_p(self):
        client = ReconfigureClient(NS.rstrip('/'), timeout=TIMEOUT)
        client.update_configuration({'mode': 'gauss_newton'})
        try:
            self.wait_state(lambda s: s.update_mode == 'gauss_newton', 'mode gauss_newton')
            self.set_pb(p=[], label='l500_phi0', clear_buffer=True)
            truth = self.of_label('l500_phi60', 20)
            few = self.update(samples=[self.sample_msg(s) for s in truth[:6]], reset=False, run_update=True)
            self.assertTrue(few.success, few.message)
            st = self.wait_state(lambda s: len(s.p_covariance) == 4, 'a 2 x 2 covariance of p')
            cov_few = st.p_covariance
            many = self.update(samples=[self.sample_msg(s) for s in truth[6:]], reset=False, run_update=True)
            self.assertTrue(many.success, many.message)
            self.assertLess(many.loss_after, many.loss_before)
            st = self.wait_state(lambda s: len(s.p_covariance) == 4 and list(s.p_covariance) != list(cov_few),
                                 'the covariance after 20 samples')
            cov = st.p_covariance
            self.assertTrue(all(math.isfinite(v) for v in cov), cov)
            self.assertGreater(cov[0], 0.0)
            self.assertGreater(cov[3], 0.0)
            self.assertAlmostEqual(cov[1], cov[2], places=12)
            # 20 samples of one grasp determine p better than 6 (Kinematic data: no noise)
            self.assertLess(cov[0] + cov[3], cov_few[0] + cov_few[3])
            est = self.estimate(u=truth[0][1], p=[])
            self.assertTrue(est.success, est.message)
            self.assertEqual(len(est.tip_covariance), 9)
            self.assertTrue(all(est.tip_covariance[4 * k] >= 0.0 for k in range(3)), est.tip_covariance)
            # the request's own p has no covariance
            self.assertEqual(len(self.estimate(u=truth[0][1], p=list(est.p)).tip_covariance), 0)
        finally:
            client.update_configuration({'mode': 'p'})
            self.wait_state(lambda s: s.update_mode == 'p' and len(s.p_covariance) == 0, 'mode p again')

    def test_6c_the_estimated_tip_marker_shows_its_confidence(self):
        # rviz: the 2-sigma ellipsoid of J_p Sigma_p J_p^T around the estimated tip (ns
        # tbnpb_tool_tip, id 3) with the Gauss-Newton updater's covariance; removed without one
        arrays = []
        rospy.Subscriber('/tbnpb/markers', MarkerArray, arrays.append)
        js = rospy.Publisher('/joint_states', JointState, queue_size=10)
        deadline = rospy.Time.now() + rospy.Duration(TIMEOUT)
        while js.get_num_connections() == 0 and rospy.Time.now() < deadline:
            rospy.sleep(0.05)
        u = self.of_label('l500_phi60', 1)[0][1]

        def confidence_marker():
            """The id-3 marker of a MarkerArray published after a joint state sent now."""
            del arrays[:]
            end = rospy.Time.now() + rospy.Duration(TIMEOUT)
            while rospy.Time.now() < end:
                js.publish(JointState(name=list(self.info.joint_names), position=u,
                                      header=rospy.Header(stamp=rospy.Time.now())))
                rospy.sleep(0.15)  # past the node's 10 Hz estimate throttle
                found = [m for a in list(arrays) for m in a.markers if m.ns == 'tbnpb_tool_tip' and m.id == 3]
                if found:
                    return found[-1]
            self.fail('no tip confidence marker on /tbnpb/markers')

        # mode p: no covariance, the marker is removed
        self.assertEqual(confidence_marker().action, Marker.DELETE)
        client = ReconfigureClient(NS.rstrip('/'), timeout=TIMEOUT)
        client.update_configuration({'mode': 'gauss_newton'})
        try:
            self.wait_state(lambda s: s.update_mode == 'gauss_newton', 'mode gauss_newton')
            res = self.update(samples=[self.sample_msg(s) for s in self.of_label('l500_phi60', 20)], reset=False,
                              run_update=True)
            self.assertTrue(res.success, res.message)
            self.wait_state(lambda s: len(s.p_covariance) == 4, 'a 2 x 2 covariance of p')
            m = confidence_marker()
            self.assertEqual(m.action, Marker.ADD)
            self.assertEqual(m.type, Marker.SPHERE)
            # its diameters are 4 standard deviations along the principal axes of the estimate
            # service's tip covariance at the same u and p (the 2 mm floor where rviz would draw nothing)
            cov = np.array(self.estimate(u=u, p=[]).tip_covariance).reshape(3, 3)
            sd = np.sqrt(np.clip(np.linalg.eigvalsh(cov), 0.0, None))
            self.assertTrue(np.allclose(sorted([m.scale.x, m.scale.y, m.scale.z]), sorted(np.maximum(4 * sd, 0.002)),
                                        rtol=1e-6, atol=1e-9), (m.scale, sd))
            q = np.array([m.pose.orientation.x, m.pose.orientation.y, m.pose.orientation.z, m.pose.orientation.w])
            self.assertAlmostEqual(float(np.linalg.norm(q)), 1.0, places=6)
        finally:
            client.update_configuration({'mode': 'p'})
            self.wait_state(lambda s: s.update_mode == 'p' and len(s.p_covariance) == 0, 'mode p again')
        self.assertEqual(confidence_marker().action, Marker.DELETE)

    def test_7_save_state(self):
        # a p other than setUp's, so that the file shows this one was written
        pb = self.set_pb(p=[], label='l700_phi30', clear_buffer=True)
        self.assertTrue(pb.success, pb.message)
        r = rospy.ServiceProxy(NS + 'save_state', Trigger)()
        self.assertTrue(r.success, r.message)
        with open(self.state_path) as f:
            text = f.read()
        self.assertIn('p: [', text)
        self.assertIn('model_path: %s\n' % os.path.join(self.data, 'small.tbnpb'), text)
        # written to 17 digits: read back exactly
        self.assertEqual(state_file_p(self.state_path), pb_of(self.model, 'l700_phi30'), text)


if __name__ == '__main__':
    rospy.init_node('test_learning_node')
    rostest.rosrun('tbnpb_learning', 'learning_node', LearningNode)
