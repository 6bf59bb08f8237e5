"""Atomic file output: write to a temporary file beside the target, then rename.

A failed or interrupted write never leaves a half-written file, and an earlier file of
the same name stays intact. Used by the result objects and the command line.

A process killed while writing (``kill -9``, a power cut) leaves its temporary file
behind. Temporaries are named ``.NAME.dctvib-tmp-XXXXXXXX.SUFFIX`` and locked (``flock``)
by their writer until the rename; the first write into a folder removes the ones there
that are stale: that exact pattern, a regular file of this user, last modified before
this process loaded this module, and not locked by a live writer (the lock goes with the
writer's process, however it ends; the age closes the moment between a writer's creating
its file and locking it). Nothing else is ever removed: a file that merely looks similar
(another pattern, a link, a folder, another user's, a newer one) stays. Temporaries of
earlier dctvib (``.NAME.XXXXXXXX.SUFFIX``) cannot be told from a user's files and are
left alone.
"""

from __future__ import annotations

import os
import re
import stat
import tempfile
import time
from collections.abc import Callable
from pathlib import Path

from .errors import InputError, OutputError

try:
    import fcntl
except ImportError:  # pragma: no cover - not POSIX: temporaries are not cleaned up
    fcntl = None

__all__ = ["atomic_write", "refuse_directory_name", "read_text_limited", "load_toml",
           "MAX_INPUT_BYTES", "check_file_name", "remove_stale_temporaries", "TEMP_MARK"]

#: Largest input file read (parameter, engine, damper, synchronizer, actuator files).
MAX_INPUT_BYTES = 8 * 1024 * 1024

#: What names a temporary file of :func:`atomic_write` (``.NAME`` + this + 8 random
#: characters of :func:`tempfile.mkstemp` + the target's suffix).
TEMP_MARK = ".dctvib-tmp-"
_TEMP_NAME = re.compile(r"^\..*" + re.escape(TEMP_MARK) + r"[a-z0-9_]{8}(\.[^.]*)?$",
                        re.DOTALL)
_RANDOM = 8
#: Temporaries modified before this moment (this module's import) are from an earlier
#: process.
_STARTED = time.time()
_cleaned: set[str] = set()


def _name_max(folder: Path) -> int:
    try:
        return int(os.pathconf(folder, "PC_NAME_MAX"))
    except (OSError, ValueError):
        return 255


def check_file_name(path: str | Path, field: str) -> None:
    """Refuse an output name longer than its folder's file system allows (``NAME_MAX``
    bytes, usually 255), before any work.

    Raises
    ------
    InputError
        Naming ``field`` and the path.
    """
    p = Path(path)
    limit = _name_max(p.parent if str(p.parent) else Path("."))
    if len(os.fsencode(p.name)) > limit:
        raise InputError(f"file name too long ({len(os.fsencode(p.name))} bytes; at most "
                         f"{limit} here)", field=field, value=str(path))


def _temp_prefix(path: Path) -> str:
    """``.NAME`` + :data:`TEMP_MARK`, NAME cut short so that the temporary's name fits
    the folder's ``NAME_MAX`` even when the target's only just does."""
    room = _name_max(path.parent) - len(os.fsencode(TEMP_MARK + path.suffix)) - _RANDOM - 1
    return "." + os.fsdecode(os.fsencode(path.name)[:max(room, 1)]) + TEMP_MARK


def remove_stale_temporaries(folder: str | Path) -> list[str]:
    """Remove the stale temporaries of killed writers in ``folder`` (module docstring),
    once per folder and process; the names removed. Errors are ignored (a file that
    cannot be examined is left alone)."""
    key = os.path.realpath(folder)
    if fcntl is None or key in _cleaned:
        return []
    _cleaned.add(key)
    removed = []
    try:
        with os.scandir(folder) as entries:
            names = [e.name for e in entries if _TEMP_NAME.match(e.name)]
    except OSError:
        return []
    for name in names:
        try:
            if _remove_if_stale(os.path.join(folder, name)):
                removed.append(name)
        except OSError:
            pass
    return removed


