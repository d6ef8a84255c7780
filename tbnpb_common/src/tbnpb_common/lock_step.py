"""The experiment's side of the lock-step simulation (tbnpb_sim/lock_step.h, tbnpb_msgs/LockStepAck).

In lock step the simulator publishes, at each step, the joint states, the frame and the ground
truth in turn and stands until the graph has processed each. LockStepClock makes the experiment
one of the graph's nodes, with the ground truth (50 Hz) as its clock: simulated time stands at
each ground-truth stamp until the experiment has looked at it, so that what it decides (a goal
sent, a rest found, a push) happens at the same simulated time however fast the machine is.

  clock = LockStepClock(publish)      # publish(input, stamp [s], passed_on, processing [s, wall])
  clock.on_clock(stamp)               # from the ground-truth subscriber, once it recorded it
  clock.on_input('tip', stamp)        # the other inputs: processed when received
  t = clock.now()                     # held: the stamp simulated time stands at
  t = clock.step()                    # done with it: the next one
  with clock.free(passed_on=[...]):   # around a call that needs simulated time to run on
      ...                             # (every stamp is acknowledged as it comes)
  clock.ack('...', stamp)             # what was passed on to the experiment (an action's result)

It starts free (the graph starting up) until hold() or now(). Wall-clock bounds keep a dead
simulator from freezing the experiment. A held stamp's acknowledgement carries the wall time from
its arrival to its release (LockStepAck.processing: the experiment's share of a step in a profile).
"""
import collections
import threading
import time


class LockStepTimeout(RuntimeError):
    pass


class LockStepClock:
    # the inputs the experiment takes (announced at start, so that the simulator waits for it
    # from the first one): its clock, the perceived tip, the learning node's grasping state and
    # estimate, and the end of a push it asked for
    INPUTS = ('ground_truth', 'tip', 'grasping_state', 'estimated_tip', 'disturbance')

    def __init__(self, publish, timeout=30.0):
        self._publish = publish
        self.timeout = timeout  # [s] of wall time to wait for the simulator's next stamp
        self._cv = threading.Condition()
        self._pending = collections.deque()  # (stamp, arrival [s, monotonic]) received while held, not yet taken
        self._current = None  # (stamp, arrival) held: taken by now(), not yet acknowledged
        self._held = False
        self._hold_from = None

    def announce(self, inputs=INPUTS):
        """Acknowledges stamp 0 of each input: the simulator waits for the experiment from now on."""
        for name in inputs:
            self._publish(name, 0.0, (), 0.0)

    def on_clock(self, stamp):
        with self._cv:
            if self._held or (self._hold_from is not None and stamp >= self._hold_from):
                self._held = True
                self._pending.append((stamp, time.monotonic()))
                self._cv.notify_all()
                return
        self._publish('ground_truth', stamp, (), 0.0)

    def on_input(self, name, stamp):
        self._publish(name, stamp, (), 0.0)

    def hold(self, from_stamp=None):
        """From the first stamp at or after `from_stamp` (any, when None) on, simulated time waits for
        the experiment."""
        with self._cv:
            if from_stamp is None:
                self._held = True
            else:
                self._hold_from = from_stamp

    @property
    def held(self):
        return self._held

    def now(self):
        """The stamp simulated time stands at (waits for it when none is held yet)."""
        with self._cv:
            self._held = True
            if self._current is None:
                if not self._cv.wait_for(lambda: self._pending, self.timeout):
                    raise LockStepTimeout('no ground truth from the simulator in %.0f s of wall time' % self.timeout)
                self._current = self._pending.popleft()
            return self._current[0]

    def step(self, passed_on=()):
        """Done with the stamp held (what was passed on with it, e.g. a goal sent): the next one."""
        self.release(passed_on)
        return self.now()

    def release(self, passed_on=()):
        """Acknowledges the stamp held, if any; the experiment takes the next one with now()."""
        with self._cv:
            t, self._current = self._current, None
        if t is not None:
            self._publish('ground_truth', t[0], tuple(passed_on), time.monotonic() - t[1])

    def free(self, passed_on=()):
        """A context: the stamp held is acknowledged (with what was passed on), and so is every
        stamp that comes until the context ends; then simulated time waits for the experiment again."""
        return _Free(self, passed_on)

    def ack(self, name, stamp, passed_on=()):
        self._publish(name, stamp, tuple(passed_on), 0.0)

    def _set_free(self, passed_on):
        with self._cv:
            self._held = False
            self._hold_from = None
            t, self._current = self._current, None
            stamps = list(self._pending)
            self._pending.clear()
        now = time.monotonic()
        if t is not None:
            self._publish('ground_truth', t[0], tuple(passed_on), now - t[1])
        for s, arrival in stamps:
            self._publish('ground_truth', s, (), now - arrival)

    def _set_held(self):
        with self._cv:
            self._held = True


class _Free:
    def __init__(self, clock, passed_on):
        self.clock, self.passed_on = clock, passed_on

    def __enter__(self):
        self.clock._set_free(self.passed_on)
        return self.clock

    def __exit__(self, *exc):
        self.clock._set_held()
        return False
