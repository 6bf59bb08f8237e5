"""CLI helpers for nonlinear dampers: the --damper option, building the damped grounded
system, and the JSON of a nonlinear periodic response (``dctvib response --damper``)."""

from __future__ import annotations

import dataclasses

import click
import numpy as np

from ..nonlinear.harmonic_balance import periodic_response
from ..nonlinear.harmonic_balance.fourier import evaluate, samples
from ..presets import powertrain
from ..presets.dampers import DAMPER_COUPLING, DamperKind, damper, damper_system
from .options import parse_sets

__all__ = ["damper_option", "method_option", "mean_torque_option", "build_damped",
           "nonlinear_payload", "solve_nonlinear", "run_nonlinear_response"]

_KINDS = "|".join(k.value for k in DamperKind)


def damper_option(default: str = "linear"):
    """--damper linear|alt1|alt2|alt3|alt4|FILE.toml."""
    return click.option(
        "--damper", "damper_name", default=default, show_default=True,
        metavar=f"{_KINDS}|FILE.toml",
        help="Torsional damper K1: linear, the paper's alternatives 1-4 (Fig. 12: alt1 "
             "piecewise stiffness Eq. 20, alt2/alt3 symmetric/asymmetric hysteresis "
             "Eq. 21, alt4 both) or a TOML damper file.")


def method_option(f):
    """--method auto|hbm|time."""
    return click.option("--method", "method", type=click.Choice(["auto", "hbm", "time"]),
                        default="auto", show_default=True,
                        help="Nonlinear steady state by harmonic balance (auto, hbm) or "
                             "by time integration (time).")(f)


def mean_torque_option(f):
    """--mean-torque/--no-mean-torque (alias --include-mean): apply T_E0 statically too
    (Eq. 15). Default: on for a damper with stages (Eq. 20: the static wind-up selects the
    stage), off otherwise (the paper's Eq. 19 about the neutral position)."""
    return click.option(
        "--mean-torque/--no-mean-torque", "--include-mean/--no-include-mean",
        "include_mean", default=None,
        help="Also apply the mean torque T_E0 as a static torque (Eq. 15), so the damper "
             "works about its wound-up position. Default: on for a damper with stages "
             "(alt1, alt4, a file with several stages), off otherwise (Eq. 19 alone).")(f)


def build_damped(model, params, gear, sets, damper_name, meshes=None):
    """(grounded powertrain, Damper, assembled system with the damper's law); ``meshes``
    as :func:`dctvib.powertrain` takes them."""
    pt = powertrain(model, params, gear, vehicle="grounded", overrides=parse_sets(sets),
                    meshes=meshes)
    role = pt.roles.damper
    if role is None:
        from ..errors import ModelError

        raise ModelError("the driveline names no torsional damper ([roles] damper)",
                         field="--damper", value=str(damper_name))
    d = damper(damper_name, float(pt.network.coupling(role).stiffness))
    if d.coupling != role and d.coupling == DAMPER_COUPLING:
        d = dataclasses.replace(d, coupling=role)  # the driveline's damper shaft
    return pt, d, damper_system(pt, d)


def solve_nonlinear(system, eng, speed, torque, method="auto", include_mean=None,
                    progress=None, input_name: str = "engine"):
    """The periodic steady state (HBM or time integration), PeriodicResponse;
    ``include_mean`` None: the library's default (on for a damper with stages);
    ``progress`` reports the time integration's periods (``--method time``, or auto's
    fallback on it)."""
    extra = {} if progress is None else {"progress": progress}
    return periodic_response(system, eng, speed=speed, torque=torque, method=method,
                             include_mean=include_mean, input_name=input_name, **extra)


