"""connected_duster: the deformable tool (a second stick on a flexible joint).

The stage-1 model (trained with the normal duster only) drives the duster task while the PR2
holds the connected duster; p starts at the centre of the PB table, and has to absorb a tool
it was never trained on. The procedure is adapt_push's: the control error at first, once
adapted (>= 20 samples), right after a push that makes the grasp slip, and once re-adapted.
The paper (real PR2): about 890 -> 160 mm, then 450 -> 190 mm after the push. Target: adapted
at most 50 mm.
"""
import os

from . import adapt_push, common, plots

TITLE = 'connected_duster: adapting to a deformable tool, and to a push'
PAPER = {'initial': 890.0, 'adapted': 160.0, 'pushed': 450.0, 'readapted': 190.0}
TARGET_ADAPTED = 50.0  # [mm]


def graph_args(args, profile):
    return dict(model_path=common.model_path(profile, 'sim'), profile='sim', tool_type='connected', l_tool=0.5,
                phi_tool=0.5236, seed=args.seed)


def run(session, args, out):
    rows, push = adapt_push.run(session, args)
    adapt_push.save_grasping_state(session, out)
    common.write_control_errors(os.path.join(out, 'control_error.csv'), rows)
    plots.control_errors({'connected duster': rows}, os.path.join(out, 'control_error.png'),
                         adapt_push.phase_marks(rows))
    fig = adapt_push.figures(rows)
    ok = fig['adapted'] <= TARGET_ADAPTED
    text = '| | ours | paper (real PR2) | target |\n|---|---|---|---|\n'
    for k, name in adapt_push.PHASES:
        tgt = '<= %.0f mm: %s' % (TARGET_ADAPTED, common.verdict(ok)) if k == 'adapted' else ''
        text += '| %s | %.1f mm | about %.0f mm | %s |\n' % (name, fig[k], PAPER[k], tgt)
    text += '\nThe push: %s.\n\n![control error](control_error.png)\n' % (push or 'not applied')
    return ok, text
