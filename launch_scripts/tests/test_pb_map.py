"""pb_map's geometry: the convex hull of the trained states and whether a free grasp lies in it."""
import os
import sys
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, '..', 'src'))

from launch_scripts.experiments.pb_map import convex_hull, inside_hull, spearman  # noqa: E402


class PbMapGeometry(unittest.TestCase):

    def test_hull_of_a_grid(self):
        # the 3 x 3 grid of the MusashiLarm's stage-1 states (phi x psi): the hull is its 4 corners
        grid = [(x, y) for x in (0, 1, 2) for y in (0, 1, 2)]
        hull = convex_hull(grid)
        self.assertEqual(sorted(hull), [(0, 0), (0, 2), (2, 0), (2, 2)])
        self.assertTrue(inside_hull(hull, (1.0, 1.0)))
        self.assertTrue(inside_hull(hull, (0.0, 1.0)))  # on an edge counts as inside
        self.assertFalse(inside_hull(hull, (2.1, 1.0)))
        self.assertFalse(inside_hull(hull, (-0.5, -0.5)))

    def test_hull_of_a_skewed_table(self):
        table = [(0.3, -0.2), (-0.1, 0.4), (0.05, 0.0), (-0.4, -0.3), (0.0, 0.1)]
        hull = convex_hull(table)
        self.assertNotIn((0.05, 0.0), hull)
        self.assertNotIn((0.0, 0.1), hull)
        self.assertTrue(inside_hull(hull, (0.0, 0.0)))
        self.assertFalse(inside_hull(hull, (0.3, 0.3)))

    def test_too_few_points_have_no_inside(self):
        self.assertFalse(inside_hull(convex_hull([(0, 0), (1, 1)]), (0.5, 0.5)))

    def test_spearman_orders(self):
        self.assertAlmostEqual(spearman([0, 30, 60], [0.1, 0.5, 0.9]), 1.0)
        self.assertAlmostEqual(spearman([0, 30, 60], [0.9, 0.5, 0.1]), -1.0)


if __name__ == '__main__':
    unittest.main()
