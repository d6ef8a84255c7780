"""Writes results/REPORT.md from the experiments' summaries, and results/REPORT.json from their
summary.json files (null for an experiment that wrote none): python3 -m ... RESULTS NAME..."""
import json
import os
import re
import sys

from launch_scripts.files import write_atomically, write_json

from .common import commit


def report(results, names):
    parts = ['# tbnpb: the paper\'s experiments on the simulated PR2 and MusashiLarm\n',
             'Commit %s. Each section is the experiment\'s `summary.md` (our figures next to the paper\'s); '
             'figures are linked from `results/NAME/`.\n' % commit()]
    for name in names:
        path = os.path.join(results, name, 'summary.md')
        parts.append('\n---\n')
        if not os.path.exists(path):
            parts.append('## %s\n\nNo summary: the experiment did not run to the end (log: `%s.log`).\n' % (name, name))
            continue
        with open(path) as f:
            text = f.read()
        text = re.sub(r'^# ', '## ', text, count=1)
        # images are next to the summary: make their links relative to the report
        text = re.sub(r'!\[([^\]]*)\]\(([^)/]+)\)', lambda m: '![%s](%s/%s)' % (m.group(1), name, m.group(2)), text)
        parts.append(text)
    out = os.path.join(results, 'REPORT.md')
    write_atomically(out, lambda f: f.write('\n'.join(parts)))
    figures = {}
    for name in names:
        path = os.path.join(results, name, 'summary.json')
        figures[name] = None
        if os.path.exists(path):
            with open(path) as f:
                figures[name] = json.load(f)
    write_json(os.path.join(results, 'REPORT.json'), {'commit': commit(), 'experiments': figures})
    return out


if __name__ == '__main__':
    if len(sys.argv) < 3:
        sys.exit('usage: python3 -m launch_scripts.experiments.report RESULTS_DIR NAME...')
    print(report(sys.argv[1], sys.argv[2:]))
