#!/usr/bin/python3
"""state_display's markers follow the learning node's p; rviz_screenshot renders pr2_demo.rviz under Xvfb.

The graph (rviz_config.test): the simulator, the real learning node with tbnpb_learning's
small test model (9 trained states l300..l700 x phi0..phi60, dim(p) 2), state_display. The
test moves p through the learning node's own set_parametric_bias service, checks the
MarkerArray on /tbnpb/state_markers, feeds state_display bad grasping states, then runs
rviz_screenshot and checks the PNG.
"""
import math
import os
import re
import shutil
import subprocess
import tempfile
import time
import unittest

import matplotlib
import numpy as np
import rospkg
import rospy
import rostest
from geometry_msgs.msg import PointStamped
from tbnpb_msgs.msg import GraspingState
from tbnpb_msgs.srv import GetModelInfo, SetParametricBias
from tbnpb_common.diagnostics_reader import DiagnosticsReader
from visualization_msgs.msg import Marker

import rviz_shot  # test/rostest/rviz_shot.py
from rviz_shot import colour_mask
from state_markers import StateMarkers, find, text_of  # test/rostest/state_markers.py

matplotlib.use('Agg')
import matplotlib.image  # noqa: E402 (after the backend)

WAIT = 20.0  # [s] for the graph's start-up and for each marker update (published at 5 Hz)
SCREENSHOT_TIMEOUT = 60.0  # [s] Xvfb + rviz start-up under load, and the settle time
SETTLE = 3.0  # [s] rviz_screenshot waits this long after the displays came up
BACKGROUND = np.array([48, 48, 48]) / 255.0  # pr2_demo.rviz's Background Color
# [mm] the small model's estimate against the true tip at the simulator's initial posture: its
# mean error over its own training data is 227 mm (`rosrun tbnpb_learning inspect small.tbnpb`:
# final_train_error_m; 150 postures per state over the arm's range, 2 x 64 units), 233.6 mm measured
# here; 1.5 times the mean (a model that estimates the tip at all, in the right frame and units)
TIP_ERROR_BOUND = 350.0


