"""Takes a PNG screenshot of rviz with a given config against the running master, headless.

Starts Xvfb (with GLX) on a free display, runs rviz there with the config, waits until rviz
subscribes to every topic of the config's enabled displays, is connected to every publisher
of them and draws something, waits --settle seconds more for the data to render, then writes
the screen as a PNG
(atomically: a temporary file renamed into place). Xvfb keeps its screen as an XWD file in
a temporary directory (-fbdir), which is read with numpy and written with matplotlib.

  rosrun launch_scripts rviz_screenshot [--config FILE] [--output PNG] [--settle S] ...

Exits 0 after one line saying what it wrote; exits 1 with a message on stderr, and no PNG,
when the master is unreachable, Xvfb or rviz fails to start, rviz dies, rviz logs an [ERROR]
line (e.g. a display class of the config that does not load), or nothing renders before
--timeout. rviz's whole output goes to --log (default: a file in a temporary directory,
kept when something went wrong).
"""
import argparse
import os
import re
import select
import shutil
import signal
import subprocess
import sys
import tempfile
import time
import xmlrpc.client

import numpy as np

ERROR_LINE = re.compile(r'^\s*\[ERROR\]')
ANSI = re.compile(r'\x1b\[[0-9;]*[A-Za-z]')  # rosconsole colours its lines
TOPIC_KEYS = ('Topic', 'Marker Topic', 'Image Topic')


def fail(msg, code=1):
    sys.stderr.write('rviz_screenshot: error: %s\n' % msg)
    sys.exit(code)


# ---- pure helpers -----------------------------------------------------------------------------

def config_topics(cfg):
    """Topics of the enabled displays of an rviz config (a dict), groups included."""
    out = []

    def walk(displays):
        for d in displays or []:
            if not isinstance(d, dict) or not d.get('Enabled', True):
                continue
            for k in TOPIC_KEYS:
                if isinstance(d.get(k), str) and d[k]:
                    out.append(d[k])
            if d.get('Class') == 'rviz/TF':
                out.append('/tf')
            walk(d.get('Displays'))

    walk((cfg.get('Visualization Manager') or {}).get('Displays'))
    return sorted(set(out))


def config_size(cfg, default=(1200, 800)):
    g = cfg.get('Window Geometry') or {}
    try:
        return int(g['Width']), int(g['Height'])
    except (KeyError, TypeError, ValueError):
        return default


