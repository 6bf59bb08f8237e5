"""Run every benchmark (``benchmarks/bench_*.py``) and print its ratios.

Usage: ``python benchmarks/run.py [NAME ...]`` (names without ``bench_`` / ``.py``).
Each module defines ``run() -> list[dict]``; every dict has at least ``name``,
``fast_s``, ``baseline_s`` and ``required_ratio`` and may add ``extra`` (text).
Both timings are measured in the same run, on the same machine. Exit status 1
if a ratio falls short of what its issue requires.
"""

from __future__ import annotations

import importlib.util
import sys
from pathlib import Path

HERE = Path(__file__).parent


def main(argv: list[str]) -> int:
    names = argv or sorted(p.stem[6:] for p in HERE.glob("bench_*.py"))
    short = 0
    for name in names:
        path = HERE / f"bench_{name}.py"
        spec = importlib.util.spec_from_file_location(f"bench_{name}", path)
        mod = importlib.util.module_from_spec(spec)
        spec.loader.exec_module(mod)
        for r in mod.run():
            ratio = r["baseline_s"] / r["fast_s"]
            ok = ratio >= r["required_ratio"]
            short += not ok
            print(f"{r['name']}: fast {r['fast_s']:.4g} s, baseline {r['baseline_s']:.4g} s, "
                  f"ratio {ratio:.1f}x (required >= {r['required_ratio']}x) "
                  f"{'OK' if ok else 'SHORT'}")
            if r.get("extra"):
                print(f"    {r['extra']}")
    return 1 if short else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
