"""real_duster.SOURCES (launch_scripts/real_sources): the real profile's errors one at a time."""
import os
import sys
import unittest

import yaml

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, '..', 'src'))

from launch_scripts.experiments.real_duster import SOURCES, profile_of  # noqa: E402

PROFILE = os.path.join(HERE, '..', '..', 'tbnpb_sim', 'config', 'real_profile.yaml')


class RealSources(unittest.TestCase):

    def setUp(self):
        with open(PROFILE) as f:
            self.real = yaml.safe_load(f)

    def test_the_sources_are_the_whole_profile_each_once(self):
        # a source added to the profile but not to the study (or twice) fails here
        keys = [k for _, ks, _ in SOURCES for k in ks]
        self.assertEqual(len(keys), len(set(keys)))
        self.assertEqual(set(keys) | {'backlash'}, set(self.real))

    def test_one_source_alone(self):
        p = profile_of(self.real, ('pid_gains', 'counterbalance_residual'))
        self.assertEqual(set(p), {'pid_gains', 'counterbalance_residual', 'backlash'})
        self.assertEqual(p['pid_gains'], self.real['pid_gains'])
        self.assertEqual(profile_of(self.real, ()), {'backlash': 0.0})  # the nominal simulator
        with self.assertRaises(ValueError):
            profile_of(self.real, ('no_such_source',))


if __name__ == '__main__':
    unittest.main()
