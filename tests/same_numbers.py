"""How results that should be the same numbers are compared: design sweeps' metrics and
the CSV tables of reports and sweeps.

The same design solved in another batch shape, chunk, thread, process or memory
alignment can differ in its last bits with older numpy SIMD loops (numpy 1.26, the lower
bound). A peak-to-peak is a sum of positive terms: a few ulp relative. A torque extreme is
a mean plus an oscillation, or harmonics that cancel, so its round-off scales with the
largest values of that metric, not with each value: seen in CI runs of 2026-12-17 with
numpy 1.26, 1.1e-14 relative on a 5.3 N m minimum of K3's torque (chunk sizes) and 1.7e-14
on a 0.83 N m minimum (one DOF against all DOFs asked for). Hence ``rtol = 1e-14`` with
``atol = 1e-14 x max |metric|``: some 45 ulp of the metric's scale. A design misplaced in
a chunk, or a metric computed otherwise, still differs by the values themselves.
"""

from __future__ import annotations

import numpy as np

RTOL = 1e-14


def assert_same_values(a, b, name: str = "", rtol: float = RTOL) -> None:
    """``a`` and ``b`` (arrays of one metric or column) equal to ``rtol`` relative plus
    ``rtol x`` the largest finite magnitude of either (NaN where the other is NaN)."""
    a, b = np.asarray(a, float), np.asarray(b, float)
    assert a.shape == b.shape, (name, a.shape, b.shape)
    finite = np.concatenate([np.abs(a[np.isfinite(a)]), np.abs(b[np.isfinite(b)])])
    scale = float(finite.max()) if finite.size else 0.0
    np.testing.assert_allclose(a, b, rtol=rtol, atol=rtol * scale, err_msg=name)


def assert_same_metrics(a: dict, b: dict) -> None:
    """Every metric of ``a`` equal in ``a`` and ``b`` (``b`` may hold more)."""
    for k in a:
        assert_same_values(a[k], b[k], k)


def assert_same_csv(a, b, rtol: float = RTOL) -> None:
    """Two CSV files: byte for byte, or else the same columns, rows and text, and numeric
    columns equal as in :func:`assert_same_values` at ``rtol``."""
    from pathlib import Path

    import pandas as pd

    if Path(a).read_bytes() == Path(b).read_bytes():
        return
    da, db = pd.read_csv(a), pd.read_csv(b)
    assert list(da.columns) == list(db.columns) and len(da) == len(db), (a, b)
    for c in da.columns:
        if pd.api.types.is_numeric_dtype(da[c]) and pd.api.types.is_numeric_dtype(db[c]):
            assert_same_values(da[c].to_numpy(float), db[c].to_numpy(float), f"{a}: {c}",
                               rtol)
        else:
            assert da[c].equals(db[c]), (a, c)
