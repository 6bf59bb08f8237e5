"""Engine forcing of the harmonic balance as a function of engine speed.

A Table 2 engine's harmonics are fixed fractions of the mean torque (Eq. 19), so its
forcing per harmonic of the base frequency does not depend on speed. A slider-crank
engine's order coefficients are ``C_q(Omega) = G0_q + u(T_E0) G1_q + Omega^2 H_q``
(gas torque at the load, plus the reciprocating inertia torque growing as the square of
speed; :mod:`dctvib.excitation.slider_crank`); with the torque
``T = Re sum_q 2 C_q e^{i q theta}`` the forcing of harmonic ``h = q / g`` is

    F_h(Omega) = 2 (G0_q + u G1_q) + Omega^2 2 H_q,

and its rate for the continuation's Jacobian, with ``omega = g Omega`` the base
frequency, ``dF_h/domega = 2 Omega (2 H_q) / g``.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from .condensation import forcing_harmonics

__all__ = ["SpeedForcing", "speed_forcing"]

#: Orders whose coefficients stay below this fraction of the largest are dropped
#: (round-off of what an even firing cancels).
CANCELLED = 1e-9
#: Highest engine speed at which the cancellation test above is made, rad/s.
REFERENCE_TOP_SPEED = 1000.0


@dataclass(frozen=True)
class SpeedForcing:
    """Forcing ``F_h(Omega) = base_h + Omega^2 quad_h`` per harmonic h, N m."""

    base: dict[int, complex]
    quad: dict[int, complex] = field(default_factory=dict)

    @property
    def speed_dependent(self) -> bool:
        """True when some harmonic grows with speed."""
        return bool(self.quad)

    def at(self, speed: float) -> dict[int, complex]:
        """The forcing at engine speed ``speed`` (rad/s)."""
        if not self.quad:
            return self.base
        out = dict(self.base)
        for h, v in self.quad.items():
            out[h] = out.get(h, 0.0) + float(speed) ** 2 * v
        return out

    def rate(self, speed: float, g: float) -> dict[int, complex] | None:
        """``dF_h / domega`` (N m s/rad) at ``speed`` (rad/s) with ``omega = g speed``, or
        None when the forcing does not depend on speed."""
        if not self.quad:
            return None
        return {h: 2.0 * float(speed) * v / float(g) for h, v in self.quad.items()}


def speed_forcing(engine_spec, eng, mean_torque: float, g: float,
                  include_mean: bool = False) -> SpeedForcing:
    """The :class:`SpeedForcing` of ``engine_spec`` (its :class:`EngineModel` ``eng``,
    base frequency ``g`` times the engine speed; Eq. 19, or Eq. 15 with
    ``include_mean``)."""
    from ...excitation.engine_speeds import _physical

    phys = _physical(engine_spec)
    if phys is None:
        return SpeedForcing(forcing_harmonics(eng, mean_torque, 1.0, g, include_mean))
    T0 = float(mean_torque)
    sb = phys.spectra(np.array([0.0, 1.0]), [T0])
    C0, C1 = sb.coefficient_nm[0, 0], sb.coefficient_nm[1, 0]
    A, B = C0, C1 - C0                            # C(Omega) = A + Omega^2 B
    # cancelled orders: below round-off of the largest coefficient at any speed up to
    # REFERENCE_TOP_SPEED (|A| in N m, |B| Omega^2 in N m)
    top = REFERENCE_TOP_SPEED ** 2
    big = float(np.max(np.abs(A) + top * np.abs(B)))
    base: dict[int, complex] = {}
    quad: dict[int, complex] = {}
    for q, a, b in zip(sb.orders, A, B, strict=True):
        if abs(a) + top * abs(b) <= CANCELLED * big:
            continue
        hr = q / g
        h = int(round(hr))
        if h < 1 or abs(hr - h) > 1e-9 * max(1.0, hr):
            from ...errors import ExcitationError

            raise ExcitationError("engine order is not a multiple of the base frequency",
                                  field="order", value=float(q))
        base[h] = base.get(h, 0.0) + 2.0 * complex(a)
        quad[h] = quad.get(h, 0.0) + 2.0 * complex(b)
    if include_mean:
        base[0] = base.get(0, 0.0) + T0
    return SpeedForcing(base, quad)
