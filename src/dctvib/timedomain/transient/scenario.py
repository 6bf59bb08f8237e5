"""The paper's operating scenarios on a preset powertrain: engine (Eq. 15) + road load (Eq. 13).

Gear-train bookkeeping: with the rigid-body mode r of the free powertrain scaled to the
engine (r_engine = 1), the vehicle turns at ``r_vehicle Omega`` (``1 / (i1 i2)`` for the
single lay-shaft model) and, by virtual work, the mean engine torque reaches the wheel as
``T_E0 / r_vehicle``. The operating point balances when that equals T_V (Eq. 13) at the
wheel speed.
"""

from __future__ import annotations

from dataclasses import dataclass

from ...deprecation import renamed
from ...excitation import EngineModel, RoadLoad, check_incline, check_speed, check_torque
from ...excitation import engine as engine_preset
from ...presets import Powertrain
from .initial import rigid_mode
from .inputs import EngineTorque, ExcitationForm, RoadLoadTorque

__all__ = ["OperatingPoint", "operating_point", "powertrain_loads"]


@dataclass(frozen=True)
class OperatingPoint:
    """Steady operation of a free powertrain.

    Attributes
    ----------
    engine_speed : float
        Omega, rad/s.
    wheel_speed : float
        Vehicle DOF speed, rad/s.
    speed_ratio : float
        wheel_speed / engine_speed (1 / (i1 i2) for the single lay-shaft model).
    wheel_torque : float
        Mean engine torque reflected to the wheel, N m.
    incline : float
        Road incline phi, rad.
    road_load : float
        T_V at the wheel speed, N m.
    """

    engine_speed: float
    wheel_speed: float
    speed_ratio: float
    wheel_torque: float
    incline: float
    road_load: float

    @property
    def imbalance(self) -> float:
        """Wheel torque minus road load, N m (0 when balanced)."""
        return self.wheel_torque - self.road_load


def _ratio(pt: Powertrain) -> float:
    """Wheel speed / engine speed of the rigid-body mode (the road-load input's speed
    per unit speed of the engine input, ``pt.roles``)."""
    from ...errors import ModelError

    s = pt.system
    roles = pt.roles
    r = rigid_mode(s, s.B[:, s.inputs.index(roles.engine_input)])
    if r is None or roles.road_load_input is None:
        raise ModelError("a grounded powertrain has no operating speed", field="grounded",
                         value=True)
    return float(s.B[:, s.inputs.index(roles.road_load_input)] @ r)


@renamed(mean_torque="torque", engine_speed="speed")
def operating_point(pt: Powertrain, *, speed: float | str | None = None, torque: float,
                    incline: float | None = None, road: RoadLoad | None = None,
                    balance: str = "incline") -> OperatingPoint:
    """The steady operating point of a free preset powertrain.

    ``speed`` and ``torque`` are keyword-only (their order was torque, speed in
    dctvib 0.1; ``mean_torque=`` and ``engine_speed=`` are deprecated spellings).

    Parameters
    ----------
    pt : Powertrain
        A free (not grounded) preset.
    speed : float or str, optional
        Omega, rad/s (or ``"3000rpm"``); required with ``balance="incline"`` or ``"none"``.
    torque : float
        T_E0, N m.
    incline : float, optional
        phi, rad; required with ``balance="speed"`` or ``"none"`` (default the set's phi).
    balance : {"incline", "speed", "none"}
        Solve the incline at the given speed (RoadLoad.balance_incline), the speed at the
        given incline (RoadLoad.balance_speed), or neither.
    """
    T0 = check_torque(torque, "torque")
    road = road or RoadLoad.from_parameters(pt.parameters)
    rho = _ratio(pt)
    wheel_torque = T0 / rho
    if balance == "incline":
        w_e = check_speed(speed, "speed")
        w_v = rho * w_e
        phi = road.balance_incline(wheel_torque, w_v)
    elif balance == "speed":
        phi = check_incline(road.phi if incline is None else incline)
        w_v = road.balance_speed(wheel_torque, phi)
        w_e = w_v / rho
    else:
        w_e = check_speed(speed, "speed")
        w_v = rho * w_e
        phi = check_incline(road.phi if incline is None else incline)
    return OperatingPoint(w_e, w_v, rho, wheel_torque, phi, road.torque(w_v, phi))


@renamed(mean_torque="torque")
def powertrain_loads(pt: Powertrain, engine: str | EngineModel, *, speed: float | str,
                     torque: float, form: str | ExcitationForm = ExcitationForm.TIME,
                     incline: float | None = None, oscillating_only: bool = False,
                     road: RoadLoad | None = None) -> list:
    """Engine torque (Eq. 15 at ``speed`` rad/s, mean ``torque`` N m; a slider-crank
    engine's spectrum taken at that operating point) and, on a free powertrain, the road
    load (Eq. 13 at incline ``incline`` rad) on the vehicle: on the inputs
    ``pt.roles.engine_input`` and ``pt.roles.road_load_input``. ``speed`` and ``torque``
    are keyword-only (torque came first in dctvib 0.1)."""
    roles = pt.roles
    eng = engine_preset(engine, speed=speed, torque=torque)
    loads = [EngineTorque(eng, mean_torque=torque, speed=speed, form=ExcitationForm(form),
                          oscillating_only=oscillating_only, target=roles.engine_input)]
    if (roles.vehicle is not None and roles.road_load_input is not None
            and roles.vehicle in pt.system.dofs):
        road = road or RoadLoad.from_parameters(pt.parameters)
        loads.append(RoadLoadTorque(road, incline, target=roles.road_load_input))
    return loads
