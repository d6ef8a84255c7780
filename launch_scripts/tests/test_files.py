"""launch_scripts.files: summary.json is written whole or not at all, as strict JSON."""
import json
import math
import os
import sys
import tempfile
import unittest

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), '..', 'src'))

from launch_scripts.files import write_json  # noqa: E402


class WriteJson(unittest.TestCase):

    def setUp(self):
        self.dir = tempfile.mkdtemp(prefix='test_files-')
        self.path = os.path.join(self.dir, 'summary.json')

    def tearDown(self):
        for name in os.listdir(self.dir):
            os.unlink(os.path.join(self.dir, name))
        os.rmdir(self.dir)

    def test_round_trip_with_non_finite_as_null(self):
        data = {'control_at_rest_mean_m': 0.0123, 'phases': {'first_10_s': float('nan'), 'last_10_s': 0.02},
                'series': [1.0, float('inf'), -float('inf')], 'label': 'l500_phi30', 'met': True, 'n': 7}
        write_json(self.path, data)
        with open(self.path) as f:
            text = f.read()
        self.assertNotIn('NaN', text)
        self.assertNotIn('Infinity', text)
        back = json.loads(text)
        self.assertEqual(back['control_at_rest_mean_m'], 0.0123)
        self.assertEqual(back['phases'], {'first_10_s': None, 'last_10_s': 0.02})
        self.assertEqual(back['series'], [1.0, None, None])
        self.assertEqual((back['label'], back['met'], back['n']), ('l500_phi30', True, 7))
        self.assertTrue(math.isnan(data['phases']['first_10_s']), 'the caller\'s data was changed')

    def test_a_failed_write_keeps_the_old_file(self):
        write_json(self.path, {'v': 1})
        with self.assertRaises(TypeError):
            write_json(self.path, {'v': object()})  # not serialisable: nothing is written
        with open(self.path) as f:
            self.assertEqual(json.load(f), {'v': 1})
        self.assertEqual(os.listdir(self.dir), ['summary.json'], 'a temporary file was left behind')


if __name__ == '__main__':
    unittest.main()
