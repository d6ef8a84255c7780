"""launch_scripts.collection and .grasps: the posture walk, the resumable CSV, grasp labels."""
import math
import os
import sys
import tempfile
import unittest

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, '..', 'src'))

from launch_scripts import collection, grasps  # noqa: E402
from launch_scripts.robot_model import ARM_JOINTS, joint_limits  # noqa: E402

# the arm's limits from the URDF the stack ships (the walk's own callers read them the same way)
with open(os.path.join(HERE, '..', '..', 'tbnpb_description', 'urdf', 'pr2_arm.urdf')) as _f:
    _LIMITS = joint_limits(_f.read())
LIMITS = [_LIMITS[j] for j in ARM_JOINTS]
CENTRE = [0.08, 0.114, 0.629, -0.341, -0.757, -1.755, 0.041]


class PostureWalk(unittest.TestCase):

    def test_inside_box_and_limits(self):
        w = collection.posture_walk(CENTRE, 0.6, LIMITS, 3000, seed=1, label='l500_phi30')
        lo = np.maximum(np.array(CENTRE) - 0.6, [a for a, _ in LIMITS])
        hi = np.minimum(np.array(CENTRE) + 0.6, [b for _, b in LIMITS])
        self.assertTrue(np.all(w >= lo - 1e-12) and np.all(w <= hi + 1e-12))
        # the elbow's upper limit (0) cuts the box: the walk must respect it
        self.assertLessEqual(w[:, 3].max(), 0.0)

    def test_covers_the_box(self):
        # 1000 steps of 0.12 rad cover each joint's range: every fifth of the box is visited
        # at least 5 % of the time (a uniform spread gives 20 %; a stuck walk fails this)
        w = collection.posture_walk(CENTRE, 0.6, LIMITS, 1000, seed=1, label='l500_phi30')
        lo = np.maximum(np.array(CENTRE) - 0.6, [a for a, _ in LIMITS])
        hi = np.minimum(np.array(CENTRE) + 0.6, [b for _, b in LIMITS])
        for j in range(7):
            hist, _ = np.histogram(w[:, j], bins=5, range=(lo[j], hi[j]))
            self.assertGreater(hist.min() / len(w), 0.05, 'joint %d: %s' % (j, hist))

    def test_deterministic_per_seed_and_state(self):
        a = collection.posture_walk(CENTRE, 0.5, LIMITS, 50, seed=3, label='l700_phi60')
        b = collection.posture_walk(CENTRE, 0.5, LIMITS, 50, seed=3, label='l700_phi60')
        c = collection.posture_walk(CENTRE, 0.5, LIMITS, 50, seed=3, label='l300_phi0')
        np.testing.assert_array_equal(a, b)
        self.assertGreater(np.abs(a[1:] - c[1:]).max(), 0.01)
        np.testing.assert_allclose(a[0], CENTRE)  # the walk starts at the centre

    def test_box_outside_limits_is_refused(self):
        with self.assertRaises(ValueError):
            collection.posture_walk([5.0] * 7, 0.1, LIMITS, 10, 1, 'l500_phi30')


class ReferencePoints(unittest.TestCase):

    def test_the_task_reference_first_then_seeded_points_within_the_spread(self):
        a = collection.reference_points([0.8, 0.15, 1.6], 3, 0.1, seed=2)
        self.assertEqual(len(a), 3)
        self.assertEqual(a[0], [0.8, 0.15, 1.6])
        self.assertTrue(all(abs(p - q) <= 0.1 for pt in a[1:] for p, q in zip(pt, a[0])))
        self.assertEqual(a, collection.reference_points([0.8, 0.15, 1.6], 3, 0.1, seed=2))
        self.assertNotEqual(a[1], collection.reference_points([0.8, 0.15, 1.6], 3, 0.1, seed=3)[1])


