"""The global sensitivity of the engagement to the assumed synchronizer values: the
Saltelli-Sobol' design over the ranges of a synchronizer set and SALib's Sobol' indices
of outputs evaluated on it (Saltelli 2002, Comput. Phys. Commun. 145, 280; Saltelli et
al. 2010, Comput. Phys. Commun. 181, 259). Used by :mod:`.sync_ensemble`."""

from __future__ import annotations

import numpy as np
import pandas as pd

from ..errors import InputError

__all__ = ["BASE", "SEED", "WHOLE", "design", "sobol_indices", "sobol_problem"]

#: Synchronizer values that are whole numbers (rounded in the design).
WHOLE = ("cone_faces", "dog_teeth")
#: Saltelli base sample N (a power of 2) and the design's seed.
BASE = 64
SEED = 0


def sobol_problem(sync) -> dict:
    """SALib's problem of ``sync``: the names of its values with a range and their bounds
    (SI); refused naming the set when none has one."""
    names = [k for k in sync.values if k in sync.ranges]
    if not names:
        raise InputError(f"the synchronizer set '{sync.name}' gives no value a range "
                         "(range = [low, high]): nothing to sample", field="synchronizer",
                         value=sync.name)
    return {"num_vars": len(names), "names": names,
            "bounds": [[float(sync.ranges[k][0]), float(sync.ranges[k][1])]
                       for k in names]}


def design(sync, base: int = BASE, seed: int = SEED) -> pd.DataFrame:
    """The Saltelli-Sobol' design over the ranges of ``sync`` (``base`` (D + 2) rows,
    D = values with a range; whole-number values (:data:`WHOLE`) uniform over the whole
    numbers of their range): one column per value, SI,
    and ``verdict_member`` (True on the rows of the design's first matrix)."""
    from SALib.sample import sobol

    from ..validate import integer

    base = integer(base, "base", low=2, high=1 << 16)
    if base & (base - 1):
        raise InputError("must be a power of 2 (Sobol' sequence)", field="base", value=base)
    prob = sobol_problem(sync)
    # a whole-number value is sampled over [low - 1/2, high + 1/2] and rounded, so that
    # every whole number of its range is equally likely (rounding a sample of [low, high]
    # gives the two ends half the weight of the others)
    wide = {**prob, "bounds": [[lo - 0.5, hi + 0.5] if k in WHOLE else [lo, hi]
                               for k, (lo, hi) in zip(prob["names"], prob["bounds"],
                                                      strict=True)]}
    X = sobol.sample(wide, base, calc_second_order=False, scramble=True, seed=seed)
    df = pd.DataFrame(X, columns=prob["names"])
    for k, (lo, hi) in zip(prob["names"], prob["bounds"], strict=True):
        if k in WHOLE:
            df[k] = np.clip(np.round(df[k]), lo, hi)
    d = prob["num_vars"]
    df.insert(0, "verdict_member", np.arange(len(df)) % (d + 2) == 0)
    df.insert(0, "member", np.arange(len(df)))
    return df


def sobol_indices(outputs: dict, names: list[str], bounds: list, seed: int = SEED,
                  min_blocks: float = 0.5) -> pd.DataFrame:
    """SALib's Sobol' S1 and ST (with 95 % confidence half-widths) of each output
    array (evaluated on :func:`design`'s rows, in order) to each of ``names``.

    The design's rows come in Saltelli blocks of ``D + 2`` per base sample (A, the D
    AB rows, B; ``calc_second_order=False``). A member that failed to complete (a
    non-finite output) removes its whole block: the estimator over the remaining
    blocks is the same estimator with a smaller base sample, over the part of the
    ranges where every member of a block completes, and the ``note`` says how many
    blocks were dropped. With fewer than ``min_blocks`` of the blocks left, no index
    is given.
    """
    from SALib.analyze import sobol

    d = len(names)
    prob = {"num_vars": d, "names": list(names), "bounds": bounds}
    rows = []
    for out, y in outputs.items():
        y = np.asarray(y, dtype=float)
        blocks = y.reshape(-1, d + 2)
        keep = np.all(np.isfinite(blocks), axis=1)
        kept = blocks[keep].ravel()
        dropped = int(np.sum(~keep))
        const = kept.size > 0 and np.ptp(kept) == 0
        if keep.sum() < max(2, min_blocks * len(keep)) or const:
            note = ("constant over the members" if const else
                    f"{int(np.sum(~np.isfinite(y)))} members failed in {dropped} of "
                    f"{len(keep)} Saltelli blocks: too few left for the indices")
            rows += [{"output": out, "parameter": n, "S1": np.nan, "S1_conf": np.nan,
                      "ST": np.nan, "ST_conf": np.nan, "note": note} for n in names]
            continue
        r = sobol.analyze(prob, kept, calc_second_order=False, conf_level=0.95, seed=seed,
                          print_to_console=False)
        note = (f"{dropped} of {len(keep)} Saltelli blocks left out ({int(np.sum(~np.isfinite(y)))}"
                " members did not complete): indices over the rest" if dropped else "")
        rows += [{"output": out, "parameter": n, "S1": float(r["S1"][i]),
                  "S1_conf": float(r["S1_conf"][i]), "ST": float(r["ST"][i]),
                  "ST_conf": float(r["ST_conf"][i]), "note": note}
                 for i, n in enumerate(names)]
    return pd.DataFrame(rows)
