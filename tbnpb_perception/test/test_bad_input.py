#!/usr/bin/python3
"""Bad input to the fused detector (/bad/points -> /tool_tip/measured): nothing is published for empty,
colourless and all-NaN clouds, an unknown frame, a stamp tf cannot reach, or absurd parameters, and the detector
keeps working (a good cloud before and after gives a tip)."""
import math
import random
import struct
import threading
import time
import unittest

import dynamic_reconfigure.client
import rospy
import rostest
import tf2_ros
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus
from geometry_msgs.msg import PointStamped, TransformStamped
from sensor_msgs import point_cloud2
from sensor_msgs.msg import PointCloud2, PointField
from std_msgs.msg import Header

PKG = 'tbnpb_perception'
CAMERA = 'head_mount_kinect_rgb_optical_frame'
XYZ = [PointField('x', 0, PointField.FLOAT32, 1), PointField('y', 4, PointField.FLOAT32, 1),
       PointField('z', 8, PointField.FLOAT32, 1)]
XYZRGB = XYZ + [PointField('rgb', 12, PointField.FLOAT32, 1)]
RED = struct.unpack('f', struct.pack('I', 0xff000000 | 230 << 16 | 30 << 8 | 40))[0]
DETECTOR = '/tool_tip/detector'  # its diagnostics: status "tool_tip/detector: input", hardware id the name


def blob(n=300, centre=(0.0, 0.0, 1.0), radius=0.02, seed=1):
    rnd = random.Random(seed)
    pts = []
    while len(pts) < n:
        d = [rnd.uniform(-1, 1) for _ in range(3)]
        if sum(v * v for v in d) <= 1.0:
            pts.append(tuple(c + radius * v for c, v in zip(centre, d)) + (RED,))
    return pts


