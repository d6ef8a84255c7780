"""real_duster: the "real robot" dusting, with the fine-tuned (stage-2) model and without it.

The paper's real-PR2 experiment with the normal duster: the simulator's real profile (another
cloth, joint offsets, backlash, camera noise), the grasp at (500 mm, 30 deg), which is not one
of the stage-2 states (long/short x phi 0/30/60), and the duster task with the updater on p,
starting at the centre of the PB table. adapt_push's procedure: the control error at first,
once adapted (>= 20 samples), right after a push, and once re-adapted. Two runs: the stage-2
model (fine-tuned on the real profile's data from the duster motion: 100 epochs of the PB table
alone, then 100 of both; launch_scripts/train_models) and, for comparison, the stage-1 model it
was fine-tuned from. The paper: about 350 -> 100 mm, unchanged by a push. Targets: stage 2
adapted and re-adapted at most 50 mm (as connected_duster), and not worse than stage 1 once
adapted. Our real profile is nearer the simulator than a real PR2 is (stage 1 alone starts
within a few cm), so the gain of fine-tuning is small here.
"""
import os

import rospkg
import yaml

from . import adapt_push, common, plots

TITLE = 'real_duster: the real profile with the fine-tuned model'
RUNS = ('stage2', 'stage1')
MODELS = {'stage2': 'real', 'stage1': 'sim'}
PAPER = {'initial': 350.0, 'adapted': 100.0, 'pushed': float('nan'), 'readapted': 100.0}
TARGET = 50.0  # [mm]


def graph_args(args, profile, run):
    return dict(model_path=common.model_path(profile, MODELS[run]), profile='real', tool_type='normal', l_tool=0.5,
                phi_tool=0.5236, seed=args.seed)


def run_one(session, args, out, run):
    rows, push = adapt_push.run(session, args)
    adapt_push.save_grasping_state(session, out)
    return dict(rows=rows, push=push, figures=adapt_push.figures(rows), samples=session.collected)


def real_profile():
    """tbnpb_sim's real profile (config/real_profile.yaml): its error sources, each with its source."""
    with open(os.path.join(rospkg.RosPack().get_path('tbnpb_sim'), 'config', 'real_profile.yaml')) as f:
        return yaml.safe_load(f)


def aggregate(results, args, out):
    rows = {k: v['rows'] for k, v in results.items()}
    common.write_control_errors(os.path.join(out, 'control_error.csv'), rows)
    plots.control_errors({'%s model' % k: r for k, r in rows.items()}, os.path.join(out, 'control_error.png'),
                         adapt_push.phase_marks(rows['stage2']))
    s2, s1 = results['stage2']['figures'], results['stage1']['figures']
    ok_s2 = s2['adapted'] <= TARGET and s2['readapted'] <= TARGET
    ok_vs = s2['adapted'] <= s1['adapted']
    text = '| | stage 2 (fine-tuned) | stage 1 | paper (real PR2) | target |\n|---|---|---|---|---|\n'
    for k, name in adapt_push.PHASES:
        tgt = ''
        if k in ('adapted', 'readapted'):
            tgt = 'stage 2 <= %.0f mm: %s' % (TARGET, common.verdict(s2[k] <= TARGET))
        if k == 'adapted':
            tgt += '; stage 2 <= stage 1: %s' % common.verdict(ok_vs)
        paper = 'about %.0f mm' % PAPER[k] if PAPER[k] == PAPER[k] else ''
        text += '| %s | %.1f mm | %.1f mm | %s | %s |\n' % (name, s2[k], s1[k], paper, tgt)
    text += ('\nThe push: stage 2: %s; stage 1: %s.\n' %
             (results['stage2']['push'] or 'not applied', results['stage1']['push'] or 'not applied'))
    if not (ok_s2 and ok_vs):
        real = real_profile()
        mount = real.get('camera_mount_error', {})
        text += ('\nWhy a target was missed: stage 1, never trained on the real profile, starts at %.1f mm and '
                 'adapts to %.1f mm here (the real profile: joint offsets of at most %.4f rad, the head camera '
                 'moved by %s mm and turned by %s mrad, the joint loops\' settling under load, a %.2f m '
                 'cloth). Stage 2 is fitted to the tips perception measured (not the true tip the control '
                 'error is scored on) over the duster motion\'s region only; that is the likely cost it pays.\n'
                 % (s1['initial'], s1['adapted'], max(abs(v) for v in real['joint_offsets'].values()),
                    ', '.join('%.1f' % (1e3 * v) for v in mount.get('xyz', [0, 0, 0])),
                    ', '.join('%.1f' % (1e3 * v) for v in mount.get('rpy', [0, 0, 0])), real['cloth_length']))
    text += '\n![control error](control_error.png)\n'
    figures = {'control_error_mean_m': {run: {k: common.metres(f[k]) for k, _ in adapt_push.PHASES}
                                        for run, f in (('stage2', s2), ('stage1', s1))},
               'paper_m': {k: common.metres(PAPER[k]) for k, _ in adapt_push.PHASES},
               'stage2_target_m': common.metres(TARGET), 'stage2_target_met': bool(ok_s2),
               'stage2_not_above_stage1': bool(ok_vs),
               'push': {run: results[run]['push'] or None for run in ('stage2', 'stage1')}}
    return ok_s2 and ok_vs, text, figures
