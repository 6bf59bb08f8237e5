"""Connecting to a dask.distributed scheduler, with one-line errors.

``--scheduler local`` starts a LocalCluster on this machine; otherwise the address of a
running scheduler, ``tcp://HOST:PORT`` (or ``tls://``, ``inproc://``).
"""

from __future__ import annotations

import re
from contextlib import contextmanager

from .errors import InputError

__all__ = ["check_address", "client_for", "connect"]

_ADDRESS = re.compile(r"^(tcp|tls|inproc)://[^\s:/]+(:\d{1,5})?(/.*)?$")


def check_address(address: str, field: str = "--scheduler") -> str:
    """Validate a scheduler address (``local`` or ``tcp://HOST:PORT`` ...).

    Raises
    ------
    InputError
        Naming ``field`` and the address.
    """
    if not isinstance(address, str) or not address.strip():
        raise InputError("give 'local' or a scheduler address tcp://HOST:PORT", field=field,
                         value=address)
    a = address.strip()
    if a == "local":
        return a
    if not _ADDRESS.match(a):
        raise InputError("not a scheduler address: use tcp://HOST:PORT (or 'local')",
                         field=field, value=address)
    port = a.split("://", 1)[1].split("/", 1)[0].rpartition(":")[2]
    if a.startswith(("tcp://", "tls://")) and (not port.isdigit() or not 0 < int(port) < 65536):
        raise InputError("needs a port 1-65535: tcp://HOST:PORT", field=field, value=address)
    return a


@contextmanager
def client_for(address: str, field: str = "--scheduler", timeout_s: float = 10.0):
    """A ``distributed.Client`` for ``address`` (``local``: a LocalCluster), closed on exit.

    Raises
    ------
    InputError
        Bad address, the optional ``distributed`` package missing, or no scheduler
        answering within ``timeout_s`` seconds.
    """
    client, cluster = connect(address, field, timeout_s)
    try:
        yield client
    finally:
        client.close()
        if cluster is not None:
            cluster.close()


def connect(address: str, field: str = "--scheduler", timeout_s: float = 10.0,
            local_workers: int | None = 2):
    """``(client, cluster)`` for ``address``: ``cluster`` is the LocalCluster started for
    ``local`` (else None); the caller closes both.

    Raises
    ------
    InputError
        As :func:`client_for`.
    """
    a = check_address(address, field)
    try:
        from distributed import Client, LocalCluster
    except ImportError:
        raise InputError("needs dask.distributed: pip install 'dctvib[distributed]'",
                         field=field, value=address) from None
    cluster = None
    try:
        if a == "local":
            kw = {} if local_workers is None else {"n_workers": local_workers,
                                                   "threads_per_worker": 1}
            cluster = LocalCluster(processes=True, dashboard_address=None, **kw)
            # not the default client: dctvib submits to it explicitly, and a default
            # left behind (also by a failed connection) would capture dask and
            # xarray calls made later in the process
            client = Client(cluster, set_as_default=False)
        else:
            client = Client(a, timeout=f"{timeout_s}s", set_as_default=False)
    except (OSError, TimeoutError, ValueError, TypeError) as exc:
        if cluster is not None:
            cluster.close()
        why = ("TLS needs a security configuration (dask's distributed.comm.tls settings)"
               if isinstance(exc, TypeError) else f"no scheduler answered: {exc}")
    else:
        return client, cluster
    # The Client that failed to connect is garbage in a reference cycle (its frames, in
    # the exception's traceback). Collected later, at a moment of the garbage collector's
    # choosing, its __del__ closes it; inside the next Client's start that deadlocked
    # distributed 2024.1, the lower bound (a stack dump of a hung test, 2026-12-17).
    # Collected here, now that the traceback is gone, it closes at once.
    import gc

    gc.collect()
    raise InputError(why, field=field, value=address)
