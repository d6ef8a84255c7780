"""Grasping states of the duster: labels like l500_phi30 (l500_phi30_psi-30 on the MusashiLarm), the paper's set.

The labels are tbnpb_msgs.grasp_label's, the one definition C++ shares (tbnpb_msgs/grasp_label.h,
used by tbnpb_sim's GraspState::label()): l_tool in mm, phi_tool and psi_tool in degrees, rounded
half away from zero; "_psi<deg>" only when psi_tool rounds to a non-zero degree.
"""
import math
import re

from tbnpb_msgs.grasp_label import grasp_label, parse_grasp_label

# The paper's nine states of the PR2 simulation: l_tool {300, 500, 700} mm x phi_tool {0, 30, 60} deg.
PAPER_STATES = tuple(grasp_label(mm / 1000.0, math.radians(deg)) for mm in (300, 500, 700) for deg in (0, 30, 60))
# The paper's nine of the MusashiLarm's geometric simulator: l_tool 500 mm, phi_tool {0, 30, 60} deg x
# psi_tool {-30, 0, 30} deg (labels as label() writes them: no _psi for psi 0).
MUSASHI_STATES = tuple(grasp_label(0.5, math.radians(phi), math.radians(psi)) for phi in (0, 30, 60)
                       for psi in (-30, 0, 30))
# The MusashiLarm's four free grasps (tbnpb_sim's musashi_sim: seeded, not on the grid).
FREE_GRASPS = ('grasp1', 'grasp2', 'grasp3', 'grasp4')
_FREE = re.compile(r'^grasp\d+$')


def label(l_tool, phi_tool, psi_tool=0.0):
    """The label of a grasp (l_tool [m], phi_tool, psi_tool [rad]), as the simulators write it."""
    return grasp_label(l_tool, phi_tool, psi_tool)


def parse_label(text, with_psi=False):
    """(l_tool [m], phi_tool [rad]) of a label like l500_phi30, and psi_tool [rad] with with_psi
    (0 when the label has none); ValueError with a sentence otherwise, and for a label with a psi
    when with_psi is False (the PR2's states have none: losing it silently would merge states)."""
    l_tool, phi, psi, has_psi = parse_grasp_label(text)
    if with_psi:
        return l_tool, phi, psi
    if has_psi:
        raise ValueError("'%s' has a psi_tool: read it with parse_label(text, with_psi=True)" % text)
    return l_tool, phi


def is_free(text):
    """Whether a label names a free grasp (grasp1 ..), set by name rather than by its geometry."""
    return bool(_FREE.match(text.strip()))


def parse_states(value):
    """A list of labels from a list or a comma/space separated string.

    'paper' = the PR2's nine of the paper, 'musashi' = the MusashiLarm's nine (phi x psi), 'free' =
    its four free grasps. Each label is geometric (l500_phi30, l500_phi30_psi-30) or a free grasp.
    """
    if isinstance(value, str):
        named = {'paper': PAPER_STATES, 'musashi': MUSASHI_STATES, 'free': FREE_GRASPS}
        if value.strip() in named:
            return list(named[value.strip()])
        value = [v for v in re.split(r'[,\s]+', value) if v]
    states = [str(v) for v in value]
    for s in states:
        if not is_free(s):
            parse_label(s, with_psi=True)
    if not states:
        raise ValueError('the list of grasping states is empty')
    if len(set(states)) != len(states):
        raise ValueError('the list of grasping states repeats a label: %s' % ', '.join(states))
    return states


def describe(text, tool_type='normal'):
    """What a person does to set the grasp of a label, in words (collect_data's prompt on a robot):
    e.g. 'hold the duster 300 mm from its end, tilted 30 deg'. l_tool is the stick's length from
    the gripper to its end, phi_tool its tilt across the parallel gripper, psi_tool about the
    second axis."""
    tool = 'connected duster' if tool_type == 'connected' else 'duster'
    if is_free(text):
        return 'hold the %s in the free grasp %s (as you grasped it when its data were named)' % (tool, text)
    l_tool, phi, psi = parse_label(text, with_psi=True)
    out = 'hold the %s %.0f mm from its end, tilted %.0f deg' % (tool, 1000 * l_tool, math.degrees(phi))
    if round(math.degrees(psi)):
        out += ', turned %.0f deg about the second axis' % math.degrees(psi)
    return out
