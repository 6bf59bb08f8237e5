"""Driveline files (issue 25): loading and assembling a file, and the paper's presets built
from their files against the Python builders they replaced.

1. ``load 40-DOF file``: a generated free-free chain of 40 inertias and 39 shafts, every
   value a named parameter with its unit and provenance; fast = ``load_driveline(path)
   .powertrain().system`` (the file read, parsed and validated anew each time); baseline =
   the same network built in Python with ``TorsionalNetwork`` and assembled. Goal of the
   issue: <= 50 ms (printed); the ratio says what the file format costs over hand-written
   code (required >= 0.02: the file may cost up to 50 times the bare builder).
2. ``powertrain("single") + modal``: fast = ``modal_analysis(powertrain("single",
   gear=g).system)`` for gears 1-6 (built from ``walker2014-single.toml``); baseline = the
   same from ``presets/single_layshaft.py`` (the old path: parameter set resolved, network
   built, assembled). Required >= 0.9: not measurably slower (the machine is shared; best
   of ``REPEATS``).
"""

from __future__ import annotations

import tempfile
import time
from pathlib import Path

import numpy as np

from dctvib import modal_analysis, powertrain
from dctvib.driveline import load_driveline
from dctvib.model import TorsionalNetwork, assemble
from dctvib.parameters import load_parameter_set
from dctvib.presets import single_layshaft_network

N = 40
REPEATS = 15
GOAL_S = 0.050


def chain_text(n: int) -> str:
    """A driveline file: a chain of ``n`` inertias J_i (kg m^2) and shafts k_i (N m/rad)."""
    out = ['[driveline]\nname = "chain"\ntitle = "benchmark chain"\n', "[parameters]"]
    out += [f'J{i} = {{ value = {0.1 + 0.001 * i!r}, unit = "kg m^2", provenance = '
            f'"assumed", note = "disc {i}" }}' for i in range(n)]
    out += [f'k{i} = {{ value = {1e4 + i!r}, unit = "N m/rad", provenance = "assumed" }}'
            for i in range(n - 1)]
    out += [f'[[inertia]]\nname = "n{i}"\ninertia = "J{i}"' for i in range(n)]
    out += [f'[[shaft]]\nname = "s{i}"\nfrom = "n{i}"\nto = "n{i + 1}"\nstiffness = "k{i}"'
            f'\ndamping = 0.5' for i in range(n - 1)]
    out += ['[[input]]\nname = "engine"\nnode = "n0"', '[roles]\nengine = "n0"']
    return "\n".join(out) + "\n"


def chain_builder(n: int):
    net = TorsionalNetwork(name="chain")
    for i in range(n):
        net = net.add_inertia(f"n{i}", 0.1 + 0.001 * i)
    for i in range(n - 1):
        net = net.couple(f"s{i}", f"n{i}", f"n{i + 1}", 1e4 + i, 0.5)
    return assemble(net.add_input("engine", "n0"))


def _best(*fns) -> list[float]:
    """Best time of each of ``fns`` over ``REPEATS`` rounds, the functions interleaved in
    each round (the machine is shared: load drifts between rounds, not within one)."""
    for fn in fns:
        fn()  # warm-up
    best = [np.inf] * len(fns)
    for _ in range(REPEATS):
        for k, fn in enumerate(fns):
            t0 = time.perf_counter()
            fn()
            best[k] = min(best[k], time.perf_counter() - t0)
    return best


def _builder_modal(pset, gear):
    params = pset.resolve("single", gear)
    sys_ = assemble(single_layshaft_network(params.values), coords=params.varying())
    return modal_analysis(sys_)


def run() -> list[dict]:
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "chain.toml"
        path.write_text(chain_text(N))

        def from_file():
            return load_driveline(path).powertrain().system

        fast, base = _best(from_file, lambda: chain_builder(N))
        a, b = from_file(), chain_builder(N)
        same = np.array_equal(a.K, b.K) and np.array_equal(a.J, b.J)
    pset = load_parameter_set("walker2014-table1-fit")
    fast2, base2 = _best(lambda: [modal_analysis(powertrain("single", gear=g).system)
                                  for g in range(1, 7)],
                         lambda: [_builder_modal(pset, g) for g in range(1, 7)])
    f1 = modal_analysis(powertrain("single", gear=2).system).frequency_hz
    f2 = _builder_modal(pset, 2).frequency_hz
    return [
        {"name": f"load {N}-DOF file", "fast_s": fast, "baseline_s": base,
         "required_ratio": 0.02,
         "extra": f"load + assemble {1e3 * fast:.1f} ms (goal <= {1e3 * GOAL_S:.0f} ms: "
                  f"{'met' if fast <= GOAL_S else 'NOT met'}); builder {1e3 * base:.2f} ms; "
                  f"same J and K: {same}"},
        {"name": 'powertrain("single") + modal, gears 1-6', "fast_s": fast2,
         "baseline_s": base2, "required_ratio": 0.9,
         "extra": f"file-built vs builder frequencies equal: {np.array_equal(f1, f2)}"},
    ]
