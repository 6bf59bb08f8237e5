"""Regenerate ``modal_regression.json``: dctvib's own full-precision modal results.

Run from the repository root after an intended change of the numerics or of the
shipped parameter set, then review the diff::

    .venv/bin/python tests/data/make_modal_regression.py

Stored per case (model x free/grounded, fourth gear, shipped set): damped and
undamped natural frequencies (Hz), damping ratios (fraction), the mode kinds and
the mode-shape magnitudes |shape| (rows: DOFs, columns: modes).
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np

from dctvib.linear import modal_analysis
from dctvib.parameters import DEFAULT_SET
from dctvib.presets import powertrain

PATH = Path(__file__).with_name("modal_regression.json")
CASES = [(model, grounded) for model in ("single", "dual") for grounded in (False, True)]


def case_key(model: str, grounded: bool) -> str:
    return f"{model}-{'grounded' if grounded else 'free'}"


def compute(model: str, grounded: bool) -> dict:
    pt = powertrain(model, DEFAULT_SET, gear=4, vehicle="grounded" if grounded else "free")
    res = modal_analysis(pt.system)
    return {
        "dofs": list(res.dofs),
        "frequency_hz": res.frequency_hz.tolist(),
        "undamped_frequency_hz": res.undamped_frequency_hz.tolist(),
        "damping_ratio": res.damping_ratio.tolist(),
        "kind": [int(k) for k in res.kind],
        "shape_abs": np.abs(res.shape).tolist(),
    }


def main() -> None:
    data = {
        "description": "dctvib modal results, shipped parameter set, fourth gear; "
                       "regenerate with tests/data/make_modal_regression.py",
        "parameter_set": DEFAULT_SET,
        "gear": 4,
        "cases": {case_key(m, g): compute(m, g) for m, g in CASES},
    }
    PATH.write_text(json.dumps(data, indent=1) + "\n", encoding="utf-8")
    print(f"wrote {PATH}")


if __name__ == "__main__":
    main()
