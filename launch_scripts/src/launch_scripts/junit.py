"""Counts test cases in JUnit result files (gtest, pytest, rosunit, rostest, lint).

catkin_test_results adds a gtest file's <testsuites> totals to its <testsuite> totals, so it
counts every gtest case twice; counting <testcase> elements gives the real numbers.

    python3 -m launch_scripts.junit build/test_results             # "N passed, N failed, N skipped"
    python3 -m launch_scripts.junit --failures build/test_results  # each failed case and its message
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
        failed += _caseless_failures(root)
    return passed, failed, skipped


def _caseless_failures(root):
    """The failures a suite without cases reports (catkin's "missing result" file is one)."""
    suites = [root] if root.tag == 'testsuite' else list(root.iter('testsuite'))
    return sum(int(s.get('failures', 0)) + int(s.get('errors', 0)) for s in suites)


def failed_cases(path, max_lines=12):
    """[(case, message)] of the failed or errored cases of one JUnit file (message cut to max_lines)."""
    try:
        root = ET.parse(path).getroot()
    except (ET.ParseError, OSError) as e:
        return [('(the result file)', 'unreadable: %s' % e)]
    out = []
    cases = list(root.iter('testcase'))
    for case in cases:
        for child in case:
            if child.tag in ('failure', 'error'):
                text = '\n'.join(t.strip() for t in (child.get('message'), child.text) if t and t.strip())
                lines = text.splitlines() or ['(no message)']
                if len(lines) > max_lines:
                    lines = lines[:max_lines] + ['... (%d more lines)' % (len(lines) - max_lines)]
                name = '.'.join(n for n in (case.get('classname'), case.get('name')) if n)
                out.append((name, '\n'.join(lines)))
                break
    if not cases and _caseless_failures(root):
        out.append(('(no test cases)', 'the suite reports failures but has no cases (did the test run?)'))
    return out


def result_files(directory):
    for base, _, files in os.walk(directory):
        for name in sorted(files):
            if name.endswith('.xml'):
                yield os.path.join(base, name)


def count_tree(directory):
    total = [0, 0, 0]
    for path in result_files(directory):
        for i, n in enumerate(count_file(path)):
            total[i] += n
    return tuple(total)


def main(argv):
    show_failures = len(argv) == 3 and argv[1] == '--failures'
    if show_failures:
        argv = argv[:1] + argv[2:]
    if len(argv) != 2 or not os.path.isdir(argv[1]):
        sys.stderr.write('usage: python3 -m launch_scripts.junit [--failures] RESULTS_DIR\n')
        return 2
    if show_failures:
        n = 0
        for path in result_files(argv[1]):
            for case, message in failed_cases(path):
                n += 1
                print('FAILED %s: %s' % (os.path.relpath(path, argv[1]), case))
                print('    ' + message.replace('\n', '\n    '))
        return 1 if n else 0
    passed, failed, skipped = count_tree(argv[1])
    print('%d passed, %d failed, %d skipped' % (passed, failed, skipped))
    return 1 if failed or not passed else 0


if __name__ == '__main__':
    sys.exit(main(sys.argv))
