"""Records the demo, pushes the tool partway, then writes the outputs and exits.

Subscribes to the simulator's ground truth (evaluation only: ~ground_truth/tool_tip and
.../grasp_state, ~ground_truth default /tbnpb_sim/ground_truth), perception's /tool_tip/measured, the learning node's
/tbnpb/estimated_tool_tip and /tbnpb/grasping_state, and the duster task's target
(~target_topic, default /duster_task/target). At ~push_at seconds it pushes the tool through
the simulator's apply_disturbance (~simulator, default /pr2_sim; the PR2's push: 8 N for 0.1 s,
down in the gripper's frame, so the stick turns in the hand). After ~duration seconds it writes
into ~results_dir:

  tip.csv         t [s], tip x y z [m] in base_link, l_tool [m], phi_tool [rad] (ground truth)
  estimation.csv  t, |estimated - true tip| [m], at rest (0/1: the true tip moved less than 3 mm
                  in the 0.3 s before)
  control.csv     per target: t sent, target x y z, true tip x y z scored (at its last rest
                  before the next target), control error at rest and when the controller
                  returned [m], at rest (0/1), t scored
  pb.csv          t, p, nearest label, buffered samples, updates
  tip.png, errors.png (estimation and control error over time, the push marked),
  pb.png (the PB trajectory over the trained states), summary.md, and summary.json (its
  figures for programs, in SI units named in the keys; written last)

then exits, so a launch file can mark it required and end with it. Its t is in seconds since the
first reference tip's stamp (summary.json's start_stamp_s). The graph may lack
learning and control (then only the tip and perception parts are written).

On a robot (~score_on perceived, ~push manual) it needs nothing of a simulator: the figures are
scored on perception's tip (/tool_tip/measured stands in for the ground truth in tip.csv, whose
l_tool and phi_tool are then empty, and in every error), and the person at the robot pushes the
tool by hand: the recorder logs the push when it is told, by Enter on its terminal (when it has
one: rosrun) or by a message on ~pushed (std_msgs/Empty, e.g. `rostopic pub -1
/demo_recorder/pushed std_msgs/Empty`); the first one is the push the phases are split at, every
one is listed in summary.json. With ~duration 0 it records until it is stopped (Ctrl-C), then
writes.

Parameters: ~duration [s] (20; 0: until stopped), ~score_on (ground_truth | perceived),
~ground_truth (/tbnpb_sim/ground_truth), ~push (simulator | manual), ~push_at [s] (10, negative =
no push; with ~push simulator), ~push_force ([N] down,
8; or [fx, fy, fz]), ~push_frame (r_gripper_tool_frame), ~push_duration [s] (0.1), ~simulator
(/pr2_sim), ~robot (the summary's name of it: "the simulated PR2"), ~target_topic, ~action
(the controller's, /tbnpb/controller/reach: its results mark the arrivals), ~results_dir
(required).
"""
import csv
import math
import os
import sys
import threading

import rospy
from geometry_msgs.msg import PointStamped, Vector3
from std_msgs.msg import Empty

from launch_scripts import grasps, timeseries
from launch_scripts.files import write_atomically, write_json
from tbnpb_msgs.msg import GraspingState, GraspState, ReachToolTipActionResult
from tbnpb_msgs.srv import ApplyDisturbance, GetModelInfo


NAN = float('nan')


def mean(v):
    return sum(v) / len(v) if v else float('nan')