def nonlinear_payload(pt, eng, dmp, res, revolutions: float = 2.0, points: int = 721
                      ) -> dict:
    """The JSON of ``dctvib response --damper ...``: the linear response's keys plus
    ``method``, ``harmonics``, ``residual``, ``stable`` and ``damper``.

    Per-order amplitudes are those of the engine orders' harmonics of the periodic
    solution (half their peak-to-peak), phases in ``|X| sin(w t + phase)``.
    """
    g = eng.fundamental_order() / res.subharmonic
    w = res.base_frequency_rad_s
    H = res.harmonics
    orders = []
    hs = []
    F = eng.torque_amplitudes(float(res.meta.get("mean_torque_nm", 0.0)))
    for n, amp in zip(eng.orders, F, strict=True):
        h = int(round(n / g))
        hs.append(h)
        orders.append({"order": float(n), "frequency_hz": float(n * res.speed_rad_s
                                                                 / (2 * np.pi)),
                       "torque_amplitude_nm": float(amp)})
    dofs = {}
    for j, d in enumerate(res.dofs):
        per = []
        for n, h in zip(eng.orders, hs, strict=True):
            X = res.angle_harmonics[j, h] if h <= H else 0j
            per.append({"order": float(n),
                        "angle_amplitude_rad": float(abs(X)),
                        "velocity_amplitude_rad_s": float(abs(X) * h * w),
                        "acceleration_amplitude_rad_s2": float(abs(X) * (h * w) ** 2),
                        "angle_phase_rad": float(np.angle(X) + np.pi / 2) if abs(X) else 0.0})
        dofs[d] = {"element": res.labels[j], "angle_p2p_rad": float(res.angle_p2p_rad[j]),
                   "velocity_p2p_rad_s": float(res.velocity_p2p_rad_s[j]),
                   "acceleration_p2p_rad_s2": float(res.acceleration_p2p_rad_s2[j]),
                   "orders": per}
    t = np.linspace(0.0, 2 * np.pi * revolutions / res.speed_rad_s, int(points))
    series = {}
    for j, d in enumerate(res.dofs):
        series[f"{d}_angle_rad"] = evaluate(res.angle_harmonics[j], w * t)
        series[f"{d}_velocity_rad_s"] = evaluate(res.velocity_harmonics[j], w * t)
        series[f"{d}_acceleration_rad_s2"] = evaluate(res.acceleration_harmonics[j], w * t)
    series["engine_torque_nm"] = eng.oscillating_torque(
        t, float(res.meta.get("mean_torque_nm", 0.0)), res.speed_rad_s)
    couplings = _coupling_torques(pt.system, res, eng.orders, hs, w)
    sync = []
    if "synchronizer" in res.dofs:
        k = res.dofs.index("synchronizer")
        J4 = float(pt.system.J[k, k])
        sync = [float(J4 * dofs["synchronizer"]["orders"][i]["acceleration_amplitude_rad_s2"])
                for i in range(len(hs))]
    return {
        "model": pt.model, "gear": pt.parameters.gear, "grounded": pt.grounded,
        "parameter_set": pt.parameters.set_name, "method": res.method,
        "engine": eng.name, "speed_rad_s": float(res.speed_rad_s),
        "mean_torque_nm": float(res.meta.get("mean_torque_nm", 0.0)),
        "fundamental_period_s": float(res.period_s), "orders": orders, "dofs": dofs,
        "couplings": couplings,
        "synchronizer_inertia_torque_amplitude_nm": sync, "time_s": t, "series": series,
        "harmonics": int(res.harmonics), "residual": float(res.residual),
        "stable": bool(res.stable), "damper": dmp.name,
        "damper_description": dmp.description,
        "include_mean": bool(res.meta.get("include_mean", False)),
    }


