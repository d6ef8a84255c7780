"""Moving a real arm safely and telling when the tool is at rest, without ROS.

What collect_data's robot interface (~interface robot) decides from what a real PR2 offers: the
URDF's joints (soft limits, velocity limits, continuous joints), the joint states and the
perceived tip on the wall clock. The rospy side (sending, waiting, stopping) is in
launch_scripts.nodes.collect_data; everything here is a plain function or class with a pytest.
"""
import math

import numpy as np


def working_posture(param):
    """The working posture of launch_scripts/config/pr2_working_posture.yaml as a dict {arm: {joint:
    angle}, fixed: {joint: position}, tolerance: {joint: how far}}; ValueError with a sentence for
    a malformed one (a fixed joint without a tolerance, a value that is not a number)."""
    if not isinstance(param, dict) or not isinstance(param.get('arm', {}), dict):
        raise ValueError('~working_posture must be {arm: {joint: angle}, fixed: {...}, tolerance: {...}}')
    out = {}
    for key in ('arm', 'fixed', 'tolerance'):
        part = param.get(key, {})
        if not isinstance(part, dict):
            raise ValueError('~working_posture/%s must map joint names to numbers' % key)
        try:
            out[key] = {str(k): float(v) for k, v in part.items()}
        except (TypeError, ValueError):
            raise ValueError('~working_posture/%s has a value that is not a number' % key)
    lacking = [j for j in out['fixed'] if j not in out['tolerance']]
    if lacking:
        raise ValueError('~working_posture/tolerance lacks %s' % ', '.join(lacking))
    return out


def fixed_joints_off(working, reported):
    """Sentences for each joint of working['fixed'] (the torso, the head) that /joint_states
    (`reported`: name -> position) puts farther than its tolerance, or does not report; [] if
    none. Each says what to command."""
    out = []
    for name, want in sorted(working['fixed'].items()):
        have = reported.get(name)
        if have is None:
            out.append('%s is not in /joint_states' % name)
        elif abs(have - want) > working['tolerance'][name]:
            out.append('%s is at %.3f, the models know %.3f (within %.3f): command it there first' % (
                name, have, want, working['tolerance'][name]))
    return out


def wrap_to(angle, centre):
    """`angle` moved by whole turns to within pi of `centre` (a continuous joint's reading: a real
    PR2 reports r_forearm_roll_joint and r_wrist_roll_joint unwrapped)."""
    return centre + math.remainder(angle - centre, 2 * math.pi)


def joint_errors(joints, measured, commanded):
    """|measured - commanded| per joint, the shortest way round for continuous joints."""
    out = []
    for j, q, c in zip(joints, measured, commanded):
        d = q - c
        out.append(abs(math.remainder(d, 2 * math.pi)) if j.continuous else abs(d))
    return out


def within_soft_limits(joints, q, margin=0.0):
    """The names of the joints of posture q beyond their soft limits (less `margin` [rad]); [] if none."""
    return [j.name for j, v in zip(joints, q)
            if not j.continuous and not (j.soft_lower + margin <= v <= j.soft_upper - margin)]


def move_duration(joints, start, goal, speed_fraction, tip_travel=0.0, max_tip_speed=math.inf, shortest=0.5):
    """[s] a one-point trajectory from `start` to `goal` takes: at least `shortest`, no joint faster
    than speed_fraction of its URDF velocity limit, and the tip no faster than max_tip_speed [m/s]
    over `tip_travel` [m] (its straight-line travel, as the model estimates it)."""
    if not 0 < speed_fraction <= 1:
        raise ValueError('the joints\' speed fraction must be in (0, 1], not %g' % speed_fraction)
    t = shortest
    for j, e in zip(joints, joint_errors(joints, start, goal)):
        if j.velocity > 0:
            t = max(t, e / (speed_fraction * j.velocity))
    if max_tip_speed > 0 and math.isfinite(max_tip_speed):
        t = max(t, tip_travel / max_tip_speed)
    return t


def in_box(point, lo, hi):
    """Whether a 3-D point lies in the axis-aligned box [lo, hi]."""
    return all(a <= p <= b for p, a, b in zip(point, lo, hi))


class RestTest:
    """When the arm has arrived and rests, and the tool tip has come to rest after it.

    arrived: every joint within `tolerance` [rad] of the command (continuous joints the shortest way)
    and slower than `rest_velocity` [rad/s]. The tip is steady once the last perceived tips
    stamped after the arm came to rest, as many as span `window` seconds and at least `frames`
    of them, all lie within `spread` [m] of their mean. The window must outlast half a swing of
    the cloth (a 0.2 m pendulum swings with a period of 0.9 s), or a swing's turning point, where
    the cloth stands still for a moment, would pass for rest.
    """

    def __init__(self, joints, command, tolerance=0.02, rest_velocity=0.02, frames=5, spread=0.003, window=0.6):
        if frames < 2 or spread <= 0 or tolerance <= 0 or rest_velocity <= 0 or window <= 0:
            raise ValueError('need frames >= 2, spread > 0, tolerance > 0, rest_velocity > 0 and window > 0')
        self.joints, self.command = joints, list(command)
        self.tolerance, self.rest_velocity = tolerance, rest_velocity
        self.frames, self.spread, self.window = frames, spread, window
        self.rest_since = None  # stamp of the first joint state at rest [s]
        self.tips = []  # (stamp, xyz) after rest_since

    def joint_state(self, stamp, positions, velocities):
        """A joint state (in self.joints' order); returns whether the arm is at rest."""
        err = max(joint_errors(self.joints, positions, self.command))
        slow = not velocities or max(abs(v) for v in velocities) < self.rest_velocity
        if err < self.tolerance and slow:
            if self.rest_since is None:
                self.rest_since = stamp
            return True
        self.rest_since = None
        self.tips = []
        return False

    def tip(self, stamp, xyz):
        """A perceived tip; returns the steady tip (the window's mean) once it is steady, else None."""
        if self.rest_since is None or stamp < self.rest_since:
            return None
        self.tips.append((stamp, np.asarray(xyz, dtype=float)))
        # the shortest tail of tips that spans the window and holds `frames` of them (at a slow
        # camera the frames decide, at a fast one the window)
        while len(self.tips) > self.frames and self.tips[1][0] <= stamp - self.window:
            self.tips.pop(0)
        if stamp - self.tips[0][0] < self.window or len(self.tips) < self.frames:
            return None
        window = np.array([x for _, x in self.tips])
        mean = window.mean(axis=0)
        if np.max(np.linalg.norm(window - mean, axis=1)) > self.spread:
            return None
        return mean
