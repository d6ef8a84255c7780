"""Runs one experiment in lock step several times with the same seed and compares the runs.

  rosrun launch_scripts same_seed [NAME] [--run RUN] [--profile pr2|musashi] [--seed N] [--quick]
                                  [--runs quiet,quiet,hog] [--against RESULT_JSON] [--out DIR]

Each run is `experiment NAME --lock-step --seed N` (one of its runs with --run, e.g. real_duster
--run stage1); a `hog` run has a busy process beside it on one of the cores the whole time. The
comparison is on every control error the runs scored (Session.reaches: the true tip once at rest,
the perceived tip) and on the run's figures: their largest difference between any two runs, which
lock step should make zero (the issue's bound is 0.1 mm). DIR/summary.md and summary.json hold the
table; each run's outputs are in DIR/NAME_k/.

--against takes the result.json of an earlier run of the same experiment, run and seed (e.g. one
recorded before a change meant to keep behaviour): it joins the comparison as run "stored", so
that one run of the changed code (--runs quiet) is compared with it reach by reach.
"""
import argparse
import itertools
import json
import math
import os
import subprocess
import sys
import time

from launch_scripts.experiments import common
from launch_scripts.files import write_json
from launch_scripts.tools import run_tool


def hog():
    """A process that keeps one core busy until it is killed."""
    return subprocess.Popen([sys.executable, '-c', 'while True: pass'])


def load(d, name='result.json'):
    """The run's reaches and figures: (list of (target, true, seen) per reach, {figure: mm})."""
    try:
        with open(os.path.join(d, name)) as f:
            result = json.load(f)
    except (OSError, ValueError) as e:
        raise RuntimeError('cannot read the run %s: %s' % (os.path.join(d, name), e))
    rows = result.get('rows', [])
    figures = {}
    for key in ('figures', 'perceived'):
        for k, v in (result.get(key) or {}).items():
            figures['%s %s' % ('true' if key == 'figures' else 'perceived', k)] = v
    return rows, figures


def largest_difference(a, b):
    """The largest difference [mm] between two runs' errors, row by row (inf when they differ in length)."""
    if len(a) != len(b):
        return math.inf
    d = 0.0
    for ra, rb in zip(a, b):
        for x, y in ((ra[1], rb[1]), (ra[4], rb[4])):
            if x is None and y is None:
                continue
            if x is None or y is None:
                return math.inf
            d = max(d, 1000 * abs(x - y))
    return d


def main(argv):
    ap = argparse.ArgumentParser(prog='same_seed', description=__doc__.split('\n')[0])
    ap.add_argument('name', nargs='?', default='real_duster')
    ap.add_argument('--run', default='stage1', help='one run of a multi-run experiment (none: all of it)')
    ap.add_argument('--profile', default='pr2', help='robot profile (musashi for musashi_duster)')
    ap.add_argument('--seed', type=int, default=1)
    ap.add_argument('--quick', action='store_true')
    ap.add_argument('--runs', default='quiet,quiet,hog', help='comma-separated: quiet or hog, one per run')
    ap.add_argument('--against', help='result.json of an earlier run to compare with (run "stored")')
    ap.add_argument('--out', default=os.path.join(common.repo_root(), 'results', 'same_seed'))
    args = ap.parse_args(argv)
    kinds = args.runs.split(',')
    if not all(k in ('quiet', 'hog') for k in kinds) or len(kinds) < (1 if args.against else 2):
        raise ValueError('--runs: two or more of quiet, hog (one with --against)')
    if not args.run:
        raise ValueError('--run: the comparison reads one run\'s result (e.g. real_duster --run stage1)')
    # the experiment's script, beside this tool's
    experiment = os.path.join(os.path.dirname(os.path.abspath(sys.argv[0])), 'experiment')
    out = os.path.abspath(args.out)
    runs = []
    if args.against:
        rows, figures = load(os.path.dirname(os.path.abspath(args.against)), os.path.basename(args.against))
        runs.append(dict(kind='stored', dir=args.against, rows=rows, figures=figures, wall_s=None))
        print('[same_seed] stored run %s: %d reaches' % (args.against, len(rows)), flush=True)
    for k, kind in enumerate(kinds):
        d = os.path.join(out, '%s_%d' % (args.name, k))
        os.makedirs(d, exist_ok=True)
        busy = hog() if kind == 'hog' else None
        t0 = time.monotonic()
        try:
            with open(os.path.join(d, 'run.log'), 'w') as log:
                rc = subprocess.call([sys.executable, experiment, args.name, '--lock-step', '--seed', str(args.seed),
                                      '--profile', args.profile, '--run', args.run, '--out', d] +
                                     (['--quick'] if args.quick else []),
                                     stdout=log, stderr=subprocess.STDOUT)
        finally:
            if busy:
                busy.kill()
                busy.wait()
        if rc != 0:
            raise RuntimeError('run %d (%s) failed (log: %s)' % (k, kind, os.path.join(d, 'run.log')))
        rows, figures = load(d)
        runs.append(dict(kind=kind, dir=d, rows=rows, figures=figures, wall_s=time.monotonic() - t0))
        print('[same_seed] run %d (%s): %d reaches scored in %.0f s' % (k, kind, len(rows), runs[-1]['wall_s']),
              flush=True)
    pairs = []
    for (i, a), (j, b) in itertools.combinations(enumerate(runs), 2):
        fig = max((abs(a['figures'][f] - b['figures'].get(f, math.inf)) for f in a['figures']
                   if math.isfinite(a['figures'][f])), default=0.0)
        pairs.append(dict(runs=[i, j], kinds=[a['kind'], b['kind']],
                          reaches_mm=largest_difference(a['rows'], b['rows']), figures_mm=fig))
    worst = max(max(p['reaches_mm'], p['figures_mm']) for p in pairs)
    text = ('| runs | reaches scored | largest difference of a control error | of a figure |\n|---|---|---|---|\n')
    for p in pairs:
        i, j = p['runs']
        text += '| %d (%s) and %d (%s) | %d, %d | %.4f mm | %.4f mm |\n' % (
            i, p['kinds'][0], j, p['kinds'][1], len(runs[i]['rows']), len(runs[j]['rows']), p['reaches_mm'],
            p['figures_mm'])
    text += '\nWall time per run: %s s.\n' % ', '.join('%.0f (%s)' % (r['wall_s'], r['kind']) for r in runs
                                                       if r['wall_s'] is not None)
    text += '\nLargest difference: %.4f mm (bound 0.1 mm: %s).\n' % (worst, common.verdict(worst <= 0.1))
    header = common.summary_header('same_seed: %s --run %s in lock step, %d runs' % (args.name, args.run, len(runs)),
                                   args.seed, ', quick' if args.quick else '')
    common.write_atomically(os.path.join(out, 'summary.md'), lambda f: f.write(header + text))
    write_json(os.path.join(out, 'summary.json'), {
        'experiment': args.name, 'run': args.run, 'seed': args.seed, 'quick': args.quick, 'commit': common.commit(),
        'runs': [dict(kind=r['kind'], reaches=len(r['rows']), wall_s=r['wall_s'], figures_mm=r['figures'])
                 for r in runs],
        'pairs': pairs, 'largest_difference_mm': worst, 'within_0_1_mm': worst <= 0.1})
    print(header + text)
    return 0 if worst <= 0.1 else 3


def run():
    """The entry point of scripts/same_seed."""
    run_tool('same_seed', main)
