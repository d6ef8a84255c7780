"""What the rviz tests share: a screenshot of rviz with a config (launch_scripts' rviz_screenshot
under Xvfb) and a colour mask of its pixels."""
import os
import re
import subprocess
import tempfile

import numpy as np
import rospkg

ANSI = re.compile(r'\x1b\[[0-9;]*[A-Za-z]')  # rosconsole colours its lines


def colour_mask(img, lo, hi):
    """Pixels with every channel within [lo, hi] (rgb, 0..1)."""
    return np.all((img >= np.array(lo)) & (img <= np.array(hi)), axis=-1)


def screenshot(config, name, settle, timeout):
    """Runs rviz_screenshot with `config` into a new temporary directory.

    Returns (the completed process, the PNG's path, the [ERROR] lines of rviz's log, the directory);
    the caller asserts on them and removes the directory when they pass.
    """
    tmp = tempfile.mkdtemp(prefix='test_%s-' % name)
    png, log = os.path.join(tmp, name + '.png'), os.path.join(tmp, 'rviz.log')
    tool = os.path.join(rospkg.RosPack().get_path('launch_scripts'), 'scripts', 'rviz_screenshot')
    r = subprocess.run([tool, '--config', config, '--output', png, '--log', log, '--settle', str(settle), '--timeout',
                        str(timeout)], stdout=subprocess.PIPE, stderr=subprocess.PIPE, universal_newlines=True,
                       timeout=timeout + 30)
    errors = []
    if os.path.exists(log):
        with open(log, errors='replace') as f:
            errors = [ln for ln in (ANSI.sub('', x) for x in f) if ln.lstrip().startswith('[ERROR]')]
    return r, png, errors, tmp
