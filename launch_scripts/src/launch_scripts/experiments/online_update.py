"""online_update: the grasp changes during the duster motion; the estimation error over time.

Two scenarios of the paper, run one after the other on one graph (the updater on p, the
stage-1 model, the tip through perception): (500 mm, 60 deg) -> (500 mm, 0 deg) and
(700 mm, 30 deg) -> (300 mm, 30 deg). Each starts with p at the first state's trained value and
the grasp there, runs the duster task, changes the grasp, and goes on until `after` samples were
collected after the change. The figure of the paper: the mean estimation error |h(u, p) - x|
once at least 20 samples were collected after the change (52.2 and 25.9 mm); ours must be at
most 30 and 20 mm with the paper's updater, 10 mm with the Gauss-Newton one. Scored with the tool
at rest (the duster task holds each target for its `dwell`, as in the demo; an estimate counts
at rest when the true tip moved less than 3 mm in the 0.3 s before it, launch_scripts.timeseries),
the in-motion figure (every other estimate) beside it.
"""
import math
import os
import threading

import numpy as np
import rospy

from . import common, plots

TITLE = 'online_update: the estimation error after a grasp change'
SCENARIOS = (('l500_phi60', 'l500_phi0', 52.2, 30.0), ('l700_phi30', 'l300_phi30', 25.9, 20.0))
PRECISE_TARGET = 10.0  # [mm] at rest, the Gauss-Newton updater's, in both scenarios


def graph_args(args, profile):
    return dict(common.updater_args(args), model_path=common.model_path(profile, 'sim'),
                initial_label=SCENARIOS[0][0], l_tool=0.5, phi_tool=1.0472, seed=args.seed)


def run(session, args, out):
    after = 30 if args.quick else 40
    results = []
    stop = threading.Event()
    targets = session.targets(cycles=100)
    dwell = float(session.profile['task'].get('dwell', 0.0))
    reached = [0]

    def move():
        session.reach(targets[reached[0] % len(targets)], settle=0.0)
        if dwell > 0:
            session.sleep(dwell)  # the tool held there, as the duster task does
        reached[0] += 1

    def motion():
        try:
            while not stop.is_set() and not rospy.is_shutdown():
                move()
        except rospy.ROSInterruptException:
            pass

    # The duster task runs on beside the waits for samples; in lock step, where the experiment
    # is one sequence of decisions on simulated time, they take turns: a target, then the count.
    mover = None
    for first, second, paper, target in SCENARIOS:
        session.set_grasp(first)
        session.set_pb(first)
        if mover is None and not session.clock:
            mover = threading.Thread(target=motion, daemon=True)
            mover.start()
        wait_samples(session, 12, move if session.clock else None)  # settle on the first state
        t_change = session.now()
        session.set_grasp(second)
        n0 = session.collected
        wait_samples(session, after, move if session.clock else None)
        t_end = session.now()
        # the time the 20th sample after the change was collected
        rows = [r for r in session.states.snapshot() if r[0] > t_change and r[7] >= n0 + 20]
        t20 = rows[0][0] if rows else t_end
        err = np.array([r for r in session.estimation.snapshot() if t_change - 5 <= r[0] <= t_end])
        before = err[err[:, 0] < t_change, 1] if len(err) else np.array([])
        late = err[err[:, 0] >= t20] if len(err) else np.zeros((0, 3))
        rest, moving = late[late[:, 2] > 0, 1], late[late[:, 2] == 0, 1]
        # what the updater fits p to: perception's error against the true tip at the same times
        # (the floor of an estimate fitted to perceived tips, scored on the true one)
        seen = [perception_error(session, t) for t in late[late[:, 2] > 0, 0]]
        seen = np.array([e for e in seen if e is not None])
        # the time from the change until the error stays under 50 mm
        above = err[(err[:, 0] >= t_change) & (err[:, 1] >= 0.050), 0] if len(err) else np.array([])
        t50 = (float(above.max()) if len(above) else t_change) - t_change
        results.append(dict(first=first, second=second, paper=paper, target=target, t_change=t_change, t20=t20,
                            t_end=t_end, n=session.collected - n0, before_mm=mean_mm(before),
                            after20_mm=mean_mm(rest), in_motion_mm=mean_mm(moving), at_rest=len(rest),
                            estimates=len(late), perception_mm=mean_mm(seen), t_under_50mm_s=t50, series=err))
    stop.set()
    session.estimation.write_csv(os.path.join(out, 'estimation_error.csv'))
    session.states.write_csv(os.path.join(out, 'grasping_state.csv'))
    plots.online_update(results, session.states.snapshot(), os.path.join(out, 'online_update.png'))
    lines = ['| change | samples after | mean error after >= 20 samples, at rest | in motion | paper | target | '
             '| under 50 mm from |', '|---|---|---|---|---|---|---|---|']
    ok = True
    figures = {'updater': args.updater, 'changes': []}
    for r in results:
        target = PRECISE_TARGET if args.updater == 'gauss_newton' else r['target']
        good = r['after20_mm'] <= target
        ok &= good
        figures['changes'].append({
            'from': r['first'], 'to': r['second'], 'samples_after_change': r['n'],
            'error_before_change_mean_m': common.metres(r['before_mm']),
            'error_after_20_samples_at_rest_mean_m': common.metres(r['after20_mm']),
            'estimates_at_rest': r['at_rest'], 'estimates': r['estimates'],
            'error_after_20_samples_in_motion_mean_m': common.metres(r['in_motion_mm']),
            'perception_error_at_rest_after_20_samples_mean_m': common.metres(r['perception_mm']),
            'paper_m': common.metres(r['paper']), 'target_m': common.metres(target), 'target_met': bool(good),
            'under_50mm_after_change_s': r['t_under_50mm_s']})
        lines.append('| %s -> %s | %d | %.1f mm (%d of %d estimates) | %.1f mm | %.1f mm | <= %.0f mm | %s | '
                     '%.0f s after the change |' % (
                         r['first'], r['second'], r['n'], r['after20_mm'], r['at_rest'], r['estimates'],
                         r['in_motion_mm'], r['paper'], target, common.verdict(good), r['t_under_50mm_s']))
    text = '\n'.join(lines) + '\n\nUpdater: %s. The estimation error before the change (last 5 s): %s.\n' % (
        args.updater, ', '.join('%.1f mm' % r['before_mm'] for r in results))
    text += ('Perception against the true tip at the at-rest estimates after 20 samples (what p is fitted to): '
             '%s.\n' % ', '.join('%.1f mm' % r['perception_mm'] for r in results))
    return ok, text, figures


def perception_error(session, t):
    """|perceived - true tip| [m] at time t (the perceived tip within 0.1 s), or None."""
    seen, truth = session.perceived.at(t, 0.1), session.truth.at(t)
    return math.dist(seen, truth) if seen is not None and truth is not None else None


def mean_mm(errors):
    return 1000 * float(np.mean(errors)) if len(errors) else float('nan')


def wait_samples(session, n, move=None, timeout=600.0):
    """Until n more samples were collected (at most `timeout` s of simulated time); move(): one
    step of the motion between the looks (none: it runs beside)."""
    start = session.collected
    deadline = session.now() + timeout
    while session.collected - start < n and session.now() < deadline and not rospy.is_shutdown():
        if move:
            move()
        else:
            rospy.sleep(0.2)
    if session.collected - start < n:
        raise RuntimeError('only %d of %d samples were collected in %.0f s' % (session.collected - start, n, timeout))
