"""Looking samples up by time in a list of increasing stamps."""
import bisect


def nearest(times, t, tolerance):
    """The index of the stamp in `times` (increasing) nearest to t, if within tolerance, else None."""
    i = bisect.bisect_left(times, t)
    best = min((j for j in (i - 1, i) if 0 <= j < len(times)), key=lambda j: abs(times[j] - t), default=None)
    return best if best is not None and abs(times[best] - t) <= tolerance else None


# The tool at rest, the one rule every control figure is scored by (the experiments' Session,
# the demo's recorder, the tests): the tip moved less than REST_SPEED * REST_WINDOW (3 mm) over
# the last REST_WINDOW seconds. The cloth ball swings on its stick after a move; a point in
# motion is scored beside it as the in-motion error.
REST_WINDOW = 0.3  # [s]
REST_SPEED = 0.01  # [m/s]
REST_MAX_WAIT = 3.0  # [s] the longest the experiments wait for rest after a reach


def _dist(a, b):
    return sum((u - v) ** 2 for u, v in zip(a, b)) ** 0.5


def at_rest(times, points, i, window=REST_WINDOW, speed=REST_SPEED):
    """Whether the point at index i had stayed within speed * window of points[i] over the window
    before it (and the samples span the window)."""
    if times[i] - times[0] < window - 1e-9:
        return False
    j = bisect.bisect_left(times, times[i] - window)
    return all(_dist(points[k], points[i]) <= speed * window for k in range(j, i))


def at_rest_at(times, points, t, tolerance=0.05, **kw):
    """Whether the point nearest to time t (within tolerance [s]) was at rest (at_rest)."""
    i = nearest(times, t, tolerance)
    return i is not None and at_rest(times, points, i, **kw)


def first_rest(times, points, t0, t1, **kw):
    """The index of the first sample in [t0, t1] at rest, or None."""
    for i in range(bisect.bisect_left(times, t0), bisect.bisect_right(times, t1)):
        if at_rest(times, points, i, **kw):
            return i
    return None


def last_rest(times, points, t0, t1, **kw):
    """The index of the last sample in [t0, t1] at rest, or None."""
    for i in range(bisect.bisect_right(times, t1) - 1, bisect.bisect_left(times, t0) - 1, -1):
        if at_rest(times, points, i, **kw):
            return i
    return None


def score(times, points, target, t_motion, i_rest):
    """The control error of one reach: (error at rest or None, in-motion error at t_motion or None)
    [m]; i_rest from first_rest / last_rest."""
    rest = _dist(points[i_rest], target) if i_rest is not None else None
    j = nearest(times, t_motion, 0.1)
    return rest, (_dist(points[j], target) if j is not None else None)
