"""Runs one of the paper's experiments on the simulated robot and writes results/NAME/.

  rosrun launch_scripts experiment NAME [--profile pr2] [--seed N] [--quick] [--updater p|gauss_newton]
                                       [--free-running] [--out DIR]

NAME: pb_map, online_update, control_update_p_vs_w, connected_duster, real_duster, musashi_duster (with
--profile musashi). Each writes CSV files,
PNG figures, summary.md (our figures next to the paper's, the seed and the commit) and
summary.json (the same figures for programs, SI units named in the keys; written last) into
DIR (default results/NAME, or $TBNPB_RESULTS/NAME; results/NAME_PROFILE for another robot than
the PR2, e.g. results/pb_map_musashi). Experiments on the node graph start their
own ROS master on a free port, the graph of the robot profile (launch_scripts/config/profiles/
PROFILE.yaml) on simulated time in lock step (simulated time waits for the nodes and for the
experiment: the same seed gives the same run, whatever the machine's load), and stop both at
the end; --free-running runs simulated time as fast as the machine goes, waiting for nobody.
--quick runs a shorter version (for tests). The models come from launch_scripts/train_models.
Exit status: 0 when every target of the experiment is met, 3 when one is missed (the summary
says which and why), 1 on an error.
"""
import argparse
import json
import os
import subprocess
import sys
import time

from launch_scripts.experiments import common
from launch_scripts.files import write_json
from launch_scripts.tools import run_tool

EXPERIMENTS = ('pb_map', 'online_update', 'control_update_p_vs_w', 'connected_duster', 'real_duster', 'musashi_duster')


def module(name):
    import importlib
    return importlib.import_module('launch_scripts.experiments.' + name)


def default_dir(name, profile):
    """results/NAME for the PR2 and for an experiment of one robot (musashi_duster); NAME_PROFILE
    for another robot's run of a shared one (pb_map --profile musashi: results/pb_map_musashi)."""
    return name if profile == 'pr2' or name.startswith(profile) else '%s_%s' % (name, profile)


def parse(argv):
    ap = argparse.ArgumentParser(prog='experiment', description=__doc__.split('\n')[0])
    ap.add_argument('name', choices=EXPERIMENTS)
    ap.add_argument('--profile', default='pr2', help='robot profile (launch_scripts/config/profiles/NAME.yaml)')
    ap.add_argument('--seed', type=int, default=1, help='simulator seed (default 1)')
    ap.add_argument('--quick', action='store_true', help='a shorter run (for tests)')
    ap.add_argument('--updater', choices=('p', 'gauss_newton'), default='p',
                    help='the online updater of the experiments that adapt p: p (the paper\'s momentum SGD) or '
                    'gauss_newton (p fitted to the buffer, with grasp-change detection); results/NAME_gauss_newton')
    ap.add_argument('--controller', choices=('gradient', 'gauss_newton'), default='gradient',
                    help='the controller\'s direction: gradient (the paper\'s) or gauss_newton')
    ap.add_argument('--lock-step', dest='lock_step', action='store_true',
                    help='run the graph in lock step (the default: simulated time waits for the nodes and the '
                    'experiment; tbnpb_sim README)')
    ap.add_argument('--free-running', dest='lock_step', action='store_false',
                    help='simulated time as fast as the machine goes, waiting for nobody (the runs then depend on '
                    'the machine\'s load)')
    ap.set_defaults(lock_step=True)
    ap.add_argument('--real-profile', help='the simulator\'s real profile file for the runs on it (default '
                    'tbnpb_sim/config/real_profile.yaml; launch_scripts/real_sources gives a part of its errors)')
    ap.add_argument('--out', help='output directory (default results/NAME)')
    ap.add_argument('--wall-profile', dest='wall_profile', action='store_true',
                    help='record where the wall time goes (the simulator\'s loop, each node\'s processing: '
                    'launch_scripts.lock_step_profile) into wall_profile.{json,md} of each run')
    ap.add_argument('--run', help=argparse.SUPPRESS)  # one run of a multi-run experiment (internal)
    return ap.parse_args(argv)


def outcome(result):
    """(ok, text, figures) of an experiment's run or aggregate ({} for one that gives no figures)."""
    return tuple(result) if len(result) == 3 else tuple(result) + ({},)


def run_graph(mod, args, profile, out, run=None):
    """Start a master and the graph, run the experiment (or one of its runs) against them."""
    master = common.Master(out)
    graph = None
    try:
        gargs = mod.graph_args(args, profile) if run is None else mod.graph_args(args, profile, run)
        gargs.update(use_sim_time='true', real_time_factor=0, lock_step='true' if args.lock_step else 'false',
                     controller_direction=args.controller)
        # the experiment takes part in the lock step where the simulator waits for the graph (the
        # profile's lock_step): the simulator waits paused until it starts it
        joins = args.lock_step and profile.get('lock_step', False)
        if joins:
            # (a longer bound than the graph's default: a node that is slow on a loaded machine
            # must not be given up on, or the run is no longer the same)
            gargs.update(lock_step_start_paused='true', lock_step_timeout=10.0)
        if args.real_profile:
            gargs['real_profile'] = os.path.abspath(args.real_profile)
        graph = common.Graph(profile, os.path.join(out, 'graph.log'), **gargs)
        import rosgraph
        import rospy
        deadline = time.monotonic() + 60
        while not rosgraph.Master('/experiment').hasParam('/use_sim_time'):
            if time.monotonic() > deadline or not graph.alive():
                raise RuntimeError('the graph did not start (log: %s)' % os.path.join(out, 'graph.log'))
            time.sleep(0.2)
        rospy.init_node('experiment', disable_signals=True)
        from launch_scripts.experiments.session import Session
        session = Session(profile, lock_step=joins)
        session.wait_ready()
        if not args.wall_profile:
            return mod.run(session, args, out) if run is None else mod.run_one(session, args, out, run)
        from launch_scripts import lock_step_profile
        recorder = lock_step_profile.LockStepProfile()
        recorder.start()
        result = mod.run(session, args, out) if run is None else mod.run_one(session, args, out, run)
        write_profile(recorder.stop(), out)
        return result
    finally:
        if graph:
            graph.stop()
        master.stop()


