"""The origin of a frame through a URDF's chain of joints, for the simulator tests' tf checks
(a few lines of numpy, so that a test compares tf with the URDF without a kinematics library)."""
import math
import xml.etree.ElementTree as ElementTree

import numpy as np


def rotation(axis, angle):
    """The rotation matrix of `angle` [rad] about the unit vector `axis` (Rodrigues)."""
    k = np.array([[0, -axis[2], axis[1]], [axis[2], 0, -axis[0]], [-axis[1], axis[0], 0]])
    return np.eye(3) + math.sin(angle) * k + (1 - math.cos(angle)) * k @ k


def position(urdf_xml, base, frame, q):
    """The origin of `frame` in `base` [m] by the URDF's chain at the joint positions q (name ->
    rad or m): each joint's origin (xyz, then rpy as Rz(y) Ry(p) Rx(r)), then its motion along or
    about its axis (revolute, continuous, prismatic; fixed joints none)."""
    joints = {j.find('child').get('link'): j for j in ElementTree.fromstring(urdf_xml).iter('joint')}
    chain, link = [], frame
    while link != base:
        chain.append(joints[link])
        link = chain[-1].find('parent').get('link')
    rot, pos = np.eye(3), np.zeros(3)
    for j in reversed(chain):
        origin = j.find('origin')
        xyz = [float(v) for v in origin.get('xyz', '0 0 0').split()] if origin is not None else [0.0] * 3
        r, p, y = (float(v) for v in origin.get('rpy', '0 0 0').split()) if origin is not None else (0.0,) * 3
        pos = pos + rot @ np.array(xyz)
        rot = rot @ rotation((0, 0, 1), y) @ rotation((0, 1, 0), p) @ rotation((1, 0, 0), r)
        kind = j.get('type')
        if kind in ('revolute', 'continuous', 'prismatic'):
            axis = j.find('axis')
            a = np.array([float(v) for v in (axis.get('xyz') if axis is not None else '1 0 0').split()])
            a = a / np.linalg.norm(a)
            if kind == 'prismatic':
                pos = pos + rot @ (a * q[j.get('name')])
            else:
                rot = rot @ rotation(a, q[j.get('name')])
    return pos
