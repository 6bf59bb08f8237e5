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

__all__ = ["atomic_write", "read_text_limited", "load_toml", "MAX_INPUT_BYTES"]

#: Largest input file read (parameter, engine, damper, synchronizer, actuator files).
MAX_INPUT_BYTES = 8 * 1024 * 1024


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
    if "\x00" in given:
        raise InputError("not a file name (it contains a NUL character)", field=field,
                         value=given)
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
    try:
        fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=path.suffix, dir=parent)
    except OSError as exc:  # name the user's path, not the temporary file's
        raise InputError(f"cannot write: {exc.strerror or exc}", field=field,
                         value=given) from None
    os.close(fd)
    try:
        write(tmp)
        umask = os.umask(0)
        os.umask(umask)
        os.chmod(tmp, 0o666 & ~umask)  # as a plain open() would, not mkstemp's 0600
        os.replace(tmp, path)
    except OSError as exc:
        if os.path.exists(tmp):
            os.unlink(tmp)
        if exc.filename in (tmp, None):  # name the user's path, not the temporary file
            exc.filename = given
        raise
    except BaseException:
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise
    return path


def read_text_limited(path: str | Path, field: str, limit: int | None = None) -> str:
    """Read a small UTF-8 text input file: only a regular file (never a FIFO, device or
    directory, which could block or never end), at most ``limit`` bytes
    (:data:`MAX_INPUT_BYTES`).

    Raises
    ------
    FileNotFoundError
        If there is no such file (the caller words the message).
    InputError
        Naming ``field`` and the path: not a regular file, too large, unreadable, or not
        UTF-8.
    """
    import stat

    limit = MAX_INPUT_BYTES if limit is None else int(limit)
    p = Path(path)
    try:
        st = os.stat(p)
    except FileNotFoundError:
        raise
    except OSError as exc:
        raise InputError(f"cannot read: {exc.strerror}", field=field, value=str(path)) from None
    except ValueError:  # a NUL character in the name
        raise InputError("not a file name (it contains a NUL character)", field=field,
                         value=str(path)) from None
    if not stat.S_ISREG(st.st_mode):
        raise InputError("not a regular file (a directory, FIFO or device is not read)",
                         field=field, value=str(path))
    if st.st_size > limit:
        raise InputError(f"larger than {limit} bytes", field=field, value=str(path))
    try:
        with open(p, "rb") as fh:
            data = fh.read(limit + 1)
    except OSError as exc:
        raise InputError(f"cannot read: {exc.strerror}", field=field, value=str(path)) from None
    if len(data) > limit:
        raise InputError(f"larger than {limit} bytes", field=field, value=str(path))
    try:
        return data.decode("utf-8")
    except UnicodeDecodeError:
        raise InputError("not UTF-8 text", field=field, value=str(path)) from None


def load_toml(path: str | Path, field: str, error: type[InputError] = InputError) -> dict:
    """Read and parse a small TOML input file (:func:`read_text_limited`: a regular file
    of at most :data:`MAX_INPUT_BYTES`).

    Raises
    ------
    FileNotFoundError
        If there is no such file (the caller words the message).
    InputError
        (or ``error``, a subclass) naming ``field`` and the path: not a regular file, too
        large, not UTF-8, malformed TOML, or nested too deeply to parse.
    """
    import tomllib

    try:
        text = read_text_limited(path, field)
    except FileNotFoundError:
        raise
    except InputError as exc:
        if error is InputError:
            raise
        raise error(exc.message, field=exc.field, value=exc.value) from None
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise error(f"malformed TOML: {exc}", field=field, value=str(path)) from None
    except RecursionError:
        data = None
    if data is None or nesting_depth(data) > MAX_NESTING:
        raise error(f"nested too deeply to read (more than {MAX_NESTING} arrays or tables "
                    "within each other)", field=field, value=str(path))
    return data


#: Deepest nesting of arrays and tables accepted in an input file (dctvib's files need 3).
MAX_NESTING = 16


def source_fingerprint(paths, skip: tuple[str, ...] = ()) -> str:
    """SHA-256 of installed dctvib sources: ``paths`` relative to the package (a folder
    stands for its ``*.py`` files, sorted), file names in ``skip`` left out; each file
    hashed as its name and bytes. Used to tell whether shipped results were computed by
    the code installed."""
    import hashlib
    from importlib import resources

    root = resources.files("dctvib")
    h = hashlib.sha256()
    for rel in paths:
        p = Path(str(root.joinpath(rel)))
        for f in sorted(p.glob("*.py")) if p.is_dir() else [p]:
            if f.name not in skip:
                h.update(f.name.encode() + f.read_bytes())
    return h.hexdigest()


def nesting_depth(obj) -> int:
    """Depth of nested dicts and lists in ``obj`` (0 for a scalar), without recursion."""
    deepest = 0
    stack = [(obj, 0)]
    while stack:
        item, d = stack.pop()
        if isinstance(item, dict | list):
            d += 1
            deepest = max(deepest, d)
            if d <= MAX_NESTING:  # deeper is refused anyway: stop counting
                stack.extend((v, d) for v in (item.values() if isinstance(item, dict)
                                             else item))
    return deepest
