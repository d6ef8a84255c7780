"""A client for tbnpb's actions (ReachToolTip) that never loses a result.

actionlib's SimpleActionClient, as packaged on Debian 12, drops the transitions of a goal that
arrive before its send_goal returns ("Got a transition callback on a goal handle that we're not
tracking"). A goal the server finishes at once (a plan without execution, a bad goal aborted on
arrival) can then leave wait_for_result waiting for a result the client already received.
GoalClient is built on actionlib.ActionClient and reads each goal handle's own state, so no
transition is lost:

    client = GoalClient('/tbnpb/controller/reach', ReachToolTipAction)
    client.wait_for_server(10.0)
    goal = client.call(ReachToolTipGoal(...), timeout=30.0)   # sent and waited for
    goal.status, goal.result, goal.text                       # GoalStatus, result, status text

    goal = client.send(ReachToolTipGoal(...), feedback_cb=print)  # or step by step
    goal.cancel(); goal.wait(5.0)
"""
import threading
import time

import actionlib
import rospy


class Goal:
    """One goal sent by a GoalClient. Times are wall seconds."""

    def __init__(self, handle, changed):
        self._handle, self._changed = handle, changed
        self.timed_out = False  # set by GoalClient.call when it gave up waiting

    @property
    def done(self):
        return self._handle.get_comm_state() == actionlib.CommState.DONE

    def wait(self, timeout):
        """True once the goal is done (its result received), False after `timeout` s or at shutdown."""
        deadline = time.monotonic() + timeout
        with self._changed:
            while not self.done and not rospy.is_shutdown():
                left = deadline - time.monotonic()
                if left <= 0:
                    return False
                self._changed.wait(min(left, 0.1))
        return self.done

    def cancel(self):
        self._handle.cancel()

    @property
    def status(self):
        """The goal's GoalStatus as the server last reported it (PENDING before it answers)."""
        return self._handle.get_goal_status()

    @property
    def result(self):
        """The action's result message, or None before the goal is done."""
        return self._handle.get_result() if self.done else None

    @property
    def text(self):
        return self._handle.get_goal_status_text()


class GoalClient:
    """Goals of one action, each with its own handle (several may be active at once)."""

    def __init__(self, name, action_type):
        self.name = name
        self._client = actionlib.ActionClient(name, action_type)
        self._changed = threading.Condition()

    def wait_for_server(self, timeout=60.0):
        return self._client.wait_for_server(rospy.Duration(timeout))

    def _notify(self, *_):
        with self._changed:
            self._changed.notify_all()

    def send(self, goal, feedback_cb=None):
        """Send `goal`; feedback_cb(feedback message) is called for each feedback. Returns a Goal."""
        on_feedback = (lambda _gh, fb: feedback_cb(fb)) if feedback_cb else None
        return Goal(self._client.send_goal(goal, transition_cb=self._notify, feedback_cb=on_feedback),
                    self._changed)

    def call(self, goal, timeout, feedback_cb=None):
        """Send `goal` and wait up to `timeout` s for its result. A goal still running then is
        cancelled; its status is whatever the server last said (see `timed_out`)."""
        g = self.send(goal, feedback_cb)
        g.timed_out = not g.wait(timeout)
        if g.timed_out:
            g.cancel()
        return g
