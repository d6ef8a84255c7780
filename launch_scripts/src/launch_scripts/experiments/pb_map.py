"""pb_map: the PB tables of the trained models in 2-D (PCA), labelled by the grasp's parameters.

Measured, not eyeballed: the Spearman rank correlation of each parameter the trained states vary
in (the PR2: l_tool and phi_tool; the MusashiLarm's geometric simulator: phi_tool and psi_tool)
with each PCA axis (target: at least 0.9 in absolute value for each, on its best axis), and,
where l_tool varies, whether the spread of the states over phi_tool grows with l_tool, as the
paper found (the distance between the phi 0 and phi 60 states for each l_tool). The stage-1
model (the paper's simulation figure) and, when it has been trained, the stage-2 model (the
paper's real-PR2 figure: the long and short grasps x phi 0/30/60, "neatly distributed" after
fine-tuning) are measured alike.

Where stage 2 is of free grasps (the MusashiLarm's grasp1..grasp4, which have no parameters to
correlate with), the figure is where they land among the stage-1 states: each free grasp's PB
in the stage-1 model, its weights fixed, fitted to that grasp's stage-2 data (the PB-only phase
of fine-tuning, alone: `train --fine-tune-from STAGE1 --pb-only-epochs N --epochs N`), drawn in
the stage-1 map with its nearest trained state and whether it lies inside their convex hull
(interpolated) or outside (extrapolated).
"""
import os
import re

import numpy as np

from launch_scripts import grasps

from . import common, plots

TITLE = 'pb_map: the parametric bias of the trained models'
NEEDS_GRAPH = False
TARGET_RHO = 0.9

_ROW = re.compile(r'^\s+(\S+)\s+p =\s+(.*?)\s+PCA \(\s*([-\d.e+]+),\s*([-\d.e+]+)\)')
# A grasp's parameters as labels carry them: l_tool [mm], phi_tool and psi_tool [deg].
FACTORS = ('l_tool', 'phi_tool', 'psi_tool')


def read_pb_table(model):
    """[(label, p vector, (pca1, pca2))] of a model file, from common.inspect_model."""
    text = common.inspect_model(model)
    rows = []
    for line in text.splitlines():
        m = _ROW.match(line)
        if m:
            rows.append((m.group(1), [float(v) for v in m.group(2).split()], (float(m.group(3)), float(m.group(4)))))
    if not rows:
        raise RuntimeError('no PB table in the output of inspect %s' % model)
    return rows


def ranks(x):
    order = np.argsort(x, kind='stable')
    r = np.empty(len(x))
    r[order] = np.arange(len(x))
    # ties share their mean rank
    for v in np.unique(x):
        idx = np.where(x == v)[0]
        r[idx] = r[idx].mean()
    return r


def spearman(a, b):
    ra, rb = ranks(np.asarray(a, float)), ranks(np.asarray(b, float))
    if ra.std() == 0 or rb.std() == 0:
        return 0.0
    return float(np.corrcoef(ra, rb)[0, 1])


def largest_rho(levels):
    """The rank correlation of `levels` with an axis that orders them perfectly (ties broken)."""
    levels = np.asarray(levels, float)
    return spearman(levels, np.argsort(np.argsort(levels, kind='stable'), kind='stable'))


def parameters(labels):
    """{factor: integer levels (mm or deg)} of geometric labels, for the factors that vary."""
    values = np.array([grasps.parse_label(lab, with_psi=True) for lab in labels])
    levels = {'l_tool': np.round(values[:, 0] * 1000), 'phi_tool': np.round(np.degrees(values[:, 1])),
              'psi_tool': np.round(np.degrees(values[:, 2]))}
    return {k: levels[k].astype(int) for k in FACTORS if len(set(levels[k])) > 1}, levels


def colour(varying, levels):
    """(values, name) the PB map is coloured by: l_tool, or psi_tool where l_tool is fixed (the
    MusashiLarm); the marker size is phi_tool."""
    key = 'psi_tool' if 'l_tool' not in varying and 'psi_tool' in varying else 'l_tool'
    return levels[key], '%s [%s]' % (key, 'mm' if key == 'l_tool' else 'deg')


