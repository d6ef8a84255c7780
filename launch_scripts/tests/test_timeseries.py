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


def swinging(t_stop, amplitude=0.05, period=1.0, decay=0.6, dt=0.02, t_end=6.0):
    """A tip that moves at 0.2 m/s along x until t_stop, then swings about its end point with a
    damped oscillation; (times, points, rest point)."""
    import math
    times, points = [], []
    for k in range(int(t_end / dt) + 1):
        t = k * dt
        if t <= t_stop:
            x = 0.2 * t
        else:
            s = t - t_stop
            x = 0.2 * t_stop + amplitude * math.exp(-s / decay) * math.sin(2 * math.pi * s / period)
        points.append((x, 0.0, 1.0))
        times.append(t)
    return times, points, (0.2 * t_stop, 0.0, 1.0)


def test_rest_is_found_once_the_swing_has_died_down():
    times, points, end = swinging(t_stop=1.0)
    i = timeseries.first_rest(times, points, 1.0, 6.0)
    assert i is not None
    # 5 cm decaying with 0.6 s: at rest 1.34 s after the stop (the swing down to about 5 mm, of
    # which a 0.3 s window sees less than 3 mm), not while it is wider
    assert 2.0 < times[i] < 3.0, times[i]
    assert not any(timeseries.at_rest(times, points, k) for k in range(len(times)) if 1.0 < times[k] < 1.8)
    rest, motion = timeseries.score(times, points, end, 1.0 + 0.25, i)
    assert rest < 0.0054  # within what is left of the swing then: 50 mm * exp(-1.34 / 0.6)
    assert motion > 0.02  # a quarter period after the stop the swing is at its widest


def test_a_point_still_moving_is_not_at_rest():
    times, points, _ = swinging(t_stop=10.0, t_end=3.0)  # moving throughout
    assert timeseries.first_rest(times, points, 0.0, 3.0) is None
    assert timeseries.last_rest(times, points, 0.0, 3.0) is None
    rest, motion = timeseries.score(times, points, (0.0, 0.0, 1.0), 2.0, None)
    assert rest is None and abs(motion - 0.4) < 1e-9


def test_the_last_rest_before_the_next_target():
    # the point rests before it moves and again after: the last rest before t = 6 s is after the move
    times, points, _ = swinging(t_stop=1.0)
    before = [(0.0, 0.0, 1.0)] * 25  # 0.5 s at rest at the start point
    times = [-0.5 + 0.02 * k for k in range(25)] + times
    points = before + points
    j = timeseries.last_rest(times, points, -0.5, 6.0)
    assert times[j] > 3.0
    assert timeseries.first_rest(times, points, -0.5, 6.0) is not None
    assert times[timeseries.first_rest(times, points, -0.5, 6.0)] < 0.0
    assert not timeseries.at_rest(times, points, 5)  # 0.1 s in: the window is not yet spanned


def test_at_rest_at_a_time():
    # what the estimation figures are scored by: the point nearest to a time, at rest or not
    times, points, _ = swinging(t_stop=1.0)
    assert not timeseries.at_rest_at(times, points, 1.3)  # swinging just after the stop
    assert timeseries.at_rest_at(times, points, 5.0)  # long settled
    assert not timeseries.at_rest_at(times, points, 99.0)  # no point near that time
