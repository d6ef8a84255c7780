"""Writing result and data files so that a crash never leaves half of one behind."""
import contextlib
import json
import math
import os
import tempfile


@contextlib.contextmanager
def replacing(path):
    """Yield a temporary path beside `path`; on success it replaces `path`, on an exception it goes.

    For writers that open the file themselves (rosbag); `write_atomically` for file objects.
    """
    d = os.path.dirname(os.path.abspath(path))
    os.makedirs(d, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=d, prefix='.' + os.path.basename(path))
    os.close(fd)
    try:
        yield tmp
        os.chmod(tmp, 0o644)  # mkstemp creates 0600
        os.replace(tmp, path)
    except BaseException:
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise


def write_atomically(path, write, mode='w'):
    """Write `path` through a temporary file in the same directory, then rename it into place.

    `write(f)` fills the open temporary file; on any exception the temporary file is removed
    and `path` keeps its old contents.
    """
    with replacing(path) as tmp:
        with open(tmp, mode, **({'newline': ''} if 'b' not in mode else {})) as f:
            write(f)
            f.flush()
            os.fsync(f.fileno())


def _finite(value):
    """`value` with every non-finite float as None: strict JSON has no NaN or Infinity."""
    if isinstance(value, float):
        return value if math.isfinite(value) else None
    if isinstance(value, dict):
        return {k: _finite(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_finite(v) for v in value]
    return value


def write_json(path, data):
    """Write `data` as JSON to `path` atomically (write_atomically); NaN and Inf become null."""
    text = json.dumps(_finite(data), indent=2, allow_nan=False) + '\n'
    write_atomically(path, lambda f: f.write(text))
