"""The experiments' figures (matplotlib, Agg; written atomically)."""
import matplotlib

matplotlib.use('Agg')
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from launch_scripts.files import write_atomically  # noqa: E402


def save(fig, path):
    write_atomically(path, lambda f: fig.savefig(f, format='png', dpi=100), mode='wb')
    plt.close(fig)


def online_update(results, states, path):
    fig, axes = plt.subplots(2, len(results), figsize=(6 * len(results), 7), squeeze=False)
    for k, r in enumerate(results):
        a = axes[0][k]
        s = r['series']
        if len(s):
            a.plot(s[:, 0] - r['t_change'], 1000 * s[:, 1], lw=0.8)
        a.axvline(0, color='k', ls='--', lw=0.8, label='grasp change')
        a.axvline(r['t20'] - r['t_change'], color='g', ls=':', lw=1, label='20 samples collected')
        a.axhline(r['paper'], color='r', lw=0.8, label='paper %.1f mm' % r['paper'])
        a.set_title('%s -> %s: mean %.1f mm after 20 samples' % (r['first'], r['second'], r['after20_mm']))
        a.set_xlabel('time since the change [s]')
        a.set_ylabel('estimation error [mm]')
        a.legend(fontsize=8)
        b = axes[1][k]
        st = np.array([(x[0], x[1], x[2]) for x in states if r['t_change'] - 5 <= x[0] <= r['t_end']])
        if len(st):
            b.plot(st[:, 1], st[:, 2], '.-', lw=0.6, ms=3)
            b.plot(st[0, 1], st[0, 2], 'go', label='start')
            b.plot(st[-1, 1], st[-1, 2], 'rs', label='end')
        b.set_xlabel('p[0]')
        b.set_ylabel('p[1]')
        b.set_title('PB trajectory')
        b.legend(fontsize=8)
    fig.tight_layout()
    save(fig, path)


def pb_map(values, labels, colour, phi_deg, path, colour_name='l_tool [mm]', extra=None, title=None):
    """The PB table in the PCA plane: colour by `colour` (l_tool, or psi_tool), marker size by phi_tool.

    extra: [(label, (x, y))] drawn as red stars in the same plane (the free grasps).
    """
    fig, a = plt.subplots(figsize=(6, 5))
    sc = a.scatter(values[:, 0], values[:, 1], c=colour, cmap='viridis', s=40 + np.asarray(phi_deg) * 2,
                   edgecolors='k')
    for (x, y), lab in zip(values, labels):
        a.annotate(lab, (x, y), fontsize=7, xytext=(4, 4), textcoords='offset points')
    fig.colorbar(sc, label='%s (marker size: phi_tool)' % colour_name)
    for lab, (x, y) in extra or []:
        a.plot(x, y, 'r*', ms=12, mec='k')
        a.annotate(lab, (x, y), fontsize=8, color='r', xytext=(4, -10), textcoords='offset points')
    a.set_xlabel('PCA 1')
    a.set_ylabel('PCA 2')
    a.set_title(title or 'PB table of the trained model (PCA)')
    fig.tight_layout()
    save(fig, path)


def control_errors(runs, path, phases):
    """runs: {name: [(t, error_m, phase)]}; one line per run, phases shaded."""
    fig, a = plt.subplots(figsize=(9, 4.5))
    for name, rows in runs.items():
        rows = np.array([(r[0], r[1]) for r in rows], dtype=float)
        if len(rows):
            a.plot(np.arange(len(rows)), 1000 * rows[:, 1], '.-', lw=0.8, ms=3, label=name)
    for x, text in phases:
        a.axvline(x, color='k', ls='--', lw=0.8)
        a.text(x, a.get_ylim()[1] * 0.95, ' ' + text, fontsize=8, va='top')
    a.set_xlabel('target')
    a.set_ylabel('control error |tip - target| [mm]')
    a.set_yscale('log')
    a.legend()
    fig.tight_layout()
    save(fig, path)
