"""The arm, the camera and the person at a real PR2, through only what a robot offers (rospy).

RobotArm moves the arm through its trajectory command and tells from /joint_states and the
perceived tip when the arm and the tool are at rest (launch_scripts.robot_arm decides, without
ROS); it stops the arm (a hold: an empty trajectory) on a halt, on stale joint states and on
Ctrl-C. Operator asks a person to set the grasp, at the terminal and on a latched topic, and
takes the answer from the terminal (Enter) or from a service a script calls (test_operator).
Nothing here knows of a simulator.
"""
import sys
import threading
import time
from collections import namedtuple

import numpy as np
import rospy
from geometry_msgs.msg import PointStamped
from sensor_msgs.msg import JointState
from std_msgs.msg import Bool
from std_srvs.srv import Trigger, TriggerResponse
from trajectory_msgs.msg import JointTrajectory, JointTrajectoryPoint

from launch_scripts import grasps
from tbnpb_msgs.msg import GraspRequest


# The last joint state with the arm's joints: when it came (monotonic wall time), its stamp [s],
# the arm's q and v in u's order, and every joint reported so far (name -> position; the torso
# and the head may come in messages of their own).
Reading = namedtuple('Reading', 'received stamp q v everything')


class Halt(RuntimeError):
    """The arm must stop now (motors halted, joint states stale, the controller not following)."""


class RobotArm:
    """The arm of `joints` (robot_arm.Joint, u's order) through the trajectory command `command`,
    /joint_states and the perceived tip `tip_topic`, on the wall clock."""

    def __init__(self, joints, command='/r_arm_controller/command', joint_states='/joint_states',
                 tip_topic='/tool_tip/measured', motors_halted='/pr2_ethercat/motors_halted', stale_after=0.5):
        self.joints = joints
        self.names = [j.name for j in joints]
        self.stale_after = stale_after
        self.cv = threading.Condition()
        self.positions = None  # the last Reading
        self.halted = False
        self.rest = None  # the RestTest of the move under way
        self.steady = None  # (stamp, xyz) once the move's tip is steady
        self.tips_seen = 0
        self.last_tip = None
        self.pub = rospy.Publisher(command, JointTrajectory, queue_size=1)
        rospy.Subscriber(joint_states, JointState, self._on_joints, queue_size=20, tcp_nodelay=True)
        rospy.Subscriber(tip_topic, PointStamped, self._on_tip, queue_size=20)
        rospy.Subscriber(motors_halted, Bool, self._on_halted, queue_size=1)

    # ---- inputs ----
    def _on_joints(self, msg):
        if len(msg.position) != len(msg.name):
            return
        index = {n: i for i, n in enumerate(msg.name)}
        everything = {n: msg.position[i] for n, i in index.items()}
        if not all(n in index for n in self.names):
            with self.cv:  # another joint group: keep the other joints (torso, head) for checks
                if self.positions:
                    self.positions.everything.update(everything)
            return
        q = [msg.position[index[n]] for n in self.names]
        v = [msg.velocity[index[n]] for n in self.names] if len(msg.velocity) == len(msg.name) else []
        if not all(np.isfinite(q)):
            return
        with self.cv:
            merged = dict(self.positions.everything) if self.positions else {}
            merged.update(everything)
            self.positions = Reading(time.monotonic(), msg.header.stamp.to_sec(), q, v, merged)
            if self.rest is not None:
                self.rest.joint_state(msg.header.stamp.to_sec(), q, v)
            self.cv.notify_all()

    def _on_tip(self, msg):
        xyz = (msg.point.x, msg.point.y, msg.point.z)
        if not all(np.isfinite(xyz)):
            return
        with self.cv:
            self.last_tip = msg
            self.tips_seen += 1
            if self.rest is not None and self.steady is None:
                mean = self.rest.tip(msg.header.stamp.to_sec(), xyz)
                if mean is not None:
                    self.steady = (msg.header.stamp, mean, msg.header.frame_id)
            self.cv.notify_all()

    def _on_halted(self, msg):
        with self.cv:
            self.halted = bool(msg.data)
            self.cv.notify_all()

    # ---- state ----
    def wait_for_joint_states(self, timeout=10.0):
        deadline = time.monotonic() + timeout
        with self.cv:
            while self.positions is None and not rospy.is_shutdown():
                if time.monotonic() > deadline:
                    raise Halt('no /joint_states with the joints %s within %.0f s' % (', '.join(self.names), timeout))
                self.cv.wait(0.05)

    def current(self):
        """(the arm's posture in u's order, every joint reported -> position)."""
        with self.cv:
            return list(self.positions.q), dict(self.positions.everything)

    def check(self):
        """Raises Halt when the arm must stop (call it while the arm may move)."""
        with self.cv:
            self._check_locked()

    def _check_locked(self):
        if self.halted:
            raise Halt('the motors are halted (/pr2_ethercat/motors_halted): reset them, then resume')
        if self.positions is None or time.monotonic() - self.positions.received > self.stale_after:
            raise Halt('the joint states are stale (none for %.1f s)' % self.stale_after)

    # ---- commands ----
    def hold(self):
        """Stops the arm where it is: a PR2 trajectory controller holds on an empty trajectory."""
        msg = JointTrajectory(joint_names=list(self.names))
        msg.header.stamp = rospy.Time.now()
        self.pub.publish(msg)

    def send(self, q, duration):
        point = JointTrajectoryPoint(positions=list(q), velocities=[0.0] * len(q),
                                     time_from_start=rospy.Duration(duration))
        msg = JointTrajectory(joint_names=list(self.names), points=[point])
        msg.header.stamp = rospy.Time(0)  # start now
        self.pub.publish(msg)

    def move_and_wait(self, q, duration, rest, timeout):
        """Sends q (a one-point trajectory of `duration` s, zero end velocity) and waits until `rest`
        (robot_arm.RestTest for q) says the arm rests and the tip is steady. Returns
        ('steady', (stamp, mean xyz, frame)), ('not at rest', None) when the arm did not come to
        rest within timeout s after the move's end, or ('not steady', None) when it rested but the
        tip did not (or was not seen: see tips). Raises Halt (after sending the hold)."""
        with self.cv:
            self.rest, self.steady = rest, None
            seen_before = self.tips_seen
        self.send(q, duration)
        deadline = time.monotonic() + duration + timeout
        try:
            with self.cv:
                while self.steady is None:
                    self._check_locked()
                    if rospy.is_shutdown():
                        raise Halt('shutting down')
                    if time.monotonic() > deadline:
                        why = 'not at rest' if rest.rest_since is None else (
                            'not steady' if self.tips_seen > seen_before else 'not seen')
                        return why, None
                    self.cv.wait(0.02)
                return 'steady', self.steady
        except Halt:
            self.hold()
            raise
        finally:
            with self.cv:
                self.rest = None


