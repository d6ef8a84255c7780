"""connected_duster: the deformable tool (a second stick on a flexible joint).

The stage-1 model (trained with the normal duster only) drives the duster task while the PR2
holds the connected duster; p starts at the centre of the PB table, and has to absorb a tool
it was never trained on. The procedure is adapt_push's: the control error at first, once
adapted (>= 20 samples), right after a push that makes the grasp slip, and once re-adapted.
The paper (real PR2): about 890 -> 160 mm, then 450 -> 190 mm after the push. Target: adapted
at most 50 mm; with the Gauss-Newton updater (--updater gauss_newton) at most 25 mm, and back under
50 mm within 10 samples after the push.
"""
import os

from . import adapt_push, common, plots

TITLE = 'connected_duster: adapting to a deformable tool, and to a push'
PAPER = {'initial': 890.0, 'adapted': 160.0, 'pushed': 450.0, 'readapted': 190.0}
TARGET_ADAPTED = 50.0  # [mm]
PRECISE_ADAPTED, PRECISE_SAMPLES = 25.0, 10  # [mm], samples after the push: the Gauss-Newton updater's


def graph_args(args, profile):
    return dict(common.updater_args(args), model_path=common.model_path(profile, 'sim'), profile='sim',
                tool_type='connected', l_tool=0.5, phi_tool=0.5236, seed=args.seed)


def run(session, args, out):
    rows, push = adapt_push.run(session, args)
    adapt_push.save_grasping_state(session, out)
    common.write_control_errors(os.path.join(out, 'control_error.csv'), rows)
    plots.control_errors({'connected duster': rows}, os.path.join(out, 'control_error.png'),
                         adapt_push.phase_marks(rows))
    fig = adapt_push.figures(rows)
    precise = args.updater == 'gauss_newton'
    target = PRECISE_ADAPTED if precise else TARGET_ADAPTED
    ok = fig['adapted'] <= target
    text = '| | ours | paper (real PR2) | target |\n|---|---|---|---|\n'
    for k, name in adapt_push.PHASES:
        tgt = '<= %.0f mm: %s' % (target, common.verdict(ok)) if k == 'adapted' else ''
        text += '| %s | %.1f mm | about %.0f mm | %s |\n' % (name, fig[k], PAPER[k], tgt)
    n = adapt_push.samples_until_under(rows)
    back = n is not None and n <= PRECISE_SAMPLES
    if precise:
        ok &= back
    text += '\nAfter the push, under 50 mm for good from %s%s.\n' % (
        'sample %d' % n if n is not None else 'no sample of the run',
        ' (target: within %d: %s)' % (PRECISE_SAMPLES, common.verdict(back)) if precise else '')
    text += '\nThe push: %s.\n\n![control error](control_error.png)\n' % (push or 'not applied')
    figures = {'control_error_mean_m': {k: common.metres(fig[k]) for k, _ in adapt_push.PHASES},
               'paper_m': {k: common.metres(PAPER[k]) for k, _ in adapt_push.PHASES},
               'adapted_target_m': common.metres(target), 'adapted_target_met': bool(fig['adapted'] <= target),
               'under_50mm_from_sample': n, 'push': push or None}
    if precise:
        figures.update(under_50mm_samples_target=PRECISE_SAMPLES, under_50mm_target_met=bool(back))
    return ok, text, figures
