"""launch_scripts.junit counts test cases right, where catkin_test_results double-counts gtest."""
import os
import sys
import tempfile
import unittest

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), '..', 'src'))

from launch_scripts.junit import count_file, count_tree, failed_cases  # noqa: E402

GTEST = '''<?xml version="1.0"?>
<testsuites tests="3" failures="1" disabled="0" errors="0" name="AllTests">
  <testsuite name="A" tests="3" failures="1" disabled="0" skipped="1" errors="0">
    <testcase name="ok" status="run" result="completed"/>
    <testcase name="bad" status="run" result="completed" classname="A"><failure message="x">line 1
line 2
line 3</failure></testcase>
    <testcase name="skip" status="run" result="skipped"><skipped/></testcase>
  </testsuite>
</testsuites>'''
MISSING = '''<?xml version="1.0"?>
<testsuite tests="1" failures="1" time="1" errors="0" name="x"></testsuite>'''


class Junit(unittest.TestCase):

    def write(self, d, name, text):
        path = os.path.join(d, name)
        with open(path, 'w') as f:
            f.write(text)
        return path

    def test_counts(self):
        with tempfile.TemporaryDirectory() as d:
            self.assertEqual(count_file(self.write(d, 'g.xml', GTEST)), (1, 1, 1))
            self.assertEqual(count_file(self.write(d, 'm.xml', MISSING)), (0, 1, 0))
            self.assertEqual(count_file(self.write(d, 'broken.xml', '<testsuite')), (0, 1, 0))
            os.makedirs(os.path.join(d, 'sub'))
            self.write(os.path.join(d, 'sub'), 'g2.xml', GTEST)
            self.assertEqual(count_tree(d), (2, 4, 2))

    def test_failed_cases(self):
        with tempfile.TemporaryDirectory() as d:
            self.assertEqual(failed_cases(self.write(d, 'g.xml', GTEST)), [('A.bad', 'x\nline 1\nline 2\nline 3')])
            self.assertEqual(failed_cases(self.write(d, 'g.xml', GTEST), max_lines=2),
                             [('A.bad', 'x\nline 1\n... (2 more lines)')])
            self.assertEqual([c for c, _ in failed_cases(self.write(d, 'm.xml', MISSING))], ['(no test cases)'])
            self.assertEqual([c for c, _ in failed_cases(self.write(d, 'b.xml', '<testsuite'))], ['(the result file)'])
            ok = GTEST.replace('<failure message="x">line 1\nline 2\nline 3</failure>', '')
            self.assertEqual(failed_cases(self.write(d, 'ok.xml', ok)), [])