def analyse(rows):
    labels = [r[0] for r in rows]
    pca = np.array([r[2] for r in rows])
    varying, levels = parameters(labels)
    l_mm, phi = levels['l_tool'], levels['phi_tool']
    rho = {k: [spearman(v, pca[:, a]) for a in range(2)] for k, v in varying.items()}
    spread = {}
    for length in sorted(set(l_mm)):
        pts = {p: pca[i] for i, p in enumerate(phi) if l_mm[i] == length}
        if min(pts) != max(pts):
            spread[int(length)] = float(np.linalg.norm(pts[max(pts)] - pts[min(pts)]))
    lengths = sorted(spread)
    grows = all(spread[a] < spread[b] for a, b in zip(lengths, lengths[1:]))
    return labels, pca, levels, varying, rho, spread, grows


def measure(model, out, name):
    """(ok, markdown, figures) for one model; writes NAME.png and NAME.csv."""
    labels, pca, levels, varying, rho, spread, grows = analyse(read_pb_table(model))
    l_mm, phi, psi = levels['l_tool'], levels['phi_tool'], levels['psi_tool']
    with_psi = 'psi_tool' in varying
    values, colour_name = colour(varying, levels)
    plots.pb_map(pca, labels, values, phi, os.path.join(out, name + '.png'), colour_name)

    def write(f):
        f.write('label,l_tool_mm,phi_tool_deg,%spca1,pca2\n' % ('psi_tool_deg,' if with_psi else ''))
        for i, lab in enumerate(labels):
            f.write('%s,%d,%d,%s%.6f,%.6f\n' % (lab, l_mm[i], phi[i], '%d,' % psi[i] if with_psi else '', pca[i, 0],
                                                pca[i, 1]))
    common.write_atomically(os.path.join(out, name + '.csv'), write)
    best = {k: max(abs(v[0]), abs(v[1])) for k, v in rho.items()}
    # with few levels (two lengths over six states) even a perfect order has a rank correlation
    # below 0.9: the target is then the perfect order's
    target = {k: min(TARGET_RHO, largest_rho(v)) for k, v in varying.items()}
    ok = all(best[k] >= target[k] - 1e-9 for k in best)
    text = ('Model `%s` (%d states).\n\n| quantity | PCA 1 | PCA 2 | best abs | target | |\n'
            '|---|---|---|---|---|---|\n' % (os.path.basename(model), len(labels)))
    for k in varying:
        text += '| rank correlation with %s | %.3f | %.3f | %.3f | >= %.3f%s | %s |\n' % (
            k, rho[k][0], rho[k][1], best[k], target[k], '' if target[k] == TARGET_RHO else ' (a perfect order)',
            common.verdict(best[k] >= target[k] - 1e-9))
    if 'l_tool' in varying and 'phi_tool' in varying:
        text += ('\nSpread over phi_tool (distance between the phi 0 and phi 60 states in the PCA plane): %s; '
                 'it %s with l_tool (the paper: it grows).\n' % (
                     ', '.join('l %d mm: %.3f' % (k, v) for k, v in sorted(spread.items())),
                     'grows' if grows else 'does **not** grow'))
    text += '\n![PB map](%s.png)\n' % name
    figures = {'model': os.path.basename(model), 'states': len(labels), 'targets_met': bool(ok),
               'rank_correlation': {k: {'pca1': float(rho[k][0]), 'pca2': float(rho[k][1]), 'best_abs': float(best[k]),
                                        'target': float(target[k]), 'met': bool(best[k] >= target[k] - 1e-9)}
                                    for k in varying}}
    if 'l_tool' in varying and 'phi_tool' in varying:
        # the distance between the phi 0 and phi 60 states in the PCA plane (PB units), per l_tool
        figures['phi_spread_pca'] = {'l_tool_%d_mm' % k: float(v) for k, v in sorted(spread.items())}
        figures['phi_spread_grows_with_l_tool'] = bool(grows)
    return ok, text, figures


def metadata(model):
    """{key: value} of the metadata block that inspect prints for a model."""
    meta, inside = {}, False
    for line in common.inspect_model(model).splitlines():
        if line.strip() == 'metadata':
            inside = True
        elif inside and line.startswith('  '):
            key, _, value = line.strip().partition(' ')
            meta[key] = value.strip()
    return meta


def convex_hull(points):
    """The 2-D convex hull, counter-clockwise (Andrew's monotone chain)."""
    pts = sorted(map(tuple, points))

    def cross(o, a, b):
        return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])

    def half(seq):
        h = []
        for p in seq:
            while len(h) >= 2 and cross(h[-2], h[-1], p) <= 0:
                h.pop()
            h.append(p)
        return h[:-1]
    return half(pts) + half(reversed(pts)) if len(pts) > 2 else pts


