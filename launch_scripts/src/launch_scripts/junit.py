"""Counts test cases in JUnit result files (gtest, pytest, rosunit, rostest, lint).

catkin_test_results adds a gtest file's <testsuites> totals to its <testsuite> totals, so it
counts every gtest case twice; counting <testcase> elements gives the real numbers.

    python3 -m launch_scripts.junit build/test_results   # prints "N passed, N failed, N skipped"
"""
import os
import sys
import xml.etree.ElementTree as ET


def count_file(path):
    """Return (passed, failed, skipped) for one JUnit file; an unreadable file counts as one failure."""
    try:
        root = ET.parse(path).getroot()
    except (ET.ParseError, OSError):
        return 0, 1, 0
    passed = failed = skipped = 0
    cases = list(root.iter('testcase'))
    for case in cases:
        tags = {child.tag for child in case}
        if tags & {'failure', 'error'}:
            failed += 1
        elif 'skipped' in tags or case.get('status') == 'notrun':
            skipped += 1
        else:
            passed += 1
    if not cases:
        # A suite without cases but with failures (catkin's "missing result" file) is a failure.
        suites = [root] if root.tag == 'testsuite' else list(root.iter('testsuite'))
        failed += sum(int(s.get('failures', 0)) + int(s.get('errors', 0)) for s in suites)
    return passed, failed, skipped


def count_tree(directory):
    total = [0, 0, 0]
    for base, _, files in os.walk(directory):
        for name in sorted(files):
            if name.endswith('.xml'):
                for i, n in enumerate(count_file(os.path.join(base, name))):
                    total[i] += n
    return tuple(total)


def main(argv):
    if len(argv) != 2 or not os.path.isdir(argv[1]):
        sys.stderr.write('usage: python3 -m launch_scripts.junit RESULTS_DIR\n')
        return 2
    passed, failed, skipped = count_tree(argv[1])
    print('%d passed, %d failed, %d skipped' % (passed, failed, skipped))
    return 1 if failed or not passed else 0


if __name__ == '__main__':
    sys.exit(main(sys.argv))
