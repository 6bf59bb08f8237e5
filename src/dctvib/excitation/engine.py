"""Engine torque: mean torque plus engine-order harmonics (paper Eqs. 15 and 19, Table 2).

Time form at constant speed Omega (Eq. 15, with a phase per order)::

    T_E(t) = T_E0 + sum_k A_k T_E0 sin(n_k Omega t + p_k)

Oscillating part only (Eq. 19): the same without ``T_E0``. Crank-angle form, for
time-domain work where the excitation follows the engine's actual angle theta_1::

    T_E(theta_1) = T_E0 (1 + sum_k A_k sin(n_k theta_1 + p_k))

Orders n_k are counted per crankshaft revolution; A_k is a fraction of the mean
torque. Units: N m, rad, rad/s, s.

Besides the fixed Table 2 spectra, :func:`.engine_lookup.engine` resolves slider-crank engines
(:mod:`dctvib.excitation.slider_crank`: cylinder pressure, reciprocating inertia, firing
order) into an EngineModel at a given speed and mean torque.
"""

from __future__ import annotations

import functools
import math
import tomllib
from dataclasses import dataclass
from enum import StrEnum
from fractions import Fraction
from pathlib import Path

import numpy as np

from ..errors import ExcitationError, InputError

__all__ = ["Harmonic", "EngineModel", "EngineKind", "ENGINES",
           "check_speed", "check_torque", "REFERENCE_SPEED_RAD_S", "REFERENCE_TORQUE_NM"]


#: Largest accepted speed, rad/s (about 10 million rpm): beyond it order frequencies and
#: their products with the inertias leave any meaning (and overflow for huge values).
MAX_SPEED_RAD_S = 1e6
#: Smallest non-zero speed the command line accepts, rad/s (one revolution in 200 years);
#: the steady-state analyses refuse speeds whose period 2 pi / speed overflows.
MIN_SPEED_RAD_S = 1e-9


def speed_with_unit(speed, field: str = "speed"):
    """:func:`dctvib.units.speeds_rad_s` (a string carries its unit, ``"3000rpm"``;
    anything else passes through), its refusal an ExcitationError naming ``field``."""
    from ..units import speeds_rad_s

    try:
        return speeds_rad_s(speed, field)
    except InputError as exc:
        raise ExcitationError(exc.message, field=field, value=speed) from None


def check_speed(speed, field: str = "speed") -> float:
    """Return an engine speed (rad/s) if finite, >= 0 and at most
    :data:`MAX_SPEED_RAD_S`, else raise ExcitationError (True is not a speed). A string
    carries its unit: ``"3000rpm"``, ``"314.16rad/s"`` (:func:`dctvib.units.speed_rad_s`)."""
    given = speed
    speed = speed_with_unit(speed, field)
    try:
        if isinstance(speed, bool):
            raise TypeError  # True is not a speed
        v = float(speed)
    except (TypeError, ValueError):
        raise ExcitationError("must be a number (rad/s)", field=field, value=given) from None
    if not math.isfinite(v) or v < 0:
        raise ExcitationError("must be a finite speed >= 0 rad/s", field=field, value=given)
    if v > MAX_SPEED_RAD_S:
        raise ExcitationError(f"must be at most {MAX_SPEED_RAD_S:g} rad/s", field=field,
                              value=given)
    return v


#: Largest accepted torque magnitude, N m: far beyond any powertrain, small enough that
#: harmonic amplitudes, responses and energies stay clear of floating-point overflow.
MAX_TORQUE_NM = 1e9


def check_torque(torque, field: str = "torque") -> float:
    """Return a torque (N m) if finite and ``|torque| <= MAX_TORQUE_NM``, else raise
    ExcitationError."""
    try:
        if isinstance(torque, bool):
            raise TypeError  # True is not a torque
        v = float(torque)
    except (TypeError, ValueError):
        raise ExcitationError("must be a number (N m)", field=field, value=torque) from None
    if not math.isfinite(v):
        raise ExcitationError("must be a finite torque in N m", field=field, value=torque)
    if abs(v) > MAX_TORQUE_NM:
        raise ExcitationError(f"must not exceed {MAX_TORQUE_NM:g} N m in magnitude",
                              field=field, value=torque)
    return v


