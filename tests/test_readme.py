"""The README's Python examples run as written, and its first two commands are the ones CI
uses."""

from __future__ import annotations

import re
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
README = (ROOT / "README.md").read_text(encoding="utf-8")


@pytest.mark.parametrize("index", range(len(re.findall(r"```python\n", README))))
def test_python_example_runs(index, capsys):
    block = re.findall(r"```python\n(.*?)```", README, re.S)[index]
    namespace: dict = {}
    exec(compile(block, f"README.md python block {index + 1}", "exec"), namespace)
    assert capsys.readouterr().out.strip()  # every example prints something


def test_first_commands_install_and_run():
    bash = re.findall(r"```bash\n(.*?)```", README, re.S)
    assert "dctvib reproduce" in bash[0] and "pip install" in bash[0]
    assert "pytest" in bash[1] and ".[test]" in bash[1]
    ci = (ROOT / ".ci" / "run").read_text(encoding="utf-8")
    assert "pip\" install -q '.[test]'" in ci and "python\" -m pytest -q" in ci
