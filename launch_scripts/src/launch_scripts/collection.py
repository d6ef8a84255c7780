"""Data collection for TBNPB training, without ROS: postures to visit and the resumable CSV.

The postures of one grasping state are a seeded random walk inside a box around a working
posture, intersected with the joint limits. A walk (rather than independent draws) keeps each
move short, so the duster settles quickly, while a few hundred steps still cover the box. The
sequence depends only on (seed, grasp label), so a resumed collection visits exactly the
postures an uninterrupted one would have, and a state collected by another worker (see
launch_scripts/train_models) gets the postures it would have had in one run.

The CSV is the learning tools' format (header grasp,u0..u{n-1},x,y,z; SI units). It is written
one complete line at a time and flushed; a collection killed mid-line leaves a partial last
line, which `read_rows` drops (and `CsvLog` truncates) on resume.
"""
import csv
import math
import os
import zlib

import numpy as np

from launch_scripts import files


def posture_walk(centre, spread, limits, n, seed, label, step=0.12):
    """n postures (n x dim array): a random walk of N(0, step) moves in centre +- spread, inside limits.

    The walk reflects at the box's faces. The first posture is the centre (clipped to the box).
    The random stream is (seed, CRC-32 of the grasp label).
    """
    centre = np.asarray(centre, dtype=float)
    spread = np.broadcast_to(np.asarray(spread, dtype=float), centre.shape)
    lo = np.maximum(centre - spread, [lim[0] for lim in limits])
    hi = np.minimum(centre + spread, [lim[1] for lim in limits])
    if np.any(hi <= lo):
        raise ValueError('the sampling box around the centre posture lies outside the joint limits')
    rng = np.random.default_rng([int(seed), zlib.crc32(str(label).encode())])
    out = np.empty((n, centre.size))
    q = np.clip(centre, lo, hi)
    for i in range(n):
        if i > 0:
            q = q + rng.normal(0.0, step, centre.size)
            # reflect into [lo, hi] (a move can cross at most a few widths; loop until inside)
            while np.any(q < lo) or np.any(q > hi):
                q = np.where(q < lo, 2 * lo - q, q)
                q = np.where(q > hi, 2 * hi - q, q)
        out[i] = q
    return out


def reference_points(reference, n, spread, seed):
    """n tip reference points for the duster motion: `reference` itself, then n - 1 drawn
    uniformly (seeded) within +- spread [m] of it in each axis."""
    rng = np.random.default_rng([int(seed), 0x7a5c])
    return [list(reference)] + [list(np.add(reference, rng.uniform(-spread, spread, 3))) for _ in range(n - 1)]


def _fields(label, u, tip):
    """The CSV fields of one sample."""
    return [label] + ['%.9g' % v for v in list(u) + list(tip)]


def header(dim_u):
    return ['grasp'] + ['u%d' % i for i in range(dim_u)] + ['x', 'y', 'z']


def read_rows(path, dim_u):
    """The complete rows of a collection CSV: a list of (label, u list, (x, y, z)).

    A missing file is an empty collection. A wrong header, or a bad line other than a partial
    last line, raises ValueError naming the line (never guessed).
    """
    if not os.path.exists(path):
        return []
    with open(path, newline='') as f:
        return _parse_rows(path, f.read(), dim_u)


def _parse_rows(path, text, dim_u):
    """read_rows of the text of `path`."""
    lines = text.split('\n')
    if not text.endswith('\n'):
        lines = lines[:-1]  # a partial last line of an interrupted run
    lines = [ln for ln in lines if ln]
    if not lines:
        return []
    if next(csv.reader([lines[0]])) != header(dim_u):
        raise ValueError('%s line 1: header is not %s' % (path, ','.join(header(dim_u))))
    rows = []
    for no, fields in enumerate(csv.reader(lines[1:]), start=2):
        if len(fields) != dim_u + 4:
            raise ValueError('%s line %d: %d fields, expected %d' % (path, no, len(fields), dim_u + 4))
        try:
            vals = [float(v) for v in fields[1:]]
        except ValueError:
            raise ValueError('%s line %d: a field is not a number' % (path, no))
        if not all(math.isfinite(v) for v in vals):
            raise ValueError('%s line %d: a field is NaN or infinite' % (path, no))
        rows.append((fields[0], vals[:dim_u], tuple(vals[dim_u:])))
    return rows