#: Largest harmonic amplitude A_k, a fraction of the mean torque: real engines reach a
#: few (Table 2: 1.8); beyond this the "harmonics" are no longer a torque ripple.
MAX_AMPLITUDE = 1e3
#: Highest engine order, per crankshaft revolution.
MAX_ORDER = 1e4

#: What a Harmonic's fields must be (the error message for a bad one).
_HARMONIC_RULES = {
    "order": f"must be a number > 0 and <= {MAX_ORDER:g} (per crankshaft revolution)",
    "amplitude": f"must be a number from 0 to {MAX_AMPLITUDE:g} (a fraction of the mean "
                 "torque)",
    "phase": "must be a finite number (rad)"}


@dataclass(frozen=True)
class Harmonic:
    """One engine order.

    Parameters
    ----------
    order : float
        Harmonic order n, per crankshaft revolution, > 0.
    amplitude : float
        A, fraction of mean torque, >= 0.
    phase : float
        p, rad.
    """

    order: float
    amplitude: float
    phase: float = 0.0

    def __post_init__(self):
        for name in ("order", "amplitude", "phase"):
            raw = getattr(self, name)
            try:
                if isinstance(raw, bool | str | bytes):
                    raise TypeError
                val = float(raw)
            except (TypeError, ValueError):
                raise ExcitationError(_HARMONIC_RULES[name], field=name, value=raw) from None
            if name == "order":
                ok = math.isfinite(val) and 0 < val <= MAX_ORDER
            elif name == "amplitude":
                ok = math.isfinite(val) and 0 <= val <= MAX_AMPLITUDE
            else:
                ok = math.isfinite(val)
            if not ok:
                raise ExcitationError(_HARMONIC_RULES[name], field=name, value=raw)
            object.__setattr__(self, name, val)


