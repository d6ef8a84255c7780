"""The grasp label, one definition for Python and C++ (include/tbnpb_msgs/grasp_label.h; the two
agree on the shared vectors in test/grasp_labels.txt).

    l<l_tool in mm>_phi<phi_tool in deg>[_psi<psi_tool in deg>]     l500_phi30, l500_phi30_psi-30

Each value is rounded half away from zero, as C's lround (30.5 deg -> 31, -0.5 deg -> -1; not
Python's round, which rounds half to even), degrees as x * 180 / pi; "_psi" only when psi_tool
rounds to a non-zero degree. Parsing takes 1-6 digits per value (l non-negative, phi and psi
optionally negative), surrounding white space ignored, degrees back as d * pi / 180.
"""
import math
import re

_LABEL = re.compile(r'^l([0-9]{1,6})_phi(-?[0-9]{1,6})(?:_psi(-?[0-9]{1,6}))?$')


def round_half_away(x):
    """x rounded to the nearest integer, halves away from zero (C's lround)."""
    if not math.isfinite(x):
        raise ValueError('cannot round %r' % x)
    a = abs(x)
    r = math.floor(a)
    if a - r >= 0.5:  # exact: a - floor(a) loses no bits
        r += 1
    return int(r) if x >= 0 else -int(r)


def grasp_label(l_tool, phi_tool, psi_tool=0.0):
    """'l500_phi30' for l_tool 0.5 m, phi_tool 30 deg; '_psi-30' appended for psi_tool -30 deg.
    ValueError on a non-finite value."""
    values = (float(l_tool), float(phi_tool), float(psi_tool))
    if not all(math.isfinite(v) for v in values):
        raise ValueError('a grasp label needs finite l_tool, phi_tool and psi_tool (got %r)' % (values,))
    text = 'l%d_phi%d' % (round_half_away(values[0] * 1000.0), round_half_away(values[1] * 180.0 / math.pi))
    psi = round_half_away(values[2] * 180.0 / math.pi)
    return text + ('_psi%d' % psi if psi != 0 else '')


def parse_grasp_label(text):
    """(l_tool [m], phi_tool [rad], psi_tool [rad], has_psi) of a geometric label (l500_phi30,
    l500_phi30_psi-30; psi_tool 0 when it has none); ValueError with a sentence for anything else
    (free grasps such as grasp1 included)."""
    m = _LABEL.match(text.strip()) if isinstance(text, str) else None
    if not m:
        raise ValueError("'%s' is not a grasp label like l500_phi30 or l500_phi30_psi-30 "
                         "(l_tool in mm, phi_tool and psi_tool in deg)" % (text,))
    psi = m.group(3)
    return (int(m.group(1)) / 1000.0, int(m.group(2)) * math.pi / 180.0,
            int(psi) * math.pi / 180.0 if psi else 0.0, psi is not None)
