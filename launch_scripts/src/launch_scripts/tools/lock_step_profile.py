"""Where a lock-step run's wall time goes (launch_scripts.lock_step_profile), as a tool.

    rosrun launch_scripts lock_step_profile real_duster --run stage1 --quick
        runs `experiment real_duster --wall-profile ...` (every experiment option passes through)
        and prints each run's tables (also in wall_profile.md beside its results)
    rosrun launch_scripts lock_step_profile --attach [--duration 30]
        profiles a graph already running on ROS_MASTER_URI for that long
"""
import argparse
import glob
import json
import os
import subprocess
import sys
import time

from launch_scripts import lock_step_profile
from launch_scripts.experiments import common
from launch_scripts.tools import run_tool


def parse(argv):
    ap = argparse.ArgumentParser(prog='lock_step_profile', description=__doc__.split('\n\n')[0],
                                 epilog='Any other argument goes to `rosrun launch_scripts experiment`.')
    ap.add_argument('--attach', action='store_true', help='profile the graph running on ROS_MASTER_URI')
    ap.add_argument('--duration', type=float, default=30.0, help='[s, wall] with --attach (default 30)')
    ap.add_argument('--json', help='also write the profile(s) here')
    return ap.parse_known_args(argv)


def attach(duration):
    import rospy
    rospy.init_node('lock_step_profile', anonymous=True, disable_signals=True)
    recorder = lock_step_profile.LockStepProfile()
    recorder.start()
    time.sleep(duration)
    return {'attached': recorder.stop()}


def experiment(rest):
    if not rest or rest[0].startswith('-'):
        raise ValueError('name an experiment (e.g. real_duster --run stage1 --quick) or give --attach')
    out = None
    if '--out' in rest:
        out = os.path.abspath(rest[rest.index('--out') + 1])
    else:
        out = os.path.join(os.environ.get('TBNPB_RESULTS', os.path.join(common.repo_root(), 'results')),
                           'lock_step_profile', rest[0])
        rest = rest + ['--out', out]
    code = subprocess.call([os.path.join(os.path.dirname(os.path.abspath(sys.argv[0])), 'experiment')] + rest +
                           ['--wall-profile'])
    if code not in (0, 3):  # 3: a target missed, the run itself complete
        raise RuntimeError('the experiment failed (exit %d; logs in %s)' % (code, out))
    found = {}
    for path in sorted(glob.glob(os.path.join(out, 'wall_profile.json')) +
                       glob.glob(os.path.join(out, 'run_*', 'wall_profile.json'))):
        with open(path) as f:
            found[os.path.relpath(os.path.dirname(path), out) or '.'] = json.load(f)
    if not found:
        raise RuntimeError('no wall_profile.json under %s' % out)
    return found


def main(argv):
    args, rest = parse(argv)
    profiles = attach(args.duration) if args.attach else experiment(rest)
    for name, p in profiles.items():
        print('\n## %s\n\n%s' % (name, lock_step_profile.table(p)))
    if args.json:
        with open(args.json, 'w') as f:
            json.dump(profiles, f, indent=1)
    return 0


def run():
    """The entry point of scripts/lock_step_profile."""
    run_tool('lock_step_profile', main)