class Recorder:
    """The reference tip (the simulator's ground truth, or on a robot perception's tip) and what
    the graph said about it, stamped in the recorder's clock (0 at the first reference tip)."""

    def __init__(self, target_topic, action, ground_truth='/tbnpb_sim/ground_truth', perceived=False):
        self.lock = threading.Lock()
        self.perceived = perceived
        # an estimate is scored against the reference tip nearest its stamp within this [s]: the
        # ground truth comes at the simulator's rate; a camera's tips about every 33-75 ms
        self.match = 0.035 if perceived else 0.015
        self.rows = []  # reference tip: t, x, y, z, l_tool, phi_tool (NaN without a ground truth)
        self.times = []  # the rows' t, for lookups
        self.grasp = None  # the latest ground-truth grasp
        self.first_grasp = None  # the one when the recording started
        self.start = None
        self.measured = []
        self.estimates = []  # t, estimated tip (x, y, z)
        self.estimation = []  # t, error (estimation_errors(), once the recording is over)
        self.targets = []  # t, (x, y, z)
        self.arrivals = []  # t of every result of the controller's action (it says: arrived)
        self.pb = []  # t, p, nearest, buffered, updates
        self.pushes = []  # t of every push logged by hand (~push manual)
        if not perceived:
            rospy.Subscriber(ground_truth + '/grasp_state', GraspState, self.on_grasp)
            rospy.Subscriber(ground_truth + '/tool_tip', PointStamped, self.on_tip)
        # perception's tip (lazy: this subscription starts the pipeline), scored against the truth
        rospy.Subscriber('/tool_tip/measured', PointStamped, self.on_measured)
        rospy.Subscriber('/tbnpb/estimated_tool_tip', PointStamped, self.on_estimated)
        rospy.Subscriber('/tbnpb/grasping_state', GraspingState, self.on_state)
        rospy.Subscriber(target_topic, PointStamped, self.on_target)
        rospy.Subscriber(action + '/result', ReachToolTipActionResult, self.on_result)

    def t(self, stamp):
        return (stamp - self.start).to_sec() if self.start is not None else None

    def on_grasp(self, msg):
        self.grasp = msg

    def on_measured(self, msg):
        if self.perceived:
            self.add_tip(msg, (NAN, NAN))
        else:
            self.measured.append(msg)

    def on_pushed(self):
        """A push by hand, now."""
        if self.start is None:
            rospy.logwarn('demo_recorder: a push before the first tip is not logged')
            return
        t = self.t(rospy.Time.now())
        with self.lock:
            self.pushes.append(t)
        rospy.loginfo('demo_recorder: push %d logged at %.1f s', len(self.pushes), t)

    def truth_at(self, t):
        """The reference tip nearest to time t within self.match [s], or None."""
        with self.lock:
            i = timeseries.nearest(self.times, t, self.match)
            return self.rows[i][1:4] if i is not None else None

    def tracking_errors(self):
        """|measured - truth| for each measured tip with a ground truth within 15 ms of its stamp [m]
        (none when the figures are scored on the measured tip itself)."""
        truth = [(r[0], r[1:4]) for r in self.rows]
        errs = []
        for m in self.measured:
            if self.start is None:
                break
            t = self.t(m.header.stamp)
            best = min(truth, key=lambda r: abs(r[0] - t), default=None)
            if best and abs(best[0] - t) <= 0.015:
                errs.append(math.dist((m.point.x, m.point.y, m.point.z), best[1]))
        return errs

    def on_tip(self, msg):
        if self.grasp is not None:
            self.add_tip(msg, (self.grasp.l_tool, self.grasp.phi_tool))

    def add_tip(self, msg, grasp):
        with self.lock:
            if self.start is None:
                self.start = msg.header.stamp
                self.first_grasp = self.grasp
            t = self.t(msg.header.stamp)
            if self.times and t < self.times[-1]:
                return  # out of order (a camera driver restarted): the lookups need increasing stamps
            p = msg.point
            self.rows.append((t, p.x, p.y, p.z) + tuple(grasp))
            self.times.append(t)

    def on_estimated(self, msg):
        if self.start is None:
            return
        with self.lock:
            self.estimates.append((self.t(msg.header.stamp), (msg.point.x, msg.point.y, msg.point.z)))

    def estimation_errors(self):
        """[(t, |estimated - true tip|, true tip at rest)] for each estimate with a reference tip
        within self.match of its stamp (at rest: launch_scripts.timeseries, the rule the control
        figures use).

        Looked up at the end: an estimate from the command (the MusashiLarm's learning node pairs
        tips with /musashi/command) is stamped when the arm is to arrive, after it is published.
        """
        with self.lock:
            estimates = list(self.estimates)
            times = list(self.times)
            points = [r[1:4] for r in self.rows]
        out = []
        for t, x in estimates:
            truth = self.truth_at(t)
            if truth is not None:
                out.append((t, math.dist(truth, x), timeseries.at_rest_at(times, points, t, self.match)))
        return out

    def on_state(self, msg):
        if self.start is not None:
            self.pb.append((self.t(msg.header.stamp), list(msg.p), msg.nearest_label, msg.buffered_samples,
                            msg.update_count))

    def on_target(self, msg):
        if self.start is not None:
            self.targets.append((self.t(rospy.Time.now()), (msg.point.x, msg.point.y, msg.point.z)))

    def on_result(self, msg):
        if self.start is not None:
            self.arrivals.append(self.t(rospy.Time.now()))

    def control_rows(self):
        """Per target: (t sent, t scored, target, true tip scored, error at rest, error in motion, at rest).

        Scored as the experiments score (launch_scripts.timeseries): the true tip at the last
        time before the next target was sent (or the end) that it was at rest; the in-motion
        error is the tip's when the controller's action returned (it said: arrived), or just
        before the next target without a result. A target whose tip never came to rest is scored
        in motion (at rest False); the last one, when the recording ended before it arrived or
        came to rest, is not scored. The time scored is when the tip was looked at, so that the
        phases around the push count each reach on the side of the push it was scored on."""
        out = []
        end = self.rows[-1][0] if self.rows else 0.0
        with self.lock:
            times = list(self.times)
            points = [r[1:4] for r in self.rows]
            arrivals = list(self.arrivals)
        for k, (t, x) in enumerate(self.targets):
            last = k + 1 == len(self.targets)
            t_next = end if last else self.targets[k + 1][0]
            if t_next - t < 0.5:
                continue  # not given the time to get there
            # a rest once the controller said it arrived (before, the tip may still rest where the
            # last target left it while the controller optimises), else once the arm has left
            arrived = [a for a in arrivals if t < a <= t_next]
            t0 = arrived[0] if arrived else t + timeseries.REST_WINDOW + 0.2
            i = timeseries.last_rest(times, points, t0, t_next - 0.05)
            if last and i is None and not arrived:
                continue  # the recording ended on the way
            t_motion = arrived[0] if arrived else t_next - 0.05
            rest, motion = timeseries.score(times, points, x, t_motion, i)
            if motion is None:
                continue
            # the tip the error is of: at rest, or the one the in-motion error was taken from
            # (nearest t_motion: that one exists whenever motion does)
            j = i if i is not None else timeseries.nearest(times, t_motion, 0.1)
            out.append((t, times[j], x, points[j], rest if rest is not None else motion, motion, i is not None))
        return out


