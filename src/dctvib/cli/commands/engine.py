"""``dctvib engine``: an engine's torque against crank angle and its order table.

Slider-crank presets (``si-inline4``, ``si-inline6``, ``si-v8``, ``diesel-inline6``,
optionally with modifiers such as ``si-inline4:misfire=3``) or files are evaluated at
the given speed and mean torque (gas torque from the cylinder pressure plus
reciprocating inertia, orders in half-order steps, phases referred to cylinder 1's
firing TDC); Table 2 engines and order-list files print their fixed orders. SI units:
rad, rad/s, N m, Pa.
"""

from __future__ import annotations

import dataclasses

import click
import numpy as np

from ...errors import InputError
from ...excitation import ENGINES, check_speed, check_torque, engine
from ...excitation.slider_crank import PhysicalEngine, TracePressure
from ...excitation.slider_crank.presets import PHYSICAL_ENGINES, is_physical, physical_engine
from ...files import atomic_write
from ..options import format_option
from ..output import emit_csv, emit_json, emit_table, plot_to_file
from ..units import SPEED

__all__ = ["engine_cmd", "engine_payload"]


def _half_orders(max_order: float) -> np.ndarray:
    return np.arange(1, int(round(2 * max_order)) + 1) / 2.0


def _order_rows(spec) -> list[dict]:
    return [{"order": float(q), "amplitude_nm": float(a), "phase_rad": float(p),
             "amplitude_ratio": float(a / spec.mean_torque_nm), "gas_amplitude_nm": float(g),
             "inertia_amplitude_nm": float(i)}
            for q, a, p, g, i in zip(spec.orders, spec.amplitude_nm, spec.phase_rad,
                                     *(2 * np.abs(c) for c in (spec.gas_coefficient_nm,
                                                               spec.inertia_coefficient_nm)),
                                     strict=True)]


def engine_payload(eng, spec, crank, misfire) -> dict:
    """The JSON object of ``dctvib engine --format json`` for a slider-crank engine."""
    return {
        "engine": eng.name, "description": eng.description, "model": "slider-crank",
        "speed_rad_s": spec.speed_rad_s, "mean_torque_nm": spec.mean_torque_nm,
        "orders": _order_rows(spec),
        "cylinders": eng.n_cylinders, "firing_order": list(eng.firing.order),
        "firing_angles_rad": eng.firing.angles_rad.tolist(), "misfire": list(misfire),
        "cylinder_scale": list(eng.cylinder_scale),
        "displacement_m3": eng.displacement_m3,
        "mean_inertia_kg_m2": eng.mean_inertia_kg_m2,
        "load": {spec.load_name: spec.load_value}, "imep_pa": spec.imep_pa,
        "peak_pressure_pa": spec.peak_pressure_pa,
        "full_load_torque_nm": eng.full_load_torque_nm(),
        "crank_angle_rad": crank.crank_angle_rad, "torque_nm": crank.torque_nm,
        "gas_torque_nm": crank.gas_torque_nm, "inertia_torque_nm": crank.inertia_torque_nm,
        "peak_torque_nm": float(crank.torque_nm.max()),
        "min_torque_nm": float(crank.torque_nm.min()),
    }


def _table2_payload(model, speed, torque, max_order) -> dict:
    amp = {float(h.order): h for h in model.harmonics}
    rows = []
    for q in _half_orders(max(max_order, float(model.orders.max()))):
        h = amp.get(float(q))
        rows.append({"order": float(q),
                     "amplitude_nm": float(h.amplitude * abs(torque)) if h else 0.0,
                     "phase_rad": float(h.phase) if h else 0.0,
                     "amplitude_ratio": float(h.amplitude) if h else 0.0})
    return {"engine": model.name, "description": model.description, "model": "orders",
            "speed_rad_s": speed, "mean_torque_nm": torque, "orders": rows}


@click.command("engine")
@click.option("--engine", "engine_name", default="si-inline4", show_default=True,
              metavar="|".join(PHYSICAL_ENGINES + tuple(ENGINES)) + "|FILE.toml",
              help="Slider-crank preset or file (evaluated at --speed and --torque), or a "
                   "Table 2 engine / order-list file (fixed orders).")
@click.option("--speed", "speed", type=SPEED, default=100.0, show_default=True,
              metavar="RAD_S|Nrpm", help="Crank speed, rad/s (>= 0; or 3000rpm): the inertia "
                                         "torque grows with its square.")
@click.option("--torque", "torque", type=float, default=None, metavar="NM",
              help="Mean (indicated) torque, N m (> 0), that sets the load [default: 100, "
                   "or a pressure trace's own].")
@click.option("--imep", "imep", type=float, default=None, metavar="PA",
              help="Set the load by the mean indicated pressure, Pa, instead of --torque.")
