"""Atomic file output: write to a temporary file beside the target, then rename.

A failed or interrupted write never leaves a half-written file, and an earlier file of
the same name stays intact. Used by the result objects and the command line.
"""

from __future__ import annotations

import os
import tempfile
from collections.abc import Callable
from pathlib import Path

from .errors import InputError

__all__ = ["atomic_write"]


def atomic_write(path: str | Path, write: Callable[[str], object],
                 field: str = "output") -> Path:
    """Call ``write(tmp_path)`` on a temporary file next to ``path``, then rename it.

    A symbolic link is written through (its target is replaced, the link kept); an
    existing target that is not a regular file (a directory, device, FIFO) is refused.

    Raises
    ------
    InputError
        Naming ``field`` and the user's path if the name is empty, the target's directory
        does not exist, or the target is not a regular file.
    """
    path = Path(path)
    given = str(path)
    if not given.strip():
        raise InputError("an empty file name", field=field, value=given)
    if path.is_symlink():
        # write through a link to its target, never replace the link itself
        path = Path(os.path.realpath(path))
    if path.exists() and not path.is_file():
        kind = "a directory" if path.is_dir() else "not a regular file (a device, FIFO or " \
            "socket)"
        raise InputError(f"is {kind}: dctvib replaces only regular files", field=field,
                         value=given)
    parent = path.parent if str(path.parent) else Path(".")
    if not parent.is_dir():
        raise InputError("directory does not exist", field=field, value=given)
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=path.suffix, dir=parent)
    os.close(fd)
    try:
        write(tmp)
        umask = os.umask(0)
        os.umask(umask)
        os.chmod(tmp, 0o666 & ~umask)  # as a plain open() would, not mkstemp's 0600
        os.replace(tmp, path)
    except BaseException:
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise
    return path