def pb_table():
    """(labels, values) of the learning node's model, or ([], []) without one."""
    try:
        rospy.wait_for_service('/tbnpb/learning/get_model_info', timeout=2.0)
        info = rospy.ServiceProxy('/tbnpb/learning/get_model_info', GetModelInfo)()
        k, d = len(info.labels), info.dim_p
        return list(info.labels), [info.pb_table[i * d:(i + 1) * d] for i in range(k)]
    except (rospy.ROSException, rospy.ServiceException):
        return [], []


def write_csv(path, header, rows):
    def w(f):
        c = csv.writer(f)
        c.writerow(header)
        c.writerows(rows)
    write_atomically(path, w)


def plots(out, rec, rows, control, push_at, labels, table):
    import matplotlib.pyplot as plt

    from launch_scripts.experiments.plots import save  # selects the Agg backend
    t = [r[0] for r in rows]
    truth = not rec.perceived  # the grasp is known only to a simulator
    fig, axes = plt.subplots(2 if truth else 1, 1, figsize=(8, 5 if truth else 3), sharex=True, squeeze=False)
    a = axes[0][0]
    for k, axis in enumerate('xyz'):
        a.plot(t, [r[k + 1] for r in rows], label=axis)
    a.set_ylabel('tool tip in base_link [m]' if truth else 'perceived tool tip in base_link [m]')
    a.legend(loc='upper right')
    if truth:
        b = axes[1][0]
        b.plot(t, [math.degrees(r[5]) for r in rows], color='tab:red')
        b.set_ylabel('phi_tool [deg]')
    axes[-1][0].set_xlabel('time [s]')
    for ax in (row[0] for row in axes):
        if push_at >= 0:
            ax.axvline(push_at, color='grey', linestyle='--')
    fig.tight_layout()
    save(fig, os.path.join(out, 'tip.png'))
    if rec.estimation or control:
        fig, a = plt.subplots(figsize=(8, 4))
        if rec.estimation:
            a.plot([e[0] for e in rec.estimation], [1000 * e[1] for e in rec.estimation], lw=0.8,
                   label='estimation |h(u, p) - tip|' + (' (perceived)' if rec.perceived else ''))
        if control:
            a.plot([c[1] for c in control], [1000 * c[4] for c in control], 'o-', ms=3, lw=0.8,
                   label='control |tip - target|, at rest')
            a.plot([c[1] for c in control], [1000 * c[5] for c in control], 'x', ms=3,
                   label='control, when the controller returned')
        if push_at >= 0:
            a.axvline(push_at, color='grey', linestyle='--', label='push')
        a.set_xlabel('time [s]')
        a.set_ylabel('error [mm]')
        a.set_yscale('log')
        a.legend()
        fig.tight_layout()
        save(fig, os.path.join(out, 'errors.png'))
    if rec.pb:
        fig, a = plt.subplots(figsize=(5.5, 5))
        for lab, v in zip(labels, table):
            a.plot(v[0], v[1], 'ks', ms=5)
            a.annotate(lab, (v[0], v[1]), fontsize=7, xytext=(3, 3), textcoords='offset points')
        p = [s[1] for s in rec.pb if len(s[1]) >= 2]
        if p:
            a.plot([v[0] for v in p], [v[1] for v in p], '.-', lw=0.7, ms=3, label='p over time')
            a.plot(p[0][0], p[0][1], 'go', label='start')
            a.plot(p[-1][0], p[-1][1], 'ro', label='end')
        a.set_xlabel('p[0]')
        a.set_ylabel('p[1]')
        a.set_title('grasping state p (trained states: squares)')
        a.legend(fontsize=8)
        fig.tight_layout()
        save(fig, os.path.join(out, 'pb.png'))


