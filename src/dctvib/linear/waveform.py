"""Measurable waveform shape and phase of a steady-state response (paper Figs. 9, 10).

The paper describes the steady-state waveforms of element 4 in words: "saw-tooth" in
gears 1-3, a "phase change" in fourth gear and an "inversion of the phase" in gears 5
and 6 (Fig. 9), and "a more saw-tooth response" as the damper stiffness K1 rises
(Fig. 10). These functions turn the words into numbers computed over one fundamental
period ``T = 2 pi / (g Omega)`` of the response (Eq. 19, g the engine's lowest order):

* **rise fraction** ``r``: the time from the waveform's minimum to its next maximum,
  over ``T`` (0 to 1). A sine, and any waveform symmetric in time, has ``r = 1/2``; an
  ideal saw-tooth has ``r -> 0`` (fast rise, slow fall) or ``r -> 1`` (slow rise, fast
  fall). The **asymmetry** ``|2 r - 1|`` (0 sine, 1 saw-tooth) is the shape measure;
  :data:`SAWTOOTH_ASYMMETRY` is the threshold of "saw-tooth".
* **harmonic ratio**: RMS of the harmonics 2, 3, ... of ``1/T`` over the amplitude of the
  first (0 for a sine; ``sqrt(pi^2/6 - 1) = 0.80`` for an ideal saw-tooth).
* **main-order phase**: the phase of the response's component at the engine's lowest
  order relative to the engine torque's component of that order, rad; and the
  **correlation** (Pearson, over one period, mean removed) of two variants' waveforms:
  negative means the waveforms are inverted against each other (``cos`` of the phase
  difference for two sinusoids).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ..errors import ExcitationError
from ..results.result_repr import ReprMixin
from .periodic import evaluate

__all__ = ["SAWTOOTH_ASYMMETRY", "WaveformShapeResult", "rise_fraction", "harmonic_ratio",
           "waveform_correlation", "waveform_shape"]

#: Asymmetry ``|2 r - 1|`` from which a waveform counts as saw-tooth: a rise fraction at
#: most 0.35 or at least 0.65 (a sine has 0; an ideal saw-tooth 1; the two-term
#: saw-tooth series ``sin x - sin(2x)/2`` 1/3, its rise fraction being 2/3).
SAWTOOTH_ASYMMETRY = 0.3

_UNITS = {"angle": "rad", "velocity": "rad/s", "acceleration": "rad/s^2"}


def rise_fraction(y: np.ndarray) -> np.ndarray:
    """Time from the minimum to the next maximum over the period, 0 to 1.

    Parameters
    ----------
    y : ndarray, shape (..., P)
        One period sampled uniformly, the end point excluded (any unit).

    Returns
    -------
    ndarray, shape (...)
        ``((argmax - argmin) mod P) / P``; 1/2 for a sine.
    """
    y = np.asarray(y, dtype=float)
    p = y.shape[-1]
    return ((np.argmax(y, axis=-1) - np.argmin(y, axis=-1)) % p) / p


def harmonic_ratio(y: np.ndarray) -> np.ndarray:
    """RMS of harmonics 2, 3, ... over the amplitude of harmonic 1 (-).

    Parameters
    ----------
    y : ndarray, shape (..., P)
        One period sampled uniformly, end point excluded (P >= 4).
    """
    c = np.abs(np.fft.rfft(np.asarray(y, dtype=float), axis=-1))
    with np.errstate(divide="ignore", invalid="ignore"):
        return np.sqrt(np.sum(c[..., 2:] ** 2, axis=-1)) / c[..., 1]


def waveform_correlation(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Pearson correlation of two waveforms over one period (mean removed), -1 to 1."""
    a = np.asarray(a, dtype=float)
    b = np.asarray(b, dtype=float)
    a = a - a.mean(axis=-1, keepdims=True)
    b = b - b.mean(axis=-1, keepdims=True)
    return np.sum(a * b, axis=-1) / np.sqrt(np.sum(a * a, axis=-1) * np.sum(b * b, axis=-1))


