"""Facts about the robot models that scripts need, read from the URDF rather than repeated."""
import math
import xml.etree.ElementTree as ET

# The joints of u, in the model's order (the PR2's right arm).
ARM_JOINTS = ('r_shoulder_pan_joint', 'r_shoulder_lift_joint', 'r_upper_arm_roll_joint', 'r_elbow_flex_joint',
              'r_forearm_roll_joint', 'r_wrist_flex_joint', 'r_wrist_roll_joint')

# Range used for continuous joints, which have no limits in the URDF [rad].
CONTINUOUS_RANGE = (-math.pi, math.pi)


def joint_limits(urdf_xml, joints=ARM_JOINTS):
    """Map joint name -> (lower, upper) for every movable joint of a URDF string.

    Raises ValueError with a sentence when the XML is not a URDF, a limit is missing, or one of
    `joints` (the joints of u: the PR2's arm unless told) is not a movable joint of it.
    """
    try:
        root = ET.fromstring(urdf_xml)
    except ET.ParseError as e:
        raise ValueError('robot_description is not valid XML: %s' % e)
    if root.tag != 'robot':
        raise ValueError('robot_description has root <%s>, expected <robot>' % root.tag)
    limits = {}
    for j in root.findall('joint'):
        kind, name = j.get('type'), j.get('name')
        if kind == 'continuous':
            limits[name] = CONTINUOUS_RANGE
        elif kind in ('revolute', 'prismatic'):
            lim = j.find('limit')
            if lim is None or lim.get('lower') is None or lim.get('upper') is None:
                raise ValueError('joint %s has no <limit lower= upper=>' % name)
            limits[name] = (float(lim.get('lower')), float(lim.get('upper')))
    missing = [n for n in joints if n not in limits]
    if missing:
        raise ValueError('robot_description lacks the arm joints %s' % ', '.join(missing))
    return limits
