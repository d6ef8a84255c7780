"""What the stack's benchmark scripts share: finding built programs, the PyTorch reference's
virtualenv, a private ROS master for round-trip measurements, and JSON output of programs."""
import contextlib
import json
import os
import socket
import subprocess
import sys
import time

VENV = os.environ.get('TBNPB_BENCH_VENV', os.path.expanduser('~/.cache/tbnpb/torch-venv'))


def libexec(pkg, name):
    """The path of a program a catkin package built; exits with a sentence when there is none."""
    try:
        dirs = subprocess.run(['catkin_find', '--libexec', pkg], stdout=subprocess.PIPE, universal_newlines=True,
                              check=True).stdout.split()
    except (OSError, subprocess.CalledProcessError):
        dirs = []
    for d in dirs:
        exe = os.path.join(d, name)
        if os.access(exe, os.X_OK):
            return exe
    sys.exit('bench: %s/%s not found (build the workspace: launch_scripts/setup)' % (pkg, name))


def ensure_venv():
    """The python of the PyTorch reference's virtualenv, created with pip's torch on first use."""
    python = os.path.join(VENV, 'bin', 'python')
    ok = os.path.exists(python) and subprocess.run([python, '-c', 'import torch'],
                                                   stderr=subprocess.DEVNULL).returncode == 0
    if ok:
        return python
    sys.stderr.write('bench: creating the PyTorch reference environment in %s (once; pip downloads torch)\n' % VENV)
    os.makedirs(os.path.dirname(VENV), exist_ok=True)
    subprocess.run(['/usr/bin/python3', '-m', 'venv', VENV], check=True)
    subprocess.run([python, '-m', 'pip', 'install', '-q', 'torch', 'numpy'], check=True)
    return python


def last_json(cmd, env=None, timeout=None):
    """Runs cmd and parses the last line it prints as JSON."""
    out = subprocess.run(cmd, stdout=subprocess.PIPE, universal_newlines=True, check=True, env=env,
                         timeout=timeout).stdout
    return json.loads(out.strip().splitlines()[-1])


@contextlib.contextmanager
def private_master(nodes=()):
    """A ROS master on a free loopback port with the given nodes (argument lists for rosrun or
    other commands) started on it; yields the environment that reaches it and stops them all."""
    sock = socket.socket()
    sock.bind(('127.0.0.1', 0))
    port = sock.getsockname()[1]
    sock.close()
    env = dict(os.environ, ROS_MASTER_URI='http://127.0.0.1:%d' % port)
    procs = [subprocess.Popen(['rosmaster', '--core', '-p', str(port)], env=env, stdout=subprocess.DEVNULL,
                              stderr=subprocess.DEVNULL)]
    try:
        time.sleep(1.0)
        for cmd in nodes:
            if callable(cmd):
                cmd(env)  # a setup step (e.g. setting parameters) before the next node
            else:
                procs.append(subprocess.Popen(cmd, env=env, stdout=subprocess.DEVNULL))
        yield env
    finally:
        for p in reversed(procs):
            p.terminate()
            p.wait(10)