class CsvLog(unittest.TestCase):

    def setUp(self):
        self.dir = tempfile.TemporaryDirectory()
        self.path = os.path.join(self.dir.name, 'sub', 'd.csv')

    def tearDown(self):
        self.dir.cleanup()

    def test_round_trip_and_resume(self):
        log = collection.CsvLog(self.path, 7)
        log.append('l500_phi30', [0.1] * 7, (0.8, -0.1, 1.6))
        log.append('l500_phi30', [0.2] * 7, (0.81, -0.1, 1.6))
        log.close()
        log = collection.CsvLog(self.path, 7)
        self.assertEqual(log.count('l500_phi30'), 2)
        log.append('l300_phi0', [0.3] * 7, (0.7, 0.0, 1.5))
        log.close()
        rows = collection.read_rows(self.path, 7)
        self.assertEqual([r[0] for r in rows], ['l500_phi30', 'l500_phi30', 'l300_phi0'])
        self.assertEqual(rows[1][2], (0.81, -0.1, 1.6))
        with open(self.path) as f:
            self.assertEqual(f.readline().strip(), 'grasp,u0,u1,u2,u3,u4,u5,u6,x,y,z')

    def test_partial_last_line_is_dropped_and_truncated(self):
        log = collection.CsvLog(self.path, 7)
        log.append('l500_phi30', [0.1] * 7, (0.8, -0.1, 1.6))
        log.close()
        with open(self.path, 'a') as f:
            f.write('l500_phi30,0.1,0.1')  # a run killed mid-line
        self.assertEqual(len(collection.read_rows(self.path, 7)), 1)
        log = collection.CsvLog(self.path, 7)
        log.append('l500_phi30', [0.2] * 7, (0.8, -0.1, 1.6))
        log.close()
        self.assertEqual(len(collection.read_rows(self.path, 7)), 2)

    def test_bad_lines_are_refused_with_their_number(self):
        os.makedirs(os.path.dirname(self.path))
        with open(self.path, 'w') as f:
            f.write('grasp,u0,u1,u2,u3,u4,u5,u6,x,y,z\nl500_phi30,1,2,3,4,5,6,7,8,9,nan\n')
        with self.assertRaisesRegex(ValueError, 'line 2: a field is NaN'):
            collection.read_rows(self.path, 7)
        with open(self.path, 'w') as f:
            f.write('grasp,u0,x,y,z\n')
        with self.assertRaisesRegex(ValueError, 'line 1: header'):
            collection.CsvLog(self.path, 7)

    def test_merge_keeps_the_order_and_refuses_unfinished_parts(self):
        a, b = self.path, os.path.join(self.dir.name, 'b.csv')
        for path, label, n in ((a, 'l300_phi0', 2), (b, 'l700_phi60', 3)):
            log = collection.CsvLog(path, 7)
            for i in range(n):
                log.append(label, [0.1 * i] * 7, (0.8, -0.1, 1.6 + i))
            log.close()
        out = os.path.join(self.dir.name, 'all.csv')
        dim_u, parts = collection.read_parts([a, b])
        collection.write_rows(out, dim_u, [r for part in parts for r in part])
        rows = collection.read_rows(out, 7)
        self.assertEqual([r[0] for r in rows], ['l300_phi0'] * 2 + ['l700_phi60'] * 3)
        self.assertEqual(rows[4][2], (0.8, -0.1, 3.6))
        with open(b, 'a') as f:
            f.write('l700_phi60,0.1')  # a worker killed mid-line
        with self.assertRaisesRegex(ValueError, 'partial line'):
            collection.read_parts([a, b])
        self.assertEqual(len(collection.read_rows(out, 7)), 5)  # the merged file was left as it was

    def test_wrong_sample_size_is_refused(self):
        log = collection.CsvLog(self.path, 7)
        with self.assertRaises(ValueError):
            log.append('l500_phi30', [0.1] * 6, (0, 0, 0))
        log.close()


