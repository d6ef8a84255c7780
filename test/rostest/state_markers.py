"""What the rviz tests read of state_display: its MarkerArray on /tbnpb/state_markers, and a wait
for the first one after now that satisfies a condition."""
import threading
import time

import rospy
from visualization_msgs.msg import MarkerArray


def find(arr, ns, mid):
    """The marker (ns, id) of a MarkerArray, or None."""
    for m in arr.markers:
        if m.ns == ns and m.id == mid:
            return m
    return None


def text_of(arr):
    """The status text of a MarkerArray ('' when it has none)."""
    m = find(arr, 'pb_status', 0)
    return m.text if m else ''


class StateMarkers:
    """Subscribes /tbnpb/state_markers (call after rospy.init_node)."""

    def __init__(self, topic='/tbnpb/state_markers'):
        self.topic = topic
        self.latest, self.count = None, 0
        self.lock = threading.Lock()
        rospy.Subscriber(topic, MarkerArray, self._on_markers, queue_size=5)

    def _on_markers(self, msg):
        with self.lock:
            self.latest = msg
            self.count += 1

    def wait(self, what, cond, timeout):
        """The first MarkerArray received after now with cond(arr) true; raises AssertionError
        naming `what` (and the last status text) after `timeout` s."""
        with self.lock:
            start = self.count
        deadline = time.time() + timeout
        last = None
        while time.time() < deadline:
            with self.lock:
                arr, n = self.latest, self.count
            if arr is not None and n > start:
                last = arr
                if cond(arr):
                    return arr
            time.sleep(0.05)
        raise AssertionError('no %s with %s within %.0f s (last text: %r)' % (
            self.topic, what, timeout, text_of(last) if last else None))