class CsvLog:
    """Appends samples to a collection CSV, one flushed line each; resumes an existing file."""

    def __init__(self, path, dim_u):
        self.path, self.dim_u = path, dim_u
        self.rows = read_rows(path, dim_u)
        os.makedirs(os.path.dirname(os.path.abspath(path)), exist_ok=True)
        if os.path.exists(path):
            self._truncate_partial_line()
        fresh = not self.rows
        self.f = open(path, 'w' if fresh else 'a', newline='')
        self.w = csv.writer(self.f, lineterminator='\n')
        if fresh:
            self.w.writerow(header(dim_u))
            self.f.flush()

    def _truncate_partial_line(self):
        with open(self.path, 'rb+') as f:
            data = f.read()
            end = data.rfind(b'\n') + 1
            if end != len(data):
                f.truncate(end)

    def count(self, label):
        return sum(1 for r in self.rows if r[0] == label)

    def append(self, label, u, tip):
        if len(u) != self.dim_u:
            raise ValueError('a sample has %d joint values, the file has %d' % (len(u), self.dim_u))
        self.w.writerow(_fields(label, u, tip))
        self.f.flush()
        self.rows.append((label, list(u), tuple(tip)))

    def close(self):
        self.f.close()


def read_complete(path):
    """(dim_u, rows) of a finished collection CSV, dim(u) from its header; ValueError if it is not finished."""
    with open(path, newline='') as f:
        text = f.read()
    if not text.endswith('\n'):
        raise ValueError('%s ends in a partial line (an unfinished collection)' % path)
    dim_u = len(next(csv.reader([text.split('\n', 1)[0]]))) - 4
    return dim_u, _parse_rows(path, text, dim_u)


def read_parts(parts):
    """(dim_u, [rows of each part]) of several finished collection CSVs; ValueError if one is not
    finished or their dim(u) differ."""
    dim_u, rows = None, []
    for p in parts:
        d, r = read_complete(p)
        if dim_u is not None and d != dim_u:
            raise ValueError('%s has dim(u) = %d, %s has %d' % (p, d, parts[0], dim_u))
        dim_u = d
        rows.append(r)
    if dim_u is None:
        raise ValueError('no collection CSV to merge')
    return dim_u, rows


def write_rows(path, dim_u, rows):
    """A collection CSV of `rows` [(label, u, tip)], written at once (temporary file, renamed)."""
    def write(f):
        w = csv.writer(f, lineterminator='\n')
        w.writerow(header(dim_u))
        for r in rows:
            w.writerow(_fields(*r))

    files.write_atomically(path, write)


def paired_difference(rows_a, rows_b, match=0.05):
    """Two collections of the same recipe compared sample by sample (read_rows' tuples). The
    postures of a planned collection depend only on its recipe, so two ways of collecting it (the
    simulator's services, a robot's interface) should record the same ones; but a posture one of
    them skipped (a tip not seen or not steady) shifts the rest of that state, and each state's
    first posture is planned from wherever the arm stood. So each sample of `rows_a` is paired
    with the sample of the same state in `rows_b` whose posture is nearest (the largest joint
    difference), when that is within `match` [rad]; the others are counted as unmatched.

    A dict: pairs, unmatched, per_state (pairs of each state), du_max_rad_median (the median over
    pairs of the largest joint difference), tip_m_median and tip_m_p95 (|tip_a - tip_b|),
    tip_mean_m (the mean of tip_a - tip_b, x y z); ValueError when no sample pairs or the
    postures have different sizes."""
    def by_state(rows):
        out = {}
        for label, u, tip in rows:
            out.setdefault(label, ([], []))
            out[label][0].append(u)
            out[label][1].append(tip)
        return {k: (np.array(u, dtype=float), np.array(t, dtype=float)) for k, (u, t) in out.items()}
    a, b = by_state(rows_a), by_state(rows_b)
    du, dtip, per_state, unmatched = [], [], {}, 0
    for label in sorted(set(a) & set(b)):
        (ua, ta), (ub, tb) = a[label], b[label]
        if ua.shape[1] != ub.shape[1]:
            raise ValueError('%s: postures of %d and %d joints' % (label, ua.shape[1], ub.shape[1]))
        # the largest joint difference of every pair of postures, and each a's nearest b
        d = np.abs(ua[:, None, :] - ub[None, :, :]).max(axis=2)
        nearest = d.argmin(axis=1)
        ok = d[np.arange(len(ua)), nearest] <= match
        unmatched += int((~ok).sum())
        per_state[label] = int(ok.sum())
        du.extend(d[np.arange(len(ua)), nearest][ok])
        dtip.extend(ta[ok] - tb[nearest[ok]])
    unmatched += sum(len(a[k][0]) for k in set(a) - set(b))
    if not du:
        raise ValueError('no sample of one collection has a posture of the other within %g rad' % match)
    dist = np.sort(np.linalg.norm(dtip, axis=1))
    return {'pairs': len(du), 'unmatched': unmatched, 'per_state': per_state,
            'du_max_rad_median': float(np.median(du)), 'tip_m_median': float(np.median(dist)),
            'tip_m_p95': float(dist[int(0.95 * (len(dist) - 1))]),
            'tip_mean_m': [float(v) for v in np.mean(dtip, axis=0)]}