def _remove_if_stale(path: str) -> bool:
    st = os.lstat(path)
    if not stat.S_ISREG(st.st_mode) or st.st_uid != os.getuid() or st.st_mtime >= _STARTED:
        return False
    fd = os.open(path, os.O_RDONLY | os.O_NOFOLLOW | os.O_NONBLOCK)
    try:
        if (os.fstat(fd).st_ino, os.fstat(fd).st_dev) != (st.st_ino, st.st_dev):
            return False
        try:
            fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:  # its writer is alive
            return False
        now = os.lstat(path)
        if (now.st_ino, now.st_dev) != (st.st_ino, st.st_dev):
            return False
        os.unlink(path)
        return True
    finally:
        os.close(fd)


def _lock(fd: int) -> None:
    """Lock a temporary until its rename (a live writer's file is not stale). A file
    system that refuses locks (ENOLCK, EOPNOTSUPP: some network ones) costs the lock,
    not the write: there the cleaner's lock fails too, and it leaves every file alone."""
    if fcntl is None:
        return
    try:
        fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
    except OSError:
        pass


def refuse_directory_name(path, field: str) -> None:
    """Refuse an output name that ends in a slash (``out.csv/``): ``Path`` would drop
    the slash and a file would be written where the user named a directory.

    Raises
    ------
    InputError
        Naming ``field`` and the name as given.
    """
    if isinstance(path, str) and path.endswith(("/", "/.", os.sep)):
        raise InputError("names a directory (it ends in a slash): give a file name",
                         field=field, value=path)


def atomic_write(path: str | Path, write: Callable[[str], object],
                 field: str = "output") -> Path:
    """Call ``write(tmp_path)`` on a temporary file next to ``path``, then rename it.

    A symbolic link is written through (its target is replaced, the link kept); an
    existing target that is not a regular file (a directory, device, FIFO) is refused.
    The folder's stale temporaries of killed writers are removed first (module
    docstring).

    Raises
    ------
    InputError
        Naming ``field`` and the user's path if the name is empty or too long, the
        target's directory does not exist, or the target is not a regular file.
    OutputError
        (an ``OSError`` too) naming ``field`` and the user's path if the file system
        refuses the write (no space, no permission); the earlier file stays intact.
    """
    refuse_directory_name(path, field)
    path = Path(path)
    given = str(path)
    if not given.strip():
        raise InputError("an empty file name", field=field, value=given)
    if "\x00" in given:
        raise InputError("not a file name (it contains a NUL character)", field=field,
                         value=given)
    try:
        check_file_name(path, field)
        if path.is_symlink():
            # write through a link to its target, never replace the link itself
            path = Path(os.path.realpath(path))
            check_file_name(path, field)
        if path.exists() and not path.is_file():
            kind = "a directory" if path.is_dir() else "not a regular file (a device, " \
                "FIFO or socket)"
            raise InputError(f"is {kind}: dctvib replaces only regular files", field=field,
                             value=given)
        parent = path.parent if str(path.parent) else Path(".")
        if not parent.is_dir():
            raise InputError("directory does not exist", field=field, value=given)
        remove_stale_temporaries(parent)
        fd, tmp = tempfile.mkstemp(prefix=_temp_prefix(path), suffix=path.suffix,
                                   dir=parent)
    except OSError as exc:  # name the user's path, not the temporary file's
        raise InputError(f"cannot write: {exc.strerror or exc}", field=field,
                         value=given) from None
    try:
        _lock(fd)
        write(tmp)
        umask = os.umask(0)
        os.umask(umask)
        os.chmod(tmp, 0o666 & ~umask)  # as a plain open() would, not mkstemp's 0600
        os.replace(tmp, path)
    except OSError as exc:
        if os.path.exists(tmp):
            os.unlink(tmp)
        err = OutputError(f"cannot write: {exc.strerror or exc}", field=field, value=given)
        # as the OSError it replaces for a Python caller: errno, strerror, the user's path
        err.errno, err.strerror, err.filename = exc.errno, exc.strerror, given
        raise err from exc
    except BaseException:
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise
    finally:
        os.close(fd)
    return path


def read_text_limited(path: str | Path, field: str, limit: int | None = None) -> str:
    """Read a small UTF-8 text input file: only a regular file (never a FIFO, device or
    directory, which could block or never end), at most ``limit`` bytes
    (:data:`MAX_INPUT_BYTES`); a leading byte-order mark (a spreadsheet's "CSV UTF-8")
    is dropped, so that the first header name reads as written.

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
        return data.decode("utf-8-sig")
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
