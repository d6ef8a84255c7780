"""control_update_p_vs_w: control with the updater on p against the updater on the weights.

PB starts at the trained (500 mm, 30 deg) state while the true grasp is (500 mm, 60 deg). The
duster task runs through the controller, once with the method's updater on p and once with
the baseline updating the weights W (lr 0.01; the controller follows the adapted network through
the learning node's ~adapted_model_path). Then the updaters are stopped and the same tip
trajectory is run from a very different posture (the task stays near the profile's
other_posture). The control error is |true tip - target| when the arm has arrived.
The paper: about 240 mm at first; 31.5 mm (p) and 19.2 mm (W) after 20 samples; 22.6 mm (p)
and 207 mm (W, over-fitted) from the other posture. Targets: p at most 25 mm at both postures,
and W at the other posture at least 3x worse than p; with the precise modes (--updater or
--controller gauss_newton) p at most 12 mm adapted and 15 mm at the other posture. Scored with
the tool at rest (Session.reach).
"""
import math
import os
import shutil

import numpy as np
import rospy
from trajectory_msgs.msg import JointTrajectory, JointTrajectoryPoint

from . import common, plots

TITLE = 'control_update_p_vs_w: control error with the updater on p or on W'
RUNS = ('p', 'W')
START, TRUTH = 'l500_phi30', 'l500_phi60'
PAPER = {'initial': 240.0, ('p', 'adapted'): 31.5, ('W', 'adapted'): 19.2, ('p', 'other'): 22.6,
         ('W', 'other'): 207.0}
TARGET_P = 25.0  # [mm]
# with the precise modes (--updater or --controller gauss_newton): at rest, the trained posture's
# and the other one's [mm]
PRECISE_P = (12.0, 15.0)
TARGET_RATIO = 3.0


def graph_args(args, profile, run):
    model = common.model_path(profile, 'sim')
    out = args.out
    # the run on p with the updater asked for (--updater), the baseline on W as the paper's
    a = dict(common.updater_args(args) if run == 'p' else dict(mode='W'), model_path=model, initial_label=START,
             l_tool=0.5, phi_tool=math.radians(60), seed=args.seed)
    if run == 'W':
        adapted = os.path.join(out, 'adapted.tbnpb')
        shutil.copyfile(model, adapted)
        a.update(adapted_model_path=adapted, controller_model_path=adapted, model_check_period=0.2)
    return a


def move_arm(session, joints, posture, duration=3.0, topic='/r_arm_controller/command'):
    """Sends the arm to a posture on the robot's command topic (the profile's `command`) and waits.
    In lock step the command is stamped and passed on: it acts from the step after it was sent."""
    pub = rospy.Publisher(topic, JointTrajectory, queue_size=1, latch=True)
    msg = JointTrajectory(joint_names=list(joints))
    msg.points = [JointTrajectoryPoint(positions=list(posture), time_from_start=rospy.Duration(duration))]
    if session.clock:
        msg.header.stamp = rospy.Time.from_sec(session.now())
        pub.publish(msg)
        session.clock.release(passed_on=['command'])
    else:
        pub.publish(msg)
    session.sleep(duration + 1.5)


def run_one(session, args, out, run):
    targets = session.targets(cycles=1)
    # adapt: the duster motion until 20 samples were collected, then `after` more targets to
    # measure; then one pass of the motion from the other posture
    after = 8 if args.quick else 20
    other_targets = targets[:12] if args.quick else targets
    rows = []  # (t, error_m, phase, samples collected so far)
    n0 = session.collected

    def reach(x, phase):
        state, res, err = session.reach(x)
        if err is not None:
            rows.append((session.now(), err, phase, session.collected - n0))
        if not session.succeeded(state):
            rospy.logwarn('experiment: target %s: %s', x, res.message if res else 'no result')

    k = 0
    while sum(1 for r in rows if r[3] >= 20) < after and k < 10 * len(targets) and not rospy.is_shutdown():
        reach(targets[k % len(targets)], 'adapt')
        k += 1
    session.configure(enabled=False)
    other = session.profile['other_posture']
    move_arm(session, session.profile['joints'], other,
             topic=session.profile.get('command', '/r_arm_controller/command'))
    session.task.reference_posture = list(other)
    for x in other_targets:
        reach(x, 'other')
    session.states.write_csv(os.path.join(out, 'grasping_state.csv'))
    adapted = [r[1] for r in rows if r[2] == 'adapt' and r[3] >= 20]
    other_errs = [r[1] for r in rows if r[2] == 'other']
    return dict(rows=rows, initial_mm=1000 * rows[0][1] if rows else float('nan'),
                adapted_mm=1000 * float(np.mean(adapted)) if adapted else float('nan'),
                other_mm=1000 * float(np.mean(other_errs)) if other_errs else float('nan'),
                samples=session.collected - n0)


