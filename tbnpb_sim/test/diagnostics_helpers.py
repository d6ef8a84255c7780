"""Reading a node's /diagnostics in a rostest: the reports of each status as they arrive, the
counter a status carries, and a wait for it to rise after an action (the first report that
shows the rise must have the expected level)."""
import threading
import time

import rospy
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus

OK, WARN, ERROR = DiagnosticStatus.OK, DiagnosticStatus.WARN, DiagnosticStatus.ERROR


class DiagnosticsReader:

    def __init__(self, wait):
        self.wait = wait  # [s] wall, per wait
        self.lock = threading.Lock()
        self.reports = {}  # status name -> [(arrival, DiagnosticStatus)]
        self.sub = rospy.Subscriber('/diagnostics', DiagnosticArray, self.on_diagnostics, queue_size=100)

    def on_diagnostics(self, msg):
        with self.lock:
            for s in msg.status:
                self.reports.setdefault(s.name, []).append((time.monotonic(), s))

    def latest(self, name):
        with self.lock:
            r = self.reports.get(name)
            return r[-1][1] if r else None

    def first(self, name, predicate, after=0.0):
        """The first report of `name` arriving after `after` (time.monotonic()) with predicate(s)
        true, or None after the wait."""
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

    @staticmethod
    def value(status, key):
        for kv in status.values:
            if kv.key == key:
                return kv.value
        raise AssertionError('no %r in %r: %s' % (key, status.name, [kv.key for kv in status.values]))

    def count(self, name, key):
        s = self.latest(name) or self.first(name, lambda s: True)
        if s is None:
            raise AssertionError('no report of %r within %.0f s' % (name, self.wait))
        return int(self.value(s, key))

    def expect_counted(self, test, name, key, action, levels=(WARN, ERROR)):
        """Runs action(); `key` of `name` must rise by exactly one, and the first report showing
        it must have one of `levels`. Returns that report."""
        before = self.count(name, key)
        start = time.monotonic()
        action()
        s = self.first(name, lambda s: int(self.value(s, key)) > before, after=start)
        test.assertIsNotNone(s, 'no report of %r with %r risen from %d within %.0f s; the last: %s' %
                             (name, key, before, self.wait, self.latest(name)))
        test.assertEqual(int(self.value(s, key)), before + 1, '%s: %r rose by more than one' % (name, key))
        test.assertIn(s.level, levels, '%s: level %d (%s) with %r risen' % (name, s.level, s.message, key))
        return s