class Operator:
    """Asks for each grasping state to be set by hand: a prompt at the terminal and a latched
    tbnpb_msgs/GraspRequest on ~grasp_request; answered by Enter at the terminal (when stdin is
    one) or a call of ~grasp_set (std_srvs/Trigger), e.g. by launch_scripts' test_operator."""

    def __init__(self):
        self.cv = threading.Condition()
        self.asked = None  # the label asked for, until answered
        self.pub = rospy.Publisher('~grasp_request', GraspRequest, queue_size=1, latch=True)
        self.srv = rospy.Service('~grasp_set', Trigger, self._on_answer)
        self.tty = sys.stdin.isatty()
        if self.tty:
            threading.Thread(target=self._read_terminal, daemon=True).start()

    def _on_answer(self, _req):
        with self.cv:
            if self.asked is None:
                return TriggerResponse(success=False, message='no grasp is asked for now')
            label, self.asked = self.asked, None
            self.cv.notify_all()
        return TriggerResponse(success=True, message='grasp %s set: collecting' % label)

    def _read_terminal(self):
        while not rospy.is_shutdown():
            if not sys.stdin.readline():
                return  # end of input
            with self.cv:
                if self.asked is not None:
                    self.asked = None
                    self.cv.notify_all()

    def ask(self, label, index, count, tool_type='normal', check=None):
        """Asks for `label` (the index-th of count states) and waits for the answer; `check` is
        called while waiting (it raises to stop)."""
        req = GraspRequest(label=label, description=grasps.describe(label, tool_type), index=index, count=count,
                           tool_type=tool_type)
        if not grasps.is_free(label):
            req.l_tool, req.phi_tool, req.psi_tool = grasps.parse_label(label, with_psi=True)
        req.header.stamp = rospy.Time.now()
        with self.cv:
            self.asked = label
        answer = 'rosservice call %s' % rospy.resolve_name('~grasp_set')
        sys.stderr.write('\n[collect_data] ==== grasping state %d of %d: %s ====\n'
                         '[collect_data] %s%s.\n'
                         '[collect_data] The arm holds still. When the grasp is set: %s\n' % (
                             index, count, label, req.description[0].upper(), req.description[1:],
                             'press Enter (or %s)' % answer if self.tty else answer))
        sys.stderr.flush()
        self.pub.publish(req)
        with self.cv:
            while self.asked is not None:
                if rospy.is_shutdown():
                    raise Halt('shutting down')
                if check:
                    check()
                self.cv.wait(0.1)
        rospy.loginfo('collect_data: grasp %s set', label)