def push_vector(value):
    """~push_force: a magnitude [N] (pushed down) or [fx, fy, fz]; ValueError otherwise."""
    v = [float(value)] if isinstance(value, (int, float)) else [float(x) for x in value]
    if len(v) not in (1, 3) or not all(math.isfinite(x) for x in v):
        raise ValueError('~push_force must be a number [N] or [fx, fy, fz], not %r' % (value,))
    return Vector3(0, 0, -v[0]) if len(v) == 1 else Vector3(*v)


def grasp_figures(g):
    """A ground-truth grasp for summary.json: its label, l_tool [m], phi_tool and psi_tool [rad]."""
    if g is None:
        return None
    return {'label': g.label, 'l_tool_m': g.l_tool, 'phi_tool_rad': g.phi_tool, 'psi_tool_rad': g.psi_tool}


def grasp_text(g):
    if g is None:
        return '-'
    text = '%.3f m, %.1f deg' % (g.l_tool, math.degrees(g.phi_tool))
    # psi where the label has one (it rounds to whole degrees) or the grasp is a free one: the
    # PR2's measured psi is a residue of the physics, not a grasp parameter
    if '_psi' in g.label or grasps.is_free(g.label):
        text += ', psi %.1f deg' % math.degrees(g.psi_tool)
    return '%s (%s)' % (g.label, text) if grasps.is_free(g.label) else text  # a free grasp's name


def read_enter(rec):
    """Logs a push at each Enter on the terminal (a thread; only when stdin is one)."""
    while not rospy.is_shutdown():
        if not sys.stdin.readline():
            return  # end of input
        rec.on_pushed()


SCORES = ('ground_truth', 'perceived')
PUSHES = ('simulator', 'manual')


def main():
    rospy.init_node('demo_recorder')
    duration = rospy.get_param('~duration', 20.0)
    score_on = rospy.get_param('~score_on', 'ground_truth')
    push_mode = rospy.get_param('~push', 'simulator')
    if score_on not in SCORES or push_mode not in PUSHES:
        rospy.logfatal('demo_recorder: ~score_on must be one of %s (not %r) and ~push one of %s (not %r)',
                       SCORES, score_on, PUSHES, push_mode)
        raise SystemExit(1)
    manual = push_mode == 'manual'
    push_at = rospy.get_param('~push_at', 10.0) if not manual else -1.0
    try:
        push_force = push_vector(rospy.get_param('~push_force', 8.0))
    except (TypeError, ValueError) as e:
        rospy.logfatal('demo_recorder: %s', e)
        raise SystemExit(1)
    push_frame = rospy.get_param('~push_frame', 'r_gripper_tool_frame')
    push_duration = rospy.get_param('~push_duration', 0.1)
    simulator = rospy.get_param('~simulator', '/pr2_sim').rstrip('/')
    robot = rospy.get_param('~robot', 'the simulated PR2')
    if not rospy.has_param('~results_dir'):
        rospy.logfatal("demo_recorder: need a '~results_dir' parameter (where the outputs go)")
        raise SystemExit(1)
    out = os.path.abspath(os.path.expanduser(rospy.get_param('~results_dir')))
    os.makedirs(out, exist_ok=True)
    rec = Recorder(rospy.get_param('~target_topic', '/duster_task/target'),
                   rospy.get_param('~action', '/tbnpb/controller/reach').rstrip('/'),
                   rospy.get_param('~ground_truth', '/tbnpb_sim/ground_truth').rstrip('/'), score_on == 'perceived')
    if manual:
        rospy.Subscriber('~pushed', Empty, lambda _: rec.on_pushed())
        tty = sys.stdin is not None and sys.stdin.isatty()
        if tty:
            threading.Thread(target=read_enter, args=(rec,), daemon=True).start()
        rospy.loginfo('demo_recorder: push the tool by hand and say when: %s%s', 'Enter here, or ' if tty else '',
                      'rostopic pub -1 %s std_msgs/Empty' % rospy.resolve_name('~pushed'))
    push_result = None
    labels, table, asked = [], [], False
    start = rospy.Time.now()
    try:
        while not rospy.is_shutdown() and (duration <= 0 or (rospy.Time.now() - start).to_sec() < duration):
            if not asked and rec.pb:  # the model's PB table, once, when the learning node speaks
                labels, table = pb_table()
                asked = True
            push_result = push(push_at, push_result, start, simulator, push_force, push_frame, push_duration)
            rospy.sleep(0.05)
    except rospy.ROSInterruptException:
        pass  # stopped: write what was recorded
    write_outputs(out, rec, robot, duration, push_at, push_result, start, labels, table)


