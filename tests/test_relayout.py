"""tools/relayout.py on a copy of this repository: the moved tree keeps its layers and its
public names, the old names work with a warning, and a second run changes nothing.

The copy holds the sources, tests, docs and tools (no data beyond the TOMLs the rewrite
reads); the moved package is imported from the copy in a subprocess (``PYTHONPATH``).
"""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
COPIED = ("src", "tests", "benchmarks", "tools", "docs", ".ci", "README.md",
          "CONTRIBUTING.md", "mkdocs.yml", "pyproject.toml")
IGNORE = shutil.ignore_patterns("__pycache__", "*.egg-info", ".hypothesis", "*.nbi", "*.nbc")


def _run(args, cwd, **env):
    return subprocess.run(args, cwd=cwd, capture_output=True, text=True, check=False,
                          env={**os.environ, **env}, timeout=600)


@pytest.fixture(scope="module")
def moved(tmp_path_factory):
    if not (ROOT / "src/dctvib/analysis/modal.py").exists():
        pytest.skip("the tree is laid out already: tools/relayout.py has done its job")
    root = tmp_path_factory.mktemp("relayout")
    for name in COPIED:
        src = ROOT / name
        if src.is_dir():
            shutil.copytree(src, root / name, ignore=IGNORE)
        elif src.exists():
            shutil.copy2(src, root / name)
    first = _run([sys.executable, "tools/relayout.py", "--root", str(root)], root)
    assert first.returncode == 0, first.stderr
    return root, first.stdout


@pytest.mark.slow
def test_relayout_moves_every_analysis_and_is_idempotent(moved):
    root, out = moved
    assert not (root / "src/dctvib/analysis/modal.py").exists()
    assert (root / "src/dctvib/linear/modal.py").exists()
    assert (root / "src/dctvib/timedomain/transient/kernel.py").exists()
    assert (root / "src/dctvib/findings/verdicts.py").exists()
    assert sorted(p.name for p in (root / "src/dctvib/analysis").iterdir()
                  if p.name != "__pycache__") == ["__init__.py"]
    assert "moved src/dctvib/analysis/modal.py -> src/dctvib/linear/modal.py" in out
    # the stale fingerprints' regeneration, in CONTRIBUTING's order, under the new names
    cmds = [line.split("#")[0].strip() for line in out.split("regenerate them, in this "
                                                              "order:")[1].splitlines()]
    assert [c for c in cmds if c.startswith("python -m")] == [
        "python -m dctvib.timedomain.engagement.study",
        "python -m dctvib.findings.sync_ensemble", "python -m dctvib.findings.verdict_store"]
    assert "dctvib.findings.nonlinear_ensemble as n" in cmds[1]
    again = _run([sys.executable, "tools/relayout.py", "--root", str(root)], root)
    assert again.returncode == 0, again.stderr
    assert again.stdout.strip() == "relayout: nothing to do (already laid out)"


@pytest.mark.slow
def test_no_old_name_left_outside_the_shim(moved):
    root, _ = moved
    left = []
    keep = {root / "src/dctvib/analysis/__init__.py", root / "tests/test_relayout.py"}
    for top in ("src", "tests", "benchmarks", "docs"):
        for f in sorted((root / top).rglob("*")):
            if f.suffix in {".py", ".md", ".toml"} and f not in keep:
                text = f.read_text(encoding="utf-8", errors="replace")
                if "dctvib.analysis" in text or "dctvib/analysis/" in text:
                    left.append(str(f.relative_to(root)))
    assert left == []


@pytest.mark.slow
def test_moved_tree_keeps_its_layers(moved):
    """The rewritten tests/test_layers.py (its table now the new layout's) on the moved tree,
    and the rewritten docs page it checks."""
    root, _ = moved
    run = _run([sys.executable, "-m", "pytest", "-q", "-p", "no:cacheprovider", "--noconftest",
                "tests/test_layers.py"], root, PYTHONPATH=str(root / "src"))
    assert run.returncode == 0, run.stdout[-3000:]
    text = (root / "tests/test_layers.py").read_text()
    assert '"timedomain": (5,' in text and '"analysis/calibration"' not in text


@pytest.mark.slow
def test_old_names_work_with_a_warning(moved):
    root, _ = moved
    code = """
import warnings
warnings.simplefilter("error")
import dctvib
import dctvib.linear.steady_state as new
assert dctvib.modal_analysis.__module__ == "dctvib.linear.modal"  # no warning: new place
warnings.simplefilter("always")
with warnings.catch_warnings(record=True) as seen:
    from dctvib.analysis import modal_analysis
    from dctvib.analysis.steady_state import steady_state
    from dctvib.analysis.transient import simulate
    import dctvib.analysis.calibration.verdicts as old_verdicts
import dctvib.findings.verdicts
assert modal_analysis is dctvib.modal_analysis
assert steady_state is new.steady_state
assert old_verdicts is dctvib.findings.verdicts
import dctvib.timedomain.transient as t
assert simulate is t.simulate
msgs = [str(w.message) for w in seen if w.category is DeprecationWarning]
assert any("dctvib.analysis.steady_state moved to dctvib.linear.steady_state" in m
           for m in msgs), msgs
assert any("dctvib.analysis.modal_analysis moved to dctvib.linear.modal_analysis" in m
           for m in msgs), msgs
print("ok")
"""
    run = _run([sys.executable, "-c", code], root, PYTHONPATH=str(root / "src"))
    assert run.returncode == 0 and run.stdout.strip() == "ok", run.stderr[-3000:]