def run_nonlinear_response(model, params, gear, sets, engine_name, speed, torque,
                           revolutions, points, fmt, plot, damper_name, method,
                           vehicle: str = "grounded", meshes=None, include_mean=None,
                           quiet: bool = False):
    """``dctvib response --damper ... [--method ...]``: the periodic steady state with the
    damper's law, written as JSON (the linear response's keys plus method, harmonics,
    residual, stable), CSV or a table, and optionally the figure of element 4.

    Needs the grounded model (a free vehicle has no periodic steady state).
    """
    from ..errors import ExcitationError, InputError
    from ..excitation import check_speed, check_torque, engine
    from .output import emit_csv, emit_json, emit_table, plot_to_file

    if vehicle != "grounded":
        raise InputError("a nonlinear damper or --method time needs the grounded model "
                         "(Eqs. 16-18): add --vehicle grounded", field="--vehicle",
                         value=vehicle)

    speed = check_speed(speed, "--speed")
    if speed <= 0:
        raise ExcitationError("must be > 0 rad/s for a steady-state response",
                              field="--speed", value=speed)
    torque = check_torque(torque, "--torque")
    eng = engine(engine_name, speed=speed, torque=torque)
    pt, dmp, system = build_damped(model, params, gear, sets, damper_name, meshes)
    from ..progress import Progress

    with Progress("response", None, "periods", quiet=quiet) as bar:
        res = solve_nonlinear(system, eng, speed, torque, method, include_mean, bar,
                              pt.roles.engine_input)
    if plot:
        plot_to_file(lambda: res.plot(dof="synchronizer"), plot)
    if fmt == "json":
        emit_json(nonlinear_payload(pt, eng, dmp, res, revolutions, points))
        return
    df = res.to_dataframe()
    if fmt == "csv":
        emit_csv(df)
        return
    click.echo(f"{pt.description}, gear {pt.parameters.gear}, parameters "
               f"{pt.parameters.set_name}; damper {dmp.name} ({dmp.description}); "
               f"{res.method} periodic steady state (H = {res.harmonics}, residual "
               f"{res.residual:.2g}, {'stable' if res.stable else 'UNSTABLE'}), engine "
               f"{eng.name}, {speed:g} rad/s, mean torque {torque:g} N m ("
               + ("applied statically too, Eq. 15" if res.meta.get("include_mean")
                  else "oscillating part only, Eq. 19") + ")")
    click.echo("\nPeak-to-peak over one period:")
    emit_table(df[["dof", "element", "angle_p2p_rad", "velocity_p2p_rad_s",
                   "acceleration_p2p_rad_s2"]])


def _coupling_torques(system, res, orders, hs, w) -> dict:
    """Torque carried by every coupling of a periodic solution, as in the linear JSON:
    ``k twist + c twist_rate`` for linear couplings, ``law(twist, rate) + c twist_rate``
    where a nonlinear law replaces the spring (N m). Peak-to-peak from samples of one
    period (2048 or more points); per-order amplitudes and phases (sine convention) by FFT.
    """
    twist = system.D @ res.angle_harmonics  # (nc, H+1), Re sum X_h e^{i h tau}
    H = twist.shape[-1] - 1
    N = max(2048, 1 << int(np.ceil(np.log2(16 * (H + 1)))))
    rate = 1j * np.arange(H + 1) * w * twist
    s_tw, s_rt = samples(twist, N), samples(rate, N)
    torque = system.k[:, None] * s_tw + system.c[:, None] * s_rt
    for i, name in enumerate(res.couplings):
        c = system.coupling_index(name)
        torque[c] = res.laws[i].torque(s_tw[c], s_rt[c]) + system.c[c] * s_rt[c]
    T = np.fft.rfft(torque, axis=-1) / N
    T[:, 1:] *= 2.0
    out = {}
    for c, name in enumerate(system.couplings):
        per = []
        for n, h in zip(orders, hs, strict=True):
            z = 1j * T[c, h] if h < T.shape[-1] else 0j  # Re(X e^{i t}) = Im(iX e^{i t})
            per.append({"order": float(n), "torque_amplitude_nm": float(abs(z)),
                        "torque_phase_rad": float(np.angle(z)) if abs(z) else 0.0})
        out[name] = {"torque_p2p_nm": float(torque[c].max() - torque[c].min()),
                     "orders": per}
    return out
