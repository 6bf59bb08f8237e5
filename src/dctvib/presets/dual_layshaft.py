"""The dual lay-shaft DCT powertrain of Walker & Zhang (2014), Fig. 5, Eqs. 7-12.

Nodes and couplings::

    engine(J1) -K1,C1- clutch(J2) -K2- input_gear(J3A)
    input_gear = i1 * gear(J3B)                           (engaged gear pair)
    gear -K3- pinion(J5A),           pinion = i2 * final_drive(J5B)
    synchronizer(J4) -K4- second_pinion(J5C),  second_pinion = i3 * final_drive
    final_drive -K5,C5- vehicle(J6)

The synchronizer sits on the second lay-shaft and carries no load: it is
excited only through the output (Eq. 10, ``J4 t4'' - K4 (i3 t5B - t4) = 0``).
"""

from __future__ import annotations

from collections.abc import Mapping

from ..model import TorsionalNetwork
from .names import (
    CLUTCH,
    DOF_LABELS,
    ENGINE,
    ENGINE_INPUT,
    FINAL_DRIVE,
    GEAR,
    ROAD_LOAD_INPUT,
    SYNCHRONIZER,
    VEHICLE,
)

__all__ = ["dual_layshaft_network"]


def dual_layshaft_network(p: Mapping) -> TorsionalNetwork:
    """Build the dual lay-shaft network from parameter values ``p`` (SI units).

    As :func:`single_layshaft_network`, plus J5C (kg m^2) and i3.
    """
    L = DOF_LABELS
    return (
        TorsionalNetwork(name="dual lay-shaft DCT")
        .add_inertia(ENGINE, p["J1"], L[ENGINE])
        .add_inertia(CLUTCH, p["J2"], L[CLUTCH])
        .add_inertia("input_gear", p["J3A"], "3A")
        .add_inertia(GEAR, p["J3B"], L[GEAR])
        .add_inertia(SYNCHRONIZER, p["J4"], L[SYNCHRONIZER])
        .add_inertia("pinion", p["J5A"], "5A")
        .add_inertia(FINAL_DRIVE, p["J5B"], L[FINAL_DRIVE])
        .add_inertia("second_pinion", p["J5C"], "5C")
        .add_inertia(VEHICLE, p["J6"], L[VEHICLE])
        .gear("i1", "input_gear", GEAR, p["i1"])
        .gear("i2", "pinion", FINAL_DRIVE, p["i2"])
        .gear("i3", "second_pinion", FINAL_DRIVE, p["i3"])
        .couple("K1", ENGINE, CLUTCH, p["K1"], p["C1"])
        .couple("K2", CLUTCH, "input_gear", p["K2"])
        .couple("K3", GEAR, "pinion", p["K3"])
        .couple("K4", SYNCHRONIZER, "second_pinion", p["K4"])
        .couple("K5", FINAL_DRIVE, VEHICLE, p["K5"], p["C5"])
        .add_input(ENGINE_INPUT, ENGINE)
        .add_input(ROAD_LOAD_INPUT, VEHICLE)
    )