def write_profile(p, out):
    """A run's wall-time profile beside its results: wall_profile.json and the tables in wall_profile.md."""
    from launch_scripts import lock_step_profile
    write_json(os.path.join(out, 'wall_profile.json'), p)
    common.write_atomically(os.path.join(out, 'wall_profile.md'), lambda f: f.write(lock_step_profile.table(p)))
    print('[experiment] wall-time profile in %s' % os.path.join(out, 'wall_profile.md'), flush=True)


def main(argv):
    args = parse(argv)
    profile = common.load_profile(args.profile)
    out = os.path.abspath(args.out or os.path.join(os.environ.get('TBNPB_RESULTS', os.path.join(
        common.repo_root(), 'results')), default_dir(args.name, args.profile) + (
            '' if args.updater == 'p' else '_' + args.updater) + (
            '' if args.controller == 'gradient' else '_controller_' + args.controller)))
    os.makedirs(out, exist_ok=True)
    mod = module(args.name)
    t0 = time.monotonic()
    if args.run:  # a child: one run, its result as JSON
        result = run_graph(mod, args, profile, out, args.run)
        with open(os.path.join(out, 'result.json'), 'w') as f:
            json.dump(result, f)
        return 0
    if getattr(mod, 'RUNS', None):
        results = {}
        for run in mod.RUNS:
            d = os.path.join(out, 'run_' + run)
            os.makedirs(d, exist_ok=True)
            cmd = [sys.executable, os.path.abspath(sys.argv[0]), args.name, '--profile', args.profile, '--seed',
                   str(args.seed), '--updater', args.updater, '--out', d, '--run', run,
                   '--lock-step' if args.lock_step else '--free-running', '--controller', args.controller] + (
                       ['--quick'] if args.quick else []) + (
                           ['--real-profile', args.real_profile] if args.real_profile else []) + (
                               ['--wall-profile'] if args.wall_profile else [])
            print('[experiment] %s: run %s' % (args.name, run), flush=True)
            if subprocess.call(cmd) != 0:
                raise RuntimeError('run %s failed (logs in %s)' % (run, d))
            with open(os.path.join(d, 'result.json')) as f:
                results[run] = json.load(f)
        ok, text, figures = outcome(mod.aggregate(results, args, out))
    elif getattr(mod, 'NEEDS_GRAPH', True):
        ok, text, figures = outcome(run_graph(mod, args, profile, out))
    else:
        ok, text, figures = outcome(mod.run(None, args, out))
    elapsed = time.monotonic() - t0
    extra = ', profile %s%s%s%s, %.0f s' % (
        args.profile, ', quick' if args.quick else '', '' if args.updater == 'p' else ', updater ' + args.updater,
        (', lock step' if args.lock_step else ', free-running') + (
            '' if args.controller == 'gradient' else ', controller ' + args.controller) + (
            ', real profile ' + args.real_profile if args.real_profile else ''), elapsed)
    # another robot's run of a shared experiment says which robot in its title (REPORT.md has both)
    title = mod.TITLE if default_dir(args.name, args.profile) == args.name else '%s (%s)' % (mod.TITLE, args.profile)
    # and the modes beyond the paper's, beside the paper's run of the same experiment
    modes = ['updater ' + args.updater] if args.updater != 'p' else []
    modes += ['controller ' + args.controller] if args.controller != 'gradient' else []
    if modes:
        title += ' [%s]' % ', '.join(modes)
    # and a run at another seed than the default, beside the default's (real_duster runs at two)
    if args.seed != 1:
        title += ' (seed %d)' % args.seed
    summary = common.summary_header(title, args.seed, extra) + text
    common.write_atomically(os.path.join(out, 'summary.md'), lambda f: f.write(summary))
    write_json(os.path.join(out, 'summary.json'), {
        'experiment': args.name, 'title': title, 'seed': args.seed, 'commit': common.commit(),
        'profile': args.profile, 'quick': args.quick, 'updater': args.updater, 'controller': args.controller,
        'lock_step': args.lock_step, 'real_profile': args.real_profile, 'duration_s': elapsed, 'targets_met': bool(ok),
        'figures': figures})
    print(summary)
    print('[experiment] %s: %s (outputs in %s)' % (args.name, 'every target met' if ok else 'a target missed', out))
    return 0 if ok else 3


def run():
    """The entry point of scripts/experiment."""
    run_tool('experiment', main, trace=True)
