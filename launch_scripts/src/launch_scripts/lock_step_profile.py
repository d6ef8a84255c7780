"""Where a lock-step run's wall time goes: the simulator's loop and each node's processing.

Two sources, both on the graph's own master and neither read by any node:

- the simulator's "simulation" status on /diagnostics: its loop's wall time by part (physics, the
  publishing of each part, the render, each lock-step wait, pacing), summed since it started
  ("profile <part> [s]", "profile <part> count", "profile simulated [s]"; tbnpb_sim's SimNode);
- /lock_step/ack: every node's acknowledgement with the wall time its input took
  (LockStepAck.processing: a callback, a goal's execute, the experiment's look at a stamp).

    profile = LockStepProfile()     # after rospy.init_node
    profile.start()                 # from the simulator's next report on
    ...                             # the run
    result = profile.stop()         # the simulator's last report; a dict (JSON)
    print(table(result))

The simulator's parts are differences between its first and its last report of the stretch, so
the figures cover whole report periods (~diagnostic_period, 1 s) and a run should be long
against that. A wait's wall time is the graph's: the processing of the nodes that take the input,
the transport to them and back, and the acknowledgements' queues.
"""
import collections
import math
import statistics
import threading
import time

import rospy
from diagnostic_msgs.msg import DiagnosticArray

PREFIX = 'profile '


def _values(status):
    return {kv.key: kv.value for kv in status.values}


def _parts(values):
    """{part: (seconds, count)} and the simulated seconds of one report's profile values."""
    parts = {}
    for key, value in values.items():
        if key.startswith(PREFIX) and key.endswith(' [s]') and key != PREFIX + 'simulated [s]':
            name = key[len(PREFIX):-len(' [s]')]
            parts[name] = (float(value), int(float(values.get(PREFIX + name + ' count', '0'))))
    return parts, float(values.get(PREFIX + 'simulated [s]', 'nan'))


class LockStepProfile:
    """Records the simulator's profile reports and every acknowledgement between start() and stop()."""

    def __init__(self, wait=10.0):
        self.wait = wait  # [s, wall] for the simulator's first and last reports
        self._lock = threading.Lock()
        self._cv = threading.Condition(self._lock)
        self._recording = False
        self._reports = []  # (arrival [s, monotonic], status name, values) of the stretch
        self._acks = collections.defaultdict(list)  # (node, input) -> [processing [s]]
        from tbnpb_msgs.msg import LockStepAck
        self._subs = [rospy.Subscriber('/diagnostics', DiagnosticArray, self._on_diagnostics, queue_size=50),
                      rospy.Subscriber('/lock_step/ack', LockStepAck, self._on_ack, queue_size=1000,
                                       tcp_nodelay=True)]

    def _on_diagnostics(self, msg):
        now = time.monotonic()
        with self._cv:
            if not self._recording:
                return
            for s in msg.status:
                values = _values(s)
                if PREFIX + 'simulated [s]' in values:
                    self._reports.append((now, s.name, values))
                    self._cv.notify_all()

    def _on_ack(self, msg):
        with self._lock:
            if self._recording and not msg.stamp.is_zero():
                self._acks[(msg.node, msg.input)].append(msg.processing)

    def _wait_report(self, after):
        """Waits for a simulator report arriving after `after` [s, monotonic]; False after the wait."""
        deadline = time.monotonic() + self.wait
        with self._cv:
            while not any(t > after for t, _, _ in self._reports):
                left = deadline - time.monotonic()
                if left <= 0 or rospy.is_shutdown():
                    return False
                self._cv.wait(left)
        return True

    def start(self):
        """Records from now on; the simulator's figures from its next report."""
        with self._lock:
            self._reports, self._acks = [], collections.defaultdict(list)
            self._recording = True
            started = time.monotonic()
        if not self._wait_report(started):
            raise RuntimeError('no simulator profile on /diagnostics within %.0f s (a SimNode reports one)' %
                               self.wait)

    def stop(self):
        """Stops at the simulator's next report; the profile of the stretch as a dict."""
        self._wait_report(time.monotonic())
        with self._lock:
            self._recording = False
            reports, acks = list(self._reports), dict(self._acks)
        return summarize(reports, acks)


