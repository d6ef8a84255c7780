"""The duster task: moves the tool tip through the method's duster motion with the controller.

From ~reference (x, y, z in ~frame) the tip alternately moves ~dy in y and ~dxz in (x, z) and
back; after ~y_span in y it reverses (launch_scripts.duster_motion). Each target goes to the
ReachToolTip action (~action, default /tbnpb/controller/reach) with the constraint "stay near
the reference posture" (~reference_posture; or the arm of ~working_posture, the file
launch_scripts/config/pr2_working_posture.yaml, on a robot; else the simulator's initial posture
~simulator/initial_positions of the joints ~joints: /pr2_sim and the PR2's arm by default, e.g.
/musashi_sim and the MusashiLarm's 5 joints; weight ~alpha 0.3), executed on the arm. With
~working_posture the task first checks on /joint_states that the torso and the head stand where
the models know them (its `fixed` joints), and refuses to start, saying what to command, if not. The
current target is published on ~target (geometry_msgs/PointStamped, latched) for rviz and
recorders; each result is logged. After ~cycles cycles (0 = forever) the node exits.
Diagnostics (/diagnostics, "duster_task: targets", every ~diagnostic_period s of wall time): the
targets sent, reached and not reached (WARN when one was not since the last report, with the
controller's reason), the age of the last result.
"""
import sys
import threading
import time

import actionlib
import rospy
from diagnostic_msgs.msg import DiagnosticStatus
from geometry_msgs.msg import PointStamped
from sensor_msgs.msg import JointState

from launch_scripts import duster_motion, robot_arm
from launch_scripts.node_diagnostics import report_on_wall_clock
from launch_scripts.robot_model import ARM_JOINTS


class TargetStats:
    """What the task's diagnostics report: counted by the task's loop, read by the report's thread."""

    def __init__(self):
        self.lock = threading.Lock()
        self.sent = self.reached = self.missed = 0
        self.reported_missed = 0  # at the last report
        self.last_result = None  # wall time
        self.last_miss = ''
        self.target = None

    def sending(self, target):
        with self.lock:
            self.sent += 1
            self.target = target

    def result(self, reached, why=''):
        with self.lock:
            self.last_result = time.monotonic()
            if reached:
                self.reached += 1
            else:
                self.missed += 1
                self.last_miss = why

    def report(self, stat):
        with self.lock:
            new = self.missed - self.reported_missed
            self.reported_missed = self.missed
            if new > 0:
                stat.summary(DiagnosticStatus.WARN, '%d targets not reached since the last report (last: %s)' % (
                    new, self.last_miss))
            elif self.sent == 0:
                stat.summary(DiagnosticStatus.OK, 'waiting for the controller')
            else:
                stat.summary(DiagnosticStatus.OK, '%d of %d targets reached' % (self.reached, self.sent))
            stat.add('targets sent', self.sent)
            stat.add('reached', self.reached)
            stat.add('not reached', self.missed)
            stat.add('last not reached', self.last_miss)
            stat.add('last result age [s]', time.monotonic() - self.last_result if self.last_result else -1.0)
            stat.add('current target', '(%.3f, %.3f, %.3f)' % tuple(self.target) if self.target else '')
        return stat


def check_fixed_joints(working, timeout=10.0):
    """ValueError unless /joint_states puts the torso and the head (working['fixed']) where the models know them."""
    try:
        msg = rospy.wait_for_message('/joint_states', JointState, timeout=timeout)
    except rospy.ROSException:
        raise ValueError('no /joint_states within %.0f s' % timeout)
    wrong = robot_arm.fixed_joints_off(working, dict(zip(msg.name, msg.position)))
    if wrong:
        raise ValueError('the robot does not stand where the models know it: %s' % '; '.join(wrong))


def main():
    rospy.init_node('duster_task')
    stats = TargetStats()
    try:
        report_on_wall_clock(rospy.get_name(), [('targets', stats.report)])
        params = duster_motion.task_parameters(rospy.get_param('~', {}))
        joints = [str(j) for j in params.get('joints', ARM_JOINTS)]
        posture = params.get('reference_posture')
        if posture is None and 'working_posture' in params:
            working = robot_arm.working_posture(params['working_posture'])
            missing = [j for j in joints if j not in working['arm']]
            if missing:
                raise ValueError('~working_posture/arm lacks %s' % ', '.join(missing))
            posture = [working['arm'][j] for j in joints]
            check_fixed_joints(working)
        elif posture is None:
            posture = duster_motion.initial_posture(params.get('simulator', '/pr2_sim'), joints)
            if not posture:
                rospy.logwarn('duster_task: no initial posture of %s under %s: no reference posture',
                              ', '.join(joints), params.get('simulator', '/pr2_sim'))
        elif 'joints' in params and len(posture) != len(joints):
            raise ValueError('~reference_posture has %d angles for %d ~joints' % (len(posture), len(joints)))
        cycles = int(params.get('cycles', 1))
        targets_per_cycle = duster_motion.task_targets(params)
        task = duster_motion.DusterTask(params.get('action', '/tbnpb/controller/reach'),
                                        params.get('frame', 'base_link'), posture, params['alpha'])
        task.wait()
    except (ValueError, KeyError, RuntimeError) as e:
        rospy.logfatal('duster_task: %s', e)
        sys.exit(1)
    pub = rospy.Publisher('~target', PointStamped, queue_size=1, latch=True)
    k = 0
    targets = targets_per_cycle[1:]  # after the first cycle, start from where the last one ended
    first = True
    while not rospy.is_shutdown() and (cycles == 0 or k < cycles):
        for target in (targets_per_cycle if first else targets):
            msg = PointStamped()
            msg.header.stamp, msg.header.frame_id = rospy.Time.now(), task.frame
            msg.point.x, msg.point.y, msg.point.z = target
            pub.publish(msg)
            stats.sending(target)
            state, res = task.reach(target)
            if rospy.is_shutdown():
                break
            stats.result(state == actionlib.GoalStatus.SUCCEEDED, res.message if res else 'no result in time')
            if params['dwell'] > 0 and res and res.command:
                rospy.sleep(params['dwell'])  # the tool held there, its cloth comes to rest
            if state == actionlib.GoalStatus.SUCCEEDED:
                rospy.loginfo('duster_task: reached (%.2f, %.2f, %.2f), estimated error %.1f mm', *target,
                              1000 * res.tip_error)
            else:
                rospy.logwarn('duster_task: target (%.2f, %.2f, %.2f): %s', *target,
                              res.message if res else 'no result in time')
                if not (res and res.command):  # nothing was executed: do not spin through the targets
                    rospy.sleep(1.0)
        first = False
        k += 1


def run():
    """The entry point of scripts/duster_task."""
    main()
