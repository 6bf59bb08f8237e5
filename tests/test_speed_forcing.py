"""A slider-crank engine's forcing followed along the harmonic balance's speed
continuation (issue 13: the order spectrum at every speed, not one mid-range spectrum)."""

from __future__ import annotations

import numpy as np
import pytest

from dctvib.excitation import engine
from dctvib.linear.steady_state import steady_state
from dctvib.nonlinear.harmonic_balance import continue_speed, periodic_response
from dctvib.nonlinear.harmonic_balance.condensation import forcing_harmonics
from dctvib.nonlinear.harmonic_balance.continuation import linear_speed_curve
from dctvib.nonlinear.harmonic_balance.speed_forcing import speed_forcing
from dctvib.presets import powertrain
from dctvib.presets.dampers import damper, damper_system

PARAMS = "walker2014-table1-fit"


@pytest.mark.parametrize("name", ["si-inline4", "si-v8", "diesel-inline6"])
def test_forcing_at_a_speed_equals_the_engine_model_there(name):
    e = engine(name, speed=250.0, torque=120.0)
    g = e.fundamental_order()
    sf = speed_forcing(name, e, 120.0, g, include_mean=True)
    assert sf.speed_dependent
    for w in (60.0, 250.0, 520.0):
        ref = forcing_harmonics(engine(name, speed=w, torque=120.0), 120.0, w, g * w,
                                True)
        got = sf.at(w)
        scale = max(abs(v) for v in ref.values())
        for h in set(ref) | set(got):
            # the engine model keeps 12-digit ratios; orders it drops are below 1e-9
            assert abs(got.get(h, 0.0) - ref.get(h, 0.0)) <= 1e-9 * scale, (name, w, h)


def test_rate_is_the_derivative_of_the_forcing():
    e = engine("si-inline4", speed=200.0, torque=100.0)
    g = e.fundamental_order()
    sf = speed_forcing("si-inline4", e, 100.0, g)
    w, dw = 200.0, 1e-3
    rate = sf.rate(w, g)
    # central difference of a quadratic in w: exact but for the cancellation of the
    # speed-independent part (round-off of |F| / (2 dw g))
    big = max(abs(v) for v in sf.at(w).values())
    for h in rate:
        fd = (sf.at(w + dw)[h] - sf.at(w - dw)[h]) / (2 * dw * g)  # d/domega, omega = g w
        assert abs(rate[h] - fd) <= 1e-6 * abs(fd) + 1e-13 * big / (dw * g)
    assert max(abs(v) for v in rate.values()) > 1e-3  # the inertia orders do grow
    table2 = speed_forcing("inline4", engine("inline4"), 100.0, 2.0)
    assert not table2.speed_dependent and table2.rate(w, 2.0) is None


def test_linear_curve_with_speed_forcing_equals_steady_states():
    pt = powertrain("single", PARAMS, 4, vehicle="grounded")
    e = engine("si-inline4", speed=150.0, torque=100.0)
    g = e.fundamental_order()
    sf = speed_forcing("si-inline4", e, 100.0, g)
    w = np.array([70.0, 150.0, 400.0])
    q, _ = linear_speed_curve(pt.system, e, 100.0, w, forcing=sf, g=g)
    j = pt.system.dof_index("synchronizer")
    for k, wk in enumerate(w):
        ss = steady_state(pt.system, engine("si-inline4", speed=wk, torque=100.0), wk,
                          100.0)
        assert q[k, j] == pytest.approx(float(ss.peak_to_peak("angle", "synchronizer")),
                                        rel=1e-8)


@pytest.mark.slow
def test_continuation_follows_the_spectrum_along_the_speeds():
    pt = powertrain("single", PARAMS, 4, vehicle="grounded")
    s = damper_system(pt, damper("alt3", float(pt.parameters["K1"])))
    r = continue_speed(s, "si-inline4", 90.0, 130.0, torque=100.0, n_points=4,
                       linear_system=pt.system)
    k = r.dof("synchronizer")
    for j in (0, len(r.speed_rad_s) // 2, len(r.speed_rad_s) - 1):
        sp = float(r.speed_rad_s[j])
        p = periodic_response(s, engine("si-inline4", speed=sp, torque=100.0), speed=sp,
                              torque=100.0, include_mean=r.meta["include_mean"],
                              harmonics=r.harmonics)
        # the same balance at the same H: equal to the corrector's tolerance
        assert r.angle_p2p_rad[j, k] == pytest.approx(float(np.ravel(p.angle_p2p_rad)[k]),
                                                      rel=1e-7)
    # and not the one-spectrum answer: the inertia orders change over 90-130 rad/s
    fixed = continue_speed(s, engine("si-inline4", speed=110.0, torque=100.0), 90.0,
                           130.0, torque=100.0, n_points=4, linear_system=pt.system,
                           harmonics=r.harmonics)
    assert abs(fixed.angle_p2p_rad[0, k] / r.angle_p2p_rad[0, k] - 1) > 1e-3
