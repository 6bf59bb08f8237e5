"""A crash-safe store of a design sweep's completed chunks (Parquet files in a folder).

A sweep is a fixed list of chunks (the sampled designs split every ``chunk_size``); each
chunk's metrics are independent of the others. The store is a folder holding

- ``sweep.json``: the sweep's fingerprint (model, parameter set and its content hash,
  gear, engine and its harmonics, operating point, DOF, speed range, design space,
  sampling, seed, number of designs, chunk size, fixed values, dctvib version and a
  SHA-256 of the code computing the metrics), written once;
- ``chunk-000012.parquet``: the metrics of chunk 12, one column per metric, written to a
  temporary name, flushed to disk and renamed, so a file of that name is complete.
  Its Parquet key-value metadata holds the chunk index, the sweep's id (the SHA-256 of
  the fingerprint of ``sweep.json``), a SHA-256 of the index, that id and the metric
  bytes (a chunk is bound to its sweep, not only to its place), and a summary of the
  fingerprint to name what differs (a value longer than 400 characters of JSON, such as
  the parameter values or per-speed engine harmonics, by a digest: a chunk does not
  carry the whole fingerprint, which can be many times its metrics).

On resume every chunk file is read back and its checksum verified; one that does not
parse, has the wrong shape, index or checksum (a corrupt or partially written file) is
deleted and its chunk recomputed, never used. A complete chunk of another sweep (copied
in from a store of the same shape, say with another seed) is refused, naming the file and
what differs: it is not this store's to delete, and its presence means stores were mixed
up, which a silent recomputation would hide. Leftover temporary files of a killed writer
are removed (the stale ones of :func:`dctvib.files.remove_stale_temporaries`: a live
writer's, another process resuming the store, stays). A store of another sweep is
refused, naming what differs; ``resume`` of a folder that holds no store is refused too
(nothing to continue).

Why Parquet: the unit of work is a chunk (a table of one row per design and one column
per metric, written once, read whole), which is what a Parquet file is; pyarrow's
reader validates the file structure and is also what pandas uses for Parquet.
"""

from __future__ import annotations

import hashlib
import json
import os
from pathlib import Path

import numpy as np

from ...errors import DctvibError, InputError
from ...files import atomic_write

__all__ = ["ChunkStore", "ForeignChunk", "MANIFEST"]

MANIFEST = "sweep.json"
_PREFIX = "chunk-"


def _canonical(value) -> str:
    """A fingerprint (or one of its values) as compact JSON, keys sorted: what is hashed."""
    return json.dumps(value, sort_keys=True, separators=(",", ":"))


def _plain(value):
    """``value`` with every integral float as an int (500.0 as 500, -0.0 as 0): equal
    fingerprints (``==``, as the manifest is compared) give equal JSON, and so one id."""
    if isinstance(value, dict):
        return {k: _plain(v) for k, v in value.items()}
    if isinstance(value, list):
        return [_plain(v) for v in value]
    if isinstance(value, float) and value.is_integer():
        return int(value)
    return value


def _sweep_id(fingerprint: dict) -> str:
    """The SHA-256 of the fingerprint: what binds a chunk to its sweep."""
    return hashlib.sha256(_canonical(_plain(fingerprint)).encode()).hexdigest()


def _summary(fingerprint: dict) -> dict:
    """The fingerprint with every value longer than 400 characters of JSON replaced by
    ``sha256:`` and 16 hex digits of its digest: what a chunk carries to name a
    difference (short whatever the number of speeds or parameters)."""
    out = {}
    for key, value in fingerprint.items():
        text = _canonical(_plain(value))
        out[key] = value if len(text) <= 400 else \
            "sha256:" + hashlib.sha256(text.encode()).hexdigest()[:16]
    return out


def _checksum(index: int, sweep_id: str, metrics: dict[str, np.ndarray]) -> str:
    h = hashlib.sha256(f"chunk {index}\nsweep {sweep_id}\n".encode())
    for k in sorted(metrics):
        a = np.ascontiguousarray(metrics[k], dtype=float)
        h.update(f"{k} {a.shape}\n".encode())
        h.update(a.tobytes())
    return h.hexdigest()


def _describe(value) -> str:
    text = json.dumps(value, sort_keys=True, default=str)
    return text if len(text) <= 80 else text[:77] + "..."


