"""What every experiment needs: its own ROS master, the node graph, recorders and outputs."""
import csv
import datetime
import math
import os
import re
import signal
import socket
import subprocess
import threading
import time

import numpy as np
import rospkg
import yaml

from launch_scripts import duster_motion
from launch_scripts.files import write_atomically


def repo_root():
    return os.path.abspath(os.path.join(os.path.dirname(__file__), '..', '..', '..', '..'))


def _head():
    try:
        return subprocess.check_output(['git', '-C', repo_root(), 'rev-parse', '--short', 'HEAD'],
                                       stderr=subprocess.DEVNULL, text=True).strip()
    except (OSError, subprocess.CalledProcessError):
        return 'unknown'


_COMMIT = _head()  # when the experiment started, not when its summary is written


def commit():
    return _COMMIT


def load_profile(name):
    path = os.path.join(rospkg.RosPack().get_path('launch_scripts'), 'config', 'profiles', name + '.yaml')
    if not os.path.exists(path):
        raise ValueError("no robot profile '%s' (expected %s)" % (name, path))
    with open(path) as f:
        profile = yaml.safe_load(f)
    with open(os.path.join(os.path.dirname(os.path.dirname(path)), profile['task'])) as f:
        profile['task'] = duster_motion.task_parameters(yaml.safe_load(f))
    return profile


def model_path(profile, which):
    models = os.environ.get('TBNPB_MODELS', os.path.join(repo_root(), 'models'))
    path = os.path.join(models, profile['models'][which])
    if not os.path.exists(path):
        raise ValueError('no model %s: run launch_scripts/train_models first' % path)
    return path


def inspect_model(model):
    """The text `rosrun tbnpb_learning inspect MODEL` prints (the PB table, the normalisation, ...)."""
    return subprocess.check_output(['rosrun', 'tbnpb_learning', 'inspect', model], text=True)


_TRAIN_ERROR = re.compile(r'mean training error ([0-9.]+) mm')


def train_model(args):
    """Runs `rosrun tbnpb_learning train --quiet ARGS`; the mean training error [mm] it reports.
    RuntimeError with its output when it fails."""
    out = subprocess.run(['rosrun', 'tbnpb_learning', 'train', '--quiet'] + list(args), stdout=subprocess.PIPE,
                         stderr=subprocess.STDOUT, text=True)
    m = _TRAIN_ERROR.search(out.stdout)
    if out.returncode != 0 or not m:
        raise RuntimeError('train %s failed:\n%s' % (' '.join(args), out.stdout[-2000:]))
    return float(m.group(1))


def training_postures(model):
    """(mean, std) of the joint commands a model was trained on, per joint, from its normalisation."""
    stats = {}
    for line in inspect_model(model).splitlines():
        parts = line.split()
        if len(parts) > 2 and parts[0] == 'input' and parts[1] in ('mean', 'std'):
            stats[parts[1]] = [float(v) for v in parts[2:]]
    if set(stats) != {'mean', 'std'}:
        raise RuntimeError('no input normalisation in the output of inspect %s' % model)
    return stats['mean'], stats['std']


def free_port():
    with socket.socket() as s:
        s.bind(('127.0.0.1', 0))
        return s.getsockname()[1]


class Master:
    """A roscore of the experiment's own on a free port (ROS_MASTER_URI set for this process)."""

    def __init__(self, log_dir):
        self.port = free_port()
        os.environ['ROS_MASTER_URI'] = 'http://127.0.0.1:%d' % self.port
        self.log = open(os.path.join(log_dir, 'roscore.log'), 'w')
        self.proc = subprocess.Popen(['roscore', '-p', str(self.port)], stdout=self.log, stderr=subprocess.STDOUT,
                                     start_new_session=True)
        deadline = time.monotonic() + 30
        while time.monotonic() < deadline:
            try:
                with socket.create_connection(('127.0.0.1', self.port), timeout=1):
                    break
            except OSError:
                time.sleep(0.2)
        else:
            raise RuntimeError('roscore did not start on port %d' % self.port)
        time.sleep(1.0)

    def stop(self):
        stop_process(self.proc)
        self.log.close()


def stop_process(proc, timeout=15):
    if proc.poll() is None:
        os.killpg(proc.pid, signal.SIGINT)
        try:
            proc.wait(timeout)
        except subprocess.TimeoutExpired:
            os.killpg(proc.pid, signal.SIGKILL)
            proc.wait()


