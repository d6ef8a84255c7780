"""The real profile's error sources one at a time: which of them the method has to close.

  rosrun launch_scripts real_sources [--seed N] [--model stage1|stage2] [--only none,camera,...]
                                     [--free-running] [--quick] [--out DIR]

For each source of tbnpb_sim/config/real_profile.yaml alone (and for none of them: the nominal
simulator), a profile file with only that source's keys is written to DIR/profiles/, and
real_duster's run of the chosen model (`experiment real_duster --run MODEL --real-profile FILE`)
is made on it, at the same seed: the control error on the perceived and on the true tip at first,
once adapted, right after the push and once re-adapted, the perceived tip's mean offset and its
scatter about the true tip. DIR/summary.md and summary.json put them side by side; the full profile's
figures are real_duster's. In lock step (the experiments' default) the runs differ by their source
alone; free-running (--free-running), the same seed's runs spread by 5-10 mm, more than most
sources move the figures. Each run takes about 5 minutes here (40 for all eight) with --quick.
"""
import argparse
import json
import os
import subprocess
import sys
import time

import yaml

from launch_scripts.experiments import adapt_push, common
from launch_scripts.experiments.real_duster import SOURCES, profile_of, real_profile
from launch_scripts.files import write_json
from launch_scripts.tools import run_tool


def main(argv):
    ap = argparse.ArgumentParser(prog='real_sources', description=__doc__.split('\n')[0])
    ap.add_argument('--seed', type=int, default=1)
    ap.add_argument('--model', choices=('stage1', 'stage2'), default='stage1',
                    help='the model real_duster runs (stage1: no fine-tuning, so each run measures what that source '
                    'leaves to the updater on p)')
    ap.add_argument('--only', help='comma-separated sources (default every one and all: %s, all)' % ', '.join(
        s[0] for s in SOURCES))
    ap.add_argument('--lock-step', dest='lock_step', action='store_true',
                    help='each run in lock step (the default): the same run but for its source')
    ap.add_argument('--free-running', dest='lock_step', action='store_false',
                    help='each run free-running (experiment --free-running)')
    ap.set_defaults(lock_step=True)
    ap.add_argument('--quick', action='store_true', help='real_duster --quick: fewer targets once adapted')
    ap.add_argument('--out', default=os.path.join(common.repo_root(), 'results', 'real_sources'))
    args = ap.parse_args(argv)
    real = real_profile()
    # and all of them together, the real profile itself, run the same way
    sources = SOURCES + (('all', tuple(k for k in real if k != 'backlash'), 'all of them (the real profile)'),)
    chosen = [s for s in sources if not args.only or s[0] in args.only.split(',')]
    if args.only and len(chosen) != len(args.only.split(',')):
        raise ValueError('unknown source in --only (known: %s)' % ', '.join(s[0] for s in sources))
    out = os.path.abspath(args.out)
    os.makedirs(os.path.join(out, 'profiles'), exist_ok=True)
    # the experiment's script, beside this tool's
    experiment = os.path.join(os.path.dirname(os.path.abspath(sys.argv[0])), 'experiment')
    results = {}
    t0 = time.monotonic()
    for name, keys, _ in chosen:
        path = os.path.join(out, 'profiles', name + '.yaml')
        common.write_atomically(path, lambda f: yaml.safe_dump(profile_of(real, keys), f))
        d = os.path.join(out, name)
        os.makedirs(d, exist_ok=True)
        print('[real_sources] %s (at %.0f s)' % (name, time.monotonic() - t0), flush=True)
        with open(os.path.join(d, 'run.log'), 'w') as log:
            rc = subprocess.call([sys.executable, experiment, 'real_duster', '--seed', str(args.seed), '--run',
                                  args.model, '--real-profile', path, '--out', d] +
                                 (['--lock-step'] if args.lock_step else ['--free-running']) +
                                 (['--quick'] if args.quick else []),
                                 stdout=log, stderr=subprocess.STDOUT)
        if rc != 0:
            raise RuntimeError('the run on %s failed (log: %s)' % (name, os.path.join(d, 'run.log')))
        with open(os.path.join(d, 'result.json')) as f:
            results[name] = json.load(f)
    text = ('| source alone | %s |\n|---|%s\n' % (' | '.join(
        '%s, perceived / true' % n for _, n in adapt_push.PHASES), '---|' * len(adapt_push.PHASES)))
    for name, _, what in chosen:
        r = results[name]
        cells = ['%s / %.1f mm' % (common.seen_mm(r['perceived'][k]), r['figures'][k]) for k, _ in adapt_push.PHASES]
        text += '| %s | %s |\n' % (what, ' | '.join(cells))
    text += '\nThe perceived tip against the true one (mean offset; scatter about it):\n\n'
    for name, _, what in chosen:
        o = results[name]['offset']
        text += '- %s: %s\n' % (what, 'never seen' if o is None else '%.1f mm (%s); %.1f mm' % (
            o['offset_mm'], ', '.join('%+.1f' % (1e3 * v) for v in o['offset_m']), o['scatter_mm']))
    header = common.summary_header('real_sources: the real profile\'s errors one at a time (%s)' % args.model,
                                   args.seed, '%s%s, %.0f s' % (', lock step' if args.lock_step else '',
                                                                ', quick' if args.quick else '', time.monotonic() - t0))
    common.write_atomically(os.path.join(out, 'summary.md'), lambda f: f.write(header + text))
    write_json(os.path.join(out, 'summary.json'), {
        'seed': args.seed, 'model': args.model, 'commit': common.commit(), 'lock_step': args.lock_step,
        'quick': args.quick,
        'sources': {name: {'keys': list(keys), 'control_error_perceived_mean_m': {
            k: common.metres(results[name]['perceived'][k]) for k, _ in adapt_push.PHASES},
            'control_error_true_mean_m': {k: common.metres(results[name]['figures'][k]) for k, _ in adapt_push.PHASES},
            'perception_offset': results[name]['offset']} for name, keys, _ in chosen}})
    print(header + text)
    return 0


def run():
    """The entry point of scripts/real_sources."""
    run_tool('real_sources', main)
