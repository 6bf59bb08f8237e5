"""The linear model beside a rattle run: which meshes of a powertrain have backlash, and
where the linear model with those meshes closed rigid reverses torque.

A mesh with a clearance can only rattle where the torque it carries changes sign; the
linear model (Eq. 19 about the statics of Eqs. 13-15) says where that happens without
the clearance. For any :class:`~dctvib.driveline.Powertrain` (the paper's or a driveline
file's) the check is made on the same powertrain with the vehicle grounded when it has one
(Eqs. 16-18, the paper's linear model) and every mesh with backlash made rigid, the other
meshes as modelled.
"""

from __future__ import annotations

import dataclasses

from ...errors import InputError
from ...model import Backlash, assemble

__all__ = ["backlash_meshes", "rigid_mesh_system", "linear_reversal"]


def backlash_meshes(pt) -> tuple[str, ...]:
    """Names of the gear meshes of ``pt`` (a Powertrain) with a backlash law, in network
    order."""
    return tuple(g.name for g in pt.network.gears if isinstance(g.law, Backlash))


def rigid_mesh_system(pt):
    """The :class:`~dctvib.model.AssembledSystem` of ``pt`` with its backlash meshes
    rigid (``theta_gear = ratio theta_follows``), the other elements unchanged."""
    net = pt.network
    for name in backlash_meshes(pt):
        net = net.with_gear(name, stiffness=None, damping=0.0, law=None)
    return assemble(net, coords=pt.parameters.varying(), meta=pt.system.meta)


def linear_reversal(pt, engine="inline4", speed=100.0, torque: float = 100.0):
    """:func:`~dctvib.linear.torque_reversal.torque_reversal` of ``pt``'s linear model:
    vehicle grounded (when ``pt`` has a vehicle), meshes with backlash rigid.

    Parameters
    ----------
    pt : Powertrain
        Free or grounded; a preset or ``powertrain(driveline=...)``.
    engine : str or EngineModel
    speed : float, str or array_like
        Engine speed, rad/s (or ``"3000rpm"``).
    torque : float
        Mean engine torque T_E0, N m.
    """
    from ...linear.torque_reversal import torque_reversal

    if not hasattr(pt, "driveline") or not hasattr(pt, "network"):
        raise InputError("must be a Powertrain (dctvib.powertrain(...))", field="pt",
                         value=type(pt).__name__)
    if pt.driveline.roles.vehicle is not None and not pt.grounded:
        pt = dataclasses.replace(pt, grounded=True)
    return torque_reversal(pt, engine, speed, torque, system=rigid_mesh_system(pt))
