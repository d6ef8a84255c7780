"""musashi_duster: the paper's MusashiLarm experiment, the duster task on the musculoskeletal arm.

The graph is the musculoskeletal simulator (muscles over LCM, the flexible hand of springs)
with the method's nodes (--profile musashi; musashi_graph.launch). The arm holds the duster in a
free grasp that no model was trained on: grasp1 drawn from another seed than the four free
grasps of the stage-2 data (FREE_GRASP_SEED). Two runs:
  geometric  (a) the geometric model: the controller's rigid tool at (l 500 mm, phi 30 deg,
             psi 0) on the URDF's chain, the wrist taken straight; no updater;
  stage2     (b) TBNPB with the stage-2 model (fine-tuned on the four free grasps), p at the
             centre of its PB table, the updater off; then (c) the updater on (adapt_push:
             the mean once >= 20 samples were collected) and (d) a push that moves the grasp
             in the hand of springs (the profile's push), then re-adapted.
The control error |tip - target| is scored on the simulator's ground-truth tip, and also on the
tip perception measures (what a real robot can score itself with). The paper (real MusashiLarm):
about 410 / 260 / 120 / 180 mm. Targets: the paper's order (a) > (b) > (c); (c) at most 60 mm;
(d) re-adapted at most 80 mm.
"""
import os
import random

import numpy as np

from . import adapt_push, common, plots

TITLE = 'musashi_duster: the duster task on the musculoskeletal MusashiLarm'
RUNS = ('geometric', 'stage2')
FREE_GRASP_SEED = 101  # the stage-2 data are of the free grasps of seed 1
PAPER = {'geometric': 410.0, 'no_updater': 260.0, 'adapted': 120.0, 'readapted': 180.0}
TARGET = {'adapted': 60.0, 'readapted': 80.0}  # [mm]


def graph_args(args, profile, run):
    # an LCM port of the run's own: nothing else on the host hears its muscles
    port = random.Random(os.getpid()).randrange(7800, 7899)
    return dict(model_path=common.model_path(profile, 'real'), grasp_name='grasp1', free_grasp_seed=FREE_GRASP_SEED,
                controller_mode='geometric' if run == 'geometric' else 'tbnpb', seed=args.seed,
                lcm_url='udpm://239.255.76.67:%d?ttl=0' % port)


def fixed_phase(session, n):
    """The control error over n targets with the updater off: [(t, truth error, perceived error)]."""
    session.configure(enabled=False)
    rows = []
    for target in session.targets(cycles=2)[:n]:
        _, _, err = session.reach(target)
        if err is not None:
            rows.append((session.now(), err, session.perceived_error))
    return rows


def run_one(session, args, out, run):
    n = 6 if args.quick else 16
    fixed = fixed_phase(session, n)
    result = dict(fixed=fixed, grasp=session.grasp_label())
    if run == 'stage2':
        session.configure(enabled=True)
        rows, push = adapt_push.run(session, args)
        adapt_push.save_grasping_state(session, out)
        result.update(rows=rows, push=push, figures=adapt_push.figures(rows), samples=session.collected,
                      perceived=adapt_push.figures(rows, column=4))
    session.reaches.write_csv(os.path.join(out, 'reaches_%s.csv' % run))
    return result


def mean_mm(values):
    v = [x for x in values if x is not None]
    return 1000 * float(np.mean(v)) if v else float('nan')


def aggregate(results, args, out):
    geo, s2 = results['geometric'], results['stage2']
    fig = dict(geometric=mean_mm(r[1] for r in geo['fixed']), no_updater=mean_mm(r[1] for r in s2['fixed']),
               **{k: v for k, v in s2['figures'].items()})
    perceived = dict(geometric=mean_mm(r[2] for r in geo['fixed']), no_updater=mean_mm(r[2] for r in s2['fixed']))
    order = fig['geometric'] > fig['no_updater'] > fig['adapted']
    ok = dict(order=order, adapted=fig['adapted'] <= TARGET['adapted'],
              readapted=fig['readapted'] <= TARGET['readapted'])
    rows = {'geometric (a)': [(t, e, 'fixed', 0) for t, e, _ in geo['fixed']],
            'TBNPB stage 2 (b, then c, d)': [(t, e, 'fixed', 0) for t, e, _ in s2['fixed']] + s2['rows']}
    common.write_control_errors(os.path.join(out, 'control_error.csv'), rows)
    plots.control_errors(rows, os.path.join(out, 'control_error.png'),
                         [(0, 'updater off'), (len(s2['fixed']), 'updater on')])
    text = ('The arm holds the duster in %s (free grasp seed %d: not one of the stage-2 data\'s grasps).\n\n'
            '| | ours (true tip) | ours (perceived tip) | paper (MusashiLarm) | target |\n|---|---|---|---|---|\n'
            % (s2['grasp'], FREE_GRASP_SEED))
    lines = (('geometric', '(a) geometric model (l 500, phi 30, psi 0)', ''),
             ('no_updater', '(b) TBNPB stage 2, no updater', 'order (a) > (b) > (c): %s' % common.verdict(order)),
             ('adapted', '(c) TBNPB + updater (mean, >= 20 samples)',
              '<= %.0f mm: %s' % (TARGET['adapted'], common.verdict(ok['adapted']))),
             ('pushed', 'right after the push', ''),
             ('readapted', '(d) re-adapted after the push (mean, >= 20 samples)',
              '<= %.0f mm: %s' % (TARGET['readapted'], common.verdict(ok['readapted']))))
    for key, name, tgt in lines:
        paper = 'about %.0f mm' % PAPER[key] if key in PAPER else ''
        seen = perceived[key] if key in perceived else s2['perceived'].get(key, float('nan'))
        # unseen: the tip stayed out of the camera's view whenever the arm had arrived (the
        # geometric model leaves it ~0.3 m above the targets, the cloth above the image's top edge)
        text += '| %s | %.1f mm | %s | %s | %s |\n' % (name, fig[key], common.seen_mm(seen), paper, tgt)
    text += '\nThe push: %s.\n\n![control error](control_error.png)\n' % (s2['push'] or 'not applied')
    keys = [key for key, _, _ in lines]
    figures = {'grasp': s2['grasp'], 'free_grasp_seed': FREE_GRASP_SEED,
               'control_error_true_tip_mean_m': {k: common.metres(fig[k]) for k in keys},
               'control_error_perceived_tip_mean_m': {k: common.metres(
                   perceived[k] if k in perceived else s2['perceived'].get(k, float('nan'))) for k in keys},
               'paper_m': {k: common.metres(v) for k, v in PAPER.items()},
               'target_m': {k: common.metres(v) for k, v in TARGET.items()},
               'targets_met': {k: bool(v) for k, v in ok.items()}, 'push': s2['push'] or None}
    return all(ok.values()), text, figures
