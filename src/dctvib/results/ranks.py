"""Ranks and Spearman's rank correlation in numpy (``scipy.stats`` costs about 1 s to
import, measured 2026-12-17)."""

from __future__ import annotations

import numpy as np

__all__ = ["average_ranks", "spearman_rho"]


def average_ranks(a, axis: int = -1) -> np.ndarray:
    """Ranks 1..n of ``a`` along ``axis``, tied values given the mean of their ranks, NaN
    for a slice holding a NaN (as ``scipy.stats.rankdata(a, axis=axis)``).

    A run of equal values at sorted positions ``first..last`` (0-based) gets the rank
    ``(first + last + 2) / 2``.
    """
    a = np.moveaxis(np.asarray(a, dtype=float), axis, -1)
    n = a.shape[-1]
    order = np.argsort(a, axis=-1, kind="mergesort")
    s = np.take_along_axis(a, order, axis=-1)
    pos = np.arange(n)
    starts = np.ones(a.shape, bool)  # the first of each run of equal sorted values
    starts[..., 1:] = s[..., 1:] != s[..., :-1]
    ends = np.ones(a.shape, bool)  # the last of each run
    ends[..., :-1] = starts[..., 1:]
    first = np.maximum.accumulate(np.where(starts, pos, 0), axis=-1)
    last = np.flip(np.minimum.accumulate(np.flip(np.where(ends, pos, n), axis=-1), axis=-1),
                   axis=-1)
    ranked = np.empty(a.shape)
    np.put_along_axis(ranked, order, 0.5 * (first + last + 2), axis=-1)
    ranked[np.isnan(a).any(axis=-1)] = np.nan
    return np.moveaxis(ranked, -1, axis)


def spearman_rho(x, y) -> float:
    """Spearman's rank correlation of two samples of equal length: Pearson's correlation of
    their average ranks (as ``scipy.stats.spearmanr(x, y).statistic``)."""
    return float(np.corrcoef(average_ranks(x), average_ranks(y))[0, 1])
