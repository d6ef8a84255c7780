#!/usr/bin/python3
"""The demo writes its CSVs, plots and summary; the duster task moved the tip; the push slipped the grasp.

demo_graph.test (the PR2) and musashi_demo.test (the MusashiLarm) run it. Parameters: ~results_dir;
~push_text, what the simulator's answer to the push says when the grasp changed ("slipped" on
the PR2, "the grasp moved" on the MusashiLarm); ~min_estimates, the estimated tips expected
(the PR2's learning node estimates from /joint_states at 10 Hz; the MusashiLarm's from each
command, one per target); ~control_bound, the largest control error at rest [m] on the true tip
of a target scored before the push, and ~adapt_ratio, the most the last target's error after the
push may be of the first's after it (p follows the new grasp; unset: neither checked).
"""
import csv
import json
import math
import os
import time
import unittest

import rospy
import rostest
from diagnostic_msgs.msg import DiagnosticArray

# [s] of wall time for summary.json: the graph records 24 s of simulated time, in lock step at
# most real time (about 30 s with start-up on an idle machine). On a loaded two-core machine: 20 s
# of start-up (the nodes, the model), the 24 s at a third of real time (72 s) and the recorder's
# plots fit. (demo_graph.test's and musashi_demo.test's time-limit holds it.)
TIMEOUT = 120.0