def summarize(reports, acks):
    """The profile of a stretch: `reports` [(arrival, status name, values)] of the simulator (the
    first and the last of one status are compared), `acks` {(node, input): [processing [s]]}."""
    if not reports:
        raise ValueError('no simulator report in the stretch')
    name = reports[0][1]
    mine = [r for r in reports if r[1] == name]
    (w0, _, v0), (w1, _, v1) = mine[0], mine[-1]
    p0, s0 = _parts(v0)
    p1, s1 = _parts(v1)
    wall = w1 - w0
    simulated = s1 - s0
    out = {'simulator': name, 'wall_s': wall, 'simulated_s': simulated,
           'real_time_factor': simulated / wall if wall > 0 else float('nan'), 'loop': {}, 'nodes': {}}
    accounted = 0.0
    for part, (sec, count) in p1.items():
        d, n = sec - p0.get(part, (0.0, 0))[0], count - p0.get(part, (0.0, 0))[1]
        accounted += d
        out['loop'][part] = {'wall_s': d, 'count': n, 'mean_ms': 1e3 * d / n if n else 0.0,
                             'share': d / wall if wall > 0 else float('nan'),
                             'per_simulated_s': d / simulated if simulated > 0 else float('nan')}
    # the loop's wall time no part covers: locks, bookkeeping, the diagnostics' own share
    rest = wall - accounted
    out['loop']['(other)'] = {'wall_s': rest, 'count': 0, 'mean_ms': 0.0,
                              'share': rest / wall if wall > 0 else float('nan'),
                              'per_simulated_s': rest / simulated if simulated > 0 else float('nan')}
    for (node, input_name), times in sorted(acks.items()):
        measured = [t for t in times if t > 0]
        entry = {'count': len(times), 'measured': len(measured), 'total_s': sum(measured),
                 'per_simulated_s': sum(measured) / simulated if simulated > 0 else float('nan'),
                 'median_ms': 1e3 * statistics.median(measured) if measured else 0.0,
                 'p90_ms': 1e3 * sorted(measured)[int(0.9 * (len(measured) - 1))] if measured else 0.0}
        out['nodes'].setdefault(node, {})[input_name] = entry
    return out


def _f(x, digits=3):
    return '-' if x is None or (isinstance(x, float) and math.isnan(x)) else '%.*f' % (digits, x)


def table(p):
    """The profile as Markdown: the loop's parts, then each node's inputs, largest first."""
    lines = ['%s: %.1f s of wall time, %.1f s simulated, %.2fx real time' % (
        p['simulator'], p['wall_s'], p['simulated_s'], p['real_time_factor']), '',
        '| simulator loop | wall [s] | share | wall per simulated s | count | mean [ms] |', '|---|---|---|---|---|---|']
    for part, e in sorted(p['loop'].items(), key=lambda kv: -kv[1]['wall_s']):
        lines.append('| %s | %s | %s | %s | %d | %s |' % (part, _f(e['wall_s'], 2), _f(100 * e['share'], 1) + ' %',
                                                          _f(e['per_simulated_s']), e['count'], _f(e['mean_ms'])))
    lines += ['', '| node | input | acknowledged | processing [s] | per simulated s | median [ms] | p90 [ms] |',
              '|---|---|---|---|---|---|---|']
    rows = [(node, i, e) for node, inputs in p['nodes'].items() for i, e in inputs.items()]
    for node, i, e in sorted(rows, key=lambda r: -r[2]['total_s']):
        lines.append('| %s | %s | %d | %s | %s | %s | %s |' % (node, i, e['count'], _f(e['total_s'], 2),
                                                               _f(e['per_simulated_s']), _f(e['median_ms']),
                                                               _f(e['p90_ms'])))
    return '\n'.join(lines) + '\n'
