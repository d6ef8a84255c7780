"""Collects TBNPB training data on the simulated PR2: (u, x_tool) for each grasping state.

For each grasping state of ~states the node re-seats the tool through the simulator's
set_grasp_state (~simulator, default /pr2_sim; a geometric label l500_phi30[_psi-30], or a free
grasp grasp1..grasp4 of the MusashiLarm, set by name), then visits postures of ~joints (default
the PR2's right arm) chosen by ~postures:

  walk   a seeded random walk around ~centre (launch_scripts.collection.posture_walk), within
         the joint limits of /robot_description (stage 1: the paper's random joint angles)
  task   the duster motion (launch_scripts.duster_motion) from ~references reference points:
         the task's own (~task/reference) and others drawn (seeded) within
         +-~reference_spread of it; each target is planned by the controller
         (ReachToolTip on ~plan_action, execute false, with the task's constraint) with the
         model the graph runs and p set to the state's trained PB (/tbnpb/learning/
         set_parametric_bias, when the model has that label); the paper's real-robot data

It moves to each posture through the simulator's move_and_settle (~move_time, then ~settle seconds of
simulated time for the cloth to come to rest, stepped synchronously: no wall-clock wait) and
records one sample:

  ~source ground_truth  the simulator's tip at rest (stage 1, the paper's simulator data;
                        every posture gives a sample). The simulator is paused for the
                        collection and reset (it steps only inside move_and_settle, which
                        publishes only the end of each move), so an uninterrupted collection
                        depends on its parameters alone.
  ~source perception    the first /tool_tip/measured stamped after settling (stage 2, the
                        "real robot"); a posture whose tip is not seen within ~tip_timeout
                        is skipped and counted

u is the command that was sent (the method's body control command), as tbnpb_msgs/ToolTipSample.
Samples go to ~out_csv (one flushed line each; an existing file is resumed where it stopped,
with the same postures) and, when the collection is complete, to ~out_bag (written to a
temporary file and renamed). A progress line goes to stderr. The node exits when done.

On a robot (~interface robot) nothing of a simulator is used: the collection takes only what a
real PR2 offers (/joint_states, the arm's trajectory command ~command, the perceived tip
/tool_tip/measured, /robot_description, /pr2_ethercat/motors_halted, the wall clock):

  the grasp     for each state a person sets the grasp by hand: a prompt at the terminal names
                the state and what it means ("hold the duster 300 mm from its end, tilted 30
                deg"), also as a latched tbnpb_msgs/GraspRequest on ~grasp_request; Enter at
                the terminal, or a call of ~grasp_set (std_srvs/Trigger, e.g. by
                test_operator), answers it. The arm first goes to the working posture and holds.
  the moves     a one-point trajectory with zero end velocity, no joint faster than
                ~max_joint_speed of its URDF velocity limit, the tip (as the controller's plan
                estimates it) no faster than ~max_tip_speed [m/s]; postures beyond the URDF's
                soft limits (its <safety_controller>) or whose planned tip leaves the box
                ~workspace_min/~workspace_max [m, base_link] are skipped and counted
  at rest       a sample is recorded once every joint is within ~rest_tolerance [rad] of the
                command and slower than ~rest_velocity [rad/s], and then the perceived tips of
                the last ~steady_window [s] (at least ~steady_frames) all lie within
                ~steady_spread [m] of their mean (the cloth settled: 0.6 s, 5 frames, 3 mm by
                default; the window outlasts half a swing of the 0.2 m cloth, whose turning
                points would otherwise pass for rest); the tip recorded is that mean. A
                posture not at rest, or whose tip is not seen or not steady, within
                ~settle_timeout [s] after the move is skipped and counted.
  stopping      the arm holds (an empty trajectory) and the node exits at once on Ctrl-C, when
                the motors are halted, when the joint states are stale (~joint_state_timeout,
                1 s: a PR2 publishes them at 1 kHz) and after ~max_failed_moves postures in a
                row that did not come to rest; run it again with the same arguments to resume.
  the torso and the head must stand where the models know them (~working_posture: the file
                launch_scripts/config/pr2_working_posture.yaml), checked on /joint_states.

Parameters: ~interface (simulator | robot), ~simulator, ~joints, ~states (list of labels, or
'paper' = the nine of the paper, 'musashi' = the MusashiLarm's nine, 'free' = its four free
grasps), ~samples_per_state,
~postures (walk | task), ~centre (joint angles [rad]; default the simulator's initial posture;
the task's reference posture too), ~spread [rad] (half width of the box), ~step [rad] (std of a
walk step), ~task (the duster task's parameters, config/pr2_duster_task.yaml), ~references,
~reference_spread [m], ~plan_action, ~seed, ~move_time, ~settle, ~tip_timeout [s], ~tool_type
(normal | connected), ~source, ~out_csv, ~out_bag (empty: no bag); on a robot also
~working_posture ({arm, fixed, tolerance}), ~command, ~max_joint_speed, ~max_tip_speed,
~rest_tolerance, ~rest_velocity, ~steady_frames, ~steady_spread, ~steady_window, ~settle_timeout,
~joint_state_timeout, ~max_failed_moves, ~workspace_min, ~workspace_max.
"""
import itertools
import signal
import sys
import time

