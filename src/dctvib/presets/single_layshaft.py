"""The single lay-shaft DCT powertrain of Walker & Zhang (2014), Fig. 4, Eqs. 1-6.

Nodes and couplings::

    engine(J1) -K1,C1- clutch(J2) -K2- input_gear(J3A)
    input_gear = i1 * gear(J3B)                           (engaged gear pair)
    gear -K3- synchronizer(J4) -K4- pinion(J5A)
    pinion = i2 * final_drive(J5B)                        (final drive pair)
    final_drive -K5,C5- vehicle(J6)

Eliminating the gear meshes gives Eqs. 1-6, e.g. Eq. 3:
``(J3B + i1^2 J3A) t3B'' + i1 K2 (i1 t3B - t2) + K3 (t3B - t4) = 0``.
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

__all__ = ["single_layshaft_network"]


def single_layshaft_network(p: Mapping) -> TorsionalNetwork:
    """Build the single lay-shaft network from parameter values ``p`` (SI units).

    ``p`` maps the paper's symbols (J1 ... J6 in kg m^2, K1 ... K5 in N m/rad,
    C1, C5 in N m s/rad, i1, i2) to scalars or arrays.
    """
    L = DOF_LABELS
    return (
        TorsionalNetwork(name="single lay-shaft DCT")
        .add_inertia(ENGINE, p["J1"], L[ENGINE])
        .add_inertia(CLUTCH, p["J2"], L[CLUTCH])
        .add_inertia("input_gear", p["J3A"], "3A")
        .add_inertia(GEAR, p["J3B"], L[GEAR])
        .add_inertia(SYNCHRONIZER, p["J4"], L[SYNCHRONIZER])
        .add_inertia("pinion", p["J5A"], "5A")
        .add_inertia(FINAL_DRIVE, p["J5B"], L[FINAL_DRIVE])
        .add_inertia(VEHICLE, p["J6"], L[VEHICLE])
        .gear("i1", "input_gear", GEAR, p["i1"])
        .gear("i2", "pinion", FINAL_DRIVE, p["i2"])
        .couple("K1", ENGINE, CLUTCH, p["K1"], p["C1"])
        .couple("K2", CLUTCH, "input_gear", p["K2"])
        .couple("K3", GEAR, SYNCHRONIZER, p["K3"])
        .couple("K4", SYNCHRONIZER, "pinion", p["K4"])
        .couple("K5", FINAL_DRIVE, VEHICLE, p["K5"], p["C5"])
        .add_input(ENGINE_INPUT, ENGINE)
        .add_input(ROAD_LOAD_INPUT, VEHICLE)
    )