@dataclass(frozen=True)
class EngineModel:
    """An engine's torque as mean plus harmonics.

    Attributes
    ----------
    name : str
        Identifier.
    harmonics : tuple of Harmonic
        The orders with amplitude and phase.
    description : str
        Provenance (e.g. "Walker & Zhang 2014, Table 2").
    cycle_revolutions : float
        Crankshaft revolutions per engine cycle (2 for a four-stroke), for plots.
    """

    name: str
    harmonics: tuple[Harmonic, ...]
    description: str = ""
    cycle_revolutions: float = 2.0

    def __post_init__(self):
        if not self.harmonics:
            raise ExcitationError("an engine needs at least one harmonic", field="orders",
                                  value=[])
        object.__setattr__(self, "harmonics", tuple(self.harmonics))
        if not all(isinstance(h, Harmonic) for h in self.harmonics):
            raise ExcitationError("harmonics must be Harmonic objects", field="harmonics",
                                  value=self.harmonics)
        orders = [h.order for h in self.harmonics]
        if len(set(orders)) != len(orders):
            raise ExcitationError("orders must be distinct", field="orders", value=orders)
        try:
            rev = float(self.cycle_revolutions)
        except (TypeError, ValueError):
            rev = math.nan
        if isinstance(self.cycle_revolutions, bool) or not (math.isfinite(rev) and rev > 0):
            raise ExcitationError("must be a finite number > 0 (crankshaft revolutions per "
                                  "engine cycle)", field="cycle_revolutions",
                                  value=self.cycle_revolutions)
        object.__setattr__(self, "cycle_revolutions", rev)

    @property
    def orders(self) -> np.ndarray:
        """Harmonic orders n_k (per revolution)."""
        return np.array([h.order for h in self.harmonics])

    @property
    def amplitudes(self) -> np.ndarray:
        """Amplitudes A_k (fraction of mean torque)."""
        return np.array([h.amplitude for h in self.harmonics])

    @property
    def phases(self) -> np.ndarray:
        """Phases p_k (rad)."""
        return np.array([h.phase for h in self.harmonics])

    def order_frequencies(self, speed) -> np.ndarray:
        """Excitation frequencies n_k Omega (rad/s) at engine speed ``speed`` (rad/s)."""
        return self.orders * check_speed(speed)

    def torque_amplitudes(self, mean_torque) -> np.ndarray:
        """Per-order torque amplitudes A_k T_E0 (N m)."""
        return self.amplitudes * abs(check_torque(mean_torque, "mean_torque"))

    def complex_amplitudes(self, mean_torque) -> np.ndarray:
        """Complex amplitudes F_k (N m) with ``A_k T0 sin(w t + p) = Im(F_k e^{i w t})``."""
        T0 = check_torque(mean_torque, "mean_torque")
        return T0 * self.amplitudes * np.exp(1j * self.phases)

    def oscillating_torque(self, t, mean_torque, speed):
        """Eq. 19: sum_k A_k T_E0 sin(n_k Omega t + p_k), N m, at times ``t`` (s)."""
        t = np.asarray(t, dtype=float)
        w = self.order_frequencies(speed)
        T0 = check_torque(mean_torque, "mean_torque")
        arg = t[..., None] * w + self.phases
        return T0 * np.sum(self.amplitudes * np.sin(arg), axis=-1)

    def torque(self, t, mean_torque, speed):
        """Eq. 15: T_E0 + oscillating part, N m, at times ``t`` (s)."""
        return check_torque(mean_torque, "mean_torque") + self.oscillating_torque(
            t, mean_torque, speed)

    def torque_at_angle(self, theta, mean_torque):
        """Crank-angle form T_E0 (1 + sum_k A_k sin(n_k theta + p_k)), N m; theta in rad."""
        theta = np.asarray(theta, dtype=float)
        T0 = check_torque(mean_torque, "mean_torque")
        return T0 * (1.0 + np.sum(self.amplitudes * np.sin(theta[..., None] * self.orders
                                                           + self.phases), axis=-1))

    def cycle_torque_percent(self, n_points: int = 721):
        """Paper Fig. 6: crank angle (rad) over one engine cycle and T_E / T_E0 in percent."""
        theta = np.linspace(0.0, 2 * np.pi * self.cycle_revolutions, int(n_points))
        return theta, 100.0 * self.torque_at_angle(theta, 1.0)

    def fundamental_order(self, max_denominator: int = 1000) -> float:
        """Largest order g with every n_k an integer multiple of g (the lowest common order).

        Orders are read as fractions with denominators up to ``max_denominator``. The
        response to the engine then repeats exactly every ``2 pi / (g Omega)`` s.

        Raises
        ------
        ExcitationError
            If an order is not such a fraction to 1e-9 (the orders are not commensurate
            and the torque is not periodic).
        """
        return _lowest_common_order(tuple(h.order for h in self.harmonics),
                                    int(max_denominator))

    @classmethod
    def from_toml(cls, path: str | Path) -> EngineModel:
        """Read an engine from TOML: ``orders``, ``amplitudes`` and optional ``phases``
        (rad), ``name``, ``description``, ``cycle_revolutions``.

        Raises
        ------
        ExcitationError
            If the file is missing or malformed, or the lists do not match.
        """
        from ..files import load_toml

        label = str(path)
        try:
            raw = load_toml(path, "engine", ExcitationError)
        except FileNotFoundError:
            raise ExcitationError("no such engine preset or file (presets: "
                                  f"{', '.join(ENGINES)}, si-inline4, si-inline6, si-v8, "
                                  "diesel-inline6)", field="engine",
                                  value=label) from None
        except (OSError, UnicodeDecodeError, tomllib.TOMLDecodeError) as exc:
            raise ExcitationError(f"cannot read engine file: {exc}", field="engine",
                                  value=label) from None
        allowed = {"name", "orders", "amplitudes", "phases", "description",
                   "cycle_revolutions"}
        for key in raw:
            if key not in allowed:
                raise ExcitationError(f"unknown key in engine file (allowed: "
                                      f"{', '.join(sorted(allowed))})", field=key,
                                      value=raw[key])
        for key in ("orders", "amplitudes"):
            if key not in raw:
                raise ExcitationError(f"missing key in engine file {label}", field=key,
                                      value=None)
        orders, amps = raw["orders"], raw["amplitudes"]
        phases = raw.get("phases", [0.0] * len(orders) if isinstance(orders, list) else None)
        for key, val in (("orders", orders), ("amplitudes", amps), ("phases", phases)):
            if not isinstance(val, list) or not all(isinstance(x, int | float)
                                                    and not isinstance(x, bool) for x in val):
                raise ExcitationError("must be a list of numbers", field=key, value=val)
        if not (len(orders) == len(amps) == len(phases)):
            raise ExcitationError("orders, amplitudes and phases must have the same length",
                                  field="amplitudes",
                                  value=f"{len(orders)} orders, {len(amps)} amplitudes, "
                                        f"{len(phases)} phases")
        harmonics = []
        for k, (o, a, p) in enumerate(zip(orders, amps, phases, strict=True)):
            try:
                harmonics.append(Harmonic(float(o), float(a), float(p)))
            except ExcitationError as exc:
                key = {"order": "orders", "amplitude": "amplitudes", "phase": "phases"}
                raise ExcitationError(f"{exc.message} (in engine file {label})",
                                      field=f"{key[exc.field]}[{k}]", value=exc.value) from None
        harmonics = tuple(harmonics)
        return cls(str(raw.get("name", Path(path).stem)), harmonics,
                   str(raw.get("description", f"user file {label}")),
                   raw.get("cycle_revolutions", 2.0))