@dataclass(frozen=True, repr=False)
class WaveformShapeResult(ReprMixin):
    """Shape and phase measures of one DOF's steady-state waveform per variant.

    Attributes
    ----------
    dof, quantity, unit : str
        The DOF, ``angle`` / ``velocity`` / ``acceleration``, and its unit.
    labels : tuple of str
        One label per variant.
    period_s : ndarray, shape (V,)
        Fundamental period ``2 pi / (g Omega)``, s.
    waveform : ndarray, shape (V, P)
        The waveform over one period (unit of ``quantity``), mean zero.
    rise_fraction, harmonic_ratio : ndarray, shape (V,)
        See the module docstring (-).
    main_phase_rad : ndarray, shape (V,)
        Phase of the lowest-order component relative to the engine torque's, rad.
    """

    dof: str
    quantity: str
    unit: str
    labels: tuple[str, ...]
    period_s: np.ndarray
    waveform: np.ndarray
    rise_fraction: np.ndarray
    harmonic_ratio: np.ndarray
    main_phase_rad: np.ndarray
    meta: dict = field(default_factory=dict)

    _repr_fields = ("rise_fraction", "asymmetry", "harmonic_ratio")

    @property
    def n_variants(self) -> int:
        """Number of variants V."""
        return len(self.labels)

    @property
    def asymmetry(self) -> np.ndarray:
        """``|2 r - 1|``: 0 for a sine, 1 for an ideal saw-tooth (-), shape (V,)."""
        return np.abs(2.0 * self.rise_fraction - 1.0)

    def is_sawtooth(self, threshold: float = SAWTOOTH_ASYMMETRY) -> np.ndarray:
        """True where ``asymmetry >= threshold`` (:data:`SAWTOOTH_ASYMMETRY`)."""
        return self.asymmetry >= threshold

    def correlation(self, reference: int) -> np.ndarray:
        """Correlation of every variant's waveform with variant ``reference``, (V,)."""
        return waveform_correlation(self.waveform, self.waveform[reference][None, :])

    def phase_shift_rad(self, reference: int) -> np.ndarray:
        """Main-order phase relative to variant ``reference``, wrapped to (-pi, pi], rad."""
        d = self.main_phase_rad - self.main_phase_rad[reference]
        return np.angle(np.exp(1j * d))

    def to_dataframe(self):
        """One row per variant: the measures with their units in the column names."""
        import pandas as pd

        return pd.DataFrame({"variant": list(self.labels), "dof": self.dof,
                             "quantity": self.quantity, "period_s": self.period_s,
                             "rise_fraction": self.rise_fraction,
                             "asymmetry": self.asymmetry,
                             "harmonic_ratio": self.harmonic_ratio,
                             "main_phase_deg": np.degrees(self.main_phase_rad),
                             "sawtooth": self.is_sawtooth()})


def waveform_shape(result, dof: str = "synchronizer", quantity: str = "angle",
                   labels=None, points: int = 720) -> WaveformShapeResult:
    """Shape and phase measures of ``dof`` in a :class:`SteadyStateResult` batch.

    Parameters
    ----------
    result : SteadyStateResult
        Steady-state response (Eqs. 14, 19); its batch is flattened to V variants.
    dof : str
        DOF name (``synchronizer`` is element 4).
    quantity : str
        ``angle`` (rad), ``velocity`` (rad/s) or ``acceleration`` (rad/s^2).
    labels : sequence of str, optional
        One per variant; default ``variant 1``, ...
    points : int
        Samples over one period (>= 16); the rise fraction resolves ``1/points``.

    Raises
    ------
    ExcitationError
        An unknown DOF or quantity, too few points or a label count that differs from V.
    """
    if quantity not in _UNITS:
        raise ExcitationError("must be angle, velocity or acceleration", field="quantity",
                              value=quantity)
    if int(points) != points or points < 16:
        raise ExcitationError("must be an integer >= 16", field="points", value=points)
    j = result.dof_index(dof)
    result._require_speed()
    phasors = result._phasors(quantity)[..., j]                  # (..., K)
    shape = result.batch_shape
    v = int(np.prod(shape)) if shape else 1
    Q = np.broadcast_to(phasors, shape + phasors.shape[-1:]).reshape(v, -1)
    w = np.broadcast_to(result.omega_rad_s, shape + phasors.shape[-1:]).reshape(v, -1)
    F = np.broadcast_to(result.torque_nm, shape + phasors.shape[-1:]).reshape(v, -1)
    orders = np.broadcast_to(result.orders, shape + phasors.shape[-1:]).reshape(v, -1)
    g = np.broadcast_to(result.fundamental_order, shape).reshape(v)
    T = np.broadcast_to(result.period_s, shape).reshape(v)
    t = T[:, None] * (np.arange(int(points)) / int(points))[None, :]
    y = evaluate(Q[..., None], w, t)[..., 0]                       # (V, P)
    y = y - y.mean(axis=-1, keepdims=True)
    main = np.argmin(np.abs(orders - g[:, None]), axis=-1)
    rows = np.arange(v)
    phase = np.angle(Q[rows, main] / F[rows, main])
    if labels is None:
        labels = tuple(f"variant {i + 1}" for i in range(v))
    labels = tuple(str(s) for s in labels)
    if len(labels) != v:
        raise ExcitationError(f"needs one label per variant ({v})", field="labels",
                              value=len(labels))
    return WaveformShapeResult(dof=dof, quantity=quantity, unit=_UNITS[quantity],
                               labels=labels, period_s=T.copy(), waveform=y,
                               rise_fraction=rise_fraction(y),
                               harmonic_ratio=harmonic_ratio(y), main_phase_rad=phase,
                               meta=dict(result.meta))
