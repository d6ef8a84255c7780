"""launch_scripts.lock_step_profile: a stretch's profile from the simulator's reports and the acknowledgements."""
import os
import sys
import unittest

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), '..', 'src'))

from launch_scripts.lock_step_profile import summarize, table  # noqa: E402


def report(arrival, simulated, parts):
    """One simulator report: {part: (seconds, count)} summed since its start."""
    values = {'profile simulated [s]': str(simulated), 'real time factor': '0'}
    for name, (sec, count) in parts.items():
        values['profile %s [s]' % name] = str(sec)
        values['profile %s count' % name] = str(count)
    return (arrival, 'pr2_sim: simulation', values)


class Summarize(unittest.TestCase):

    def test_differences_of_the_first_and_last_report(self):
        reports = [report(10.0, 2.0, {'physics': (0.5, 2000), 'wait cloud': (1.0, 30)}),
                   report(11.0, 2.5, {'physics': (0.6, 2500), 'wait cloud': (1.2, 37)}),
                   ('x', 'another status', {}),  # not the simulator's: ignored
                   report(14.0, 4.0, {'physics': (1.0, 4000), 'wait cloud': (2.5, 60)})]
        acks = {('/learning', 'tip'): [0.002, 0.004, 0.0, 0.003], ('/experiment', 'ground_truth'): [0.01] * 10}
        p = summarize([r for r in reports if r[1] != 'another status'], acks)
        self.assertEqual(p['simulator'], 'pr2_sim: simulation')
        self.assertAlmostEqual(p['wall_s'], 4.0)
        self.assertAlmostEqual(p['simulated_s'], 2.0)
        self.assertAlmostEqual(p['real_time_factor'], 0.5)
        physics = p['loop']['physics']
        self.assertAlmostEqual(physics['wall_s'], 0.5)
        self.assertEqual(physics['count'], 2000)
        self.assertAlmostEqual(physics['mean_ms'], 0.25)
        self.assertAlmostEqual(physics['share'], 0.125)
        self.assertAlmostEqual(p['loop']['wait cloud']['per_simulated_s'], 0.75)
        # what no part covers is the rest of the wall time
        self.assertAlmostEqual(p['loop']['(other)']['wall_s'], 4.0 - 0.5 - 1.5)
        tip = p['nodes']['/learning']['tip']
        self.assertEqual((tip['count'], tip['measured']), (4, 3))  # a 0 is "not measured"
        self.assertAlmostEqual(tip['total_s'], 0.009)
        self.assertAlmostEqual(tip['median_ms'], 3.0)
        self.assertAlmostEqual(p['nodes']['/experiment']['ground_truth']['per_simulated_s'], 0.05)
        text = table(p)
        self.assertIn('0.50x real time', text)
        # the largest part first, the nodes by their total
        self.assertLess(text.index('| wait cloud |'), text.index('| physics |'))
        self.assertLess(text.index('| /experiment |'), text.index('| /learning |'))

    def test_no_report_is_an_error(self):
        with self.assertRaises(ValueError):
            summarize([], {})


if __name__ == '__main__':
    unittest.main()