class PairedDifference(unittest.TestCase):

    def test_pairs_by_state_and_nearest_posture(self):
        a = [('s1', [0.0, 0.0], (0.0, 0.0, 0.0)), ('s2', [1.0, 1.0], (1.0, 0.0, 0.0)),
             ('s1', [0.1, 0.0], (0.0, 0.0, 0.0)), ('s3', [0.0, 0.0], (0.0, 0.0, 0.0)),
             ('s1', [3.0, 3.0], (0.0, 0.0, 0.0))]
        # b skipped nothing but lists s1's postures in another order and has one a lacks; s3 is
        # only in a; a's s1 [3, 3] has no posture within 0.05 rad in b
        b = [('s2', [1.0, 1.02], (1.0, 0.0, 0.004)), ('s1', [0.1, 0.03], (0.0, 0.0, 0.0)),
             ('s1', [5.0, 5.0], (9.0, 9.0, 9.0)), ('s1', [0.0, 0.01], (0.003, 0.0, 0.0))]
        d = collection.paired_difference(a, b)
        self.assertEqual(d['pairs'], 3)
        self.assertEqual(d['unmatched'], 2)  # s1 [3, 3] and s3
        self.assertEqual(d['per_state'], {'s1': 2, 's2': 1})
        self.assertAlmostEqual(d['du_max_rad_median'], 0.02)  # of 0.01, 0.03, 0.02
        self.assertAlmostEqual(d['tip_m_median'], 0.003)  # of 0.003, 0, 0.004
        np.testing.assert_allclose(d['tip_mean_m'], [-0.001, 0.0, -0.004 / 3])

    def test_a_skipped_posture_shifts_nothing(self):
        walk = [[0.01 * k, -0.02 * k] for k in range(20)]
        b = [('s', u, (u[0], u[1], 0.0)) for u in walk]
        a = [r for k, r in enumerate(b) if k != 3]  # a skipped the fourth posture
        d = collection.paired_difference(a, b)
        self.assertEqual((d['pairs'], d['unmatched']), (19, 0))
        self.assertEqual(d['tip_m_p95'], 0.0)

    def test_nothing_in_common_or_other_sizes(self):
        with self.assertRaises(ValueError):
            collection.paired_difference([('s1', [0.0], (0, 0, 0))], [('s2', [0.0], (0, 0, 0))])
        with self.assertRaises(ValueError):
            collection.paired_difference([('s1', [0.0], (0, 0, 0))], [('s1', [0.0, 1.0], (0, 0, 0))])


class Grasps(unittest.TestCase):

    def test_labels(self):
        self.assertEqual(grasps.label(0.5, math.radians(30)), 'l500_phi30')
        l_tool, phi = grasps.parse_label('l700_phi-30')
        self.assertAlmostEqual(l_tool, 0.7)
        self.assertAlmostEqual(phi, math.radians(-30))
        self.assertEqual(len(grasps.PAPER_STATES), 9)
        # the MusashiLarm's psi_tool, as tbnpb_sim's GraspState::label() writes it (musashi_test.cpp
        # checks the same labels)
        self.assertEqual(grasps.label(0.5, math.radians(30), math.radians(-30)), 'l500_phi30_psi-30')
        self.assertEqual(grasps.label(0.5, math.radians(60), math.radians(0.4)), 'l500_phi60')
        l_tool, phi, psi = grasps.parse_label('l500_phi0_psi30', with_psi=True)
        self.assertAlmostEqual(psi, math.radians(30))
        self.assertEqual(grasps.parse_label('l500_phi30', with_psi=True)[2], 0.0)
        with self.assertRaises(ValueError):
            grasps.parse_label('l500_phi0_psi30')  # a psi would be lost
        self.assertEqual(grasps.parse_states('paper'), list(grasps.PAPER_STATES))
        self.assertEqual(grasps.parse_states('l300_phi0, l700_phi60'), ['l300_phi0', 'l700_phi60'])
        for bad in ('l500', 'x', 'l300_phi0,l300_phi0', ''):
            with self.assertRaises(ValueError):
                grasps.parse_states(bad)


if __name__ == '__main__':
    unittest.main()
