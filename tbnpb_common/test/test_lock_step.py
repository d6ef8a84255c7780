"""tbnpb_common.lock_step: the experiment's side of the lock step, without ROS."""
import os
import sys
import threading
import time
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, '..', 'src'))

from tbnpb_common.lock_step import LockStepClock, LockStepTimeout  # noqa: E402


class LockStepClockTest(unittest.TestCase):

    def setUp(self):
        self.acks = []
        self.processing = []  # each acknowledgement's processing time [s, wall]

        def publish(name, stamp, passed_on, processing):
            self.acks.append((name, stamp, passed_on))
            self.processing.append(processing)
        # a timeout far above the tests' own delays: only the silent simulator's case waits it out
        self.clock = LockStepClock(publish, timeout=30.0)

    def test_free_until_held_from_a_stamp(self):
        self.clock.announce(('ground_truth', 'tip'))
        self.assertEqual(self.acks, [('ground_truth', 0.0, ()), ('tip', 0.0, ())])
        del self.acks[:]
        self.clock.hold(from_stamp=1.04)
        for t in (1.00, 1.02, 1.04):
            self.clock.on_clock(t)
        # before the hold: acknowledged as they came; the first at or after it is held
        self.assertEqual(self.acks, [('ground_truth', 1.00, ()), ('ground_truth', 1.02, ())])
        self.assertEqual(self.clock.now(), 1.04)
        self.assertEqual(self.clock.now(), 1.04)  # the same until done with it
        self.clock.on_input('tip', 1.04)  # the other inputs: on receipt
        self.assertEqual(self.acks[-1], ('tip', 1.04, ()))

    def test_step_acknowledges_with_what_was_passed_on(self):
        self.clock.hold()
        self.clock.on_clock(2.0)
        self.assertEqual(self.clock.now(), 2.0)
        threading.Timer(0.05, self.clock.on_clock, (2.02,)).start()  # the simulator goes on once acknowledged
        self.assertEqual(self.clock.step(passed_on=['goal']), 2.02)
        self.assertEqual(self.acks, [('ground_truth', 2.0, ('goal',))])

    def test_free_around_a_blocking_call(self):
        self.clock.hold()
        self.clock.on_clock(3.0)
        self.clock.now()
        with self.clock.free(passed_on=['/tbnpb/controller/reach/goal']):
            self.assertFalse(self.clock.held)
            self.clock.on_clock(3.02)  # the arm moves: every stamp acknowledged as it comes
            self.clock.on_clock(3.04)
        self.assertTrue(self.clock.held)
        self.clock.ack('/tbnpb/controller/reach/result', 3.05)
        self.clock.on_clock(3.06)  # held again
        self.assertEqual(self.acks, [('ground_truth', 3.0, ('/tbnpb/controller/reach/goal',)),
                                     ('ground_truth', 3.02, ()), ('ground_truth', 3.04, ()),
                                     ('/tbnpb/controller/reach/result', 3.05, ())])
        self.assertEqual(self.clock.now(), 3.06)

    def test_a_held_stamp_carries_its_processing_time(self):
        # from the stamp's arrival to its release: the experiment's share of the step
        self.clock.on_input('tip', 0.5)
        self.assertEqual(self.processing, [0.0])  # taken on receipt: nothing measured
        self.clock.hold()
        self.clock.on_clock(5.0)
        self.assertEqual(self.clock.now(), 5.0)
        time.sleep(0.05)
        self.clock.release()
        self.assertEqual(self.acks[-1], ('ground_truth', 5.0, ()))
        self.assertGreaterEqual(self.processing[-1], 0.05)
        self.assertLess(self.processing[-1], 5.0, 'the time of this stamp, not since the clock began')

    def test_a_silent_simulator_is_an_error_not_a_freeze(self):
        self.clock.timeout = 0.5
        self.clock.hold()
        with self.assertRaises(LockStepTimeout):
            self.clock.now()


if __name__ == '__main__':
    unittest.main()
