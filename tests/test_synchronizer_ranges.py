"""Plausible ranges of synchronizer values (``range = [low, high]`` in a set's TOML)."""

import math

import pytest

from dctvib.errors import ParameterError
from dctvib.synchronizer.parameters import load_synchronizer


def _write(tmp_path, entry: str):
    p = tmp_path / "s.toml"
    p.write_text("[meta]\nname = 'x'\n[cone]\n" + entry + "\n")
    return p


def test_a_range_is_read_kept_through_overrides_and_tabled(tmp_path):
    p = _write(tmp_path, "radius = { value = 0.04, provenance = 'assumed', "
                         "range = [0.03, 0.05] }")
    s = load_synchronizer(p)
    assert s.ranges["cone_radius"] == (0.03, 0.05)
    assert s.values["cone_radius"] == 0.04
    row = {r["name"]: r for r in s.table()}["cone_radius"]
    assert (row["range_low"], row["range_high"]) == (0.03, 0.05)
    assert s.with_overrides({"cone_radius": 0.045}).ranges["cone_radius"] == (0.03, 0.05)


def test_a_base_range_is_dropped_where_a_partial_file_changes_the_value(tmp_path):
    base = load_synchronizer()
    for key in base.ranges:
        table, _, name = key.partition("_")
        value = base.values[key]
        other = value * 1.01 if value else 1e-3
        if not base.ranges[key][0] <= other <= base.ranges[key][1]:
            other = value * 0.99
        p = tmp_path / "partial.toml"
        p.write_text(f"[{table}]\n{name} = {other!r}\n")
        try:
            s = load_synchronizer(p)
        except ParameterError:
            continue  # the changed value breaks another rule of the set
        assert key not in s.ranges
        assert all(s.ranges[k] == base.ranges[k] for k in s.ranges)
        return
    pytest.skip("the default set gives no range")


@pytest.mark.parametrize("rng, why", [
    ("[0.05, 0.03]", "hold the value"),
    ("[0.041, 0.05]", "hold the value"),
    ("[0.03]", "two numbers"),
    ("['a', 0.05]", "two numbers"),
    ("[-1.0, 0.05]", "range bound must be > 0"),
    ("[0.03, inf]", "range bound must be a finite number"),
])
def test_a_bad_range_names_the_entry(tmp_path, rng, why):
    p = _write(tmp_path, f"radius = {{ value = 0.04, range = {rng} }}")
    with pytest.raises(ParameterError, match=why) as err:
        load_synchronizer(p)
    assert err.value.field == "cone.radius.range"
    assert not (isinstance(err.value.value, float) and math.isnan(err.value.value))
