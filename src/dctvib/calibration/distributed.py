"""Multi-start calibration in chunks, in-process or on a dask.distributed cluster.

The starts are fitted in fixed chunks of :data:`START_CHUNK` (:func:`.solver.fit_starts`
on each), in this process or one chunk per task on a cluster. The chunking is the same
either way, so every start sees the same batched arithmetic and the cluster's result equals
the in-process one (on the same numpy/BLAS, bit for bit).
"""

from __future__ import annotations

from contextlib import contextmanager

import numpy as np

from .solver import fit_starts

__all__ = ["START_CHUNK", "fit_chunked", "client_context"]

START_CHUNK = 16


@contextmanager
def client_context(scheduler):
    """A ``distributed.Client`` for ``scheduler``: an address (``local`` or
    ``tcp://HOST:PORT``, via :func:`dctvib.cluster.client_for`), a running ``Client``
    (used as is, not closed), or a cluster object such as ``LocalCluster`` (a client is
    opened on it and closed after).

    Raises
    ------
    InputError
        Bad address, distributed missing, no scheduler answering (see ``client_for``).
    """
    if isinstance(scheduler, str):
        from ..cluster import client_for

        with client_for(scheduler) as client:
            yield client
        return
    if hasattr(scheduler, "submit") and hasattr(scheduler, "gather"):
        yield scheduler
        return
    if hasattr(scheduler, "scheduler_address"):
        from distributed import Client

        client = Client(scheduler, set_as_default=False)
        try:
            yield client
        finally:
            client.close()
        return
    from ..errors import InputError

    raise InputError("give an address (local, tcp://HOST:PORT), a distributed.Client or a "
                     "cluster", field="scheduler", value=repr(scheduler))


def _fit(problem, z0, loss):
    return fit_starts(problem, z0, loss=loss)


def fit_chunked(problem, z0: np.ndarray, loss: str = "linear", scheduler=None,
                progress=None) -> tuple[np.ndarray, np.ndarray]:
    """:func:`.solver.fit_starts` over ``z0`` (S, n_var) in chunks of
    :data:`START_CHUNK`; ``scheduler`` None: in this process, else one task per chunk on
    the cluster (:func:`client_context`); ``progress(done, total)`` (starts) after each
    chunk. Returns end points and residuals, (S, ...)."""
    z0 = np.atleast_2d(z0)
    chunks = [z0[i:i + START_CHUNK] for i in range(0, len(z0), START_CHUNK)]
    if scheduler is None:
        parts = []
        for c in chunks:
            parts.append(_fit(problem, c, loss))
            if progress:
                progress(sum(len(p[0]) for p in parts), len(z0))
    else:
        with client_context(scheduler) as client:
            [prob] = client.scatter([problem], broadcast=True)
            futures = [client.submit(_fit, prob, c, loss, pure=False) for c in chunks]
            if progress:  # in submission order (each future waited for in turn)
                for k, f in enumerate(futures):
                    f.result()
                    progress(min((k + 1) * START_CHUNK, len(z0)), len(z0))
            parts = client.gather(futures)
    return (np.concatenate([p[0] for p in parts]), np.concatenate([p[1] for p in parts]))