class Graph:
    """One roslaunch of the robot's graph (against the running master); stopped with stop()."""

    def __init__(self, robot, log_path, **args):
        pkg, launch = robot['graph']
        cmd = ['roslaunch', '--wait', pkg, launch] + ['%s:=%s' % (k, v) for k, v in args.items()]
        self.log = open(log_path, 'w')
        self.proc = subprocess.Popen(cmd, stdout=self.log, stderr=subprocess.STDOUT, start_new_session=True)

    def alive(self):
        return self.proc.poll() is None

    def stop(self):
        stop_process(self.proc)
        self.log.close()


class Series:
    """A thread-safe list of (t, values...) rows with a CSV writer."""

    def __init__(self, columns):
        self.columns = columns
        self.rows = []
        self.lock = threading.Lock()

    def add(self, *row):
        with self.lock:
            self.rows.append(row)

    def snapshot(self):
        with self.lock:
            return list(self.rows)

    def write_csv(self, path):
        rows = self.snapshot()

        def write(f):
            w = csv.writer(f)
            w.writerow(self.columns)
            w.writerows([('%.6g' % v) if isinstance(v, float) else v for v in r] for r in rows)
        write_atomically(path, write)


def write_control_errors(path, rows):
    """Control-error rows [(t, error_m, phase, samples)] of one run as CSV, or of {run: rows} with a run column."""
    named = isinstance(rows, dict)

    def write(f):
        f.write(('run,' if named else '') + 'index,t,error_m,phase,samples\n')
        for name, rr in (rows.items() if named else [(None, rows)]):
            for i, r in enumerate(rr):
                f.write(('%s,' % name if named else '') + '%d,%.3f,%.5f,%s,%d\n' % (i, r[0], r[1], r[2], r[3]))
    write_atomically(path, write)


def updater_args(args):
    """The learning node's updater of a run (--updater): the paper's momentum SGD on p, or
    Gauss-Newton on p with grasp-change detection."""
    return dict(mode=args.updater, change_detection='true' if args.updater == 'gauss_newton' else 'false')


def summary_header(title, seed, extra=''):
    return ('# %s\n\nseed %s, commit %s, %s UTC%s\n\n' %
            (title, seed, commit(), datetime.datetime.utcnow().strftime('%Y-%m-%d %H:%M'), extra))


def metres(mm):
    """A figure in mm as metres, for summary.json (its keys say _m)."""
    return mm / 1000.0


def verdict(ok):
    return 'met' if ok else '**missed**'


def seen_mm(mm):
    """A figure on the perceived tip [mm] for a summary table: 'not seen' where the tip never was (NaN)."""
    return '%.1f mm' % mm if math.isfinite(mm) else 'not seen'


def perception_offset(reaches):
    """What the perceived tip's offset from the true one explains of the true control error, over
    the reaches where the tip was seen after the arrival: {n, offset_mm (|mean(seen - true)|), true_mm
    (mean |true - target|), without_offset_mm (mean |true + mean offset - target|: the true error
    with that offset taken out), explained (1 - without / true), scatter_mm (mean |seen - true -
    mean offset|: what perception puts between the two beyond the offset, the floor under which a
    perceived control error says nothing)}; None when the tip was never seen."""
    # Session.reaches: t, target (3), the model's tip (3), the true tip (3), the seen tip (3), ...
    rows = np.array([[float(v) for v in r[1:13]] for r in reaches], dtype=float) if reaches else np.zeros((0, 12))
    rows = rows[np.isfinite(rows).all(axis=1)] if len(rows) else rows
    if not len(rows):
        return None
    target, true, seen = rows[:, 0:3], rows[:, 6:9], rows[:, 9:12]
    d = (seen - true).mean(axis=0)
    true_mm = 1000 * float(np.linalg.norm(true - target, axis=1).mean())
    without = 1000 * float(np.linalg.norm(true + d - target, axis=1).mean())
    scatter = 1000 * float(np.linalg.norm(seen - true - d, axis=1).mean())
    return dict(n=len(rows), offset_mm=1000 * float(np.linalg.norm(d)), offset_m=[float(v) for v in d],
                true_mm=true_mm, without_offset_mm=without, explained=1 - without / true_mm if true_mm > 0 else 0.0,
                scatter_mm=scatter)
