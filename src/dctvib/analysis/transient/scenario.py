"""The paper's operating scenarios on a preset powertrain: engine (Eq. 15) + road load (Eq. 13).

Gear-train bookkeeping: with the rigid-body mode r of the free powertrain scaled to the
engine (r_engine = 1), the vehicle turns at ``r_vehicle Omega`` (``1 / (i1 i2)`` for the
single lay-shaft model) and, by virtual work, the mean engine torque reaches the wheel as
``T_E0 / r_vehicle``. The operating point balances when that equals T_V (Eq. 13) at the
wheel speed.
"""

from __future__ import annotations

from dataclasses import dataclass

from ...excitation import EngineModel, RoadLoad, check_incline, check_speed, check_torque
from ...excitation import engine as engine_preset
from ...presets import ENGINE_INPUT, ROAD_LOAD_INPUT, Powertrain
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
    s = pt.system
    roles = pt.roles
    r = rigid_mode(s, s.B[:, s.inputs.index(roles.engine_input or ENGINE_INPUT)])
    if r is None:
        from ...errors import ModelError

        raise ModelError("a grounded powertrain has no operating speed", field="grounded",
                         value=True)
    return float(s.B[:, s.inputs.index(roles.road_load_input or ROAD_LOAD_INPUT)] @ r)


def operating_point(pt: Powertrain, mean_torque: float, engine_speed: float | None = None,
                    incline: float | None = None, road: RoadLoad | None = None,
                    balance: str = "incline") -> OperatingPoint:
    """The steady operating point of a free preset powertrain.

    Parameters
    ----------
    pt : Powertrain
        A free (not grounded) preset.
    mean_torque : float
        T_E0, N m.
    engine_speed : float, optional
        Omega, rad/s; required with ``balance="incline"`` or ``"none"``.
    incline : float, optional
        phi, rad; required with ``balance="speed"`` or ``"none"`` (default the set's phi).
    balance : {"incline", "speed", "none"}
        Solve the incline at the given speed (RoadLoad.balance_incline), the speed at the
        given incline (RoadLoad.balance_speed), or neither.
    """
    T0 = check_torque(mean_torque, "torque")
    road = road or RoadLoad.from_parameters(pt.parameters)
    rho = _ratio(pt)
    wheel_torque = T0 / rho
    if balance == "incline":
        w_e = check_speed(engine_speed, "speed")
        w_v = rho * w_e
        phi = road.balance_incline(wheel_torque, w_v)
    elif balance == "speed":
        phi = check_incline(road.phi if incline is None else incline)
        w_v = road.balance_speed(wheel_torque, phi)
        w_e = w_v / rho
    else:
        w_e = check_speed(engine_speed, "speed")
        w_v = rho * w_e
        phi = check_incline(road.phi if incline is None else incline)
    return OperatingPoint(w_e, w_v, rho, wheel_torque, phi, road.torque(w_v, phi))


def powertrain_loads(pt: Powertrain, engine: str | EngineModel, mean_torque: float,
                     speed: float, *, form: str | ExcitationForm = ExcitationForm.TIME,
                     incline: float | None = None, oscillating_only: bool = False,
                     road: RoadLoad | None = None) -> list:
    """Engine torque (Eq. 15 at ``speed`` rad/s, mean ``mean_torque`` N m; a slider-crank
    engine's spectrum taken at that operating point) and, on a free powertrain, the road
    load (Eq. 13 at incline ``incline`` rad) on the vehicle."""
    eng = engine_preset(engine, speed=speed, mean_torque=mean_torque)
    roles = pt.roles
    loads = [EngineTorque(eng, mean_torque, speed, ExcitationForm(form), oscillating_only,
                          target=roles.engine_input)]
    if roles.vehicle in pt.system.dofs and roles.road_load_input:
        road = road or RoadLoad.from_parameters(pt.parameters)
        loads.append(RoadLoadTorque(road, incline, target=roles.road_load_input))
    return loads
