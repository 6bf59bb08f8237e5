"""Nonlinear coupling laws: multi-stage stiffness and hysteresis (paper Eqs. 20-21).

Every law follows :class:`dctvib.model.laws_protocol.CouplingLaw`: it replaces a
coupling's linear spring ``k * twist`` by ``torque(twist, twist_rate)`` (N m); the
coupling's viscous damping ``c * twist_rate`` stays. ``twist = D[c] @ q`` (rad) is the
coupling's relative angle ``theta_b - theta_a`` and ``twist_rate`` its rate (rad/s);
the generalized force on the degrees of freedom is ``-D[c]^T torque``.

Sign convention against the paper. For the damper K1 (``a`` = engine, ``b`` =
clutch) the twist is ``theta_2 - theta_1``, while Eq. 20 is written in
``theta_1 - theta_2 = -twist`` (engine minus clutch). Laws here take the *twist*;
:meth:`MultiStageStiffness.eq20` and :class:`Hysteresis` translate the paper's
regions (``theta_1 - theta_2 >= 0`` is ``twist <= 0``).

All methods are vectorised element by element over numpy arrays.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from ..errors import ParameterError

__all__ = ["LinearStiffness", "CubicStiffness", "MultiStageStiffness", "Hysteresis", "CombinedLaw",
           "law_summary"]


def _finite(name: str, value, *, nonnegative: bool = False, positive: bool = False) -> float:
    try:
        v = float(value)
    except (TypeError, ValueError):
        raise ParameterError("must be a real number", field=name, value=value) from None
    if not np.isfinite(v):
        raise ParameterError("must be finite", field=name, value=value)
    if nonnegative and v < 0:
        raise ParameterError("must be >= 0", field=name, value=value)
    if positive and v <= 0:
        raise ParameterError("must be > 0", field=name, value=value)
    return v


def _softplus(u: np.ndarray) -> np.ndarray:
    """log(1 + exp(u)), overflow-safe."""
    return np.logaddexp(0.0, u)


def _sigmoid(u: np.ndarray) -> np.ndarray:
    """1 / (1 + exp(-u)) = (1 + tanh(u / 2)) / 2."""
    return 0.5 * (1.0 + np.tanh(0.5 * u))


@dataclass(frozen=True)
class LinearStiffness:
    """A linear spring as a law: ``torque = k * twist`` (N m).

    Parameters
    ----------
    k : float
        Stiffness, N m/rad, >= 0.
    """

    k: float

    def __post_init__(self):
        object.__setattr__(self, "k", _finite("k", self.k, nonnegative=True))

    def torque(self, twist, twist_rate):
        """``k * twist`` (N m); twist in rad, twist_rate in rad/s (unused)."""
        return self.k * np.asarray(twist, float) + 0.0 * np.asarray(twist_rate, float)

    def stiffness(self, twist, twist_rate):
        """``k`` (N m/rad), broadcast to the input shape."""
        return np.full(np.broadcast(np.asarray(twist), np.asarray(twist_rate)).shape, self.k)

    def damping(self, twist, twist_rate):
        """0 (N m s/rad)."""
        return np.zeros(np.broadcast(np.asarray(twist), np.asarray(twist_rate)).shape)


@dataclass(frozen=True)
class CubicStiffness:
    """Duffing-type spring: ``torque = k twist + k3 twist^3`` (N m), twist in rad.

    Parameters
    ----------
    k : float
        Linear stiffness, N m/rad, >= 0.
    k3 : float
        Cubic coefficient, N m/rad^3 (> 0 hardening, < 0 softening).
    """

    k: float
    k3: float

    def __post_init__(self):
        object.__setattr__(self, "k", _finite("k", self.k, nonnegative=True))
        object.__setattr__(self, "k3", _finite("k3", self.k3))

    def torque(self, twist, twist_rate):
        """``k s + k3 s^3``, N m."""
        s = np.asarray(twist, float) + 0.0 * np.asarray(twist_rate, float)
        return self.k * s + self.k3 * s ** 3

    def stiffness(self, twist, twist_rate):
        """``k + 3 k3 s^2``, N m/rad."""
        s = np.asarray(twist, float) + 0.0 * np.asarray(twist_rate, float)
        return self.k + 3.0 * self.k3 * s ** 2

    def damping(self, twist, twist_rate):
        """0 N m s/rad."""
        return np.zeros(np.broadcast(np.asarray(twist), np.asarray(twist_rate)).shape)

    @property
    def reference_stiffness(self) -> float:
        """``k``, N m/rad."""
        return self.k


@dataclass(frozen=True)
class MultiStageStiffness:
    """Piecewise-linear (multi-stage) spring, optionally smoothed; paper Eq. 20 generalised.

    Stage ``j`` (``j = 0..m``) has stiffness ``k_j`` (N m/rad) on
    ``b_j <= twist < b_{j+1}`` with breakpoints ``b_1 < ... < b_m`` (rad) and
    ``b_0 = -inf``, ``b_{m+1} = +inf``. The torque is the integral of the stiffness
    from the neutral position, so ``torque(0) = 0``:

        T(s) = k_0 s + sum_j (k_j - k_{j-1}) [ r(s - b_j) - r(-b_j) ],

    with the ramp ``r(u) = max(u, 0)``; with ``smoothing = e > 0`` (rad) the ramp is
    ``r(u) = e log(1 + exp(u / e))``, so the stiffness changes from stage to stage as
    ``(1 + tanh((s - b_j) / (2 e))) / 2``. Stiffness is ``dT/ds``; damping 0. Far from
    a smoothed corner the torque differs from the exact one by a constant of order
    ``|k_j - k_(j-1)| e log 2`` (the price of keeping ``T(0) = 0``).

    Paper Eq. 20, ``K1 = k1a`` for ``theta_1 - theta_2 >= 0`` and ``k1b`` below, is
    :meth:`eq20` (twist ``= theta_2 - theta_1``, so ``k1a`` acts for twist < 0).

    Parameters
    ----------
    stiffnesses : sequence of float
        ``k_0 .. k_m``, N m/rad, each >= 0; one more than the breakpoints.
    breakpoints : sequence of float
        ``b_1 .. b_m``, rad, strictly increasing, finite.
    smoothing : float
        Width ``e`` of the transitions, rad, >= 0 (0: exact corners).

    Raises
    ------
    ParameterError
        Naming the field and the offending value.
    """

    stiffnesses: tuple[float, ...]
    breakpoints: tuple[float, ...] = ()
    smoothing: float = 0.0

    def __post_init__(self):
        ks = _as_list("stiffnesses", self.stiffnesses)
        bs = _as_list("breakpoints", self.breakpoints)
        ks = tuple(_finite(f"stiffnesses[{i}]", k, nonnegative=True) for i, k in enumerate(ks))
        bs = tuple(_finite(f"breakpoints[{i}]", b) for i, b in enumerate(bs))
        if len(ks) != len(bs) + 1:
            raise ParameterError(f"needs one more stiffness than breakpoints ({len(bs)} "
                                 "breakpoints)", field="stiffnesses", value=list(ks))
        for i in range(1, len(bs)):
            if not bs[i] > bs[i - 1]:
                raise ParameterError("breakpoints must be strictly increasing",
                                     field=f"breakpoints[{i}]", value=bs[i])
        object.__setattr__(self, "stiffnesses", ks)
        object.__setattr__(self, "breakpoints", bs)
        object.__setattr__(self, "smoothing",
                           _finite("smoothing", self.smoothing, nonnegative=True))

    @classmethod
    def eq20(cls, k1a: float, k1b: float, smoothing: float = 0.0) -> MultiStageStiffness:
        """Paper Eq. 20: ``k1a`` (N m/rad) for ``theta_1 - theta_2 >= 0`` (twist <= 0),
        ``k1b`` for ``theta_1 - theta_2 < 0`` (twist > 0); ``smoothing`` in rad."""
        return cls((k1a, k1b), (0.0,), smoothing)

    def _ramp(self, u):
        e = self.smoothing
        return np.maximum(u, 0.0) if e == 0 else e * _softplus(u / e)

    def _step(self, u):
        e = self.smoothing
        return (u >= 0).astype(float) if e == 0 else _sigmoid(u / e)

    def torque(self, twist, twist_rate):
        """Torque, N m, at twist (rad); twist_rate (rad/s) only sets the shape."""
        s = np.asarray(twist, float) + 0.0 * np.asarray(twist_rate, float)
        k = self.stiffnesses
        out = k[0] * s
        for j, b in enumerate(self.breakpoints, start=1):
            out = out + (k[j] - k[j - 1]) * (self._ramp(s - b) - self._ramp(np.float64(-b)))
        return out

    def stiffness(self, twist, twist_rate):
        """d torque / d twist, N m/rad."""
        s = np.asarray(twist, float) + 0.0 * np.asarray(twist_rate, float)
        k = self.stiffnesses
        out = np.full(s.shape, k[0])
        for j, b in enumerate(self.breakpoints, start=1):
            out = out + (k[j] - k[j - 1]) * self._step(s - b)
        return out

    def damping(self, twist, twist_rate):
        """0 N m s/rad (a spring)."""
        return np.zeros(np.broadcast(np.asarray(twist), np.asarray(twist_rate)).shape)

    @property
    def reference_stiffness(self) -> float:
        """Stiffness at the neutral position, N m/rad (for linearisation)."""
        return float(self.stiffness(0.0, 0.0))


@dataclass(frozen=True)
class Hysteresis:
    """Friction-type hysteresis torque of a torsional damper: this library's reading of
    paper Eq. 21.

    Eq. 21 lost its operators in the extracted text (see ``equations.md``). The paper
    describes a torque of tanh functions of the relative velocity, with hysteresis
    torque coefficients H1 for the positive and H2 for the negative region and phase
    coefficients phi1, phi2 for the transitions; its first term survives as
    ``H2/2 tanh(theta_2' - theta_1')``. The form implemented here (our reading, not the
    paper's verbatim equation) is, with ``x = theta_1 - theta_2 = -twist`` (rad, as in
    Eq. 20) and ``v = theta_2' - theta_1' = twist_rate`` (rad/s, as in Eq. 21):

        T_H = tanh(v / v_e) [ H1/4 (1 + tanh((x - phi1) / x_e))
                            + H2/4 (1 - tanh((x + phi2) / x_e)) ]

    It opposes relative motion (it adds to the transmitted torque in the sense of
    the twist rate, like a viscous damper, so the generalized force ``-D^T T_H``
    removes energy), has magnitude ``H1/2`` deep in the positive region
    ``x > phi1`` and ``H2/2`` deep in the negative region ``x < -phi2``, so that the
    torque jumps by ``H1`` (resp. ``H2``) on a velocity reversal: H is the height of
    the hysteresis loop, N m. phi1, phi2 (rad) place the transitions; with
    ``phi1 = phi2 = 0`` it reduces to ``H2/2 tanh(v) + (H1/4 - H2/4) tanh(v)(1 +
    tanh(x))`` for unit smoothing, close to the surviving tokens of Eq. 21, and with
    ``H1 = H2 = H`` to the symmetric ``H/2 tanh(v / v_e)``. The work done per cycle
    equals the loop area ``oint T_H d(twist)``, always >= 0.

    Parameters
    ----------
    H1, H2 : float
        Loop heights in the positive and negative regions, N m, >= 0.
    phi1, phi2 : float
        Transition positions, rad (finite; 0 puts both at the neutral position).
    velocity_smoothing : float
        ``v_e``, rad/s, > 0 (the paper's tanh of a velocity in rad/s: 1 rad/s).
    displacement_smoothing : float
        ``x_e``, rad, > 0.
    """

    H1: float
    H2: float
    phi1: float = 0.0
    phi2: float = 0.0
    velocity_smoothing: float = 1.0
    displacement_smoothing: float = 5e-3

    def __post_init__(self):
        for name in ("H1", "H2"):
            object.__setattr__(self, name, _finite(name, getattr(self, name),
                                                   nonnegative=True))
        for name in ("phi1", "phi2"):
            object.__setattr__(self, name, _finite(name, getattr(self, name)))
        for name in ("velocity_smoothing", "displacement_smoothing"):
            object.__setattr__(self, name, _finite(name, getattr(self, name), positive=True))

    def _level(self, x):
        xe = self.displacement_smoothing
        return (0.25 * self.H1 * (1.0 + np.tanh((x - self.phi1) / xe))
                + 0.25 * self.H2 * (1.0 - np.tanh((x + self.phi2) / xe)))

    def _dlevel_dx(self, x):
        xe = self.displacement_smoothing
        return (0.25 * self.H1 / xe * (1.0 - np.tanh((x - self.phi1) / xe) ** 2)
                - 0.25 * self.H2 / xe * (1.0 - np.tanh((x + self.phi2) / xe) ** 2))

    def torque(self, twist, twist_rate):
        """Hysteresis torque T_H, N m, at twist (rad) and twist rate (rad/s)."""
        s, v = np.broadcast_arrays(np.asarray(twist, float), np.asarray(twist_rate, float))
        return np.tanh(v / self.velocity_smoothing) * self._level(-s)

    def stiffness(self, twist, twist_rate):
        """d T_H / d twist, N m/rad (nonzero only across the region transitions)."""
        s, v = np.broadcast_arrays(np.asarray(twist, float), np.asarray(twist_rate, float))
        return -np.tanh(v / self.velocity_smoothing) * self._dlevel_dx(-s)

    def damping(self, twist, twist_rate):
        """d T_H / d twist_rate, N m s/rad."""
        s, v = np.broadcast_arrays(np.asarray(twist, float), np.asarray(twist_rate, float))
        ve = self.velocity_smoothing
        return self._level(-s) / ve * (1.0 - np.tanh(v / ve) ** 2)

    @property
    def reference_stiffness(self) -> float:
        """0 N m/rad: hysteresis adds no spring."""
        return 0.0


@dataclass(frozen=True)
class CombinedLaw:
    """The sum of several laws acting on one coupling, e.g. a multi-stage spring with
    hysteresis (the paper's alternative 4: Eq. 20 with the asymmetric Eq. 21).

    Parameters
    ----------
    parts : tuple of laws
        Each following the coupling-law protocol; torques (N m), stiffnesses (N m/rad)
        and dampings (N m s/rad) add.
    """

    parts: tuple

    def __post_init__(self):
        parts = tuple(self.parts)
        if not parts:
            raise ParameterError("a combined law needs at least one part", field="parts",
                                 value=[])
        for p in parts:
            if not all(hasattr(p, m) for m in ("torque", "stiffness", "damping")):
                raise ParameterError("not a coupling law", field="parts", value=p)
        object.__setattr__(self, "parts", parts)

    def torque(self, twist, twist_rate):
        """Sum of the parts' torques, N m."""
        return sum(p.torque(twist, twist_rate) for p in self.parts)

    def stiffness(self, twist, twist_rate):
        """Sum of the parts' stiffnesses, N m/rad."""
        return sum(p.stiffness(twist, twist_rate) for p in self.parts)

    def damping(self, twist, twist_rate):
        """Sum of the parts' dampings, N m s/rad."""
        return sum(p.damping(twist, twist_rate) for p in self.parts)

    @property
    def reference_stiffness(self) -> float:
        """Sum of the parts' neutral stiffnesses, N m/rad."""
        return float(sum(reference_stiffness(p) for p in self.parts))


def reference_stiffness(law) -> float:
    """A law's stiffness at the neutral position (N m/rad), for linearisation."""
    ref = getattr(law, "reference_stiffness", None)
    if ref is not None:
        return float(ref)
    return float(np.asarray(law.stiffness(np.zeros(1), np.zeros(1)))[0])


def law_summary(law) -> str:
    """One-line description of a law, with units."""
    if law is None:
        return "linear"
    if isinstance(law, LinearStiffness):
        return f"linear spring {law.k:g} N m/rad"
    if isinstance(law, MultiStageStiffness):
        return (f"multi-stage spring k = {list(law.stiffnesses)} N m/rad, breakpoints "
                f"{list(law.breakpoints)} rad, smoothing {law.smoothing:g} rad")
    if isinstance(law, Hysteresis):
        return (f"hysteresis H1 = {law.H1:g} N m, H2 = {law.H2:g} N m, phi1 = {law.phi1:g} "
                f"rad, phi2 = {law.phi2:g} rad")
    if isinstance(law, CombinedLaw):
        return " + ".join(law_summary(p) for p in law.parts)
    return type(law).__name__


def _as_list(name: str, values) -> list:
    if isinstance(values, str | bytes) or not isinstance(values, Sequence | np.ndarray):
        raise ParameterError("must be a list of numbers", field=name, value=values)
    return list(values)
