"""Looking samples up by time in a list of increasing stamps."""
import bisect


def nearest(times, t, tolerance):
    """The index of the stamp in `times` (increasing) nearest to t, if within tolerance, else None."""
    i = bisect.bisect_left(times, t)
    best = min((j for j in (i - 1, i) if 0 <= j < len(times)), key=lambda j: abs(times[j] - t), default=None)
    return best if best is not None and abs(times[best] - t) <= tolerance else None