@click.option("--misfire", "misfire", type=int, multiple=True, metavar="CYLINDER",
              help="Cylinder (1-based) that does not fire; repeatable. The load is raised "
                   "so that the mean torque stays --torque.")
@click.option("--pressure-trace", "trace", default=None, metavar="FILE.csv",
              help="Measured cylinder pressure (columns crank_angle_deg from firing TDC, "
                   "pressure_pa in Pa, peak 5-300 bar) instead of the engine's single-zone "
                   "cycle.")
@click.option("--max-order", "max_order", type=click.FloatRange(12.0, 48.0), default=12.0,
              show_default=True, help="Highest order listed (half-order steps).")
@click.option("--points", "points", type=click.IntRange(2, 100_000), default=721,
              show_default=True, help="Crank-angle points of the torque curve over one "
                                      "cycle (720 deg).")
@format_option()
@click.option("--out", "out", default=None, metavar="FILE.csv",
              help="Write the torque against crank angle (and each cylinder's pressure) "
                   "as CSV, atomically.")
@click.option("--plot", "plot", default=None, metavar="FILE.png",
              help="Torque against crank angle and the order spectrum (.png, .pdf, .svg).")
def engine_cmd(engine_name, speed, torque, imep, misfire, trace, max_order, points, fmt,
               out, plot):
    """Engine torque against crank angle and its order spectrum at one operating point.

    Orders per crankshaft revolution in half-order steps; amplitude a_q (N m) and phase
    p_q (rad) of a_q sin(q theta + p_q), theta from cylinder 1's firing TDC.
    """
    speed = check_speed(speed, "--speed")
    if torque is not None:
        torque = check_torque(torque, "--torque")
    if not is_physical(engine_name) or engine_name in ENGINES:
        if misfire or trace or imep is not None:
            raise InputError("needs a slider-crank engine (" + ", ".join(PHYSICAL_ENGINES)
                             + " or a file with [geometry])", field="--engine",
                             value=engine_name)
        model = engine(engine_name)
        payload = _table2_payload(model, speed, 100.0 if torque is None else torque,
                                  max_order)
        _emit_orders(payload, fmt)
        return
    eng: PhysicalEngine = physical_engine(engine_name)
    if trace:
        eng = dataclasses.replace(eng, pressure=TracePressure.from_csv(trace))
    if misfire:
        eng = eng.with_misfire(*misfire)
    if imep is not None:
        if torque is not None:
            raise InputError("give either --torque or --imep", field="--imep", value=imep)
        if not (np.isfinite(imep) and imep > 0):
            raise InputError("must be a finite pressure > 0 Pa", field="--imep", value=imep)
        torque = float(eng.torque_for_imep(imep))
    if torque is None and not trace:
        torque = 100.0
    spec = eng.spectrum(speed, torque, max_order=max_order)
    theta = np.linspace(0.0, 4 * np.pi, points)
    crank = eng.torque(theta, speed, spec.mean_torque_nm)
    if out:
        if not str(out).lower().endswith(".csv"):
            raise InputError("file must end in .csv", field="--out", value=out)
        df = crank.to_dataframe()
        atomic_write(out, lambda tmp: df.to_csv(tmp, index=False), field="--out")
    if plot:
        from ...plotting.engine_model import plot_engine_summary

        ref = ENGINES.get({4: "inline4", 6: "inline6", 8: "v8"}.get(eng.n_cylinders, ""))
        plot_to_file(lambda: plot_engine_summary(crank, spec, reference=ref), plot)
    payload = engine_payload(eng, spec, crank, misfire)
    if fmt == "json":
        emit_json(payload)
        return
    _emit_orders(payload, fmt, header=(
        f"{eng.name}: {eng.description}\n{eng.n_cylinders} cylinders, firing order "
        f"{'-'.join(map(str, eng.firing.order))}"
        + (f", misfire {', '.join(map(str, misfire))}" if misfire else "")
        + f"; {speed:g} rad/s, mean torque {spec.mean_torque_nm:.6g} N m, IMEP "
          f"{spec.imep_pa:.6g} Pa, {spec.load_name} {spec.load_value:.6g}, peak pressure "
          f"{spec.peak_pressure_pa:.6g} Pa; torque {payload['min_torque_nm']:.6g} to "
          f"{payload['peak_torque_nm']:.6g} N m"))


def _emit_orders(payload, fmt, header=None):
    import pandas as pd

    if fmt == "json":
        emit_json(payload)
        return
    df = pd.DataFrame(payload["orders"])
    if fmt == "csv":
        emit_csv(df)
        return
    click.echo(header or f"{payload['engine']}: {payload['description']}")
    big = df["amplitude_nm"] > 1e-9 * max(df["amplitude_nm"].max(), 1e-300)
    click.echo("\nOrders (amplitude a_q, phase p_q of a_q sin(q theta + p_q); cancelled "
               "orders omitted):")
    emit_table(df[big])