class TestBadInput(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node('test_bad_input')
        cls.timeout = rospy.get_param('~timeout', 15.0)
        cls.lock = threading.Lock()
        cls.received = []
        cls.pub = rospy.Publisher('/bad/points', PointCloud2, queue_size=1)
        cls.sub = rospy.Subscriber('/tool_tip/measured', PointStamped, cls.on_tip, queue_size=10)
        # A moving frame with a live transform, for the extrapolation case.
        cls.broadcaster = tf2_ros.TransformBroadcaster()
        cls.tf_timer = rospy.Timer(rospy.Duration(0.05), cls.send_moving_frame)
        cls.diag = []  # (wall time of arrival, DiagnosticStatus) of the detector's status
        cls.diag_sub = rospy.Subscriber('/diagnostics', DiagnosticArray, cls.on_diagnostics, queue_size=50)
        deadline = time.time() + cls.timeout
        while cls.pub.get_num_connections() == 0 and time.time() < deadline:
            time.sleep(0.1)

    @classmethod
    def on_tip(cls, msg):
        with cls.lock:
            cls.received.append(msg)

    @classmethod
    def on_diagnostics(cls, msg):
        with cls.lock:
            cls.diag.extend((time.time(), s) for s in msg.status if s.name == DETECTOR[1:] + ': input')

    def wait_status(self, predicate, since):
        """The first status of the detector that arrived after `since` (wall time) for which
        predicate(status, values) holds, and its values."""
        deadline = time.time() + self.timeout
        last = None
        while time.time() < deadline:
            with self.lock:
                seen = [s for t, s in self.diag if t >= since]
            for s in seen:
                last = s
                values = {kv.key: kv.value for kv in s.values}
                if predicate(s, values):
                    return s, values
            time.sleep(0.1)
        self.fail('no detector diagnostics as expected within %.0f s; the last: %r' % (self.timeout, last))

    @classmethod
    def send_moving_frame(cls, _event):
        t = TransformStamped()
        t.header.stamp = rospy.Time.now()
        t.header.frame_id = 'base_link'
        t.child_frame_id = 'moving_frame'
        t.transform.translation.x = 0.1 * math.sin(t.header.stamp.to_sec())
        t.transform.rotation.w = 1.0
        cls.broadcaster.sendTransform(t)

    def send(self, points, fields=XYZRGB, frame=CAMERA, stamp=None, width=None, height=1):
        """Publish a cloud (the tips received so far forgotten); its stamp."""
        header = Header(frame_id=frame, stamp=stamp or rospy.Time.now())
        msg = point_cloud2.create_cloud(header, fields, points)
        if width is not None:
            msg.width, msg.height = width, height
            msg.row_step = msg.point_step * width
        with self.lock:
            del self.received[:]
        self.pub.publish(msg)
        return header.stamp

    def tips_within(self, seconds):
        deadline = time.time() + seconds
        while time.time() < deadline:
            with self.lock:
                if self.received:
                    return list(self.received)
            time.sleep(0.05)
        with self.lock:
            return list(self.received)

    def expect_tip(self, what):
        tips = self.tips_within(self.timeout)
        self.assertTrue(tips, 'no tip for %s within %.0f s' % (what, self.timeout))
        self.assertEqual(tips[0].header.frame_id, 'base_link')
        return tips[0]

    def expect_nothing(self, what, stamp, restore=None):
        """No tip for the bad cloud sent with `stamp`, with the detector shown to be alive: a good
        cloud sent after it gives a tip. (The detector takes each cloud in milliseconds and keeps
        one: the good cloud goes 1.5 s after the bad one, so it does not take the bad one's place.)
        `restore()` makes the parameters valid again before the good cloud, where they were not."""
        quiet = self.tips_within(1.5)
        self.assertEqual(quiet, [], 'a tip was published for %s' % what)
        if restore:
            restore()
        control = self.send(blob(seed=3))
        deadline = time.time() + self.timeout
        while time.time() < deadline:
            with self.lock:
                got = list(self.received)
            if any(t.header.stamp == control for t in got):
                break
            time.sleep(0.05)
        self.assertTrue(any(t.header.stamp == control for t in got),
                        'no tip for a good cloud after %s: the detector did not take it in' % what)
        if not restore:  # (after a restore the bad cloud's parameters are gone: only `quiet` counts)
            self.assertFalse(any(t.header.stamp == stamp for t in got), 'a tip was published for %s' % what)

    def test_bad_inputs(self):
        self.assertGreater(self.pub.get_num_connections(), 0, 'the detector never subscribed to /bad/points')
        self.send(blob())
        tip = self.expect_tip('a good red blob')
        self.assertAlmostEqual(tip.point.z, 1.3 + 1.0, delta=0.01)  # camera 1.3 m above base_link, blob 1 m out

        self.expect_nothing('an empty cloud', self.send([], width=0, height=0))
        self.expect_nothing('a cloud without rgb', self.send([p[:3] for p in blob()], fields=XYZ))
        nan = float('nan')
        self.expect_nothing('an all-NaN cloud', self.send([(nan, nan, nan, RED)] * 640, width=32, height=20))
        self.expect_nothing('a grey cloud (no colour match)',
                            self.send([(0.0, 0.0, 1.0, struct.unpack('f', struct.pack('I', 0xff808080))[0])] * 200))
        self.expect_nothing('an unknown frame', self.send(blob(), frame='no_such_frame'))
        self.expect_nothing('a stamp 30 s after the last transform (extrapolation)',
                            self.send(blob(), frame='moving_frame', stamp=rospy.Time.now() + rospy.Duration(30.0)))
        self.send(blob(), frame='moving_frame')
        self.expect_tip('a good cloud in the moving frame')

        client = dynamic_reconfigure.client.Client('/tool_tip/detector', timeout=self.timeout)
        valid = {'s_min': 0.5, 's_max': 1.0, 'min_cluster_size': 30, 'max_cluster_size': 100000}
        # each refused set of parameters: nothing for a good blob while they are in force, a tip
        # for the next one once they are valid again
        client.update_configuration({'s_min': 0.9, 's_max': 0.1})
        self.expect_nothing('saturation bounds min 0.9 > max 0.1', self.send(blob()),
                            restore=lambda: client.update_configuration(valid))
        client.update_configuration({'min_cluster_size': 500, 'max_cluster_size': 100})
        self.expect_nothing('cluster sizes min 500 > max 100', self.send(blob()),
                            restore=lambda: client.update_configuration(valid))
        self.send(blob(seed=2))
        self.expect_tip('a good cloud after the parameters were fixed')

    def test_diagnostics(self):
        """/diagnostics counts each refused cloud by its reason, WARN for the report after it, OK
        again once good clouds come, ERROR while the parameters are invalid."""
        self.assertGreater(self.pub.get_num_connections(), 0, 'the detector never subscribed to /bad/points')
        status, before = self.wait_status(lambda s, v: True, time.time())
        self.assertEqual(status.hardware_id, DETECTOR)
        for reason, cloud in (('empty cloud', lambda: self.send([], width=0, height=0)),
                              ('no transform', lambda: self.send(blob(), frame='no_such_frame'))):
            key = 'refused: ' + reason
            sent = time.time()
            cloud()
            status, values = self.wait_status(lambda s, v: int(v[key]) > int(before[key]), sent)
            self.assertEqual(int(values[key]), int(before[key]) + 1, values)
            self.assertEqual(status.level, DiagnosticStatus.WARN, status.message)
            self.assertIn('1 of 1 clouds refused', status.message)
            self.assertIn(reason, values['last refusal'])
            before = values
        # good clouds again: OK, a tip counted, its age in the values
        good = time.time()
        self.send(blob(seed=4))
        self.expect_tip('a good cloud after the refused ones')
        status, values = self.wait_status(
            lambda s, v: s.level == DiagnosticStatus.OK and int(v['published: tip']) > int(before['published: tip']),
            good)
        self.assertGreaterEqual(float(values['age of the last tip [s]']), 0.0)
        self.assertEqual(values['refused: empty cloud'], before['refused: empty cloud'])
        # invalid parameters: ERROR until they are fixed
        client = dynamic_reconfigure.client.Client(DETECTOR, timeout=self.timeout)
        changed = time.time()
        client.update_configuration({'v_min': 0.9, 'v_max': 0.1})
        try:
            status, values = self.wait_status(lambda s, v: s.level == DiagnosticStatus.ERROR, changed)
            self.assertIn('invalid parameters', status.message)
            self.assertNotEqual(values['invalid parameters'], '')
        finally:
            client.update_configuration({'v_min': 0.4, 'v_max': 1.0})  # the config's
        fixed = time.time()
        status, values = self.wait_status(lambda s, v: v['invalid parameters'] == '', fixed)
        self.assertNotEqual(status.level, DiagnosticStatus.ERROR, status.message)


if __name__ == '__main__':
    rostest.rosrun(PKG, 'bad_input', TestBadInput)