import numpy as np
import rosbag
import rospy
from geometry_msgs.msg import Point, PointStamped

from launch_scripts import collection, duster_motion, grasps, robot_arm
from launch_scripts.files import replacing
from launch_scripts.robot_interface import Halt, Operator, RobotArm
from launch_scripts.robot_model import ARM_JOINTS, joint_limits, urdf_joints
from std_srvs.srv import SetBool, Trigger
from tbnpb_msgs.msg import ReachToolTipResult, ToolTipSample
from tbnpb_msgs.srv import MoveAndSettle, SetGraspState, SetParametricBias

SOURCES = ('ground_truth', 'perception')
POSTURES = ('walk', 'task')
INTERFACES = ('simulator', 'robot')
# why a posture gave no sample (on a robot), in the order the summary lists them
SKIPS = ('not seen', 'not steady', 'not at rest', 'beyond the soft limits', 'outside the workspace')


class Progress:
    """Progress on stderr: one rewritten line on a terminal, else a line per 10 % done."""

    def __init__(self, total, done):
        self.total, self.start_done, self.t0 = total, done, time.monotonic()
        self.tty = sys.stderr.isatty()
        self.last_decile = 10 * done // max(total, 1)
        self.last_show = 0.0

    def show(self, done, state, skipped):
        now = time.monotonic()
        decile = 10 * done // max(self.total, 1)
        if self.tty and now - self.last_show < 0.2 and done < self.total:
            return
        if not self.tty and decile == self.last_decile:
            return
        self.last_show, self.last_decile = now, decile
        rate = (done - self.start_done) / max(now - self.t0, 1e-6)
        left = (self.total - done) / rate if rate > 0 else float('nan')
        n = 30 * done // max(self.total, 1)
        sys.stderr.write('%s[collect_data] [%s%s] %d/%d  %s  %.1f samples/s  %s left  %d skipped%s' %
                         ('\r' if self.tty else '', '#' * n, '.' * (30 - n), done, self.total, state, rate,
                          '%dm%02ds' % divmod(int(left), 60) if left == left else '?', skipped,
                          ' ' if self.tty else '\n'))
        sys.stderr.flush()