def inside_hull(hull, p):
    n = len(hull)
    return n > 2 and all((hull[(i + 1) % n][0] - hull[i][0]) * (p[1] - hull[i][1]) -
                         (hull[(i + 1) % n][1] - hull[i][1]) * (p[0] - hull[i][0]) >= 0 for i in range(n))


def free_grasps_in_stage1(stage1, stage2, out, epochs=100):
    """(markdown, figures) of where the stage-2 data's free grasps land in the stage-1 PB map
    (writes pb_map_free_grasps.png)."""
    data = metadata(stage2).get('datasets', '').split(',')[0]
    if not data or not os.path.exists(data):
        return 'Not measured: the stage-2 data `%s` are not there.\n' % data, {'not_measured': 'no data ' + data}
    fitted = os.path.join(out, 'free_grasps_in_stage1.tbnpb')
    common.train_model(['--data', data, '--out', fitted, '--fine-tune-from', stage1, '--epochs', str(epochs),
                        '--pb-only-epochs', str(epochs), '--batch', '30', '--seed', '1'])
    trained, free = read_pb_table(stage1), read_pb_table(fitted)
    p1 = np.array([r[1] for r in trained])
    centre = p1.mean(axis=0)
    axes = np.linalg.svd(p1 - centre)[2]  # the stage-1 table's principal axes, for both
    xy1, xyf = (p1 - centre) @ axes.T, (np.array([r[1] for r in free]) - centre) @ axes.T
    labels = [r[0] for r in trained]
    varying, levels = parameters(labels)
    values, colour_name = colour(varying, levels)
    plots.pb_map(xy1, labels, values, levels['phi_tool'], os.path.join(out, 'pb_map_free_grasps.png'), colour_name,
                 extra=[(r[0], xy) for r, xy in zip(free, xyf)],
                 title='free grasps (stars) among the stage-1 states')
    spacing = np.median([np.sort(np.linalg.norm(xy1 - x, axis=1))[1] for x in xy1])
    hull = convex_hull(xy1)
    text = ('Each free grasp\'s PB fitted in the stage-1 model (its weights fixed, %d epochs on the grasp\'s '
            'stage-2 samples of `%s`), in the stage-1 map (the median distance between neighbouring trained '
            'states: %.3f).\n\n| free grasp | nearest stage-1 state | distance | in the trained states\' hull |\n'
            '|---|---|---|---|\n' % (epochs, os.path.basename(data), spacing))
    figures = {'neighbour_spacing': float(spacing), 'free_grasps': {}}
    for r, xy in zip(free, xyf):
        d = np.linalg.norm(xy1 - xy, axis=1)
        k = int(np.argmin(d))
        text += '| %s | %s | %.3f (%.1f x the spacing) | %s |\n' % (
            r[0], labels[k], d[k], d[k] / spacing, 'inside' if inside_hull(hull, xy) else 'outside')
        figures['free_grasps'][r[0]] = {'nearest_state': labels[k], 'distance': float(d[k]),
                                        'inside_hull': bool(inside_hull(hull, xy))}
    return text + '\n![free grasps in the stage-1 map](pb_map_free_grasps.png)\n', figures


def run(_session, args, out):
    profile = common.load_profile(args.profile)
    ok, text, stage1 = measure(common.model_path(profile, 'sim'), out, 'pb_map')
    text = '### Stage 1 (the simulator)\n\n' + text
    try:
        stage2 = common.model_path(profile, 'real')
    except ValueError as e:
        text += '\n### Stage 2 (the real profile, fine-tuned)\n\nNot measured: %s.\n' % e
        return ok, text, {'stage1': stage1, 'stage2': {'not_measured': str(e)}}
    if any(grasps.is_free(r[0]) for r in read_pb_table(stage2)):
        text2, free = free_grasps_in_stage1(common.model_path(profile, 'sim'), stage2, out)
        return ok, text + '\n### Stage 2: the free grasps among the stage-1 states\n\n' + text2, {
            'stage1': stage1, 'stage2_free_grasps_in_stage1': free}
    ok2, text2, figures2 = measure(stage2, out, 'pb_map_stage2')
    return ok and ok2, text + '\n### Stage 2 (the real profile, fine-tuned)\n\n' + text2, {
        'stage1': stage1, 'stage2': figures2}
