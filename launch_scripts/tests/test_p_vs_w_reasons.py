"""control_update_p_vs_w's measured reasons for a missed target: how the errors after 20 samples are spread."""
import os
import sys
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, '..', 'src'))

from launch_scripts.experiments.control_update_p_vs_w import spread  # noqa: E402


class Spread(unittest.TestCase):

    def test_errors_still_falling_are_called_so_with_both_means(self):
        # p still converging while the first targets were scored (the lock-step run of da33db6)
        v = [60.5, 50.6, 16.1, 37.9, 35.9, 34.7, 27.8, 25.8, 26.0, 28.5, 24.4, 20.2, 21.6, 13.6, 20.4, 19.6, 10.0]
        text = spread(v)
        self.assertTrue(text.startswith('still falling'), text)
        self.assertIn('the first 5 targets 40.2 mm', text)
        self.assertIn('the last 5 17.0 mm', text)

    def test_a_flat_error_is_steady(self):
        v = [24.0, 26.0, 25.0, 23.0, 27.0, 24.5, 25.5, 26.5, 23.5, 25.0]
        self.assertEqual(spread(v), 'a steady error, not a few bad targets')

    def test_errors_apart_by_an_order_are_spread_out(self):
        v = [1.0, 1.5, 20.0, 22.0, 2.0, 25.0, 21.0, 1.2, 24.0, 23.0]
        self.assertEqual(spread(v), 'spread out')

    def test_too_few_targets_for_a_trend(self):
        self.assertEqual(spread([60.0, 50.0, 16.0, 10.0]), 'spread out')


if __name__ == '__main__':
    unittest.main()
