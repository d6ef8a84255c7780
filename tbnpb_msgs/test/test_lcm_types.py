#!/usr/bin/python3
"""The generated Python LCM types decode what they encode and match the C++ bytes."""
import binascii
import os
import unittest

from tbnpb_lcm import muscle_command_t, muscle_state_t

HERE = os.path.dirname(os.path.abspath(__file__))


def vector(name):
    with open(os.path.join(HERE, name)) as f:
        return binascii.unhexlify(f.readline().strip())


def make_command():
    c = muscle_command_t()
    c.utime = 1234567890123
    c.n = 2
    c.names = ['biceps', 'triceps']
    c.lengths = [0.25, -1.0 / 3.0]
    return c


def make_state():
    s = muscle_state_t()
    s.utime = -5
    s.n = 3
    s.lengths = [0.1, 0.2, 0.3]
    s.tensions = [10.0, 20.5, 1e-9]
    s.n_joints = 1
    s.joint_names = ['elbow']
    s.joint_angles = [-0.75]
    return s


class LcmTypes(unittest.TestCase):

    def test_command_matches_cpp_bytes(self):
        self.assertEqual(make_command().encode(), vector('muscle_command_t.hex'))

    def test_state_matches_cpp_bytes(self):
        self.assertEqual(make_state().encode(), vector('muscle_state_t.hex'))

    def test_decode(self):
        d = muscle_state_t.decode(vector('muscle_state_t.hex'))
        self.assertEqual(list(d.tensions), [10.0, 20.5, 1e-9])
        self.assertEqual(list(d.joint_names), ['elbow'])

    def test_wrong_type_refused(self):
        with self.assertRaises(ValueError):
            muscle_state_t.decode(vector('muscle_command_t.hex'))


if __name__ == '__main__':
    unittest.main()
