"""The duster task of the method: tip targets, and a client that sends them to the controller.

From a reference point r in the base frame the tip alternately moves `dy` in y, then `dxz` in
(x, z) and back; after `y_span` in y the y direction reverses. One cycle goes out and back in y.
"""
import math

import rospy
from actionlib_msgs.msg import GoalStatus
from geometry_msgs.msg import Point, PointStamped

from launch_scripts.robot_model import ARM_JOINTS
from tbnpb_common.goal_client import GoalClient
from tbnpb_msgs.msg import ReachToolTipAction, ReachToolTipGoal


# The duster task's parameters (config/pr2_duster_task.yaml) and their defaults.
TASK_DEFAULTS = dict(reference=[0.8, 0.15, 1.6], dy=0.1, dxz=[0.2, -0.2], y_span=0.5, y_direction=-1.0, alpha=0.3,
                     dwell=0.0)


def task_parameters(task):
    """The duster task's parameters from a dict with the keys of config/pr2_duster_task.yaml (missing
    ones take TASK_DEFAULTS; other keys are kept), checked: ValueError when one is wrong."""
    t = dict(TASK_DEFAULTS, **task)
    t['reference'] = [float(v) for v in t['reference']]
    if len(t['reference']) != 3:
        raise ValueError('the duster task\'s reference needs 3 values (x, y, z) [m]')
    t['dxz'] = [float(v) for v in t['dxz']]
    for k in ('dy', 'y_span', 'y_direction', 'alpha', 'dwell'):
        t[k] = float(t[k])
    if not (0.0 <= t['dwell'] <= 60.0):
        raise ValueError('the duster task\'s dwell must lie within [0, 60] s')
    if t.get('reference_posture') is not None:
        t['reference_posture'] = [float(v) for v in t['reference_posture']]
        if not t['reference_posture'] or not all(math.isfinite(v) for v in t['reference_posture']):
            raise ValueError('the duster task\'s reference_posture needs one finite angle [rad] per joint of u')
    task_targets(t)  # refuses bad steps
    return t


def initial_posture(simulator='/pr2_sim', joints=ARM_JOINTS):
    """The simulator's initial posture (`<simulator>/initial_positions`, a map joint -> angle) of
    `joints`, in their order: the duster task's default reference posture. [] when the parameter
    does not name every joint (the task then has no reference posture). Needs rospy.init_node."""
    init = rospy.get_param(simulator.rstrip('/') + '/initial_positions', {})
    if not isinstance(init, dict) or not all(j in init for j in joints):
        return []
    return [float(init[j]) for j in joints]


def task_targets(task, reference=None, cycles=1):
    """The targets of `cycles` cycles of the task `task` (task_parameters), from `reference`
    (default the task's own)."""
    return duster_targets(task['reference'] if reference is None else reference, task['dy'], task['dxz'],
                          task['y_span'], cycles, task['y_direction'])


def duster_targets(reference, dy=0.1, dxz=(0.2, -0.2), y_span=0.5, cycles=1, y_direction=1.0):
    """The targets [(x, y, z)] of `cycles` cycles, starting at the reference point."""
    if not (dy > 0 and y_span >= dy and cycles >= 1 and y_direction in (1.0, -1.0, 1, -1)):
        raise ValueError('need dy > 0, y_span >= dy, cycles >= 1 and y_direction +-1')
    x0, y0, z0 = reference
    steps = int(round(y_span / dy))
    out = [(x0, y0, z0)]
    # y offsets of one cycle: out to y_span and back to 0, a step at a time
    ys = [k * dy for k in range(1, steps + 1)] + [k * dy for k in range(steps - 1, -1, -1)]
    for _ in range(cycles):
        for y in ys:
            yy = y0 + y_direction * y
            prev = out[-1]
            out.append((prev[0] + dxz[0], prev[1], prev[2] + dxz[1]))  # (x, z) out ...
            out.append(prev)  # ... and back
            out.append((x0, yy, z0))  # then the y step
    return out


class DusterTask:
    """Sends targets to the ReachToolTip action (/tbnpb/controller/reach by default) one by one."""

    def __init__(self, action='/tbnpb/controller/reach', frame='base_link', reference_posture=None, alpha=0.3,
                 constraint=None, timeout=30.0):
        self.client = GoalClient(action, ReachToolTipAction)
        self.frame, self.timeout = frame, timeout
        self.reference_posture = list(reference_posture or [])
        self.alpha = alpha
        self.constraint = constraint or (ReachToolTipGoal.CONSTRAINT_NEAR_REFERENCE if self.reference_posture
                                         else ReachToolTipGoal.CONSTRAINT_NONE)

    def wait(self, timeout=60.0):
        if not self.client.wait_for_server(timeout):
            raise RuntimeError('no ReachToolTip action server on %s' % self.client.name)

    def reach(self, target, execute=True, stamp=None):
        """Send one target and wait for the result: (GoalStatus, ReachToolTipResult or None).

        execute False: the controller only plans (the command it would send is in the result).
        stamp: the target's time (lock step: when the experiment sent it; the controller starts
        from the joint state of that time); none: the latest.
        """
        goal = ReachToolTipGoal(target=PointStamped(point=Point(*target)), constraint=self.constraint,
                                reference_command=self.reference_posture, alpha=self.alpha, execute=execute)
        goal.target.header.frame_id = self.frame
        if stamp is not None:
            goal.target.header.stamp = stamp
        g = self.client.call(goal, self.timeout)
        return (GoalStatus.ABORTED, None) if g.timed_out else (g.status, g.result)
