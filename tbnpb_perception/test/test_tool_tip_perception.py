#!/usr/bin/python3
"""The perception graph end to end: lazy while nobody listens, /tool_tip/measured in base_link on the synthetic
camera's ground truth (transformed with tf), the three-nodelet chain equal to the fused detector, and lazy again
once the listeners leave."""
import threading
import time
import unittest

import rosgraph
import rospy
import rostest
import tf2_geometry_msgs  # noqa: F401 (registers PointStamped with tf2)
import tf2_ros
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus
from geometry_msgs.msg import PointStamped

PKG = 'tbnpb_perception'
INPUT = '/camera/points'
# each nodelet's status on /diagnostics and what it publishes
NODELETS = {'/tool_tip/detector': 'tip', '/tool_tip/color_filter': 'cloud',
            '/tool_tip/euclidean_clustering': 'cluster', '/tool_tip/centroid': 'tip'}


def subscribers_of(topic):
    _, subs, _ = rosgraph.Master('/test_tool_tip_perception').getSystemState()
    for name, nodes in subs:
        if name == topic:
            return nodes
    return []


def publishers_of(topic):
    pubs, _, _ = rosgraph.Master('/test_tool_tip_perception').getSystemState()
    for name, nodes in pubs:
        if name == topic:
            return nodes
    return []


def wait_for(predicate, timeout, period=0.1):
    deadline = time.time() + timeout
    while time.time() < deadline and not rospy.is_shutdown():
        if predicate():
            return True
        time.sleep(period)
    return predicate()


class Recorder:
    """Messages of one topic by stamp."""

    def __init__(self, topic):
        self.lock = threading.Lock()
        self.msgs = {}
        self.sub = rospy.Subscriber(topic, PointStamped, self.cb, queue_size=50)

    def cb(self, msg):
        with self.lock:
            self.msgs[msg.header.stamp] = msg

    def snapshot(self):
        with self.lock:
            return dict(self.msgs)


def distance(a, b):
    return ((a.x - b.x) ** 2 + (a.y - b.y) ** 2 + (a.z - b.z) ** 2) ** 0.5


