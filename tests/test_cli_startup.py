"""Issue 23.5: ``dctvib engage`` imports only what one engagement needs (its start-up was
0.76 s of its 1.4 s), and every command's help still works with the commands loaded
lazily. The time itself is measured in ``benchmarks/bench_engage_cli.py``, not here."""

from __future__ import annotations

import json
import random
import subprocess
import sys

import numpy as np
import pandas as pd
import pytest

from dctvib.cli.commands import REGISTRY
from dctvib.cli.table_format import _layout, format_cell_column, human_frame, render_table

#: Modules that cost start-up time and that one default engagement does not need.
HEAVY = ("pandas", "xarray", "matplotlib", "SALib", "dask", "scipy.optimize",
         "scipy.integrate", "scipy.stats", "pyarrow", "jinja2", "tqdm")


def _modules_after(argv: list[str]) -> tuple[int, set[str], str]:
    code = ("import json, sys\n"
            "from dctvib.cli.main import main\n"
            f"rc = main({argv!r})\n"
            "sys.stdout.flush()\n"
            "print('\\n' + json.dumps([rc, sorted(sys.modules)]))\n")
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                       timeout=600)
    assert r.returncode == 0, r.stderr
    rc, mods = json.loads(r.stdout.strip().splitlines()[-1])
    return rc, set(mods), r.stdout


def test_one_engagement_imports_no_heavy_module():
    rc, mods, out = _modules_after(["engage"])
    assert rc == 0
    assert "sync_time_s" in out  # the table was printed
    assert {m for m in HEAVY if m in mods} == set()


@pytest.mark.parametrize("fmt", ["json"])
def test_one_engagement_as_json_imports_no_heavy_module(fmt):
    rc, mods, out = _modules_after(["engage", "--format", fmt])
    assert rc == 0
    assert json.loads(out.strip().splitlines()[0])["sync_time_s"] > 0
    assert {m for m in HEAVY if m in mods} == set()


def test_help_of_dctvib_and_of_every_command(run_cli):
    r = run_cli("--help")
    assert r.code == 0, r.err
    for name in REGISTRY:
        assert name in r.out  # every command listed
    for name in REGISTRY:
        r = run_cli(name, "--help")
        assert r.code == 0, (name, r.err)
        assert r.out.startswith(f"Usage: dctvib {name} "), (name, r.out[:80])
        assert "--help" in r.out


def test_help_does_not_run_numerics():
    rc, mods, out = _modules_after(["engage", "--help"])
    assert rc == 0 and "--samples" in out
    assert "numba" not in mods and "pandas" not in mods


def _random_frame(rng: random.Random) -> pd.DataFrame:
    cols = {}
    n_rows = rng.randint(1, 7)
    for c in range(rng.randint(1, 6)):
        name = rng.choice(["a", "quantity", "x y", "speed_rad_s", ""]) + str(c)
        kind = rng.choice("fisbn")
        if kind == "f":
            v = [rng.choice([rng.uniform(-1e6, 1e6), 1e-12, float("nan"), 0.0, 2.0])
                 for _ in range(n_rows)]
        elif kind == "i":
            v = [rng.randint(-1000, 1000) for _ in range(n_rows)]
        elif kind == "s":
            v = [rng.choice(["", "kg m^2", "1 (< 0: reversed)", " lead", "trail ",
                             "a" * rng.randint(0, 20)]) for _ in range(n_rows)]
        elif kind == "b":
            v = [rng.choice([True, False]) for _ in range(n_rows)]
        else:
            v = [rng.choice([None, 1.5, "x"]) for _ in range(n_rows)]
        cols[name] = v
    return pd.DataFrame(cols)


def test_the_tables_layout_is_pandas_to_string():
    """The table is laid out without pandas; 500 random frames (floats, NaN, round-off,
    integers, text with spaces, booleans, None) give pandas' own ``to_string`` text."""
    rng = random.Random(20261224)
    for _ in range(500):
        df = _random_frame(rng)
        text = {c: format_cell_column(df[c].tolist()) for c in df.columns}
        assert _layout(text, list(df.columns)) == human_frame(df).to_string(index=False)


def test_rows_render_as_their_dataframe():
    rows = [{"quantity": "sync_time_s", "value": 0.0112, "unit": "s"},
            {"quantity": "cone_torque_nm", "value": None, "unit": "N m"},
            {"quantity": "clash", "value": False, "unit": ""}]
    for width in (100, 30, 12):
        assert render_table(rows, width=width) == render_table(pd.DataFrame(rows),
                                                               width=width)
    assert render_table(rows, width=100).splitlines()[2].split() == ["cone_torque_nm", "-",
                                                                     "N", "m"]
    wide = pd.DataFrame({f"c{k}_rad_s": np.arange(3.0) + k for k in range(30)})
    assert render_table(wide, width=60) == render_table(
        {c: wide[c].to_numpy() for c in wide.columns}, width=60)
