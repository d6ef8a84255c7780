"""Grasping states of the PR2 duster: labels like l500_phi30 and the paper's default set."""
import math
import re

# The paper's nine states of the PR2 simulation: l_tool {300, 500, 700} mm x phi_tool {0, 30, 60} deg.
PAPER_STATES = tuple('l%d_phi%d' % (mm, deg) for mm in (300, 500, 700) for deg in (0, 30, 60))

_LABEL = re.compile(r'^l(\d+)_phi(-?\d+)$')


def label(l_tool, phi_tool):
    """The label of a grasp (l_tool [m], phi_tool [rad]), as the simulator writes it."""
    return 'l%d_phi%d' % (round(l_tool * 1000), round(math.degrees(phi_tool)))


def parse_label(text):
    """(l_tool [m], phi_tool [rad]) of a label like l500_phi30; ValueError with a sentence otherwise."""
    m = _LABEL.match(text.strip())
    if not m:
        raise ValueError("'%s' is not a grasp label like l500_phi30 (l_tool in mm, phi_tool in deg)" % text)
    return int(m.group(1)) / 1000.0, math.radians(int(m.group(2)))


def parse_states(value):
    """A list of labels from a list or a comma/space separated string; 'paper' = the nine of the paper."""
    if isinstance(value, str):
        if value.strip() == 'paper':
            return list(PAPER_STATES)
        value = [v for v in re.split(r'[,\s]+', value) if v]
    states = [str(v) for v in value]
    for s in states:
        parse_label(s)
    if not states:
        raise ValueError('the list of grasping states is empty')
    if len(set(states)) != len(states):
        raise ValueError('the list of grasping states repeats a label: %s' % ', '.join(states))
    return states