class DemoOutputs(unittest.TestCase):

    def test_outputs(self):
        # the duster task's diagnostics while it runs (the last report of its targets)
        task = []
        sub = rospy.Subscriber('/diagnostics', DiagnosticArray, lambda m: task.extend(
            s for s in m.status if s.name == 'duster_task: targets'))
        out = rospy.get_param('~results_dir')
        summary = os.path.join(out, 'summary.json')
        # The recorder writes summary.json last (after summary.md), atomically; wait for one newer
        # than this test.
        started = time.time()
        while not (os.path.exists(summary) and os.path.getmtime(summary) >= started):
            self.assertLess(time.time() - started, TIMEOUT, 'no new %s within %.0f s' % (summary, TIMEOUT))
            time.sleep(0.2)
        with open(summary) as f:
            figures = json.load(f)
        self.assertGreaterEqual(os.path.getmtime(os.path.join(out, 'summary.md')), started, 'no new summary.md')
        with open(os.path.join(out, 'tip.csv')) as f:
            rows = list(csv.DictReader(f))
        # ground truth at 50 Hz for 24 s, minus start-up
        self.assertGreater(len(rows), 600, 'only %d samples recorded' % len(rows))
        xs = [float(r['x']) for r in rows]
        zs = [float(r['z']) for r in rows]
        self.assertGreater(max(xs) - min(xs) + max(zs) - min(zs), 0.05, 'the arm did not move the tip')
        phi = [float(r['phi_tool']) for r in rows]
        early = [p for r, p in zip(rows, phi) if float(r['t']) < 9.0]
        late = [p for r, p in zip(rows, phi) if float(r['t']) > 16.0]
        self.assertTrue(early and late, 'the recording does not span the push')
        # the push at 12 s (the PR2's 8 N, the MusashiLarm's 15 N) turns the stick in the hand by
        # more than 0.05 rad (measured: ~0.2 and ~1 rad)
        self.assertGreater(abs(late[-1] - early[0]), 0.05, 'the push did not slip the grasp')
        self.assertIsNotNone(figures['push'], 'the push was not made: %s' % figures)
        self.assertTrue(figures['push']['slipped'], figures['push'])  # the simulator's answer, as a field
        self.assertIn(rospy.get_param('~push_text', 'slipped'), figures['push']['message'])
        self.assertEqual(figures['samples'], len(rows))
        # perception ran on the camera and tracked the tip: bound 40 mm on the mean error
        # (measured about 10-13 mm with the arm moving, tbnpb_perception/README.md)
        perception = figures['perception']
        self.assertGreater(perception['tips'], 0, 'no tips on /tool_tip/measured')
        self.assertLess(perception['error_mean_m'], 0.040, perception)
        self.assertLessEqual(perception['error_median_m'], perception['error_max_m'], perception)
        for png in ('tip.png', 'errors.png', 'pb.png'):
            self.assertGreater(os.path.getsize(os.path.join(out, png)), 1000, png)
        # the duster task reached targets through the controller (a target every ~3 s), and the
        # learning node estimated the tip and published its grasping state
        with open(os.path.join(out, 'control.csv')) as f:
            control = list(csv.DictReader(f))
        self.assertGreaterEqual(len(control), 3, 'only %d targets reached' % len(control))
        # scored at rest (the tip moved less than 3 mm in 0.3 s) where it came to rest, the
        # in-motion error beside it: at rest, the error is the rest point's
        for c in control:
            self.assertIn(c['at_rest'], ('0', '1'))
            self.assertTrue(math.isfinite(float(c['in_motion_error_m'])))
            if c['at_rest'] == '0':
                self.assertEqual(c['error_m'], c['in_motion_error_m'])
        at_rest = sum(c['at_rest'] == '1' for c in control)
        self.assertGreaterEqual(at_rest, rospy.get_param('~min_at_rest', 1), '%d of %d targets at rest' % (
            at_rest, len(control)))
        self.assertEqual((figures['targets_scored'], figures['targets_at_rest']), (len(control), at_rest))
        # the control error on the true tip of every target scored before the grasp changed (the
        # push, seen in tip.csv as phi_tool leaving its first value), with p at the grasp held
        bound = rospy.get_param('~control_bound', None)
        if bound is not None:
            slip = next(float(r['t']) for r, p in zip(rows, phi) if abs(p - phi[0]) > 0.01)
            before = [c for c in control if float(c['t_scored']) < slip and c['at_rest'] == '1']
            errors = ['%.1f' % (1e3 * float(c['error_m'])) for c in before]
            rospy.loginfo('demo_outputs: control error at rest before the push (at %.2f s): %s mm; after it: %s mm',
                          slip, ', '.join(errors), ', '.join('%.1f' % (1e3 * float(c['error_m'])) for c in control
                                                             if float(c['t_scored']) >= slip))
            self.assertGreaterEqual(len(before), 2, 'only %d targets scored at rest before the push at %.2f s' % (
                len(before), slip))
            for c in before:
                where = '(%s, %s, %s)' % (c['target_x'], c['target_y'], c['target_z'])
                self.assertLess(float(c['error_m']), bound, 'target %s: the true tip %.1f mm from it (bound %.0f mm; '
                                'before the push: %s mm)' % (where, 1e3 * float(c['error_m']), 1e3 * bound,
                                                             ', '.join(errors)))
            after = [float(c['error_m']) for c in control if float(c['t_scored']) >= slip and c['at_rest'] == '1']
            self.assertGreaterEqual(len(after), 2, 'only %d targets scored at rest after the push' % len(after))
            ratio = rospy.get_param('~adapt_ratio')
            self.assertLess(after[-1], ratio * after[0], 'after the push the error went from %.1f to %.1f mm (%s mm): '
                            'p did not follow the grasp' % (1e3 * after[0], 1e3 * after[-1],
                                                            ', '.join('%.1f' % (1e3 * e) for e in after)))
        with open(os.path.join(out, 'estimation.csv')) as f:
            # the PR2: at least 5 s of the 10 Hz estimates (the learning node starts last: it loads
            # the model); the MusashiLarm: one per target
            self.assertGreaterEqual(len(list(csv.DictReader(f))), rospy.get_param('~min_estimates', 50))
        with open(os.path.join(out, 'pb.csv')) as f:
            self.assertGreater(len(list(csv.DictReader(f))), 1)
        # the error table: each row has its four phases, a mean [m] or null where a phase had none
        phases = {'first_10_s', 'before_push_10_s', 'after_push_10_s', 'last_10_s'}
        for row in ('estimation', 'estimation_at_rest', 'control_at_rest', 'control_in_motion'):
            self.assertEqual(set(figures['error_mean_m'][row]), phases, row)
        self.assertTrue(any(v is not None for v in figures['error_mean_m']['control_at_rest'].values()),
                        figures['error_mean_m'])
        # the duster task reported its targets on /diagnostics while it ran: some sent and reached,
        # none reached that was not sent
        sub.unregister()
        self.assertTrue(task, 'no "duster_task: targets" status on /diagnostics')
        values = {kv.key: kv.value for kv in task[-1].values}
        self.assertGreaterEqual(int(values['targets sent']), 3, values)
        self.assertGreaterEqual(int(values['reached']), 1, values)
        self.assertLessEqual(int(values['reached']) + int(values['not reached']), int(values['targets sent']), values)
        self.assertEqual(task[-1].hardware_id, '/duster_task')


if __name__ == '__main__':
    rospy.init_node('test_demo_outputs')
    rostest.rosrun('tbnpb_test', 'demo_outputs', DemoOutputs)
