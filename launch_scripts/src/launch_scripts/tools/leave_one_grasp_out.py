"""How well a fine-tuning recipe generalises to a grasp it was not fine-tuned on.

  rosrun launch_scripts leave_one_grasp_out --data STAGE2.csv --from STAGE1.tbnpb [--recipe "ARGS"]...

For each grasp label of the data: fine-tune from the stage-1 model on the other grasps with the
recipe's `train` arguments, then fit the left-out grasp's PB alone on its own samples (W fixed,
--fit-epochs, the online updater's job done offline) and report its best-fit error, beside the
fine-tuned model's error on the grasps it saw. The left-out error is what an unseen grasp, or
one a push made, leaves the updater to work with. Prints one line per recipe and a Markdown
table; the models go into a temporary directory (--keep DIR to keep them).

The MusashiLarm's stage-2 recipe in launch_scripts/train_models was chosen with it:
  rosrun launch_scripts leave_one_grasp_out --data data/musashi_stage2.csv \\
    --from models/musashi_stage1.tbnpb --recipe "--epochs 200 --pb-only-epochs 100" \\
    --recipe "--epochs 105 --pb-only-epochs 100" --recipe "--epochs 100 --pb-only-epochs 100"
"""
import argparse
import csv
import os
import shlex
import tempfile

from launch_scripts.experiments import common
from launch_scripts.tools import run_tool


def split(rows, label):
    """(rows of every other grasp, rows of `label`) of CSV rows (dicts with a 'grasp' column)."""
    return [r for r in rows if r['grasp'] != label], [r for r in rows if r['grasp'] == label]


def write(path, header, rows):
    with open(path, 'w', newline='') as f:
        w = csv.DictWriter(f, fieldnames=header)
        w.writeheader()
        w.writerows(rows)


def train(args, joints):
    """The mean training error [mm] that `train` reports."""
    return common.train_model(['--joint-names', joints] + args)


def model_joints(model):
    for line in common.inspect_model(model).splitlines():
        if line.startswith('joints'):
            return ','.join(line.split()[1:])
    raise RuntimeError('no joints in the output of inspect %s' % model)


def main(argv):
    ap = argparse.ArgumentParser(prog='leave_one_grasp_out', description=__doc__.split('\n')[0])
    ap.add_argument('--data', required=True, help='CSV with a grasp column (collect_data writes one)')
    ap.add_argument('--from', dest='stage1', required=True, help='the model to fine-tune from')
    ap.add_argument('--recipe', action='append', help='train arguments of a recipe (repeat to compare)')
    ap.add_argument('--batch', type=int, default=30)
    ap.add_argument('--fit-epochs', type=int, default=300)
    ap.add_argument('--keep', help='keep the models in this directory')
    a = ap.parse_args(argv)
    recipes = a.recipe or ['--epochs 105 --pb-only-epochs 100']
    with open(a.data) as f:
        reader = csv.DictReader(f)
        header, rows = reader.fieldnames, list(reader)
    if not header or 'grasp' not in header:
        raise ValueError('%s has no grasp column' % a.data)
    labels = sorted(set(r['grasp'] for r in rows))
    if len(labels) < 2:
        raise ValueError('%s has %d grasp(s): nothing to leave out' % (a.data, len(labels)))
    joints = model_joints(a.stage1)
    work = a.keep or tempfile.mkdtemp(prefix='loo_')
    os.makedirs(work, exist_ok=True)
    for label in labels:  # the splits, once for every recipe
        others, own = split(rows, label)
        write(os.path.join(work, 'without_%s.csv' % label), header, others)
        write(os.path.join(work, 'only_%s.csv' % label), header, own)
    table = []
    for k, recipe in enumerate(recipes):
        seen, left = [], []
        for label in labels:
            tuned = os.path.join(work, 'r%d_without_%s.tbnpb' % (k, label))
            seen.append(train(['--data', os.path.join(work, 'without_%s.csv' % label), '--out', tuned,
                               '--fine-tune-from', a.stage1, '--batch', str(a.batch), '--seed', '1'] +
                              shlex.split(recipe), joints))
            left.append(train(['--data', os.path.join(work, 'only_%s.csv' % label), '--out',
                               os.path.join(work, 'r%d_fit_%s.tbnpb' % (k, label)), '--fine-tune-from', tuned,
                               '--epochs', str(a.fit_epochs), '--pb-only-epochs', str(a.fit_epochs), '--batch',
                               str(a.batch), '--seed', '1'], joints))
            print('[leave_one_grasp_out] "%s", %s left out: %.1f mm on the others, %.1f mm fitted' % (
                recipe, label, seen[-1], left[-1]), flush=True)
        table.append((recipe, seen, left))
    print('\n| recipe | left-out grasp, PB fitted [mm] (%s) | mean | on the seen grasps [mm] |\n|---|---|---|---|'
          % ', '.join(labels))
    for recipe, seen, left in table:
        fitted = ' / '.join('%.1f' % v for v in left)
        print('| `%s` | %s | %.1f | %.1f-%.1f |' % (recipe, fitted, sum(left) / len(left), min(seen), max(seen)))
    return 0


def run():
    """The entry point of scripts/leave_one_grasp_out."""
    run_tool('leave_one_grasp_out', main, errors=(ValueError, RuntimeError, OSError))