class TestToolTipPerception(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node('test_tool_tip_perception')
        cls.timeout = rospy.get_param('~timeout', 20.0)
        cls.tip_tolerance = rospy.get_param('~tip_tolerance', 0.002)
        cls.chain_tolerance = rospy.get_param('~chain_tolerance', 0.001)
        cls.samples = rospy.get_param('~samples', 10)
        cls.tf_buffer = tf2_ros.Buffer()
        cls.tf_listener = tf2_ros.TransformListener(cls.tf_buffer)

    def listen_then_leave(self, output, upstream):
        """A listener on `output` makes its nodelet subscribe to `upstream` within the timeout; once
        it leaves, the nodelet unsubscribes again within the timeout."""
        listener = rospy.Subscriber(output, rospy.AnyMsg, lambda _: None)  # clouds and points alike
        try:
            self.assertTrue(wait_for(lambda: subscribers_of(upstream), self.timeout),
                            'nobody subscribed to %s within %.0f s of a listener on %s' % (upstream, self.timeout,
                                                                                           output))
        finally:
            listener.unregister()
        self.assertTrue(wait_for(lambda: not subscribers_of(upstream), self.timeout),
                        'still subscribed to %s %.0f s after the last listener of %s left: %s' %
                        (upstream, self.timeout, output, subscribers_of(upstream)))

    def test_1_lazy_without_listeners(self):
        for topic in (INPUT, '/tool_tip/measured', '/tool_tip/filtered', '/tool_tip/cluster',
                      '/tool_tip/chain/measured'):
            self.assertTrue(wait_for(lambda: publishers_of(topic), self.timeout),
                            '%s was never advertised: the graph did not come up' % topic)
        time.sleep(2.0)  # the camera has been publishing for a while
        self.assertEqual(subscribers_of(INPUT), [], 'the camera has subscribers although nobody listens to the tip')
        self.assertEqual(subscribers_of('/tool_tip/filtered'), [],
                         'the chain subscribed to the colour filter although nobody listens to it')
        # the nodelets are up and would have been seen subscribing: a listener makes them (the
        # fused detector on the camera, the chain down to the colour filter's output), and the
        # graph is lazy again for the next test
        self.listen_then_leave('/tool_tip/measured', INPUT)
        self.listen_then_leave('/tool_tip/chain/measured', '/tool_tip/filtered')

    def test_2_measured_in_base_link(self):
        truth = Recorder('/camera/tip_truth')
        measured = Recorder('/tool_tip/measured')
        try:
            def matched():
                t, m = truth.snapshot(), measured.snapshot()
                return [(t[s], m[s]) for s in m if s in t]
            self.assertTrue(wait_for(lambda: len(matched()) >= self.samples, self.timeout),
                            'only %d tips with ground truth in %.0f s' % (len(matched()), self.timeout))
            self.assertTrue(subscribers_of(INPUT), 'the detector is not subscribed to the camera while listened to')
            for t, m in matched():
                self.assertEqual(m.header.frame_id, 'base_link', 'tip not in base_link')
                self.assertEqual(t.header.frame_id, 'head_mount_kinect_rgb_optical_frame')
                expected = self.tf_buffer.transform(t, 'base_link', rospy.Duration(2.0))
                err = distance(expected.point, m.point)
                self.assertLess(err, self.tip_tolerance, 'tip %.4f m from the ground truth at stamp %s' %
                                (err, m.header.stamp.to_sec()))
                # Not trivially equal in both frames: the transform moves points by about a metre.
                self.assertGreater(distance(t.point, m.point), 0.5)
        finally:
            truth.sub.unregister()
            measured.sub.unregister()

    def test_3_chain_equals_fused(self):
        fused = Recorder('/tool_tip/measured')
        chain = Recorder('/tool_tip/chain/measured')
        try:
            def matched():
                f, c = fused.snapshot(), chain.snapshot()
                return [(f[s], c[s]) for s in c if s in f]
            self.assertTrue(wait_for(lambda: len(matched()) >= self.samples, self.timeout),
                            'only %d stamps with both fused and chained tips in %.0f s' %
                            (len(matched()), self.timeout))
            for f, c in matched():
                self.assertEqual(c.header.frame_id, 'base_link')
                self.assertLess(distance(f.point, c.point), self.chain_tolerance, 'chain and fused tips differ')
            # while listened to, every nodelet reports on /diagnostics: OK, subscribed, outputs going out
            since = time.time()
            statuses = {}
            lock = threading.Lock()

            def on_diagnostics(msg):
                with lock:
                    for st in msg.status:
                        statuses.setdefault(st.name, []).append((time.time(), st))

            diag = rospy.Subscriber('/diagnostics', DiagnosticArray, on_diagnostics, queue_size=50)
            try:
                for name, output in NODELETS.items():
                    def working():
                        with lock:
                            seen = [st for t, st in statuses.get(name[1:] + ': input', []) if t >= since]
                        for st in seen:
                            v = {kv.key: kv.value for kv in st.values}
                            if (st.level == DiagnosticStatus.OK and v['subscribed'] == 'True' and
                                    int(v['published: ' + output]) > 0 and
                                    0.0 <= float(v['age of the last %s [s]' % output]) < 1.0):
                                return st
                        return None
                    self.assertTrue(wait_for(working, self.timeout),
                                    'no OK status of %s with %ss going out on /diagnostics: %r' %
                                    (name, output, statuses.get(name[1:] + ': input', [(0, None)])[-1][1]))
                    self.assertEqual(working().hardware_id, name)
            finally:
                diag.unregister()
        finally:
            fused.sub.unregister()
            chain.sub.unregister()

    def test_4_lazy_again_after_listeners_leave(self):
        # its own listeners (not those of the tests before it): each nodelet of the chain, and the
        # fused detector, subscribes while listened to and unsubscribes once they leave
        for output, upstream in (('/tool_tip/measured', INPUT), ('/tool_tip/chain/measured', '/tool_tip/cluster'),
                                 ('/tool_tip/cluster', '/tool_tip/filtered'), ('/tool_tip/filtered', INPUT)):
            self.listen_then_leave(output, upstream)


if __name__ == '__main__':
    rostest.rosrun(PKG, 'tool_tip_perception', TestToolTipPerception)
