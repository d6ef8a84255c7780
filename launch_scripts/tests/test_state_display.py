"""state_display's confidence ellipse of p (the Gauss-Newton updater's covariance) on the PB panel."""
import math
import os
import sys

import pytest

rospy = pytest.importorskip('rospy')
from visualization_msgs.msg import Marker  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, '..', 'src'))

from launch_scripts.nodes import state_display as sd  # noqa: E402


def test_the_ellipse_is_the_two_sigma_outline_of_the_covariance():
    p = (0.3, -0.2)
    # standard deviations 0.1 and 0.2, correlated 0.5
    s0, s1, rho = 0.1, 0.2, 0.5
    cov = [s0 * s0, rho * s0 * s1, rho * s0 * s1, s1 * s1]
    pts = sd.confidence_ellipse(p, cov)
    assert len(pts) == sd.ELLIPSE_POINTS + 1 and pts[0] == pytest.approx(pts[-1])
    # every point has the Mahalanobis distance sigma (2) from p
    det = cov[0] * cov[3] - cov[1] * cov[2]
    for x, y in pts:
        dx, dy = x - p[0], y - p[1]
        m2 = (cov[3] * dx * dx - 2 * cov[1] * dx * dy + cov[0] * dy * dy) / det
        assert math.sqrt(m2) == pytest.approx(sd.ELLIPSE_SIGMA, rel=1e-9)
    # and it reaches 2 sigma along each axis at most
    assert max(abs(x - p[0]) for x, _ in pts) == pytest.approx(2 * s0, rel=1e-2)
    assert max(abs(y - p[1]) for _, y in pts) == pytest.approx(2 * s1, rel=1e-2)


def test_a_smaller_covariance_draws_a_smaller_ellipse():
    p = (0.0, 0.0)
    wide = sd.confidence_ellipse(p, [0.04, 0.0, 0.0, 0.04])
    narrow = sd.confidence_ellipse(p, [0.0004, 0.0, 0.0, 0.0004])
    assert max(math.hypot(*q) for q in narrow) == pytest.approx(0.1 * max(math.hypot(*q) for q in wide))


@pytest.mark.parametrize('p, cov', [
    ((0.0, 0.0), []),  # the SGD modes: no covariance
    ((0.0, 0.0), [1.0, 0.0, 0.0]),  # wrong size
    ((0.0, 0.0), [float('nan'), 0.0, 0.0, 1.0]),
    ((0.0, 0.0), [float('inf')] * 4),  # too few samples for a fit
    ((0.0, 0.0), [1.0, 2.0, 2.0, 1.0]),  # not positive definite
    ((0.0,), [1.0]),  # dim(p) 1: nothing to outline
])
def test_no_ellipse_without_a_usable_covariance(p, cov):
    assert sd.confidence_ellipse(p, cov) == []


def ellipse_marker(arr):
    return next(m for m in arr.markers if m.ns == 'pb_panel' and m.id == 7)


def test_the_panel_draws_the_ellipse_and_removes_it():
    table = [('a', (0.0, 0.0)), ('b', (1.0, 1.0))]
    args = ('base_link', [0.0, 0.9, 1.3], 0.95, 0.5, table, [(0.5, 0.5)], (0.5, 0.5), 'a', 'text', rospy.Time(0))
    m = ellipse_marker(sd.panel_markers(*args, covariance=[0.01, 0.0, 0.0, 0.01]))
    assert m.action == Marker.ADD and len(m.points) == sd.ELLIPSE_POINTS + 1
    # within the panel even when p is barely determined
    wide = ellipse_marker(sd.panel_markers(*args, covariance=[100.0, 0.0, 0.0, 100.0]))
    assert all(abs(q.y) <= 0.25 + 1e-12 and abs(q.z) <= 0.25 + 1e-12 for q in wide.points)
    assert ellipse_marker(sd.panel_markers(*args)).action == Marker.DELETE
