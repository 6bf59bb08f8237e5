"""Synchronizer engagement against closed forms (research notes, sections 1 and 6).

With the hub fixed, no harmonics and a constant actuator force the cone torque is
constant while slipping, so the target decelerates linearly: t_s = J dw / (T_c + T_d)
and W = T_c J dw^2 / (2 (T_c + T_d)). The kernel integrates polynomials of degree one
exactly and locates the zero of the slip to round-off, so 1e-6 relative is generous.
"""

from __future__ import annotations

import math

import pytest

from dctvib.synchronizer import index_torque_per_force, lock_ratio
from dctvib.timedomain.engagement import engagement

# the shipped default walker2014-dct-synchronizer values, written out independently
MU, R_C, ALPHA, FACES = 0.10, 0.035, 0.113446, 2
J_GEAR, J_OPEN = 0.001, 0.010
I3, I4, I5 = 1.44, 1.0, 0.85  # walker2014-table1-fit gear ratios 3, 4 and 5


def _closed(F, drag=0.0):
    J = J_GEAR + J_OPEN * I5**2            # target side reflected to the synchronizer
    dw = 100.0 / I5 - 100.0 / I4           # open shaft at engine speed, hub in 4th
    Tc = F * FACES * MU * R_C / math.sin(ALPHA)
    return J, dw, Tc, J * dw / (Tc + drag), Tc * J * dw**2 / (2 * (Tc + drag))


@pytest.mark.parametrize("force", [150.0, 400.0, 1200.0])
def test_sync_time_and_work_without_drag(force):
    J, dw, Tc, ts, W = _closed(force)
    r = engagement("single", 4, "inline4", 100.0, 100.0, harmonics=False, drag=False,
                   hub="fixed", sync_overrides={"actuator_force": force},
                   sample_interval=None)
    s = r.summary
    assert s["target_inertia_kg_m2"] == pytest.approx(J, rel=1e-12)
    assert s["slip_at_sync_start_rad_s"] == pytest.approx(dw, rel=1e-12)
    assert s["cone_torque_nm"] == pytest.approx(Tc, rel=1e-12)
    assert s["sync_time_s"] == pytest.approx(ts, rel=1e-6)
    assert s["sync_friction_work_j"] == pytest.approx(W, rel=1e-6)
    assert W == pytest.approx(J * dw**2 / 2, rel=1e-12)


@pytest.mark.parametrize("target_gear, ratio", [(5, I5), (3, I3)])
def test_sync_with_constant_drag_helping_or_opposing(target_gear, ratio):
    """A constant drag T_d = 0.8 N m on the target, slowing it: on the up-shift
    pre-selection (4 -> 5, the target faster) it helps the cone, on the down-shift
    (4 -> 3, the target slower, to be sped up) it opposes it. t_s = J |dw| / (T_c +- T_d).
    (A negative constant drag, which would drive the target, is refused.)"""
    drag = 0.8
    J = J_GEAR + J_OPEN * ratio**2
    dw = 100.0 / ratio - 100.0 / I4
    Tc = 400.0 * FACES * MU * R_C / math.sin(ALPHA)
    r = engagement("single", 4, "inline4", 100.0, 100.0, target_gear=target_gear,
                   harmonics=False, drag=True, hub="fixed", sample_interval=None,
                   sync_overrides={"drag_constant": drag, "drag_viscous": 0.0,
                                   "drag_quadratic": 0.0, "actuator_force": 400.0})
    s = r.summary
    assert s["target_inertia_kg_m2"] == pytest.approx(J, rel=1e-12)
    # the drag also acts during the ~2 ms of free travel before cone contact: take the
    # slip at the contact as dw (it is dw0 - T_d t_contact / J)
    dw_c = s["slip_at_sync_start_rad_s"]
    assert dw_c == pytest.approx(dw - drag * s["contact_time_s"] / J, rel=1e-9)
    net = Tc + math.copysign(drag, dw_c)  # the drag slows the target: helps if dw > 0
    assert s["sync_time_s"] == pytest.approx(J * abs(dw_c) / net, rel=1e-6)
    assert s["sync_friction_work_j"] == pytest.approx(Tc * J * dw_c**2 / (2 * net),
                                                      rel=1e-6)


def test_lock_ratio_table_values():
    """Research notes 6.3 and 6.5: S2 defaults (frictionless chamfer) give 4.5; cone
    torque per unit F R_c at mu_c 0.1, 6.5 deg is 0.883; index torque per unit F R_i at
    mu_i 0.1 is 0.818 / 0.682 / 0.538 / 0.451 for beta 45 / 50 / 56 / 60 deg."""
    s2 = lock_ratio(0.3, 0.022, math.radians(4.4381), 0.028, math.radians(56.0), 0.0)
    assert s2 == pytest.approx((0.3 * 0.022 / math.sin(math.radians(4.4381)))
                               / (0.028 / math.tan(math.radians(56.0))), rel=1e-12)
    assert round(s2, 1) == 4.5
    assert 0.1 / math.sin(math.radians(6.5)) == pytest.approx(0.883, abs=1e-3)
    for beta, expect in ((45, 0.818), (50, 0.682), (56, 0.538), (60, 0.451)):
        got = index_torque_per_force(1.0, math.radians(beta), 0.1)
        assert got == pytest.approx(expect, abs=1e-3)
        tb = math.tan(math.radians(beta))
        assert got == pytest.approx((1 - 0.1 * tb) / (0.1 + tb), rel=1e-12)
