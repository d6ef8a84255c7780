"""real_duster: the "real robot" dusting, with the fine-tuned (stage-2) model and without it.

The paper's real-PR2 experiment with the normal duster: the simulator's real profile (a real
PR2's documented errors: joint zero offsets and noise, the head camera's calibrated extrinsics,
depth quantisation, the joint loops' settling under load, another cloth, a stick that bends;
tbnpb_sim/config/real_profile.yaml), the grasp at (500 mm, 30 deg), which is not one of the
stage-2 states (long/short x phi 0/30/60), and the duster task with the updater on p, starting at
the centre of the PB table. adapt_push's procedure: the control error at first, once adapted
(>= 20 samples), right after a push, and once re-adapted. Two runs: the stage-2 model (fine-tuned
on the real profile's data from the duster motion, tips through perception: 100 epochs of the
PB table alone, then 100 of both; launch_scripts/train_models) and, for comparison, the stage-1
model it was fine-tuned from. The paper: about 350 -> 100 mm, unchanged by a push.

The control error twice: on the perceived tip (what a real robot can measure, and the paper's
figure) and on the simulator's true tip. Targets, on the perceived tip: stage 2 adapted better
than stage 1 adapted and at most 50 mm, re-adapted at most 60 mm. A camera extrinsic error moves
the perceived tip and cannot be learned away from perceived tips: the summary measures the mean
offset of the perceived tip from the true one, how much of the true error it explains, and the
perceived tip's scatter about the true one beyond it (the floor of a perceived figure).
"""
import os

import rospkg
import yaml

from . import adapt_push, common, plots

TITLE = 'real_duster: the real profile with the fine-tuned model'
RUNS = ('stage2', 'stage1')
MODELS = {'stage2': 'real', 'stage1': 'sim'}
PAPER = {'initial': 350.0, 'adapted': 100.0, 'pushed': float('nan'), 'readapted': 100.0}
TARGET = 50.0  # [mm] stage 2 adapted, on the perceived tip
TARGET_READAPTED = 60.0  # [mm] stage 2 re-adapted, on the perceived tip


def graph_args(args, profile, run):
    return dict(model_path=common.model_path(profile, MODELS[run]), profile='real', tool_type='normal', l_tool=0.5,
                phi_tool=0.5236, seed=args.seed)


def run_one(session, args, out, run):
    rows, push = adapt_push.run(session, args)
    adapt_push.save_grasping_state(session, out)
    return dict(rows=rows, push=push, figures=adapt_push.figures(rows), perceived=adapt_push.figures(rows, column=4),
                offset=common.perception_offset(session.reaches.snapshot()), samples=session.collected)


# The profile's error sources, one at a time (launch_scripts/real_sources): each with the keys of
# real_profile.yaml it is made of; all of them together are the real profile.
SOURCES = (
    ('none', (), 'the nominal simulator (no source)'),
    ('joint_offsets', ('joint_offsets',), 'joint zero offsets'),
    ('joint_noise', ('joint_noise',), 'joint noise'),
    ('camera', ('camera_mount_error',), 'head camera extrinsics'),
    ('depth_steps', ('depth_step_at_1m',), 'depth quantisation'),
    ('joint_loops', ('pid_gains', 'counterbalance_residual'), 'joint loops under load'),
    ('cloth', ('cloth_length', 'cloth_mass'), 'the other cloth'),
    ('stick', ('stick_flexural_rigidity', 'stick_bend_damping'), 'a stick that bends'),
)


def profile_of(real, keys):
    """The real profile with only `keys` (backlash, 0 in both, keeps a file with none of them loadable)."""
    missing = [k for k in keys if k not in real]
    if missing:
        raise ValueError('the real profile has no %s' % ', '.join(missing))
    p = {k: real[k] for k in keys}
    p.setdefault('backlash', real.get('backlash', 0.0))
    return p


def real_profile(path=None):
    """tbnpb_sim's real profile (config/real_profile.yaml, or `path`): its error sources, each with its source."""
    with open(path or os.path.join(rospkg.RosPack().get_path('tbnpb_sim'), 'config', 'real_profile.yaml')) as f:
        return yaml.safe_load(f) or {}


