"""launch_scripts.timeseries: the nearest stamp within a tolerance."""
import os
import sys
import unittest

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), '..', 'src'))

from launch_scripts import timeseries  # noqa: E402


class Nearest(unittest.TestCase):

    def test_nearest_within_tolerance(self):
        t = [0.0, 0.1, 0.2, 0.3]
        self.assertEqual(timeseries.nearest(t, 0.14, 0.05), 1)
        self.assertEqual(timeseries.nearest(t, 0.16, 0.05), 2)
        self.assertEqual(timeseries.nearest(t, -0.01, 0.05), 0)
        self.assertEqual(timeseries.nearest(t, 0.3, 0.0), 3)

    def test_none_beyond_tolerance_or_empty(self):
        self.assertIsNone(timeseries.nearest([0.0, 0.1], 0.5, 0.05))
        self.assertIsNone(timeseries.nearest([], 0.1, 1.0))


if __name__ == '__main__':
    unittest.main()
