"""Writing result and data files so that a crash never leaves half of one behind."""
import os
import tempfile


def write_atomically(path, write, mode='w'):
    """Write `path` through a temporary file in the same directory, then rename it into place.

    `write(f)` fills the open temporary file; on any exception the temporary file is removed
    and `path` keeps its old contents.
    """
    d = os.path.dirname(os.path.abspath(path))
    os.makedirs(d, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=d, prefix='.' + os.path.basename(path))
    try:
        with os.fdopen(fd, mode, **({'newline': ''} if 'b' not in mode else {})) as f:
            write(f)
            f.flush()
            os.fsync(f.fileno())
        os.chmod(tmp, 0o644)  # mkstemp creates 0600
        os.replace(tmp, path)
    except BaseException:
        os.unlink(tmp)
        raise
