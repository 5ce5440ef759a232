"""Atomic output files: written under a temporary name in the target's directory, then renamed.

A reader (or a resumed run) therefore sees either the previous file or the complete new one, never a
half-written file, whatever interrupts the writer. ``os.replace`` is atomic on POSIX and Windows when
both names are in one directory.
"""

from __future__ import annotations

import os
from contextlib import contextmanager
from pathlib import Path

__all__ = ["atomic_path", "check_output_dir"]


@contextmanager
def atomic_path(path):
    """Yield a temporary path beside ``path``; on success it is renamed to ``path``, on error removed.

    The temporary name keeps the suffix (writers that infer the format from it, e.g. matplotlib's
    ``savefig``, still work).

    Examples
    --------
    >>> import tempfile, pathlib
    >>> target = pathlib.Path(tempfile.mkdtemp()) / "out.txt"
    >>> with atomic_path(target) as tmp:
    ...     _ = tmp.write_text("done")
    >>> target.read_text()
    'done'
    """
    path = Path(path)
    tmp = path.with_name(f".{path.stem}.partial-{os.getpid()}{path.suffix}")
    try:
        yield tmp
        os.replace(tmp, path)
    finally:
        if tmp.exists():
            tmp.unlink()


def check_output_dir(path, option: str = "--out") -> Path:
    """Refuse an output directory that cannot be used, before any work is done.

    Parameters
    ----------
    path : path-like
        The directory; it may not exist yet (then its nearest existing parent must be a writable directory).
    option : str
        Name of the option the path came from, for the message.

    Returns
    -------
    Path

    Raises
    ------
    ValueError
        The path exists and is not a directory, or the directory (or the parent it would be made in) is
        not writable.
    """
    path = Path(path)
    if path.exists() and not path.is_dir():
        raise ValueError(f"{option}={str(path)!r} exists and is not a directory; give a directory for the outputs")
    probe = path
    while not probe.exists():
        probe = probe.parent
    if not probe.is_dir():
        raise ValueError(f"{option}={str(path)!r}: {str(probe)!r} is not a directory")
    if not os.access(probe, os.W_OK | os.X_OK):
        raise ValueError(f"{option}={str(path)!r}: directory {str(probe)!r} is not writable")
    return path
