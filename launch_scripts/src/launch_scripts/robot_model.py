"""Facts about the robot models that scripts need, read from the URDF rather than repeated."""
import math
import xml.etree.ElementTree as ET

# The joints of u, in the model's order (the PR2's right arm).
ARM_JOINTS = ('r_shoulder_pan_joint', 'r_shoulder_lift_joint', 'r_upper_arm_roll_joint', 'r_elbow_flex_joint',
              'r_forearm_roll_joint', 'r_wrist_flex_joint', 'r_wrist_roll_joint')

# Range used for continuous joints, which have no limits in the URDF [rad].
CONTINUOUS_RANGE = (-math.pi, math.pi)


class Joint:
    """A movable joint of a URDF: its kind, hard and soft limits [rad or m] and velocity limit."""

    def __init__(self, name, kind, lower=-math.inf, upper=math.inf, soft_lower=None, soft_upper=None, velocity=0.0):
        self.name, self.kind = name, kind
        self.lower, self.upper = lower, upper
        self.soft_lower = lower if soft_lower is None else max(lower, soft_lower)
        self.soft_upper = upper if soft_upper is None else min(upper, soft_upper)
        self.velocity = velocity

    @property
    def continuous(self):
        return self.kind == 'continuous'


def urdf_joints(urdf_xml):
    """Map name -> Joint of every movable joint of a URDF string, with the <safety_controller> soft
    limits a real arm's safety controllers hold it within (the hard limits where there are none).
    ValueError with a sentence for XML that is not a URDF or a limited joint without limits."""
    try:
        root = ET.fromstring(urdf_xml)
    except ET.ParseError as e:
        raise ValueError('robot_description is not valid XML: %s' % e)
    if root.tag != 'robot':
        raise ValueError('robot_description has root <%s>, expected <robot>' % root.tag)
    out = {}
    for j in root.findall('joint'):
        kind, name = j.get('type'), j.get('name')
        if kind not in ('revolute', 'prismatic', 'continuous'):
            continue
        lim, safety = j.find('limit'), j.find('safety_controller')
        velocity = float(lim.get('velocity', 0.0)) if lim is not None else 0.0
        if kind == 'continuous':
            out[name] = Joint(name, kind, velocity=velocity)
            continue
        if lim is None or lim.get('lower') is None or lim.get('upper') is None:
            raise ValueError('joint %s has no <limit lower= upper=>' % name)
        soft = (None, None)
        if safety is not None:
            soft = tuple(float(safety.get(k)) if safety.get(k) is not None else None
                         for k in ('soft_lower_limit', 'soft_upper_limit'))
        out[name] = Joint(name, kind, float(lim.get('lower')), float(lim.get('upper')), soft[0], soft[1], velocity)
    return out


def joint_limits(urdf_xml, joints=ARM_JOINTS):
    """Map joint name -> (lower, upper) for every movable joint of a URDF string (continuous
    joints: CONTINUOUS_RANGE).

    Raises ValueError with a sentence when the XML is not a URDF, a limit is missing, or one of
    `joints` (the joints of u: the PR2's arm unless told) is not a movable joint of it.
    """
    limits = {n: CONTINUOUS_RANGE if j.continuous else (j.lower, j.upper) for n, j in urdf_joints(urdf_xml).items()}
    missing = [n for n in joints if n not in limits]
    if missing:
        raise ValueError('robot_description lacks the arm joints %s' % ', '.join(missing))
    return limits
