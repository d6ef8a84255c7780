#!/usr/bin/python3
"""The grasp label (tbnpb_msgs.grasp_label) on the vectors test/grasp_label_test.cpp reads too."""
import math
import os
import unittest

from tbnpb_msgs.grasp_label import grasp_label, parse_grasp_label, round_half_away

HERE = os.path.dirname(os.path.abspath(__file__))


def vectors():
    with open(os.path.join(HERE, 'grasp_labels.txt')) as f:
        return [line.split() for line in f if line.strip() and not line.startswith('#')]


class GraspLabel(unittest.TestCase):

    def test_shared_vectors(self):
        counts = {'label': 0, 'parse': 0, 'reject': 0}
        for row in vectors():
            kind = row[0]
            self.assertIn(kind, counts, 'unknown kind of vector %r' % kind)
            counts[kind] += 1
            if kind == 'label':
                self.assertEqual(len(row), 5, row)
                self.assertEqual(grasp_label(float(row[1]), float(row[2]), float(row[3])), row[4], row)
            elif kind == 'parse':
                self.assertEqual(len(row), 6, row)
                self.assertEqual(parse_grasp_label(row[1]),
                                 (float(row[2]), float(row[3]), float(row[4]), row[5] == '1'), row)
            else:
                self.assertEqual(len(row), 2, row)
                with self.assertRaisesRegex(ValueError, 'is not a grasp label'):
                    parse_grasp_label(row[1])
        # the file was found and read (an empty file must not pass)
        self.assertGreaterEqual(counts['label'], 10)
        self.assertGreaterEqual(counts['parse'], 5)
        self.assertGreaterEqual(counts['reject'], 10)

    def test_round_trip_and_bad_input(self):
        for mm in (100, 300, 500, 700):
            for phi in (-60, 0, 30, 60):
                for psi in (-30, 0, 30):
                    s = grasp_label(mm / 1000.0, phi * math.pi / 180, psi * math.pi / 180)
                    l_tool, p, q, has_psi = parse_grasp_label(s)
                    self.assertEqual(grasp_label(l_tool, p, q), s)
                    self.assertEqual(has_psi, psi != 0, s)
        self.assertEqual(parse_grasp_label('  l500_phi30\n')[0], 0.5)
        for bad in (float('nan'), float('inf')):
            with self.assertRaises(ValueError):
                grasp_label(0.5, bad)
        self.assertEqual([round_half_away(x) for x in (2.5, -2.5, 0.49999999999999994, -0.5, 3.4999)],
                         [3, -3, 0, -1, 3])


if __name__ == '__main__':
    unittest.main()