def read_xwd(path):
    """An XWD file (Xvfb's -fbdir screen) as an (h, w, 3) uint8 array. Raises ValueError."""
    with open(path, 'rb') as f:
        data = f.read()
    if len(data) < 100:
        raise ValueError('%s: %d bytes, not an XWD file' % (path, len(data)))
    h = np.frombuffer(data, dtype='>u4', count=25)
    header_size, version, depth, width, height = int(h[0]), int(h[1]), int(h[3]), int(h[4]), int(h[5])
    byte_order, bpp, bpl = int(h[7]), int(h[11]), int(h[12])
    masks, ncolors = (int(h[14]), int(h[15]), int(h[16])), int(h[19])
    if version != 7 or bpp != 32 or depth < 24:
        raise ValueError('%s: XWD version %d, %d bits per pixel, depth %d: need version 7, 32 bpp, depth 24'
                         % (path, version, bpp, depth))
    offset = header_size + 12 * ncolors
    if len(data) < offset + bpl * height:
        raise ValueError('%s: truncated (%d bytes, need %d)' % (path, len(data), offset + bpl * height))
    words = np.frombuffer(data, dtype='<u4' if byte_order == 0 else '>u4', count=(bpl // 4) * height,
                          offset=offset).reshape(height, bpl // 4)[:, :width]
    out = np.empty((height, width, 3), np.uint8)
    for i, m in enumerate(masks):
        shift = (m & -m).bit_length() - 1
        out[..., i] = (words & m) >> shift
    return out


def save_png(img, path):
    """Writes img to path atomically (a temporary file in the same directory, then a rename)."""
    import matplotlib
    matplotlib.use('Agg')
    import matplotlib.image
    d = os.path.dirname(os.path.abspath(path))
    os.makedirs(d, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix='.rviz_screenshot-', suffix='.png', dir=d)
    os.close(fd)
    try:
        matplotlib.image.imsave(tmp, img, format='png')
        os.chmod(tmp, 0o644)
        os.replace(tmp, path)
    except BaseException:
        os.unlink(tmp)
        raise


def error_lines(log_path):
    try:
        with open(log_path, errors='replace') as f:
            lines = [ANSI.sub('', ln).rstrip() for ln in f]
        return [ln for ln in lines if ERROR_LINE.match(ln)]
    except OSError:
        return []


def tail(path, n=15):
    try:
        with open(path, errors='replace') as f:
            return ''.join(f.readlines()[-n:])
    except OSError:
        return ''


# ---- processes --------------------------------------------------------------------------------

def start_xvfb(width, height, fbdir, log):
    """Starts Xvfb on a free display (-displayfd picks it); returns (process, display number)."""
    r, w = os.pipe()
    try:
        proc = subprocess.Popen(['Xvfb', '-displayfd', str(w), '-screen', '0', '%dx%dx24' % (width, height),
                                 '-fbdir', fbdir, '-nolisten', 'tcp', '-nocursor', '+extension', 'GLX', '+render',
                                 '-noreset'],
                                pass_fds=(w,), stdout=log, stderr=subprocess.STDOUT, start_new_session=True)
    except OSError as e:
        fail('cannot start Xvfb (Debian package xvfb): %s' % e)
    os.close(w)
    buf = b''
    deadline = time.monotonic() + 10.0
    while b'\n' not in buf and time.monotonic() < deadline and proc.poll() is None:
        ready, _, _ = select.select([r], [], [], 0.2)
        if ready:
            chunk = os.read(r, 16)
            if not chunk:
                break
            buf += chunk
    os.close(r)
    if b'\n' not in buf:
        stop(proc, signal.SIGTERM)
        return None, None
    return proc, int(buf.strip())


def stop(proc, sig, wait=5.0):
    if proc is None or proc.poll() is not None:
        return
    try:
        os.killpg(proc.pid, sig)
        proc.wait(wait)
    except subprocess.TimeoutExpired:
        os.killpg(proc.pid, signal.SIGKILL)
        proc.wait(2.0)
    except ProcessLookupError:
        pass


def not_receiving(master, node, topics):
    """The topics of `topics` that `node` does not receive yet: not subscribed, or a topic with
    publishers that `node` has no connection to yet (all of them when the master or the node
    does not answer). A topic nobody publishes counts as received once subscribed."""
    try:
        pubs, subs, _ = master.getSystemState()
        subscribed = {t for t, nodes in subs if node in nodes}
        published = {t for t, nodes in pubs if nodes}
        pending = [t for t in topics if t not in subscribed or t in published]
        if not pending or any(t not in subscribed for t in pending):
            return pending
        # rviz's own view of its connections: [id, peer, direction, transport, topic, connected, ...]
        code, _, bus = xmlrpc.client.ServerProxy(master.lookupNode(node)).getBusInfo('/rviz_screenshot')
        connected = {c[4] for c in bus if code == 1 and len(c) > 5 and c[2] == 'i' and c[5]}
        return [t for t in pending if t not in connected]
    except Exception:  # noqa: B902 (any master or node failure means "not yet")
        return list(topics)


def main(argv):
    try:
        import rospkg
        default_config = os.path.join(rospkg.RosPack().get_path('launch_scripts'), 'rviz', 'pr2_demo.rviz')
    except Exception:  # noqa: B902 (no ROS package path: the user names the config)
        default_config = None
    results = os.environ.get('TBNPB_RESULTS', 'results')
    ap = argparse.ArgumentParser(description='Screenshot of rviz under Xvfb, against the running master.')
    ap.add_argument('--config', default=default_config, help='rviz config (default: launch_scripts/rviz/pr2_demo.rviz)')
    ap.add_argument('--output', default=os.path.join(results, 'rviz', 'demo.png'),
                    help='PNG to write (default $TBNPB_RESULTS/rviz/demo.png, or results/rviz/demo.png)')
    ap.add_argument('--settle', type=float, default=3.0,
                    help='seconds to wait after the displays came up before the shot (default 3)')
    ap.add_argument('--timeout', type=float, default=60.0,
                    help='give up when the displays are not up after this many seconds (default 60)')
    ap.add_argument('--size', default='', help='screen WxH (default: the config\'s Window Geometry, else 1200x800)')
    ap.add_argument('--log', default='', help='file for rviz\'s output (default: in the temporary directory)')
    ap.add_argument('--name', default='rviz_screenshot_%d' % os.getpid(), help='rviz node name')
    ap.add_argument('--keep', action='store_true', help='keep the temporary directory (Xvfb screen, logs)')
    args = ap.parse_args(argv)

    if not args.config or not os.path.isfile(args.config):
        fail('no rviz config %r' % args.config)
    import yaml
    try:
        with open(args.config) as f:
            cfg = yaml.safe_load(f) or {}
    except (OSError, yaml.YAMLError) as e:
        fail('cannot read the rviz config %s: %s' % (args.config, e))
    if not isinstance(cfg, dict):
        fail('%s is not an rviz config (not a YAML mapping)' % args.config)
    width, height = config_size(cfg)
    if args.size:
        try:
            width, height = (int(v) for v in args.size.lower().split('x'))
        except ValueError:
            fail('--size %r: need WxH' % args.size)
    topics = config_topics(cfg)
    if not (args.settle >= 0 and args.timeout > 0):
        fail('need --settle >= 0 and --timeout > 0')

    import rosgraph
    master = rosgraph.Master('/rviz_screenshot')
    try:
        master.getPid()
    except Exception as e:  # noqa: B902 (socket errors, ...)
        fail('no ROS master at %s (%s): start the graph first' % (rosgraph.get_master_uri(), e))

    tmp = tempfile.mkdtemp(prefix='rviz_screenshot-')
    log_path = args.log or os.path.join(tmp, 'rviz.log')
    xvfb = rviz = None
    ok = False
    try:
        with open(os.path.join(tmp, 'xvfb.log'), 'w') as xlog:
            xvfb, display = start_xvfb(width, height, tmp, xlog)
        if xvfb is None:
            raise RuntimeError('Xvfb did not start:\n' + tail(os.path.join(tmp, 'xvfb.log')))
        env = dict(os.environ, DISPLAY=':%d' % display, LIBGL_ALWAYS_SOFTWARE='1', QT_X11_NO_MITSHM='1')
        env.pop('XAUTHORITY', None)
        node = '/' + args.name.lstrip('/')
        with open(log_path, 'w') as rlog:
            rviz = subprocess.Popen(['rviz', '-d', args.config, '__name:=' + node.lstrip('/')], env=env,
                                    stdout=rlog, stderr=subprocess.STDOUT, stdin=subprocess.DEVNULL,
                                    start_new_session=True)
        screen = os.path.join(tmp, 'Xvfb_screen0')
        t0 = time.monotonic()
        up_at = None
        img = None
        while True:
            if rviz.poll() is not None:
                raise RuntimeError('rviz exited with code %d before the shot; its output (%s):\n%s'
                                   % (rviz.returncode, log_path, tail(log_path)))
            errors = error_lines(log_path)
            if errors:
                raise RuntimeError('rviz logged errors (%s):\n%s' % (log_path, '\n'.join(errors)))
            now = time.monotonic()
            if up_at is None:
                missing = not_receiving(master, node, topics)
                drawn = False
                if not missing:
                    try:
                        frame = read_xwd(screen)
                        drawn = int(frame.reshape(-1, 3).std(axis=0).max()) > 0  # not one uniform colour
                    except (OSError, ValueError):
                        pass
                if not missing and drawn:
                    up_at = now
                elif now - t0 > args.timeout:
                    raise RuntimeError('rviz not up after %.0f s: %s' % (
                        args.timeout, 'not receiving ' + ', '.join(missing) if missing else 'nothing drawn'))
            elif now - up_at >= args.settle:
                img = read_xwd(screen)
                break
            time.sleep(0.2)
        # errors logged while the last frame was drawn count too
        errors = error_lines(log_path)
        if errors:
            raise RuntimeError('rviz logged errors (%s):\n%s' % (log_path, '\n'.join(errors)))
        save_png(img, args.output)
        ok = True
    except RuntimeError as e:
        sys.stderr.write('rviz_screenshot: error: %s\n' % e)
    finally:
        stop(rviz, signal.SIGINT)
        stop(xvfb, signal.SIGTERM)
        if args.keep:
            sys.stderr.write('rviz_screenshot: Xvfb screen and logs kept in %s\n' % tmp)
        elif not ok and not args.log:  # rviz's log is in tmp: keep it, without the 4 MB screen
            try:
                os.unlink(os.path.join(tmp, 'Xvfb_screen0'))
            except OSError:
                pass
            sys.stderr.write('rviz_screenshot: logs kept in %s\n' % tmp)
        else:
            shutil.rmtree(tmp, ignore_errors=True)
    if not ok:
        return 1
    bg = img.reshape(-1, 3)
    colours, counts = np.unique(bg, axis=0, return_counts=True)
    print('rviz_screenshot: wrote %s (%dx%d, %s; displays up after %.1f s, shot %.1f s later; %.0f %% of the pixels '
          'differ from the most common colour)' % (args.output, img.shape[1], img.shape[0],
                                                   os.path.basename(args.config), up_at - t0, args.settle,
                                                   100.0 * (1.0 - counts.max() / bg.shape[0])))
    return 0


def run():
    """The entry point of scripts/rviz_screenshot."""
    import rospy
    sys.exit(main(rospy.myargv(sys.argv)[1:]))
