"""One BLAS thread for the harmonic balance's many small dense solves.

The harmonic balance solves thousands of dense systems of a few hundred unknowns
(``(2H+1) m``). Multi-threaded OpenBLAS gains nothing at that size and, on a machine
whose cores are busy, its threads wait for each other: a 258 x 258 solve measured
2.6 ms on one thread and 250 ms with the default two threads on the shared two-core
machine of issue 11 — the main reason a 200-speed sweep took minutes. The numerics run
with one BLAS thread (restored afterwards); a user's explicit ``OPENBLAS_NUM_THREADS``
or ``OMP_NUM_THREADS`` is respected. Without an OpenBLAS found this is a no-op.
"""

from __future__ import annotations

import ctypes
import functools
import glob
import os
from contextlib import contextmanager

__all__ = ["single_blas_thread", "with_single_blas_thread"]

_SET = ("scipy_openblas_set_num_threads64_", "scipy_openblas_set_num_threads",
        "openblas_set_num_threads64_", "openblas_set_num_threads")
_GET = ("scipy_openblas_get_num_threads64_", "scipy_openblas_get_num_threads",
        "openblas_get_num_threads64_", "openblas_get_num_threads")


@functools.cache
def _controls() -> tuple:
    """(get, set) function pairs of the OpenBLAS libraries numpy and scipy bundle."""
    import numpy

    site = os.path.dirname(os.path.dirname(numpy.__file__))
    out = []
    for path in sorted(glob.glob(os.path.join(site, "numpy.libs", "*openblas*"))
                       + glob.glob(os.path.join(site, "scipy.libs", "*openblas*"))):
        try:
            lib = ctypes.CDLL(path)  # already loaded by numpy/scipy: the same instance
        except OSError:
            continue
        get = next((getattr(lib, n) for n in _GET if hasattr(lib, n)), None)
        put = next((getattr(lib, n) for n in _SET if hasattr(lib, n)), None)
        if get is not None and put is not None:
            get.restype = ctypes.c_int
            out.append((get, put))
    return tuple(out)


@contextmanager
def single_blas_thread():
    """Run the block with one OpenBLAS thread, restoring the previous count."""
    if os.environ.get("OPENBLAS_NUM_THREADS") or os.environ.get("OMP_NUM_THREADS"):
        yield
        return
    saved = []
    try:
        for get, put in _controls():
            saved.append((put, int(get())))
            put(1)
    except (OSError, AttributeError, ValueError):  # pragma: no cover - exotic builds
        pass
    try:
        yield
    finally:
        for put, n in saved:
            put(n)


def with_single_blas_thread(func):
    """Decorator form of :func:`single_blas_thread`."""

    @functools.wraps(func)
    def wrapper(*args, **kwargs):
        with single_blas_thread():
            return func(*args, **kwargs)

    return wrapper
