#!/usr/bin/python3
"""state_display without a learning node: a 3-D p is plotted by its first two components and
the text says so; the trajectory is bounded; bad states and tips are skipped; the tip error
is |estimated - ground truth| for tips of one frame and close stamps, in mm."""
import time
import unittest

import rospy
import rostest
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus
from geometry_msgs.msg import Point, PointStamped
from std_msgs.msg import Header
from tbnpb_msgs.msg import GraspingState
from visualization_msgs.msg import Marker

from state_markers import StateMarkers, find, text_of  # test/rostest/state_markers.py

WAIT = 15.0  # [s] for each marker update (published at 5 Hz)


class StateDisplayAlone(unittest.TestCase):

    @classmethod
    def setUpClass(cls):
        rospy.init_node('test_rviz_state_display')
        cls.markers = StateMarkers()
        cls.state_pub = rospy.Publisher('/tbnpb/grasping_state', GraspingState, queue_size=10)
        cls.tip_pubs = {name: rospy.Publisher(topic, PointStamped, queue_size=10) for name, topic in (
            ('estimated', '/tbnpb/estimated_tool_tip'), ('measured', '/tool_tip/measured'),
            ('gt', '/tbnpb_sim/ground_truth/tool_tip'), ('target', '/test/target'))}

    def wait_connected(self, pub):
        deadline = time.time() + WAIT
        while pub.get_num_connections() == 0 and time.time() < deadline:
            time.sleep(0.05)
        self.assertGreater(pub.get_num_connections(), 0, 'state_display does not subscribe %s' % pub.name)

    def wait_markers(self, what, cond):
        """The first MarkerArray after now that satisfies cond; fails after WAIT."""
        return self.markers.wait(what, cond, WAIT)

    def next_markers(self, n, what):
        """The next n MarkerArrays (state_display publishes at 5 Hz, so the last is at least
        (n - 1) / 5 s after now)."""
        seen = []

        def count(arr):  # the wait looks at the latest array more than once: each counts once
            if not seen or seen[-1] is not arr:
                seen.append(arr)
            return len(seen) >= n
        self.wait_markers(what, count)
        return seen

    def state(self, p, label='s1'):
        return GraspingState(p=p, nearest_label=label, nearest_distance=0.25, buffered_samples=3,
                             buffer_capacity=20, updater_active=False, update_mode='p', update_count=7,
                             mean_residual=0.0042)

    def test_1_dim3_without_model(self):
        self.wait_connected(self.state_pub)
        arr = self.wait_markers('the waiting text', lambda a: 'waiting for the learning node' in text_of(a))
        self.assertIn('waiting for /tbnpb/grasping_state', text_of(arr))
        # five distinct 3-D states; ~trajectory_length is 4
        ps = [[0.1 * k, -0.1 * k, 5.0] for k in range(5)]
        for p in ps:
            self.state_pub.publish(self.state(p))
            time.sleep(0.05)
        arr = self.wait_markers('p = %s' % ps[-1], lambda a: 'p = [0.400, -0.400, 5.000]' in text_of(a))
        text = text_of(arr)
        self.assertIn('(dim 3: plotting p[0], p[1])', text)
        self.assertIn('nearest s1  (distance 0.250)', text)
        self.assertIn('buffer 3/20  mode p  updates 7', text)
        self.assertIn('mean residual 4.2 mm', text)
        self.assertIn('model info: waiting for the learning node', text)
        traj = find(arr, 'pb_panel', 5)
        self.assertEqual(traj.type, Marker.LINE_STRIP)
        self.assertEqual(len(traj.points), 4, 'the trajectory keeps ~trajectory_length points')
        # no PB table: the table markers are deleted, no labels
        self.assertEqual(find(arr, 'pb_panel', 4).action, Marker.DELETE)
        self.assertFalse([m for m in arr.markers if m.ns == 'pb_labels'])
        # p[0] grows and p[1] falls along the trajectory: right and down on the panel
        self.assertGreater(traj.points[-1].y, traj.points[0].y)
        self.assertLess(traj.points[-1].z, traj.points[0].z)
        # the current p sits at the trajectory's end (in the panel frame: same height)
        cur = find(arr, 'pb_panel', 6)
        self.assertAlmostEqual(cur.pose.position.z - arr.markers[0].pose.position.z, traj.points[-1].z, delta=1e-9)

        # bad states: a 2-D p after 3-D ones, NaN, empty; none is shown in the next markers
        for p in ([1.0, 2.0], [float('nan'), 0.0, 1.0], []):
            self.state_pub.publish(self.state(p, label='bad'))
        for arr in self.next_markers(3, 'markers after bad states'):
            self.assertIn('p = [0.400, -0.400, 5.000]', text_of(arr))
            self.assertNotIn('bad', text_of(arr))
        # then a good state on the same topic (in order): shown, so the bad ones were taken in
        self.state_pub.publish(self.state([0.5, -0.5, 5.0], label='good'))
        arr = self.wait_markers('the good state after the bad ones', lambda a: 'p = [0.500, -0.500, 5.000]' in
                                text_of(a))
        self.assertIn('nearest good', text_of(arr))
        self.assertNotIn('bad', text_of(arr))

    def test_2_tip_error(self):
        for pub in self.tip_pubs.values():
            self.wait_connected(pub)
        now = rospy.Time.now()
        base = Header(stamp=now, frame_id='base_link')
        # estimated and ground truth 12.3 mm apart; measured in another frame: not compared
        self.tip_pubs['estimated'].publish(PointStamped(header=base, point=Point(0.8, -0.1, 1.6)))
        self.tip_pubs['gt'].publish(PointStamped(header=base, point=Point(0.8, -0.1, 1.6123)))
        self.tip_pubs['measured'].publish(PointStamped(header=Header(stamp=now, frame_id='other'),
                                                       point=Point(0.0, 0.0, 0.0)))
        self.tip_pubs['target'].publish(PointStamped(header=base, point=Point(0.7, 0.0, 1.5)))
        arr = self.wait_markers('a tip error', lambda a: 'vs ground truth' in text_of(a))
        self.assertIn('tip error 12.3 mm vs ground truth', text_of(arr))
        self.assertNotIn('vs measured', text_of(arr))
        target = find(arr, 'target', 0)
        self.assertIsNotNone(target, 'no target marker')
        self.assertEqual((target.pose.position.x, target.pose.position.z), (0.7, 1.5))
        # a non-finite estimate is skipped: the error stays the one of the last good estimate
        self.tip_pubs['estimated'].publish(PointStamped(header=base, point=Point(float('nan'), 0.0, 0.0)))
        for arr in self.next_markers(3, 'markers after a NaN tip'):
            self.assertIn('tip error 12.3 mm vs ground truth', text_of(arr))
        # then a good estimate on the same topic (in order), 20.0 mm from the ground truth: shown,
        # so the NaN one was taken in before it
        self.tip_pubs['estimated'].publish(PointStamped(header=base, point=Point(0.8, -0.1, 1.5923)))
        self.wait_markers('the good estimate after the NaN one', lambda a: 'tip error 20.0 mm vs ground truth' in
                          text_of(a))
        # tips older than ~max_tip_age (1 s) are not compared
        arr = self.wait_markers('no tip error', lambda a: 'no tips to compare' in text_of(a))

    def test_3_diagnostics(self):
        # a grasping state shown and one skipped (NaN p): counted, the skip a WARN with its reason;
        # without a learning node the model's status waits for the PB table
        statuses = []
        sub = rospy.Subscriber('/diagnostics', DiagnosticArray, lambda m: statuses.extend(
            (time.time(), s) for s in m.status if s.name.startswith('state_display: ')))
        self.wait_connected(self.state_pub)
        sent = time.time()
        self.state_pub.publish(self.state([0.1, 0.2, 0.3], label='shown'))
        self.state_pub.publish(self.state([float('nan'), 0.2, 0.3], label='skipped'))

        def first(name, cond):
            deadline = time.time() + WAIT
            while time.time() < deadline:
                for t, st in list(statuses):
                    values = {kv.key: kv.value for kv in st.values}
                    if t > sent and st.name == name and cond(st, values):
                        return st, values
                time.sleep(0.1)
            self.fail('no %r status as expected; seen: %r' % (name, statuses[-3:]))
        st, values = first('state_display: inputs', lambda st, v: int(v['grasping states skipped']) >= 1)
        self.assertEqual(st.level, DiagnosticStatus.WARN, st.message)
        self.assertIn('non-finite p', values['last skipped'])
        self.assertGreaterEqual(int(values['grasping states shown']), 1)
        self.assertGreaterEqual(float(values['grasping state age [s]']), 0.0)
        self.assertEqual(st.hardware_id, '/state_display')
        # nothing skipped since: the next report is OK, the counts kept
        st, values = first('state_display: inputs', lambda st, v: st.level == DiagnosticStatus.OK)
        self.assertGreaterEqual(int(values['grasping states skipped']), 1)
        st, values = first('state_display: model', lambda st, v: True)
        self.assertEqual(st.level, DiagnosticStatus.WARN, st.message)
        self.assertEqual(values['service'], '/tbnpb/learning/get_model_info')
        self.assertEqual(values['trained states'], '0')
        sub.unregister()


if __name__ == '__main__':
    rostest.rosrun('tbnpb_test', 'rviz_state_display', StateDisplayAlone)
