"""A crash-safe store of a design sweep's completed chunks (Parquet files in a folder).

A sweep is a fixed list of chunks (the sampled designs split every ``chunk_size``); each
chunk's metrics are independent of the others. The store is a folder holding

- ``sweep.json``: the sweep's fingerprint (model, parameter set and its content hash,
  gear, engine and its harmonics, operating point, DOF, speed range, design space,
  sampling, seed, number of designs, chunk size, fixed values, dctvib version), written
  once;
- ``chunk-000012.parquet``: the metrics of chunk 12, one column per metric, written to a
  temporary name, flushed to disk and renamed, so a file of that name is complete.
  Its Parquet key-value metadata holds the chunk index, its number of designs and a
  SHA-256 of the metric bytes.

On resume every chunk file is read back and its checksum verified; one that does not
parse, has the wrong shape or checksum (a corrupt or partially written file) is deleted
and its chunk recomputed, never used. Leftover temporary files of a killed writer are
removed. A store of another sweep is refused, naming what differs.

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

from ...errors import InputError
from ...files import atomic_write

__all__ = ["ChunkStore", "MANIFEST"]

MANIFEST = "sweep.json"
_PREFIX = "chunk-"


def _checksum(index: int, metrics: dict[str, np.ndarray]) -> str:
    h = hashlib.sha256(f"chunk {index}\n".encode())
    for k in sorted(metrics):
        a = np.ascontiguousarray(metrics[k], dtype=float)
        h.update(f"{k} {a.shape}\n".encode())
        h.update(a.tobytes())
    return h.hexdigest()


def _describe(value) -> str:
    text = json.dumps(value, sort_keys=True, default=str)
    return text if len(text) <= 80 else text[:77] + "..."


class ChunkStore:
    """The chunk store of one sweep in folder ``path``.

    Use :meth:`open`; then :meth:`completed`, :meth:`read`, :meth:`write`.
    """

    def __init__(self, path: Path, fingerprint: dict, n_chunks: int):
        self.path = Path(path)
        self.fingerprint = fingerprint
        self.n_chunks = int(n_chunks)

    # -- opening -----------------------------------------------------------------------
    @classmethod
    def open(cls, path, fingerprint: dict, n_chunks: int, resume: bool) -> ChunkStore:
        """Create the store, or (``resume``) reopen one of the same sweep.

        Raises
        ------
        InputError
            ``--store`` if the folder exists but is not a store, or is a store and
            ``resume`` is False; ``--resume`` if the store holds another sweep (naming
            the first field that differs and both values).
        """
        path = Path(path)
        fingerprint = json.loads(json.dumps(fingerprint, sort_keys=True, default=str))
        manifest = path / MANIFEST
        if path.exists() and not path.is_dir():
            raise InputError("exists and is not a directory", field="--store",
                             value=str(path))
        if manifest.exists():
            if not resume:
                raise InputError("a sweep store already exists here: pass --resume to "
                                 "continue it, or choose another folder", field="--store",
                                 value=str(path))
            try:
                stored = json.loads(manifest.read_text(encoding="utf-8"))
            except (OSError, ValueError):
                raise InputError("the store's sweep.json is unreadable", field="--store",
                                 value=str(path)) from None
            for key in sorted(set(stored) | set(fingerprint)):
                if stored.get(key) != fingerprint.get(key):
                    raise InputError(
                        f"the store holds another sweep: its {key} is "
                        f"{_describe(stored.get(key))}, this run's is "
                        f"{_describe(fingerprint.get(key))}", field="--resume", value=key)
        else:
            if path.exists() and any(path.iterdir()):
                raise InputError("exists, is not empty and holds no sweep store",
                                 field="--store", value=str(path))
            if not (path.parent if str(path.parent) else Path(".")).is_dir():
                raise InputError("parent directory does not exist", field="--store",
                                 value=str(path))
            path.mkdir(exist_ok=True)
            text = json.dumps(fingerprint, indent=1, sort_keys=True)
            atomic_write(manifest, lambda tmp: Path(tmp).write_text(text, encoding="utf-8"),
                         field="--store")
        store = cls(path, fingerprint, n_chunks)
        store._remove_temporaries()
        return store

    def _remove_temporaries(self) -> None:
        for p in self.path.iterdir():  # a killed writer's temporary files (never renamed)
            if p.name.startswith("." + _PREFIX) or p.name.startswith("." + MANIFEST):
                p.unlink(missing_ok=True)

    # -- chunks ------------------------------------------------------------------------
    def chunk_path(self, index: int) -> Path:
        """File of chunk ``index``."""
        return self.path / f"{_PREFIX}{index:06d}.parquet"

    def completed(self, sizes: list[int]) -> dict[int, dict[str, np.ndarray]]:
        """The verified chunks: index -> metrics. Corrupt files are deleted (recomputed).

        ``sizes`` are the expected numbers of designs per chunk.
        """
        out = {}
        for i in range(self.n_chunks):
            p = self.chunk_path(i)
            if not p.exists():
                continue
            data = self.read(i, sizes[i])
            if data is None:
                p.unlink(missing_ok=True)
            else:
                out[i] = data
        return out

    def read(self, index: int, size: int) -> dict[str, np.ndarray] | None:
        """Metrics of chunk ``index`` if its file is complete and its checksum right."""
        import pyarrow.parquet as pq

        try:
            table = pq.read_table(self.chunk_path(index))
            meta = table.schema.metadata or {}
            if int(meta.get(b"dctvib_chunk", b"-1")) != index or table.num_rows != size:
                return None
            data = {name: table.column(name).to_numpy().astype(float, copy=True)
                    for name in table.column_names}
            if meta.get(b"dctvib_sha256", b"").decode() != _checksum(index, data):
                return None
            return data
        except Exception:  # noqa: BLE001 - any unreadable file is a corrupt chunk
            return None

    def write(self, index: int, metrics: dict[str, np.ndarray]) -> None:
        """Write chunk ``index`` atomically (temporary file, fsync, rename)."""
        import pyarrow as pa
        import pyarrow.parquet as pq

        cols = {k: np.ascontiguousarray(v, dtype=float) for k, v in metrics.items()}
        table = pa.table(cols).replace_schema_metadata({
            "dctvib_chunk": str(index), "dctvib_sha256": _checksum(index, cols)})

        def put(tmp):
            with open(tmp, "wb") as f:
                pq.write_table(table, f)
                f.flush()
                os.fsync(f.fileno())

        atomic_write(self.chunk_path(index), put, field="--store")
