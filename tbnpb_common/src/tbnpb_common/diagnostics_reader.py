"""Reading the nodes' /diagnostics in a rostest: the reports of each status as they arrive, the
values a status carries, and a wait for a counter to rise after an action (the first report that
shows the rise must have the expected level).

    diag = DiagnosticsReader(wait=10.0)           # after rospy.init_node
    s = diag.expect(self, 'pr2_sim: simulation', lambda s: s.level == OK, 'level OK')
    diag.value(s, 'paused')
    diag.expect_counted(self, 'pr2_sim: arm commands', 'arm commands refused: sizes', send_bad_command)

Every wait is bounded by `wait` [s, wall]; times are time.monotonic().
"""
import threading
import time

import rospy
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus

OK, WARN, ERROR = DiagnosticStatus.OK, DiagnosticStatus.WARN, DiagnosticStatus.ERROR


class DiagnosticsReader:
    """Subscribes /diagnostics (call after rospy.init_node) and keeps every report by status name."""

    def __init__(self, wait, topic='/diagnostics'):
        self.wait = wait  # [s] wall, per wait
        self.lock = threading.Lock()
        self.reports = {}  # status name -> [(arrival, DiagnosticStatus)]
        self.sub = rospy.Subscriber(topic, DiagnosticArray, self.on_diagnostics, queue_size=100)

    def on_diagnostics(self, msg):
        with self.lock:
            for s in msg.status:
                self.reports.setdefault(s.name, []).append((time.monotonic(), s))

    def latest(self, name, after=0.0):
        """The last report of `name` that arrived after `after`, or None."""
        with self.lock:
            for arrival, s in reversed(self.reports.get(name, [])):
                if arrival > after:
                    return s
        return None

    def first(self, name, predicate, after=0.0):
        """The first report of `name` arriving after `after` with predicate(s) true, or None
        after the wait."""
        deadline = time.monotonic() + self.wait
        seen = 0
        while time.monotonic() < deadline and not rospy.is_shutdown():
            with self.lock:
                fresh = [s for arrival, s in self.reports.get(name, []) if arrival > after][seen:]
            for s in fresh:
                seen += 1
                if predicate(s):
                    return s
            time.sleep(0.02)
        return None

    def expect(self, test, name, predicate, what, after=0.0):
        """first(), failing `test` (a unittest.TestCase) after the wait with `what` was wanted and
        the last report seen."""
        s = self.first(name, predicate, after)
        if s is None:
            test.fail('no report of %r with %s within %.0f s; the last: %s' %
                      (name, what, self.wait, self.latest(name)))
        return s

    @staticmethod
    def value(status, key):
        for kv in status.values:
            if kv.key == key:
                return kv.value
        raise AssertionError('no %r in %r: %s' % (key, status.name, [kv.key for kv in status.values]))

    def count(self, name, key):
        """The counter `key` in the latest report of `name` (waiting for the first one)."""
        s = self.latest(name) or self.first(name, lambda s: True)
        if s is None:
            raise AssertionError('no report of %r within %.0f s' % (name, self.wait))
        return int(self.value(s, key))

    def expect_counted(self, test, name, key, action, levels=(WARN, ERROR), by=1):
        """Runs action(); `key` of `name` must rise by exactly `by`, and the first report showing
        the rise must have one of `levels`. Returns that report."""
        before = self.count(name, key)
        start = time.monotonic()
        action()
        s = self.expect(test, name, lambda s: int(self.value(s, key)) >= before + by,
                        '%r risen from %d by %d' % (key, before, by), after=start)
        test.assertEqual(int(self.value(s, key)), before + by, '%s: %r rose by more than %d' % (name, key, by))
        test.assertIn(s.level, levels, '%s: level %d (%s) with %r risen' % (name, s.level, s.message, key))
        return s
