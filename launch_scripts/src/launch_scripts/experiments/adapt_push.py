"""The procedure of the paper's duster experiments on the PR2: adapt, get pushed, adapt again.

The duster task runs through the controller with the updater on p. The control error
|true tip - target| is measured when the arm has arrived: at first, once adapted (>= 20
samples), right after a push (the profile's `push`; the PR2's: 8 N down in the gripper frame for
0.1 s, so the grasp slips), and once re-adapted (>= 20 samples after the push).
connected_duster, real_duster and musashi_duster use it.
"""
import os

import numpy as np
import rospy

# The PR2's push, when the profile names none.
PUSH = {'force': [0.0, 0.0, -8.0], 'frame': 'r_gripper_tool_frame', 'duration': 0.1}
PHASES = (('initial', 'initial control error'), ('adapted', 'adapted (mean, >= 20 samples)'),
          ('pushed', 'right after the push'), ('readapted', 're-adapted (mean, >= 20 samples)'))


def run(session, args):
    """Runs both phases; returns (rows, push message).

    rows: [(t, error_m, phase, samples since the phase began, error on the perceived tip [m] or None)].
    """
    targets = session.targets(cycles=1)
    after = 5 if args.quick else 12  # targets measured once 20 samples were collected in a phase
    rows = []
    push = None
    k = 0
    for phase in ('adapt', 'pushed'):
        n_phase = session.collected
        if phase == 'pushed':
            p = dict(PUSH, **session.profile.get('push', {}))
            push = session.push(p['force'], p['frame'], p['duration'])
        while (sum(1 for r in rows if r[2] == phase and r[3] >= 20) < after and k < 20 * len(targets)
               and not rospy.is_shutdown()):
            _, _, err = session.reach(targets[k % len(targets)])
            k += 1
            if err is not None:
                rows.append((session.now(), err, phase, session.collected - n_phase,
                             session.perceived_error))
    return rows, push


def figures(rows, column=1):
    """{initial, adapted, pushed, readapted} control errors [mm] of one run (NaN when not measured).

    column 1: on the true tip; 4: on the perceived tip (rows where it was seen).
    """
    def mean_mm(sel):
        v = [r[column] for r in rows if sel(r) and r[column] is not None]
        return 1000 * float(np.mean(v)) if v else float('nan')

    def first_mm(phase):
        r = next((r for r in rows if r[2] == phase and r[column] is not None), None)
        return 1000 * r[column] if r else float('nan')
    return dict(initial=first_mm('adapt'), adapted=mean_mm(lambda r: r[2] == 'adapt' and r[3] >= 20),
                pushed=first_mm('pushed'), readapted=mean_mm(lambda r: r[2] == 'pushed' and r[3] >= 20))


def samples_until_under(rows, bound=0.050, phase='pushed'):
    """The samples collected in a phase when its control error fell under `bound` [m] for good (the
    samples of its first reach from which every later one is under it), or None if it never did."""
    errors = [(r[3], r[1]) for r in rows if r[2] == phase]
    for k, (n, _) in enumerate(errors):
        if all(e < bound for _, e in errors[k:]):
            return n
    return None


def phase_marks(rows):
    return [(0, 'adapting'), (sum(1 for r in rows if r[2] == 'adapt'), 'pushed')]


def save_grasping_state(session, out):
    session.states.write_csv(os.path.join(out, 'grasping_state.csv'))