def aggregate(results, args, out):
    runs = {'update %s' % k: [(r[0], r[1]) for r in v['rows']] for k, v in results.items()}
    n_adapt = sum(1 for r in results['p']['rows'] if r[2] == 'adapt')
    plots.control_errors(runs, os.path.join(out, 'control_error.png'),
                         [(0, 'adapting'), (n_adapt, 'updaters stopped, other posture')])
    common.write_control_errors(os.path.join(out, 'control_error.csv'), {k: v['rows'] for k, v in results.items()})
    p, w = results['p'], results['W']
    precise = args.updater == 'gauss_newton' or args.controller == 'gauss_newton'
    t_adapted, t_other = PRECISE_P if precise else (TARGET_P, TARGET_P)
    ok_p = p['adapted_mm'] <= t_adapted and p['other_mm'] <= t_other
    ratio = w['other_mm'] / p['other_mm'] if p['other_mm'] > 0 else float('nan')
    ok_ratio = ratio >= TARGET_RATIO
    text = ('| | update p | update W | paper (p / W) | target |\n|---|---|---|---|---|\n'
            '| initial control error | %.1f mm | %.1f mm | about %.0f mm | |\n'
            '| after >= 20 samples (mean) | %.1f mm | %.1f mm | %.1f / %.1f mm | p <= %.0f mm: %s |\n'
            '| updaters stopped, other posture (mean) | %.1f mm | %.1f mm | %.1f / %.1f mm | p <= %.0f mm: %s |\n'
            '| W / p at the other posture | | %.1fx | %.1fx | >= %.0fx: %s |\n\n' % (
                p['initial_mm'], w['initial_mm'], PAPER['initial'], p['adapted_mm'], w['adapted_mm'],
                PAPER[('p', 'adapted')], PAPER[('W', 'adapted')], t_adapted,
                common.verdict(p['adapted_mm'] <= t_adapted), p['other_mm'], w['other_mm'], PAPER[('p', 'other')],
                PAPER[('W', 'other')], t_other, common.verdict(p['other_mm'] <= t_other), ratio,
                PAPER[('W', 'other')] / PAPER[('p', 'other')], TARGET_RATIO, common.verdict(ok_ratio)))
    text += ('PB started at %s, the true grasp was %s; samples collected while adapting: p %d, W %d.\n' %
             (START, TRUTH, p['samples'], w['samples']))
    if not ok_p:
        text += '\n' + why_p_missed(p, common.load_profile(args.profile))
    text += '\n![control error](control_error.png)\n'
    figures = {'start': START, 'truth': TRUTH, 'ratio_w_to_p_other_posture': ratio, 'ratio_target': TARGET_RATIO,
               'ratio_target_met': bool(ok_ratio),
               'p_adapted_target_m': common.metres(t_adapted), 'p_other_target_m': common.metres(t_other),
               'p_targets_met': bool(ok_p)}
    for k, run in (('p', p), ('W', w)):
        figures['update_' + k] = {
            'initial_control_error_m': common.metres(run['initial_mm']),
            'after_20_samples_control_error_mean_m': common.metres(run['adapted_mm']),
            'other_posture_control_error_mean_m': common.metres(run['other_mm']), 'samples': run['samples'],
            'paper_after_20_samples_m': common.metres(PAPER[(k, 'adapted')]),
            'paper_other_posture_m': common.metres(PAPER[(k, 'other')])}
    figures['paper_initial_m'] = common.metres(PAPER['initial'])
    return ok_p and ok_ratio, text, figures


def spread(v, n=5):
    """How errors [mm] in the order of their targets are spread: still falling (the first n targets'
    mean more than 1.5x the last n's: p was converging while they were scored), steady, or spread out."""
    if len(v) >= 2 * n and np.mean(v[:n]) > 1.5 * np.mean(v[-n:]):
        return 'still falling: the first %d targets %.1f mm on average, the last %d %.1f mm' % (
            n, np.mean(v[:n]), n, np.mean(v[-n:]))
    return 'a steady error, not a few bad targets' if np.percentile(v, 10) > 0.5 * np.median(v) else 'spread out'


def why_p_missed(p, profile):
    """Measured reasons for a missed p target: how the errors spread, and how far from the
    training postures the other posture lies."""
    text = ''
    for phase, name in (('adapt', 'after >= 20 samples'), ('other', 'at the other posture')):
        v = [1000 * r[1] for r in p['rows'] if r[2] == phase and (phase == 'other' or r[3] >= 20)]
        if v:
            text += ('- %s: median %.1f mm, 10-90 %% range %.1f-%.1f mm over %d targets (%s).\n' % (
                name, np.median(v), np.percentile(v, 10), np.percentile(v, 90), len(v), spread(v)))
    mean, std = common.training_postures(common.model_path(profile, 'sim'))
    z = [abs(u - m) / s for u, m, s in zip(profile['other_posture'], mean, std) if s > 0]
    j = int(np.argmax(z))
    text += ('- the other posture lies up to %.2f standard deviations of the training postures from their '
             'mean (%s), near the edge of the box the model was trained in (1.73 for a uniform box).\n' % (
                 z[j], profile['joints'][j]))
    return 'Why the p target was missed (measured):\n\n' + text
