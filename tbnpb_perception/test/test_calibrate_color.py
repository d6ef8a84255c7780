#!/usr/bin/python3
"""calibrate_color on the simulator: the fitted file, loaded into the detector, finds the cloth."""
import os
import shutil
import signal
import subprocess
import tempfile
import threading
import time
import unittest

import numpy as np
import roslib.packages
import rospkg
import rospy
import rostest
import yaml
from geometry_msgs.msg import PointStamped
from std_msgs.msg import Int32

COLOUR_KEYS = ('h_min', 'h_max', 's_min', 's_max', 'v_min', 'v_max')
LIMIT = 60.0  # [s] of wall time for a perception run's frames and tips (calibrate_color.test: 240 s in all)


class CalibrateColor(unittest.TestCase):

    @classmethod
    def setUpClass(cls):
        cls.tolerance = rospy.get_param('~tip_tolerance')
        cls.surface_offset = rospy.get_param('~surface_offset')
        cls.frames = rospy.get_param('~frames')
        cls.radius = rospy.get_param('~radius')
        cls.timeout = rospy.get_param('~timeout')
        found = roslib.packages.find_node('tbnpb_perception', 'calibrate_color')
        assert found, 'no calibrate_color executable in tbnpb_perception'
        cls.tool = found[0]
        cls.base = os.path.join(rospkg.RosPack().get_path('tbnpb_perception'), 'config', 'tool_tip_perception.yaml')
        cls.tmp = tempfile.mkdtemp(prefix='calibrate_color_test_')
        cls.lock = threading.Lock()
        cls.truth = None
        cls.tips = []
        cls.frames_seen = 0  # by the detector: its cluster count, one a frame
        rospy.Subscriber('/tbnpb_sim/ground_truth/tool_tip', PointStamped, cls.on_truth)
        rospy.Subscriber('/tool_tip/measured', PointStamped, cls.on_tip)
        rospy.Subscriber('/tool_tip/detector/cluster_num', Int32, cls.on_cluster_num)
        deadline = time.time() + cls.timeout
        while cls.truth is None and time.time() < deadline:
            time.sleep(0.05)
        assert cls.truth is not None, 'no ground truth from the simulator'

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.tmp, ignore_errors=True)

    @classmethod
    def on_truth(cls, msg):
        with cls.lock:
            cls.truth = msg

    @classmethod
    def on_tip(cls, msg):
        with cls.lock:
            cls.tips.append(msg)

    @classmethod
    def on_cluster_num(cls, msg):
        with cls.lock:
            cls.frames_seen += 1

    def calibrate(self, out, args):
        return subprocess.run([self.tool, '--out', out, '--frames', str(self.frames)] + args, stdout=subprocess.PIPE,
                              stderr=subprocess.PIPE, universal_newlines=True, timeout=self.timeout + 60)

    def around_truth(self, offset=(0.0, 0.0, 0.0)):
        with self.lock:
            t = self.truth
        self.assertEqual(t.header.frame_id, 'base_link')
        return ['--point'] + ['%.4f' % (v + o) for v, o in zip((t.point.x, t.point.y, t.point.z), offset)] + [
            '--frame', 'base_link', '--radius', str(self.radius)]

    def tips_with(self, params, seconds, min_frames=10, min_tips=0):
        """The perception launch file run with a parameter file for at least `seconds`, and until the detector
        has processed `min_frames` frames and published `min_tips` tips (up to LIMIT s: a loaded machine may
        give fewer frames in `seconds`): its tips, each with its distance to the ground truth."""
        with self.lock:
            del self.tips[:]
            type(self).frames_seen = 0
        launch = subprocess.Popen(['roslaunch', 'tbnpb_perception', 'tool_tip_perception.launch', 'params:=' + params,
                                   'surface_offset:=%g' % self.surface_offset],
                                  stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        try:
            start = time.time()
            while time.time() - start < LIMIT:
                with self.lock:
                    done = type(self).frames_seen >= min_frames and len(self.tips) >= min_tips
                if done and time.time() - start >= seconds:
                    break
                time.sleep(0.1)
            elapsed = time.time() - start
        finally:
            launch.send_signal(signal.SIGINT)
            try:
                launch.wait(timeout=20)
            except subprocess.TimeoutExpired:
                launch.kill()
                launch.wait()
        with self.lock:
            tips, truth, frames_done = list(self.tips), self.truth, type(self).frames_seen
        self.assertGreaterEqual(frames_done, min_frames, 'the detector processed %d frames in %.0f s' % (
            frames_done, elapsed))
        self.assertGreaterEqual(len(tips), min_tips, 'the detector gave %d tips in %.0f s' % (len(tips), elapsed))
        true = np.array([truth.point.x, truth.point.y, truth.point.z])
        return [(m, float(np.linalg.norm(np.array([m.point.x, m.point.y, m.point.z]) - true))) for m in tips]

    def test_1_fitted_bounds_find_the_cloth(self):
        out = os.path.join(self.tmp, 'calibrated.yaml')
        r = self.calibrate(out, self.around_truth())
        self.assertEqual(r.returncode, 0, 'calibrate_color failed:\n%s\n%s' % (r.stdout, r.stderr))
        rospy.loginfo('calibrate_color:\n%s', r.stdout)
        self.assertIn('fitted: hue', r.stdout)
        with open(out) as f:
            text = f.read()
        fitted = yaml.safe_load(text)
        with open(self.base) as f:
            base = yaml.safe_load(f)
        # the format of tool_tip_perception.yaml: its keys, the colour's fitted, the others its own
        self.assertEqual(set(fitted), set(base))
        for k in base:
            if k not in COLOUR_KEYS:
                self.assertEqual(fitted[k], base[k], k)
        self.assertTrue(text.startswith('# Colour bounds fitted by'), text[:200])
        self.assertTrue(all(0.0 <= fitted[k] <= 1.0 for k in COLOUR_KEYS[2:]), fitted)
        self.assertLess(fitted['s_min'], fitted['s_max'])
        self.assertLess(fitted['v_min'], fitted['v_max'])
        # the simulator's cloth is pink-red, about 342 deg (the shipped bounds: 340 .. 20)
        centre = fitted['h_min'] + ((fitted['h_max'] - fitted['h_min']) % 360.0) / 2.0
        self.assertLess(abs((centre - 342.0 + 180.0) % 360.0 - 180.0), 15.0, fitted)
        tips = self.tips_with(out, 8.0, min_tips=10)  # (the detector with the fitted file: 10 tips at least)
        errors = [d for _, d in tips]
        rospy.loginfo('fitted file: %d tips, mean %.1f mm, max %.1f mm from the ground truth', len(errors),
                      1e3 * np.mean(errors), 1e3 * max(errors))
        self.assertLess(float(np.mean(errors)), self.tolerance, 'mean %.1f mm' % (1e3 * np.mean(errors)))
        self.assertEqual(tips[-1][0].header.frame_id, 'base_link')

    def test_2_green_bounds_do_not(self):
        # the same file with a green hue range: nothing at the cloth (the calibration is what finds it)
        with open(self.base) as f:
            text = f.read()
        green = os.path.join(self.tmp, 'green.yaml')
        with open(green, 'w') as f:
            f.write(text.replace('h_min: 340.0', 'h_min: 100.0').replace('h_max: 20.0', 'h_max: 140.0'))
        near = [d for _, d in self.tips_with(green, 5.0) if d < self.tolerance]
        self.assertEqual(near, [], 'green bounds found the red cloth')

    def assert_refused(self, args, message):
        out = os.path.join(self.tmp, 'refused.yaml')
        r = self.calibrate(out, args)
        self.assertEqual(r.returncode, 1, 'calibrate_color %s: %d\n%s\n%s' % (args, r.returncode, r.stdout, r.stderr))
        self.assertIn(message, r.stderr)
        self.assertFalse(os.path.exists(out), 'a file was written')
        self.assertEqual([f for f in os.listdir(self.tmp) if '.tmp.' in f], [], 'a temporary file was left')

    def test_3_refusals(self):
        # a point in the air half a metre above the cloth: no cloth points
        self.assert_refused(self.around_truth((0.0, 0.0, 0.5)), 'is the cloth in the selection')
        self.assert_refused(['--input', '/no/such/cloud', '--timeout', '2'], 'nobody publishes it')
        self.assert_refused(self.around_truth() + ['--frame', 'no_such_frame', '--timeout', '3'],
                            'cannot put the point into the cloud')
        r = self.calibrate(os.path.join(self.tmp, 'x.yaml'), ['--radius', '-1'])
        self.assertEqual(r.returncode, 2, r.stderr)


if __name__ == '__main__':
    rospy.init_node('test_calibrate_color')
    rostest.rosrun('tbnpb_perception', 'calibrate_color', CalibrateColor)
