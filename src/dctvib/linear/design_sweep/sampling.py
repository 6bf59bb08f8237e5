"""Latin hypercube samples of the unit cube, without importing ``scipy.stats``.

``scipy.stats.qmc.LatinHypercube(d, seed=seed).random(n)`` (strength 1, scrambled, no
optimisation) draws the offsets within the strata first and then shuffles the strata of
each dimension, all from ``numpy.random.default_rng(seed)``; :func:`latin_hypercube`
draws the same numbers in the same order, so the samples are identical to SciPy's (SciPy
1.11-1.17 use this algorithm; ``tests/test_ranks.py`` compares them). Importing
``scipy.stats`` took about 1 s, a third of the report's design-sweep section (measured
2026-12-17).
"""

from __future__ import annotations

import numpy as np

__all__ = ["latin_hypercube"]


def latin_hypercube(n: int, d: int, seed: int = 0) -> np.ndarray:
    """``n`` points of a Latin hypercube in ``[0, 1)^d``, shape ``(n, d)``: in each
    dimension exactly one point in each stratum ``[j/n, (j+1)/n)``, placed uniformly in it.

    Point ``i``, dimension ``k``: ``(pi_k(i) - u_ik) / n`` with ``u`` uniform on
    ``[0, 1)`` and ``pi_k`` a random permutation of ``1..n``.
    """
    rng = np.random.default_rng(seed)
    offsets = rng.uniform(size=(n, d))
    strata = np.tile(np.arange(1, n + 1), (d, 1))
    for k in range(d):  # one permutation per dimension, in SciPy's order of draws
        rng.shuffle(strata[k, :])
    return (strata.T - offsets) / n