class Collector:

    def __init__(self):
        self.interface = rospy.get_param('~interface', 'simulator')
        if self.interface not in INTERFACES:
            raise ValueError("~interface must be one of %s, not '%s'" % (', '.join(INTERFACES), self.interface))
        self.robot = self.interface == 'robot'
        self.source = rospy.get_param('~source', 'perception' if self.robot else 'ground_truth')
        if self.robot and self.source != 'perception':
            raise ValueError('on a robot the tip comes from perception (~source perception): '
                             'a robot has no ground truth')
        if self.source not in SOURCES:
            raise ValueError("~source must be one of %s, not '%s'" % (', '.join(SOURCES), self.source))
        self.states = grasps.parse_states(rospy.get_param('~states', 'paper'))
        self.n = int(rospy.get_param('~samples_per_state', 1000))
        self.seed = int(rospy.get_param('~seed', 1))
        self.move_time = float(rospy.get_param('~move_time', 0.4))
        self.settle = float(rospy.get_param('~settle', 1.2))
        self.tip_timeout = float(rospy.get_param('~tip_timeout', 0.5))
        self.spread = rospy.get_param('~spread', 0.5)
        self.step = float(rospy.get_param('~step', 0.12))
        self.tool_type = rospy.get_param('~tool_type', 'normal')
        self.postures = rospy.get_param('~postures', 'walk')
        if self.postures not in POSTURES:
            raise ValueError("~postures must be one of %s, not '%s'" % (', '.join(POSTURES), self.postures))
        self.out_csv = rospy.get_param('~out_csv', '')
        self.out_bag = rospy.get_param('~out_bag', '')
        if not self.out_csv:
            raise ValueError("need a '~out_csv' parameter (where the samples go)")
        if self.n < 1 or self.move_time <= 0 or self.settle < 0 or self.step <= 0:
            raise ValueError('need ~samples_per_state >= 1, ~move_time > 0, ~settle >= 0, ~step > 0')
        # the simulator's services (and its initial posture) are under its namespace
        self.simulator = rospy.get_param('~simulator', '/pr2_sim').rstrip('/')
        self.joints = [str(j) for j in rospy.get_param('~joints', list(ARM_JOINTS))]
        if not self.joints or len(set(self.joints)) != len(self.joints):
            raise ValueError('~joints must name the joints of u, each once')
        urdf = rospy.get_param('/robot_description', None)
        if urdf is None:
            raise ValueError('no /robot_description (start the %s first)' % ('robot' if self.robot else 'simulator'))
        limits = joint_limits(urdf, self.joints)
        self.limits = [limits[j] for j in self.joints]
        centre = rospy.get_param('~centre', None)
        if self.robot:
            self.working = robot_arm.working_posture(rospy.get_param('~working_posture', {}))
            if centre is None:
                missing = [j for j in self.joints if j not in self.working['arm']]
                if missing:
                    raise ValueError('~working_posture/arm lacks %s (or give ~centre)' % ', '.join(missing))
                centre = [self.working['arm'][j] for j in self.joints]
        elif centre is None:
            init = rospy.get_param(self.simulator + '/initial_positions', {})
            centre = [float(init.get(j, 0.0)) for j in self.joints]
        if len(centre) != len(self.joints):
            raise ValueError('~centre has %d values, ~joints %d' % (len(centre), len(self.joints)))
        self.centre = [float(c) for c in centre]
        self.stamps = {}
        self.tips = []
        self.residuals = []
        self.timing = [0.0, 0.0]  # wall time in move_and_settle, waiting for the tip [s]
        if self.source == 'perception' and not self.robot:  # (on a robot, RobotArm takes the tips)
            rospy.Subscriber('/tool_tip/measured', PointStamped, self.on_tip, queue_size=50)
        self.skips = dict.fromkeys(SKIPS, 0)
        self.planned_tip = None  # the controller's estimate of the next posture's tip (task postures)
        if self.robot:
            self._init_robot(urdf)
        else:
            self._init_simulator()
        if self.postures == 'task':
            self._init_task()

    def _init_robot(self, urdf):
        """The arm and the person at a robot: nothing of a simulator."""
        joints = urdf_joints(urdf)
        self.arm_joints = [joints[j] for j in self.joints]
        # the walk's box within the soft limits, where the arm's safety controllers let it go
        self.limits = [(j.soft_lower, j.soft_upper) if not j.continuous else lim
                       for j, lim in zip(self.arm_joints, self.limits)]
        self.speed = float(rospy.get_param('~max_joint_speed', 0.3))
        self.tip_speed = float(rospy.get_param('~max_tip_speed', 0.25))
        self.rest_args = dict(tolerance=float(rospy.get_param('~rest_tolerance', 0.02)),
                              rest_velocity=float(rospy.get_param('~rest_velocity', 0.02)),
                              frames=int(rospy.get_param('~steady_frames', 5)),
                              spread=float(rospy.get_param('~steady_spread', 0.003)),
                              window=float(rospy.get_param('~steady_window', 0.6)))
        robot_arm.RestTest(self.arm_joints, self.centre, **self.rest_args)  # validates them
        self.settle_timeout = float(rospy.get_param('~settle_timeout', 5.0))
        self.max_failed = int(rospy.get_param('~max_failed_moves', 5))
        self.box = (rospy.get_param('~workspace_min', [0.3, -0.7, 0.9]),
                    rospy.get_param('~workspace_max', [1.3, 0.7, 2.0]))
        if not (0 < self.speed <= 1 and self.tip_speed > 0 and self.settle_timeout > 0 and self.max_failed >= 1):
            raise ValueError('need 0 < ~max_joint_speed <= 1, ~max_tip_speed > 0, ~settle_timeout > 0, '
                             '~max_failed_moves >= 1')
        if len(self.box[0]) != 3 or len(self.box[1]) != 3 or any(a >= b for a, b in zip(*self.box)):
            raise ValueError('~workspace_min and ~workspace_max must be 3 numbers each, min < max')
        self.arm = RobotArm(self.arm_joints, rospy.get_param('~command', '/r_arm_controller/command'),
                            stale_after=float(rospy.get_param('~joint_state_timeout', 1.0)))
        self.operator = Operator()
        self.arm.wait_for_joint_states()
        _, reported = self.arm.current()
        wrong = robot_arm.fixed_joints_off(self.working, reported)
        if wrong:
            raise ValueError('the robot does not stand where the models know it: %s' % '; '.join(wrong))
        self.failed_in_a_row = 0
        self.last_tip = None

    def _init_simulator(self):
        sim = self.simulator + '/'
        for name in ('set_grasp_state', 'move_and_settle', 'pause', 'reset'):
            rospy.wait_for_service(sim + name, timeout=30.0)
        self.pause = rospy.ServiceProxy(sim + 'pause', SetBool)
        self.reset = rospy.ServiceProxy(sim + 'reset', Trigger)
        self.set_grasp_state = rospy.ServiceProxy(sim + 'set_grasp_state', SetGraspState)
        self.move_and_settle = rospy.ServiceProxy(sim + 'move_and_settle', MoveAndSettle, persistent=True)

    def _init_task(self):
        self.task = duster_motion.task_parameters(rospy.get_param('~task', {}))
        n_ref = int(rospy.get_param('~references', 3))
        spread = float(rospy.get_param('~reference_spread', 0.1))
        if n_ref < 1 or spread < 0:
            raise ValueError('need ~references >= 1 and ~reference_spread >= 0')
        self.references = collection.reference_points(self.task['reference'], n_ref, spread, self.seed)
        # plans only (execute false), each answered within 10 s
        self.planner = duster_motion.DusterTask(rospy.get_param('~plan_action', '/tbnpb/controller/reach'),
                                                'base_link', self.centre, self.task['alpha'], timeout=10.0)
        try:
            self.planner.wait(60.0)
        except RuntimeError as e:
            raise RuntimeError('%s (the task postures are planned by it)' % e)
        rospy.wait_for_service('/tbnpb/learning/set_parametric_bias', timeout=30.0)
        self.set_pb = rospy.ServiceProxy('/tbnpb/learning/set_parametric_bias', SetParametricBias)
        self.plan_failures = 0

    def plan(self, target):
        """The controller's plan for a tip target (ReachToolTipResult), or None when it did not answer."""
        _, result = self.planner.reach(target, execute=False)
        if result is None:
            rospy.logwarn('collect_data: the controller did not answer for %s within %.0f s', target,
                          self.planner.timeout)
        return result

    def task_postures(self, state):
        """Endless postures of the duster motion for `state`: each target planned by the controller."""
        res = self.set_pb(label=state, clear_buffer=True)
        if not res.success:
            rospy.logwarn('collect_data: planning %s with the current p: %s', state, res.message)
        for ref in itertools.cycle(self.references):
            for target in duster_motion.task_targets(self.task, ref):
                r = self.plan(target)
                # UNREACHABLE still holds the best command found: a posture as good as any
                if r is None or (not r.success and r.error_code != ReachToolTipResult.UNREACHABLE):
                    self.plan_failures += 1
                    if self.plan_failures > 50:
                        raise RuntimeError('the controller did not plan 50 targets; last: %s' %
                                           (r.message if r else 'no result'))
                    continue
                p = r.estimated_tip.point
                self.planned_tip = (p.x, p.y, p.z)
                yield [r.command[r.joint_names.index(j)] for j in self.joints]

    def on_tip(self, msg):
        self.tips.append(msg)
        del self.tips[:-100]

    def tip_after(self, t, timeout):
        """The first tip stamped at or after t, waiting up to timeout seconds of ROS time for it.

        The wait also lasts at least timeout seconds of wall time: on a loaded machine /clock can
        run ahead of the tip messages, which come on another connection.
        """
        deadline = rospy.Time.now() + rospy.Duration(timeout)
        wall_deadline = time.monotonic() + timeout
        while not rospy.is_shutdown():
            for m in list(self.tips):
                if m.header.stamp >= t:
                    return m
            if rospy.Time.now() > deadline and time.monotonic() > wall_deadline:
                return None
            time.sleep(0.002)
        return None

    def move_robot(self, q):
        """Moves the robot's arm to q and waits for rest; the steady tip (a PointStamped), or None
        with the reason counted in self.skips. Raises Halt to stop."""
        beyond = robot_arm.within_soft_limits(self.arm_joints, q)
        if beyond:
            self.skips['beyond the soft limits'] += 1
            return None
        if self.planned_tip is not None and not robot_arm.in_box(self.planned_tip, *self.box):
            self.skips['outside the workspace'] += 1
            return None
        t0 = time.monotonic()
        start, _ = self.arm.current()
        travel = 0.0
        if self.planned_tip is not None and self.last_tip is not None:
            travel = float(np.linalg.norm(np.subtract(self.planned_tip, self.last_tip)))
        duration = robot_arm.move_duration(self.arm_joints, start, q, self.speed, travel, self.tip_speed,
                                           shortest=self.move_time)
        rest = robot_arm.RestTest(self.arm_joints, q, **self.rest_args)
        why, steady = self.arm.move_and_wait(q, duration, rest, self.settle_timeout)
        self.timing[0] += time.monotonic() - t0
        if why == 'not at rest':
            self.failed_in_a_row += 1
            if self.failed_in_a_row >= self.max_failed:
                self.arm.hold()
                raise Halt('%d postures in a row did not come to rest within %.1f s of their move: check the '
                           'arm controller' % (self.failed_in_a_row, self.settle_timeout))
        else:
            self.failed_in_a_row = 0
        if steady is None:
            self.skips[why] += 1
            return None
        stamp, mean, frame = steady
        if not robot_arm.in_box(mean, *self.box):
            self.skips['outside the workspace'] += 1
            return None
        self.last_tip = tuple(mean)
        tip = PointStamped()
        tip.header.stamp, tip.header.frame_id = stamp, frame
        tip.point = Point(*mean)
        return tip

    def move(self, q, move_time):
        """Move to q and wait ~settle; the tip at rest (ground truth) or as perception sees it, or None."""
        if self.robot:
            return self.move_robot(q)
        t0 = time.monotonic()
        # with the ground truth nothing watches the move: the simulator publishes only its end
        res = self.move_and_settle(joint_names=list(self.joints), positions=list(q), move_time=move_time,
                                   settle_time=self.settle, quiet=self.source == 'ground_truth')
        if not res.success:
            raise RuntimeError('the simulator refused a posture: %s' % res.message)
        self.residuals.append(res.residual_motion)
        t1 = time.monotonic()
        tip = res.tip if self.source == 'ground_truth' else self.tip_after(res.tip.header.stamp, self.tip_timeout)
        self.timing[0] += t1 - t0
        self.timing[1] += time.monotonic() - t1
        return tip

    def set_grasp(self, state, index, count):
        """Sets the grasp of `state`: the simulator re-seats the tool, or a person regrasps it."""
        if self.robot:
            self.move_robot_home()
            self.operator.ask(state, index, count, self.tool_type, check=self.arm.check)
            return
        if grasps.is_free(state):
            res = self.set_grasp_state(grasp_name=state)
        else:
            l_tool, phi_tool, psi_tool = grasps.parse_label(state, with_psi=True)
            res = self.set_grasp_state(tool_type=self.tool_type, l_tool=l_tool, phi_tool=phi_tool, psi_tool=psi_tool)
        if not res.success:
            raise RuntimeError('the simulator refused the grasp %s: %s' % (state, res.message))

    def move_robot_home(self):
        """The arm to the working posture (where a person regrasps the tool), and held there."""
        start, _ = self.arm.current()
        duration = robot_arm.move_duration(self.arm_joints, start, self.centre, self.speed, shortest=1.0)
        rest = robot_arm.RestTest(self.arm_joints, self.centre, **self.rest_args)
        why, _ = self.arm.move_and_wait(self.centre, duration, rest, self.settle_timeout)
        if why == 'not at rest':
            self.arm.hold()
            raise Halt('the arm did not come to rest at the working posture within %.1f s of the move' %
                       self.settle_timeout)
        self.planned_tip = None

    def run(self):
        quiet = self.source == 'ground_truth'
        if self.robot:
            try:
                return self._collect()
            except (Halt, KeyboardInterrupt) as e:
                self.arm.hold()
                raise Halt('stopped%s; the arm holds. Run the same command again to resume where it stopped' %
                           (': %s' % e if str(e) else ' (Ctrl-C)'))
        if quiet:
            self.pause(True)
            self.reset()  # from the simulator's initial state, however long it ran before
        try:
            return self._collect()
        finally:
            if quiet and not rospy.is_shutdown():
                self.pause(False)

    def _collect(self):
        log = collection.CsvLog(self.out_csv, len(self.joints))
        done = sum(min(log.count(s), self.n) for s in self.states)
        total = self.n * len(self.states)
        if done:
            rospy.loginfo('collect_data: resuming %s with %d of %d samples', self.out_csv, done, total)
        progress = Progress(total, done)
        skipped = 0
        done_now = done
        for index, state in enumerate(self.states, start=1):
            have = log.count(state)
            if have >= self.n:
                continue
            self.set_grasp(state, index, len(self.states))
            if self.postures == 'walk':
                walk = collection.posture_walk(self.centre, self.spread, self.limits, 10 * self.n, self.seed,
                                               state, self.step)
                # resume after the last recorded posture (postures skipped as unseen are not recorded)
                walk = iter(walk[self._resume_index(log, state, walk):])
            else:
                # planned from where the arm is: a resumed state goes on with the motion from its start
                walk = itertools.islice(self.task_postures(state), 10 * self.n)
            first = True
            while have < self.n and not rospy.is_shutdown():
                q = next(walk, None)
                if q is None:
                    raise RuntimeError('%s: the tip was not seen at %d postures; check the camera and '
                                       '~centre' % (state, skipped))
                # the first posture may be far from where the arm is
                tip = self.move(q, 2.0 if first else self.move_time)
                first = False
                if tip is None:
                    skipped = sum(self.skips.values()) if self.robot else skipped + 1
                else:
                    log.append(state, q, (tip.point.x, tip.point.y, tip.point.z))
                    self.stamps[len(log.rows) - 1] = (tip.header.stamp, tip.header.frame_id)
                    have += 1
                done_now = sum(min(log.count(s), self.n) for s in self.states)
                progress.show(done_now, state, skipped)
        if progress.tty:
            sys.stderr.write('\n')
        log.close()
        if rospy.is_shutdown():
            return False
        if self.out_bag:
            self.write_bag(log.rows)
        if self.robot:
            # (train_models reads the first line's form: "collect_data: N samples ...")
            postures = (done_now - progress.start_done) + sum(self.skips.values())
            rospy.loginfo('collect_data: %d samples in %s%s on the robot; postures skipped: %s; %.1f samples a '
                          'minute, %.1f s a posture (moving and coming to rest)', len(log.rows), self.out_csv,
                          ' and ' + self.out_bag if self.out_bag else '',
                          ', '.join('%s %d' % kv for kv in self.skips.items()),
                          60.0 * (done_now - progress.start_done) / max(time.monotonic() - progress.t0, 1e-6),
                          self.timing[0] / max(postures, 1))
            return True
        res = sorted(self.residuals) or [0.0]
        n = max(len(self.residuals), 1)
        rospy.loginfo('collect_data: %d samples in %s%s (%d postures unseen); the tip moved %.2f mm (median), '
                      '%.2f mm (max) in the last 0.1 s of settling; per posture %.0f ms moving, %.0f ms waiting '
                      'for the tip', len(log.rows), self.out_csv, ' and ' + self.out_bag if self.out_bag else '',
                      skipped, 1000 * res[len(res) // 2], 1000 * res[-1], 1000 * self.timing[0] / n,
                      1000 * self.timing[1] / n)
        return True

    @staticmethod
    def _resume_index(log, state, walk):
        rows = [r for r in log.rows if r[0] == state]
        if not rows:
            return 0
        last = rows[-1][1]
        for i in range(len(walk)):
            if max(abs(a - b) for a, b in zip(walk[i], last)) < 1e-6:
                return i + 1
        raise RuntimeError('%s does not continue the walk of %s with this ~seed/~centre/~spread/~step: '
                           'remove it or use the parameters it was collected with' % (log.path, state))

    def write_bag(self, rows):
        now = rospy.Time.now()
        with replacing(self.out_bag) as tmp, rosbag.Bag(tmp, 'w') as bag:
            for idx, (label, u, tip) in enumerate(rows):
                stamp, frame = self.stamps.get(idx, (now, 'base_link'))
                s = ToolTipSample(joint_names=list(self.joints), u=list(u), tip=Point(*tip), grasp_label=label)
                s.header.stamp, s.header.frame_id = stamp, frame
                bag.write('/tbnpb/samples', s, t=stamp if stamp > rospy.Time(0) else now)


def interrupt(*_):
    """SIGTERM as Ctrl-C: the collection stops the arm on its way out."""
    raise KeyboardInterrupt()


def main():
    # on a robot, Ctrl-C (and roslaunch's SIGINT/SIGTERM) reaches the collection, which holds the arm first
    rospy.init_node('collect_data', disable_signals=True)
    signal.signal(signal.SIGTERM, interrupt)
    try:
        ok = Collector().run()
    except KeyboardInterrupt:
        rospy.logfatal('collect_data: stopped (Ctrl-C)')
        sys.exit(130)
    except (ValueError, RuntimeError, rospy.ROSException) as e:
        rospy.logfatal('collect_data: %s', e)
        sys.exit(1)
    sys.exit(0 if ok else 1)


def run():
    """The entry point of scripts/collect_data."""
    main()