def aggregate(results, args, out):
    rows = {k: v['rows'] for k, v in results.items()}
    common.write_control_errors(os.path.join(out, 'control_error.csv'), rows)
    plots.control_errors({'%s model' % k: r for k, r in rows.items()}, os.path.join(out, 'control_error.png'),
                         adapt_push.phase_marks(rows['stage2']))
    s2, s1 = results['stage2']['perceived'], results['stage1']['perceived']
    t2, t1 = results['stage2']['figures'], results['stage1']['figures']
    ok_adapted = s2['adapted'] <= TARGET
    ok_readapted = s2['readapted'] <= TARGET_READAPTED
    ok_vs = s2['adapted'] < s1['adapted']
    text = ('| | stage 2, perceived tip | stage 2, true tip | stage 1, perceived tip | stage 1, true tip | '
            'paper (real PR2, perceived) | target (perceived) |\n|---|---|---|---|---|---|---|\n')
    for k, name in adapt_push.PHASES:
        tgt = ''
        if k == 'adapted':
            tgt = 'stage 2 <= %.0f mm: %s; stage 2 < stage 1: %s' % (TARGET, common.verdict(ok_adapted),
                                                                     common.verdict(ok_vs))
        elif k == 'readapted':
            tgt = 'stage 2 <= %.0f mm: %s' % (TARGET_READAPTED, common.verdict(ok_readapted))
        paper = 'about %.0f mm' % PAPER[k] if PAPER[k] == PAPER[k] else ''
        text += '| %s | %s | %.1f mm | %s | %.1f mm | %s | %s |\n' % (name, common.seen_mm(s2[k]), t2[k],
                                                                      common.seen_mm(s1[k]), t1[k], paper, tgt)
    text += ('\nThe push: stage 2: %s; stage 1: %s.\n' %
             (results['stage2']['push'] or 'not applied', results['stage1']['push'] or 'not applied'))
    real = real_profile(getattr(args, 'real_profile', None))
    mount = real.get('camera_mount_error', {})
    text += ('\nThe real profile\'s errors: joint zero offsets up to %.1f mrad, joint noise %.1f mrad, the head camera '
             'moved by (%s) mm and turned by (%s) mrad, depth steps of %.1f mm at 1 m, the PR2\'s joint loops under '
             'the load (counterbalance residual %s N m), a %.2f m, %.0f g cloth, a stick of E I %.0f N m^2.\n' % (
                 1e3 * max([abs(v) for v in real.get('joint_offsets', {}).values()] or [0.0]),
                 1e3 * real.get('joint_noise', 0.0),
                 ', '.join('%.1f' % (1e3 * v) for v in mount.get('xyz', [0, 0, 0])),
                 ', '.join('%.1f' % (1e3 * v) for v in mount.get('rpy', [0, 0, 0])),
                 1e3 * real.get('depth_step_at_1m', 0.0),
                 ', '.join('%.0f' % v for v in real.get('counterbalance_residual', {}).values()) or '0',
                 real.get('cloth_length', 0.2), 1e3 * real.get('cloth_mass', 0.03),
                 real.get('stick_flexural_rigidity', 0.0)))
    for run in RUNS:
        o = results[run]['offset']
        if o is None:
            text += '\n%s: the tip was never seen after an arrival: its offset is not measured.\n' % run
            continue
        share = ('the offset explains %.0f %% of it' % (100 * o['explained']) if o['explained'] > 0 else
                 'the offset does not explain it')
        text += ('\n%s: the perceived tip is offset from the true one by %.1f mm on average over the %d reaches where '
                 'it was seen (the mean vector %s mm: what the camera\'s extrinsic error and perception put between '
                 'them). Over those reaches the true control error is %.1f mm; with that offset taken out of the true '
                 'tip it would be %.1f mm: %s. Beyond that offset the perceived tip scatters %.1f mm about the true '
                 'one: a perceived control error below that says nothing.\n' % (
                     run, o['offset_mm'], o['n'], ', '.join('%+.1f' % (1e3 * v) for v in o['offset_m']), o['true_mm'],
                     o['without_offset_mm'], share, o['scatter_mm']))
    text += '\n![control error](control_error.png)\n'
    figures = {'control_error_perceived_mean_m': {run: {k: common.metres(f[k]) for k, _ in adapt_push.PHASES}
                                                  for run, f in (('stage2', s2), ('stage1', s1))},
               'control_error_true_mean_m': {run: {k: common.metres(f[k]) for k, _ in adapt_push.PHASES}
                                             for run, f in (('stage2', t2), ('stage1', t1))},
               'perception_offset': {run: results[run]['offset'] for run in RUNS},
               'paper_m': {k: common.metres(PAPER[k]) for k, _ in adapt_push.PHASES},
               'stage2_adapted_target_m': common.metres(TARGET), 'stage2_adapted_target_met': bool(ok_adapted),
               'stage2_readapted_target_m': common.metres(TARGET_READAPTED),
               'stage2_readapted_target_met': bool(ok_readapted), 'stage2_better_than_stage1': bool(ok_vs),
               'push': {run: results[run]['push'] or None for run in ('stage2', 'stage1')}}
    return ok_adapted and ok_readapted and ok_vs, text, figures
