"""common.perception_offset: how much of the true control error the perceived tip's offset explains."""
import math
import os
import sys
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, '..', 'src'))

from launch_scripts.experiments.common import perception_offset  # noqa: E402

NAN = float('nan')


def reach(target, true, seen):
    # a Session.reaches row: t, target, model tip, true tip, seen tip, success, message, command, at rest, in motion
    return [0.0, *target, 0.0, 0.0, 0.0, *true, *seen, True, '', '', 1, 0.0]


class PerceptionOffset(unittest.TestCase):

    def test_a_camera_offset_the_controller_followed_explains_all(self):
        # the perceived tip 30 mm off in x, the controller put it on the target: the true tip is
        # 30 mm short, all of it the offset's
        rows = [reach((1.0, y, 1.0), (0.97, y, 1.0), (1.0, y, 1.0)) for y in (0.0, 0.1, 0.2)]
        o = perception_offset(rows)
        self.assertEqual(o['n'], 3)
        self.assertAlmostEqual(o['offset_mm'], 30.0, places=6)
        self.assertAlmostEqual(o['true_mm'], 30.0, places=6)
        self.assertAlmostEqual(o['without_offset_mm'], 0.0, places=6)
        self.assertAlmostEqual(o['explained'], 1.0, places=6)
        self.assertAlmostEqual(o['scatter_mm'], 0.0, places=6)  # the same offset every time

    def test_an_error_the_offset_does_not_cause(self):
        # the perceived tip 30 mm beyond the true one, which is itself 10 mm beyond the target:
        # taking the offset out makes it worse (explained < 0)
        rows = [reach((1.0, 0.0, 1.0), (1.01, 0.0, 1.0), (1.04, 0.0, 1.0))]
        o = perception_offset(rows)
        self.assertAlmostEqual(o['without_offset_mm'], 40.0, places=6)
        self.assertLess(o['explained'], 0.0)

    def test_the_scatter_about_the_offset(self):
        # perceived 10 mm beyond the true tip in x, then 10 mm short: no mean offset, 10 mm of scatter
        rows = [reach((1.0, 0.0, 1.0), (1.0, 0.0, 1.0), (1.01, 0.0, 1.0)),
                reach((1.0, 0.0, 1.0), (1.0, 0.0, 1.0), (0.99, 0.0, 1.0))]
        o = perception_offset(rows)
        self.assertAlmostEqual(o['offset_mm'], 0.0, places=6)
        self.assertAlmostEqual(o['scatter_mm'], 10.0, places=6)

    def test_unseen_reaches_are_left_out(self):
        rows = [reach((1.0, 0.0, 1.0), (0.98, 0.0, 1.0), (NAN, NAN, NAN)),
                reach((1.0, 0.0, 1.0), (0.98, 0.0, 1.0), (1.0, 0.0, 1.0))]
        o = perception_offset(rows)
        self.assertEqual(o['n'], 1)
        self.assertTrue(math.isclose(o['offset_mm'], 20.0, rel_tol=1e-9))
        self.assertIsNone(perception_offset([rows[0]]))
        self.assertIsNone(perception_offset([]))


if __name__ == '__main__':
    unittest.main()