def push(push_at, push_result, start, simulator, force, frame, duration):
    """Pushes the tool through the simulator once ~push_at has come; the push's result, False if it
    failed, or None before it."""
    if push_at >= 0 and push_result is None and (rospy.Time.now() - start).to_sec() >= push_at:
        try:
            rospy.wait_for_service(simulator + '/apply_disturbance', timeout=5.0)
            push_result = rospy.ServiceProxy(simulator + '/apply_disturbance', ApplyDisturbance)(
                force=force, frame_id=frame, duration=duration)
            rospy.loginfo('demo_recorder: pushed the tool: %s', push_result.message)
        except (rospy.ROSException, rospy.ServiceException) as e:
            rospy.logwarn('demo_recorder: could not push the tool: %s', e)
            push_result = False
    return push_result


def write_outputs(out, rec, robot, duration, push_at, push_result, start, labels, table):
    with rec.lock:
        rows = list(rec.rows)
        pushes = list(rec.pushes)
    errs = rec.tracking_errors()
    rec.estimation = rec.estimation_errors()
    control = rec.control_rows()
    if not labels and not rospy.is_shutdown():
        labels, table = pb_table()
    # the recorder's clock starts with the first reference tip; the push time in that clock (a
    # push by hand: the first one logged)
    if pushes:
        t_push = pushes[0]
    else:
        t_push = push_at - ((rec.start - start).to_sec() if rec.start else 0.0) if push_at >= 0 else -1.0

    write_csv(os.path.join(out, 'tip.csv'), ['t', 'x', 'y', 'z', 'l_tool', 'phi_tool'],
              [['%.3f' % r[0]] + ['%.5f' % v for v in r[1:]] for r in rows])
    write_csv(os.path.join(out, 'estimation.csv'), ['t', 'error_m', 'at_rest'],
              [('%.3f' % t, '%.5f' % e, int(r)) for t, e, r in rec.estimation])
    write_csv(os.path.join(out, 'control.csv'), ['t', 'target_x', 'target_y', 'target_z', 'tip_x', 'tip_y', 'tip_z',
                                                 'error_m', 'in_motion_error_m', 'at_rest', 't_scored'],
              [['%.3f' % c[0]] + ['%.4f' % v for v in list(c[2]) + list(c[3])] +
               ['%.5f' % c[4], '%.5f' % c[5], int(c[6]), '%.3f' % c[1]] for c in control])
    write_csv(os.path.join(out, 'pb.csv'), ['t', 'p', 'nearest', 'buffered', 'updates'],
              [('%.3f' % s[0], ' '.join('%.5f' % v for v in s[1]), s[2], s[3], s[4]) for s in rec.pb])
    if rows:
        plots(out, rec, rows, control, t_push, labels, table)

    def phase(values, lo, hi):
        return [v for t, v in values if lo <= t < hi]

    # The summary's figures, computed once: summary.md says them, summary.json holds them (SI
    # units, named in the keys; null for a phase without values).
    e = sorted(errs)
    if duration <= 0:  # recorded until stopped
        duration = rows[-1][0] if rows else 0.0
    figures = {
        'robot': robot, 'samples': len(rows), 'duration_s': duration, 'push_at_s': push_at,
        'start_stamp_s': rec.start.to_sec() if rec.start else None,  # the ROS time of t = 0
        'scored_on': 'perceived tip' if rec.perceived else 'ground truth',
        'pushes_by_hand_s': pushes,
        'grasp_before': grasp_figures(rec.first_grasp), 'grasp_after': grasp_figures(rec.grasp),
        'push': {'message': push_result.message, 'slipped': bool(push_result.slipped)} if push_result else None,
        'perception': {'tips': len(e), 'error_mean_m': mean(e) if e else None,
                       'error_median_m': e[len(e) // 2] if e else None, 'error_max_m': e[-1] if e else None}}
    phases = ('first_10_s', 'before_push_10_s', 'after_push_10_s', 'last_10_s')
    rows_of_table = (('estimation', 'estimation'), ('estimation_at_rest', 'estimation, at rest'),
                     ('control_at_rest', 'control, at rest'), ('control_in_motion', 'control, in motion'))
    if rec.estimation or control:
        end = rows[-1][0] if rows else 0.0
        t_p = t_push if t_push >= 0 else end
        series = {'estimation': [(t, e) for t, e, _ in rec.estimation],
                  'estimation_at_rest': [(t, e) for t, e, r in rec.estimation if r],
                  'control_at_rest': [(c[1], c[4]) for c in control],
                  'control_in_motion': [(c[1], c[5]) for c in control]}
        figures['error_mean_m'] = {}
        for key, values in series.items():
            cells = [phase(values, 0, 10), phase(values, t_p - 10, t_p), phase(values, t_p, t_p + 10),
                     phase(values, end - 10, end + 1)]
            figures['error_mean_m'][key] = {name: mean(c) if c else None for name, c in zip(phases, cells)}
        figures['targets_scored'] = len(control)
        figures['targets_at_rest'] = sum(1 for c in control if c[6])
        figures['grasping_state_updates'] = rec.pb[-1][4] if rec.pb else 0

    def summary(f):
        if pushes:
            pushed = 'pushed by hand at %s s' % ', '.join('%.1f' % t for t in pushes)
        else:
            pushed = 'pushed at %.0f s' % push_at if push_at >= 0 else 'not pushed'
        f.write('# demo: %s dusting, its tool %s\n\n' % (robot, pushed))
        f.write('| samples | duration [s] | grasp before | grasp after |\n|---|---|---|---|\n')
        before, after = grasp_text(rec.first_grasp), grasp_text(rec.grasp)
        f.write('| %d | %.1f | %s | %s |\n\n' % (len(rows), duration, before, after))
        if push_result:
            f.write('push: %s\n\n' % push_result.message)
        pf = figures['perception']
        if rec.perceived:
            f.write('scored on the perceived tip (/tool_tip/measured): %s has no ground truth\n\n' % robot)
        elif pf['tips']:
            mm = (1e3 * pf['error_mean_m'], 1e3 * pf['error_median_m'], 1e3 * pf['error_max_m'])
            f.write('perception: %d tips on /tool_tip/measured, error against the ground truth: mean %.1f mm, '
                    'median %.1f mm, max %.1f mm\n\n' % ((pf['tips'],) + mm))
        else:
            f.write('perception: no tips on /tool_tip/measured\n\n')
        if 'error_mean_m' in figures:
            f.write('| error [mm] (mean) | first 10 s | 10 s before the push | 10 s after the push | last 10 s |\n'
                    '|---|---|---|---|---|\n')
            for key, name in rows_of_table:
                cells = ['%.1f' % (1e3 * v) if v is not None else '-' for v in
                         (figures['error_mean_m'][key][ph] for ph in phases)]
                f.write('| %s | %s |\n' % (name, ' | '.join(cells)))
            f.write('\n%d targets of the duster task scored (%d with the tool at rest: the tip moved less than '
                    '3 mm in 0.3 s before the next target); %d grasping-state updates.\n' % (
                        figures['targets_scored'], figures['targets_at_rest'], figures['grasping_state_updates']))
    write_atomically(os.path.join(out, 'summary.md'), summary)
    write_json(os.path.join(out, 'summary.json'), figures)
    rospy.loginfo('demo_recorder: %d samples written to %s', len(rows), out)
    if not rows:
        raise SystemExit(2)


def run():
    """The entry point of scripts/demo_recorder."""
    main()
