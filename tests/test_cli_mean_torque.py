"""``--mean-torque/--no-mean-torque`` of ``dctvib response`` and ``dctvib sweep-speed``
with a nonlinear damper: on by default for a damper with stages (Eq. 20), and the static
wind-up it adds is the mean torque over the stage stiffness."""

from __future__ import annotations

import json

import numpy as np
import pytest

from dctvib.cli.main import main


def _json(capsys, *args):
    code = main(list(args))
    out, err = capsys.readouterr()
    assert code == 0, err
    return json.loads(out)


def _p2p(d):
    return d["dofs"]["synchronizer"]["angle_p2p_rad"]


def test_response_default_applies_mean_torque_for_staged_damper(capsys):
    base = ("response", "--vehicle", "grounded", "--damper", "alt1", "--speed", "100", "--points",
            "64",
            "--format", "json")
    d = _json(capsys, *base)
    on = _json(capsys, *base, "--mean-torque")
    off = _json(capsys, *base, "--no-mean-torque")
    assert d["include_mean"] is True and on["include_mean"] is True
    assert off["include_mean"] is False
    assert _p2p(d) == pytest.approx(_p2p(on), rel=1e-12)  # same computation
    # the wound-up damper runs mostly in the stiff stage: a different response
    assert abs(_p2p(d) / _p2p(off) - 1) > 0.1


def test_response_hysteresis_only_damper_keeps_eq19_by_default(capsys):
    d = _json(capsys, "response", "--vehicle", "grounded", "--damper", "alt2", "--speed", "100",
              "--points", "32",
              "--format", "json")
    assert d["include_mean"] is False


def test_sweep_speed_option(capsys):
    base = ("sweep-speed", "--damper", "alt1", "--speed-range", "95:105:3", "--quiet",
            "--format", "json")
    d = _json(capsys, *base)
    off = _json(capsys, *base, "--no-mean-torque")
    assert d["include_mean"] is True and off["include_mean"] is False
    a = [p["angle_p2p_rad"] for p in d["points"]]
    b = [p["angle_p2p_rad"] for p in off["points"]]
    assert len(a) == len(b) and not np.allclose(a, b, rtol=0.05)