def _first_difference(stored: dict, fingerprint: dict, ours: str = "this run's"
                      ) -> tuple[str, str] | None:
    """The first key (sorted) whose values differ, and ``its KEY is A, <ours> is B``."""
    for key in sorted(set(stored) | set(fingerprint)):
        if stored.get(key) != fingerprint.get(key):
            return key, (f"its {key} is {_describe(stored.get(key))}, {ours} is "
                         f"{_describe(fingerprint.get(key))}")
    return None


class ForeignChunk(InputError):
    """A complete chunk file of another sweep sits in the store (refused, never used nor
    deleted)."""


def _os_error(exc: OSError, what: str, path) -> InputError:
    """An OS error on the store as one line naming ``--store`` and the path."""
    return InputError(f"{what}: {exc.strerror or exc}", field="--store", value=str(path))


class ChunkStore:
    """The chunk store of one sweep in folder ``path``.

    Use :meth:`open`; then :meth:`completed`, :meth:`read`, :meth:`write`.
    """

    def __init__(self, path: Path, fingerprint: dict, n_chunks: int):
        self.path = Path(path)
        self.fingerprint = fingerprint
        self.sweep_id = _sweep_id(fingerprint)
        self.n_chunks = int(n_chunks)

    # -- opening -----------------------------------------------------------------------
    @classmethod
    def open(cls, path, fingerprint: dict, n_chunks: int, resume: bool) -> ChunkStore:
        """Create the store, or (``resume``) reopen one of the same sweep.

        Raises
        ------
        InputError
            ``--store`` if the folder exists but is not a store, or is a store and
            ``resume`` is False, or (``resume``) holds no store, or the file system
            refuses it (a dangling link, a folder that cannot be made, ...); ``--resume``
            if the store holds another sweep (naming the first field that differs and
            both values).
        """
        path = Path(path)
        fingerprint = json.loads(json.dumps(fingerprint, sort_keys=True, default=str))
        try:
            return cls._open(path, fingerprint, n_chunks, resume)
        except DctvibError:
            raise
        except OSError as exc:
            raise _os_error(exc, "cannot use the folder", path) from None

    @classmethod
    def _open(cls, path: Path, fingerprint: dict, n_chunks: int, resume: bool
              ) -> ChunkStore:
        manifest = path / MANIFEST
        if path.is_symlink() and not path.exists():
            raise InputError(f"a symbolic link to {os.readlink(path)!r}, which does not "
                             "exist", field="--store", value=str(path))
        if path.exists() and not path.is_dir():
            raise InputError("exists and is not a directory", field="--store",
                             value=str(path))
        if manifest.exists() or manifest.is_symlink():
            if not resume:
                raise InputError("a sweep store already exists here: pass --resume to "
                                 "continue it, or choose another folder", field="--store",
                                 value=str(path))
            stored = cls._read_manifest(path)
            differs = _first_difference(stored, fingerprint)
            if differs is not None and "code" not in stored:
                raise InputError("the store was made by an earlier dctvib, whose stores "
                                 "carry no code fingerprint: start the sweep in a new "
                                 "folder", field="--store", value=str(path))
            if differs is not None:
                raise InputError(f"the store holds another sweep: {differs[1]}",
                                 field="--resume", value=differs[0])
            # equal, but perhaps spelled otherwise (500 and 500.0): the store's own
            # fingerprint is the identity its chunks were written with
            fingerprint = stored
        elif resume:
            what = "the folder holds no sweep.json" if path.is_dir() else \
                "no such folder"
            raise InputError(f"no sweep store to resume ({what}): leave out --resume to "
                             "start the sweep", field="--store", value=str(path))
        else:
            if path.exists():  # a run killed while writing sweep.json left its temporary
                from ...files import remove_stale_temporaries

                remove_stale_temporaries(path)
            if path.exists() and any(path.iterdir()):
                raise InputError("exists, is not empty and holds no sweep store",
                                 field="--store", value=str(path))
            if not (path.parent if str(path.parent) else Path(".")).is_dir():
                raise InputError("parent directory does not exist", field="--store",
                                 value=str(path))
            try:
                path.mkdir(exist_ok=True)
            except OSError as exc:
                raise _os_error(exc, "cannot create the folder", path) from None
            text = json.dumps(fingerprint, indent=1, sort_keys=True)
            atomic_write(manifest, lambda tmp: Path(tmp).write_text(text, encoding="utf-8"),
                         field="--store")
        return cls(path, fingerprint, n_chunks)

    @staticmethod
    def _read_manifest(path: Path) -> dict:
        """The fingerprint in ``sweep.json``: a JSON object, else refused."""
        from ...files import read_text_limited

        try:
            stored = json.loads(read_text_limited(path / MANIFEST, "--store"))
        except (OSError, ValueError, RecursionError):
            stored = None
        if not isinstance(stored, dict):
            raise InputError("the store's sweep.json is unreadable or not a sweep's "
                             "fingerprint (a JSON object)", field="--store",
                             value=str(path))
        return stored

    def _remove_temporaries(self) -> None:
        """A killed writer's temporary files (never renamed): only the stale ones of
        :func:`dctvib.files.remove_stale_temporaries`, never a live writer's (another
        process resuming this store) nor a user's file (``.sweep.json.swp``)."""
        from ...files import remove_stale_temporaries

        remove_stale_temporaries(self.path)

    # -- chunks ------------------------------------------------------------------------
    def chunk_path(self, index: int) -> Path:
        """File of chunk ``index``."""
        return self.path / f"{_PREFIX}{index:06d}.parquet"

    def completed(self, sizes: list[int]) -> dict[int, dict[str, np.ndarray]]:
        """The verified chunks: index -> metrics. Corrupt files are deleted (recomputed),
        and a killed writer's temporaries, once every chunk file has been checked.

        ``sizes`` are the expected numbers of designs per chunk.

        Raises
        ------
        InputError
            ``--store`` naming the chunk file: a complete chunk of another sweep, or not
            a regular file (a folder of a chunk's name), or one the file system refuses;
            nothing in the store is changed then.
        """
        out, corrupt = {}, []
        for i in range(self.n_chunks):
            p = self.chunk_path(i)
            try:
                if not (p.exists() or p.is_symlink()):
                    continue
                if p.is_symlink() or not p.is_file():
                    raise InputError("not a regular file (a chunk's name in the store is "
                                     "taken): move it away, then resume", field="--store",
                                     value=str(p))
                data = self.read(i, sizes[i])
            except OSError as exc:
                raise _os_error(exc, "cannot read the chunk file", p) from None
            if data is None:
                corrupt.append(p)
            else:
                out[i] = data
        try:
            for p in corrupt:
                p.unlink(missing_ok=True)
            self._remove_temporaries()
        except OSError as exc:
            raise _os_error(exc, "cannot remove a corrupt chunk file", self.path) from None
        return out

    def read(self, index: int, size: int) -> dict[str, np.ndarray] | None:
        """Metrics of chunk ``index`` if its file is complete, of this sweep, and its
        checksum right; None if it is not (corrupt).

        Raises
        ------
        ForeignChunk
            A complete chunk (its checksum right) of another sweep.
        """
        import pyarrow.parquet as pq

        try:
            table = pq.read_table(self.chunk_path(index))
            meta = table.schema.metadata or {}
            data = {name: table.column(name).to_numpy().astype(float, copy=True)
                    for name in table.column_names}
            sweep = meta.get(b"dctvib_sweep_id", b"").decode()
            claimed = int(meta.get(b"dctvib_chunk", b"-1"))
            if meta.get(b"dctvib_sha256", b"").decode() != _checksum(claimed, sweep, data):
                return None
            theirs = json.loads(meta.get(b"dctvib_sweep", b"null").decode())
        except Exception:  # noqa: BLE001 - any unreadable file is a corrupt chunk
            return None
        if sweep != self.sweep_id:
            differs = _first_difference(theirs, _summary(self.fingerprint), "this store's") \
                if isinstance(theirs, dict) else None
            raise ForeignChunk(
                "a chunk of another sweep" + (f" ({differs[1]})" if differs else "")
                + ": move it out of the store, then resume", field="--store",
                value=str(self.chunk_path(index)))
        if claimed != index or table.num_rows != size:
            return None
        return data

    def write(self, index: int, metrics: dict[str, np.ndarray]) -> None:
        """Write chunk ``index`` atomically (temporary file, fsync, rename)."""
        import pyarrow as pa
        import pyarrow.parquet as pq

        cols = {k: np.ascontiguousarray(v, dtype=float) for k, v in metrics.items()}
        table = pa.table(cols).replace_schema_metadata({
            "dctvib_chunk": str(index), "dctvib_sweep_id": self.sweep_id,
            "dctvib_sweep": _canonical(_summary(self.fingerprint)),
            "dctvib_sha256": _checksum(index, self.sweep_id, cols)})

        def put(tmp):
            with open(tmp, "wb") as f:
                pq.write_table(table, f)
                f.flush()
                os.fsync(f.fileno())

        atomic_write(self.chunk_path(index), put, field="--store")