class EngineKind(StrEnum):
    """The engines of the paper's Table 2."""

    INLINE4 = "inline4"
    INLINE6 = "inline6"
    V8 = "v8"


def _table2(name, orders, amps, text):
    return EngineModel(name, tuple(Harmonic(o, a) for o, a in zip(orders, amps, strict=True)),
                       f"{text}; Walker & Zhang (2014), Table 2")


#: The paper's Table 2 engines.
ENGINES: dict[str, EngineModel] = {
    EngineKind.INLINE4.value: _table2("inline4", (2, 4), (1.8, 0.7), "inline four-cylinder"),
    EngineKind.INLINE6.value: _table2("inline6", (3, 6, 9), (1.2, 0.5, 0.2),
                                      "inline six-cylinder"),
    EngineKind.V8.value: _table2("v8", (4, 8, 16), (0.9, 0.15, 0.03), "V8, even firing"),
}


#: Operating point (rad/s, N m) at which a slider-crank engine is resolved by
#: :func:`dctvib.excitation.engine_lookup.engine` when the caller gives none: the paper's
#: 100 rad/s and 100 N m.
REFERENCE_SPEED_RAD_S = 100.0
REFERENCE_TORQUE_NM = 100.0


@functools.lru_cache(maxsize=1024)
def _lowest_common_order(orders: tuple[float, ...], max_denominator: int) -> float:
    """:meth:`EngineModel.fundamental_order` of engines with these orders (cached: a phase
    or speed study asks for it for thousands of engines with the same orders)."""
    fr = [Fraction(o).limit_denominator(max_denominator) for o in orders]
    for o, f in zip(orders, fr, strict=True):
        if abs(float(f) - o) > 1e-9 * o:
            raise ExcitationError(f"order is not a fraction with denominator <= "
                                  f"{max_denominator}: the engine torque is not periodic",
                                  field="orders", value=o)
    num = 0
    den = 1
    for f in fr:
        den = den * f.denominator // math.gcd(den, f.denominator)
    for f in fr:
        num = math.gcd(num, int(f * den))
    return num / den