class RvizConfig(unittest.TestCase):

    @classmethod
    def setUpClass(cls):
        rospy.init_node('test_rviz_config')
        cls.markers = StateMarkers()
        cls.diag = DiagnosticsReader(wait=WAIT)

    def wait_markers(self, what, cond):
        """The first MarkerArray after now that satisfies cond; fails after WAIT."""
        return self.markers.wait(what, cond, WAIT)

    def model_info(self):
        path = rospy.get_param('~model_path')
        self.assertTrue(os.path.isfile(path), 'no test model %s: build it with `make -C build tests`' % path)
        rospy.wait_for_service('/tbnpb/learning/get_model_info', WAIT)
        info = rospy.ServiceProxy('/tbnpb/learning/get_model_info', GetModelInfo)()
        self.assertTrue(info.success, info.message)
        self.assertEqual(info.dim_p, 2, 'the PR2 test model has a 2-D PB')
        self.assertEqual(len(info.labels), 9, info.labels)
        return info

    def set_p(self, p=None, label=''):
        srv = rospy.ServiceProxy('/tbnpb/learning/set_parametric_bias', SetParametricBias)
        res = srv(p=p or [], label=label, clear_buffer=True)
        self.assertTrue(res.success, res.message)
        return tuple(res.p)

    def test_1_markers_follow_p(self):
        info = self.model_info()
        table = {lab: tuple(info.pb_table[2 * k:2 * k + 2]) for k, lab in enumerate(info.labels)}
        # the table arrives once state_display has called get_model_info: 9 points, 9 labels
        self.wait_markers('the 9 trained states', lambda a: find(a, 'pb_panel', 4) is not None and len(
            find(a, 'pb_panel', 4).points) == 9 and find(a, 'pb_labels', 8) is not None)
        # start at l500_phi30 (where the learning node starts; another test may have moved p): the
        # trajectory so far, n0 points (a LINE_STRIP of one point is deleted: 1)
        start = self.set_p(label='l500_phi30')
        before = self.wait_markers('p at l500_phi30', lambda a: 'p = [%.3f, %.3f]' % start in text_of(a))
        n0 = max(1, len(find(before, 'pb_panel', 5).points))
        # move p: two trained states, a point between them, then back to the initial state
        a, b = table['l300_phi0'], table['l700_phi60']
        path = [self.set_p(label='l300_phi0'), self.set_p(p=[0.5 * (a[0] + b[0]), 0.5 * (a[1] + b[1])]),
                self.set_p(label='l700_phi60'), self.set_p(label='l500_phi30')]
        self.assertEqual(path[-1], table['l500_phi30'])
        # each new p adds a point: n0 + 4
        arr = self.wait_markers('a %d-point trajectory' % (n0 + 4), lambda a: find(a, 'pb_panel', 5) is not None and
                                len(find(a, 'pb_panel', 5).points) == n0 + 4)
        traj = find(arr, 'pb_panel', 5)
        self.assertEqual(traj.type, Marker.LINE_STRIP)
        self.assertEqual(traj.header.frame_id, 'base_link')
        # the path ends where it started (back at l500_phi30): its point before the path and its
        # last sit on the table point of l500_phi30 (same panel mapping, 3 mm further out of the panel)
        pts = find(arr, 'pb_panel', 4).points
        k = info.labels.index('l500_phi30')
        first = traj.points[n0 - 1]
        for q in (first, traj.points[-1]):
            self.assertAlmostEqual(q.y, pts[k].y, delta=1e-9)
            self.assertAlmostEqual(q.z, pts[k].z, delta=1e-9)
        self.assertGreater(math.hypot(traj.points[n0].y - first.y, traj.points[n0].z - first.z), 0.02,
                           'p moved between trained states but the plot did not')
        cur = find(arr, 'pb_panel', 6)
        self.assertEqual(cur.action, Marker.ADD)
        # the nearest trained state: the learning node's label, drawn orange in the panel
        text = text_of(arr)
        self.assertIn('nearest l500_phi30  (distance 0.000)', text)
        self.assertIn('p = [%.3f, %.3f]' % table['l500_phi30'], text)
        self.assertIn('mode p', text)
        self.assertRegex(text, r'buffer 0/\d+')
        self.assertNotIn('dim 2', text)
        label = [m for m in arr.markers if m.ns == 'pb_labels' and m.text == 'l500_phi30']
        self.assertEqual(len(label), 1)
        self.assertGreater(label[0].color.r, 0.9)
        self.assertLess(label[0].color.b, 0.1)
        # the estimated tip against the simulator's ground truth, as state_display reports it (its
        # diagnostics' value, the number the text shows), is the distance of the two tips the test
        # reads itself: the arm rests at the simulator's initial posture, so both stand still; to
        # 1 mm (the cloth's last sway)
        estimated = rospy.wait_for_message('/tbnpb/estimated_tool_tip', PointStamped, WAIT).point
        truth = rospy.wait_for_message('/tbnpb_sim/ground_truth/tool_tip', PointStamped, WAIT).point
        mine = 1e3 * math.dist((estimated.x, estimated.y, estimated.z), (truth.x, truth.y, truth.z))
        key = 'tip error vs ground truth [mm]'
        s = self.diag.expect(self, 'state_display: inputs', lambda s: float(self.diag.value(s, key)) >= 0,
                             'a tip error', after=time.monotonic())
        err = float(self.diag.value(s, key))
        rospy.loginfo('rviz_config: tip error %.1f mm reported, %.1f mm from the two topics', err, mine)
        self.assertAlmostEqual(err, mine, delta=1.0)
        self.assertLess(err, TIP_ERROR_BOUND, 'the estimated tip %.1f mm from the true one' % err)
        # and the text shows that number (to its 0.1 mm)
        arr = self.wait_markers('a tip error', lambda a: 'vs ground truth' in text_of(a))
        shown = float(re.search(r'tip error ([0-9.]+) mm vs ground truth', text_of(arr)).group(1))
        self.assertAlmostEqual(shown, err, delta=1.0)

    def test_2_bad_grasping_states_are_skipped(self):
        self.model_info()
        p0 = self.set_p(label='l500_phi30')
        before = self.wait_markers('p at l500_phi30', lambda a: 'p = [%.3f, %.3f]' % p0 in text_of(a))
        n_before = max(1, len(find(before, 'pb_panel', 5).points))  # one point: a deleted LINE_STRIP
        pub = rospy.Publisher('/tbnpb/grasping_state', GraspingState, queue_size=5)
        deadline = time.time() + WAIT
        while pub.get_num_connections() == 0 and time.time() < deadline:
            time.sleep(0.05)
        self.assertGreater(pub.get_num_connections(), 0, 'state_display does not subscribe /tbnpb/grasping_state')
        for p in ([float('nan'), 0.0], [0.1, 0.2, 0.3], [], [float('inf'), 1.0]):
            pub.publish(GraspingState(p=p, nearest_label='bad', update_mode='p'))
        # then a good state on the same topic (queue 5, in order): once it is shown, state_display
        # has taken in the bad ones before it, and only the good one added a point
        good = tuple(v + 0.05 for v in p0)
        pub.publish(GraspingState(p=list(good), nearest_label='good', update_mode='p'))
        arr = self.wait_markers('the good state after the bad ones', lambda a: 'p = [%.3f, %.3f]' % good in text_of(a))
        self.assertEqual(len(find(arr, 'pb_panel', 5).points), n_before + 1, 'a bad state added a point')
        text = text_of(arr)
        self.assertIn('nearest good', text)
        self.assertNotIn('bad', text)
        self.set_p(label='l500_phi30')  # the learning node's p shown again

    def test_3_screenshot(self):
        self.model_info()
        # a trajectory to see: from l300_phi0 to l700_phi60 through the middle of the table
        for lab in ('l300_phi0', 'l500_phi30', 'l700_phi60', 'l500_phi30'):
            self.set_p(label=lab)
        self.wait_markers('the trajectory', lambda a: find(a, 'pb_panel', 5) is not None and len(
            find(a, 'pb_panel', 5).points) >= 3)
        r, png, errors, tmp = rviz_shot.screenshot(rospy.get_param('~config'), 'demo', SETTLE, SCREENSHOT_TIMEOUT)
        self.assertEqual(r.returncode, 0, 'rviz_screenshot failed:\n%s%s' % (r.stdout, r.stderr))
        self.assertRegex(r.stdout.strip(), r'^rviz_screenshot: wrote %s \(1200x800' % re.escape(png))
        self.assertEqual(errors, [], 'rviz logged errors')
        img = matplotlib.image.imread(png)[..., :3]
        # the screen is the config's window geometry
        self.assertEqual(img.shape, (800, 1200, 3))
        # the 3-D view (right of the Displays panel, above the status bar) is not just background:
        # the robot, the cloud, the duster and the panel cover more than 10 % of it
        view = img[80:760, 380:1180]
        differ = np.abs(view - BACKGROUND).max(axis=-1) > 0.05
        self.assertGreater(differ.mean(), 0.10, 'the 3-D view is mostly background')
        # The duster's cloth (rgb 1.0, 0.08, 0.35, shaded by rviz's light): pink pixels, red well
        # above blue so that the red TF axes and the red measured-tip marker do not count. Seen
        # here: ~900 from the Duster markers, ~500 from the camera cloud alone; at least 300.
        pink = colour_mask(view, (0.45, 0.0, 0.12), (1.0, 0.25, 0.6)) & (view[..., 0] > 2.0 * view[..., 2])
        self.assertGreater(int(pink.sum()), 300, 'too few duster-pink pixels in %s' % png)
        # The PB panel: the trajectory (cyan 0, 0.85, 1; ~500 pixels seen) and the current p and
        # nearest label (orange 1, 0.55, 0; ~150 seen). Nothing else in the scene has these colours
        # (0 pixels of each in a shot without state_markers); at least 50 each.
        cyan = colour_mask(view, (0.0, 0.6, 0.75), (0.25, 1.0, 1.0))
        orange = colour_mask(view, (0.8, 0.35, 0.0), (1.0, 0.7, 0.15))
        for name, mask in (('trajectory cyan', cyan), ('current-p orange', orange)):
            self.assertGreater(int(mask.sum()), 50, 'too few %s pixels in %s' % (name, png))
        shutil.rmtree(tmp)  # kept when an assertion failed: the PNG and rviz's log are what to look at

    def test_4_broken_config_fails(self):
        with open(rospy.get_param('~config')) as f:
            text = f.read()
        self.assertIn('Class: rviz/MarkerArray', text)
        tmp = tempfile.mkdtemp(prefix='test_rviz_config-')
        self.addCleanup(shutil.rmtree, tmp, True)
        cfg, png = os.path.join(tmp, 'broken.rviz'), os.path.join(tmp, 'broken.png')
        with open(cfg, 'w') as f:
            f.write(text.replace('Class: rviz/MarkerArray', 'Class: rviz/NoSuchDisplay', 1))
        tool = os.path.join(rospkg.RosPack().get_path('launch_scripts'), 'scripts', 'rviz_screenshot')
        r = subprocess.run([tool, '--config', cfg, '--output', png, '--log', os.path.join(tmp, 'rviz.log'),
                            '--settle', '1', '--timeout', str(SCREENSHOT_TIMEOUT)], stdout=subprocess.PIPE,
                           stderr=subprocess.PIPE, universal_newlines=True, timeout=SCREENSHOT_TIMEOUT + 30)
        self.assertEqual(r.returncode, 1, r.stdout + r.stderr)
        self.assertIn('rviz logged errors', r.stderr)
        self.assertIn('rviz/NoSuchDisplay', r.stderr)
        self.assertFalse(os.path.exists(png), 'a PNG was written for a config that did not load')


if __name__ == '__main__':
    rostest.rosrun('tbnpb_test', 'rviz_config', RvizConfig)
