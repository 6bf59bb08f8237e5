"""Plant single-line bugs one at a time in a copy of src/ and run the tests named for
each: the hand-made mutation check of code mutmut cannot mutate (numba kernels) or
where a mutant run costs too much (CLI simulations). See CONTRIBUTING.md "Mutation
testing".

    python tools/plant_bugs.py [tools/planted-bugs.json]

Each entry: ``name``, ``file`` (relative to src/dctvib), ``old`` (one line or more, found
exactly once), ``new``, ``tests`` (pytest arguments). Prints KILLED or SURVIVED per bug;
exit status 1 if any survived (or
could not be tested). Kernels edited here compile afresh (the numba cache is
keyed on their sources, in a temporary DCTVIB_CACHE_DIR).
"""

from __future__ import annotations

import json
import os
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

REPO = Path(__file__).resolve().parent.parent


def main(argv: list[str]) -> int:
    plants = json.loads(Path(argv[0] if argv else REPO / "tools/planted-bugs.json")
                        .read_text(encoding="utf-8"))
    survived = 0
    with tempfile.TemporaryDirectory() as tmp:
        for p in plants:
            work = Path(tmp) / "tree"
            shutil.rmtree(work, ignore_errors=True)
            shutil.copytree(REPO / "src", work / "src",
                            ignore=shutil.ignore_patterns("__pycache__", "*.egg-info"))
            f = work / "src" / "dctvib" / p["file"]
            text = f.read_text(encoding="utf-8")
            if text.count(p["old"]) != 1:
                print(f"{p['name']}: the line to change is not found once", flush=True)
                survived += 1
                continue
            f.write_text(text.replace(p["old"], p["new"]), encoding="utf-8")
            env = dict(os.environ, PYTHONPATH=str(work / "src"), MPLBACKEND="Agg",
                       DCTVIB_CACHE_DIR=str(Path(tmp) / "cache"))
            r = subprocess.run([sys.executable, "-m", "pytest", "-q", "-x",
                                "-p", "no:cacheprovider", *p["tests"]],
                               cwd=REPO, env=env, capture_output=True, text=True)
            failed = [ln for ln in r.stdout.splitlines() if ln.startswith("FAILED")]
            if r.returncode == 1 and failed:  # a test failed (2+: pytest could not run)
                print(f"{p['name']}: KILLED ({failed[0][7:]})", flush=True)
            else:
                print(f"{p['name']}: SURVIVED" + (f" (pytest exit {r.returncode})"
                                                   if r.returncode else ""), flush=True)
                survived += 1
    return 1 if survived else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
