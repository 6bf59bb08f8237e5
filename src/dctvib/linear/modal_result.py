"""Typed results of the modal analyses: damped modes (Tables 1, 3) and undamped modes."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ..results.figure import returns_figure
from ..results.result_repr import result_repr, result_repr_html

__all__ = ["ModalResult", "UndampedModalResult", "RIGID", "OSCILLATORY", "OVERDAMPED"]

RIGID, OSCILLATORY, OVERDAMPED = 0, 1, 2
_KIND_NAMES = {RIGID: "rigid", OSCILLATORY: "oscillatory", OVERDAMPED: "overdamped"}


@dataclass(frozen=True)
class ModalResult:
    """Damped modes of one system or a batch of systems.

    Attributes
    ----------
    dofs, labels : tuple of str
        Degree-of-freedom names and the paper's element numbers.
    frequency_hz : ndarray, shape (..., n_modes)
        Damped natural frequency, Hz (0 for rigid and overdamped modes).
    undamped_frequency_hz : ndarray, shape (..., n_modes)
        ``|lambda| / 2 pi``, Hz.
    damping_ratio : ndarray, shape (..., n_modes)
        Fraction of critical (not %).
    eigenvalue : ndarray, shape (..., n_modes), complex
        The state-space eigenvalue, rad/s (upper half-plane one of each pair).
    shape : ndarray, shape (..., n_dofs, n_modes), complex
        Mode shapes, each scaled so that its largest component is 1 (real).
    kind : ndarray of int, shape (..., n_modes)
        RIGID, OSCILLATORY or OVERDAMPED.
    coords : dict
        Parameter arrays varying over the batch.
    meta : dict
        Description of the system.
    """

    __repr__ = result_repr
    _repr_html_ = result_repr_html

    dofs: tuple[str, ...]
    labels: tuple[str, ...]
    frequency_hz: np.ndarray
    undamped_frequency_hz: np.ndarray
    damping_ratio: np.ndarray
    eigenvalue: np.ndarray
    shape: np.ndarray
    kind: np.ndarray
    coords: dict = field(default_factory=dict)
    meta: dict = field(default_factory=dict)

    @property
    def batch_shape(self) -> tuple[int, ...]:
        """Shape of the parameter batch."""
        return self.frequency_hz.shape[:-1]

    @property
    def n_modes(self) -> int:
        """Number of modes (= number of DOFs)."""
        return self.frequency_hz.shape[-1]

    def variant(self, index) -> ModalResult:
        """The result of one variant of a batch."""
        idx = np.unravel_index(index, self.batch_shape) if np.isscalar(index) else tuple(index)
        idx = tuple(idx)
        return ModalResult(
            self.dofs, self.labels, self.frequency_hz[idx], self.undamped_frequency_hz[idx],
            self.damping_ratio[idx], self.eigenvalue[idx], self.shape[idx], self.kind[idx],
            {k: np.broadcast_to(v, self.batch_shape)[idx] for k, v in self.coords.items()},
            dict(self.meta))

    def signed_shapes(self) -> np.ndarray:
        """Mode shapes as signed real magnitudes, largest = +1 per mode:
        ``|x| / |x_max| * sign(Re(x / x_max))`` (the sign of each DOF's motion relative
        to the largest), shape (..., n_dofs, n_modes)."""
        z = np.asarray(self.shape)
        k = np.argmax(np.abs(z), axis=-2)[..., None, :]
        ref = np.take_along_axis(z, k, axis=-2)
        ref = np.where(ref == 0, 1.0, ref)
        rel = z / ref
        return np.abs(rel) * np.where(rel.real < 0, -1.0, 1.0)

    def to_dataframe(self):
        """One row per (variant, mode): mode, frequency_hz, undamped_frequency_hz,
        damping_ratio, kind, and the parameter columns of a batch."""
        import pandas as pd

        nb = int(np.prod(self.batch_shape)) if self.batch_shape else 1
        nm = self.n_modes
        data = {}
        if self.batch_shape:
            data["variant"] = np.repeat(np.arange(nb), nm)
            for k, v in self.coords.items():
                data[k] = np.repeat(np.broadcast_to(v, self.batch_shape).reshape(-1), nm)
        data["mode"] = np.tile(np.arange(1, nm + 1), nb)
        data["frequency_hz"] = self.frequency_hz.reshape(-1)
        data["undamped_frequency_hz"] = self.undamped_frequency_hz.reshape(-1)
        data["damping_ratio"] = self.damping_ratio.reshape(-1)
        data["kind"] = [_KIND_NAMES[int(k)] for k in self.kind.reshape(-1)]
        return pd.DataFrame(data)

    def shapes_dataframe(self):
        """Mode shapes of a single system: one row per (mode, dof) with
        ``shape_real``, ``shape_imag``, ``shape_abs`` and ``shape_phase_rad``."""
        import pandas as pd

        if self.batch_shape:
            raise ValueError("shapes_dataframe needs a single system: use .variant(i)")
        rows = []
        for m in range(self.n_modes):
            for d, name in enumerate(self.dofs):
                z = self.shape[d, m]
                rows.append({"mode": m + 1, "dof": name, "element": self.labels[d],
                             "shape_real": z.real, "shape_imag": z.imag,
                             "shape_abs": abs(z), "shape_phase_rad": float(np.angle(z))})
        return pd.DataFrame(rows)

    def to_xarray(self):
        """An xarray Dataset with dims (variant dims..., mode[, dof])."""
        import xarray as xr

        bdims = tuple(f"variant_{k}" for k in range(len(self.batch_shape)))
        dims = bdims + ("mode",)
        ds = xr.Dataset(
            {
                "frequency_hz": (dims, self.frequency_hz),
                "undamped_frequency_hz": (dims, self.undamped_frequency_hz),
                "damping_ratio": (dims, self.damping_ratio),
                "shape_real": (bdims + ("dof", "mode"), self.shape.real),
                "shape_imag": (bdims + ("dof", "mode"), self.shape.imag),
            },
            coords={"mode": np.arange(1, self.n_modes + 1), "dof": list(self.dofs)},
            attrs={k: str(v) for k, v in self.meta.items()},
        )
        for k, v in self.coords.items():
            ds = ds.assign_coords({k: (bdims, np.broadcast_to(v, self.batch_shape))})
        return ds

    @returns_figure
    def plot(self, ax=None, modes=None):
        """Plot the mode shapes (magnitude with sign of the real part) of a single system."""
        from ..plotting.modal import plot_mode_shapes

        return plot_mode_shapes(self, ax=ax, modes=modes)


@dataclass(frozen=True)
class UndampedModalResult:
    """Undamped modes, ``K phi = w^2 J phi``.

    Attributes
    ----------
    frequency_hz : ndarray, shape (..., n)
        Undamped natural frequencies, Hz, ascending (rigid-body modes 0).
    shape : ndarray, shape (..., n, n)
        Mass-normalised mode shapes (columns), ``phi^T J phi = I``.
    """

    __repr__ = result_repr
    _repr_html_ = result_repr_html

    dofs: tuple[str, ...]
    frequency_hz: np.ndarray
    shape: np.ndarray
    coords: dict = field(default_factory=dict)
    meta: dict = field(default_factory=dict)
    labels: tuple[str, ...] = ()

    def to_xarray(self):
        """An xarray Dataset: ``frequency_hz`` (variant dims..., mode) and the
        mass-normalised ``shape`` (variant dims..., dof, mode)."""
        import xarray as xr

        bdims = tuple(f"variant_{k}" for k in range(self.frequency_hz.ndim - 1))
        ds = xr.Dataset(
            {"frequency_hz": (bdims + ("mode",), self.frequency_hz),
             "shape": (bdims + ("dof", "mode"), self.shape)},
            coords={"mode": np.arange(1, self.frequency_hz.shape[-1] + 1),
                    "dof": list(self.dofs)},
            attrs={k: str(v) for k, v in self.meta.items()},
        )
        if self.labels:
            ds = ds.assign_coords(element=("dof", list(self.labels)))
        return ds

    def to_dataframe(self):
        """One row per (variant, mode) with ``frequency_hz``."""
        import pandas as pd

        nm = self.frequency_hz.shape[-1]
        flat = self.frequency_hz.reshape(-1, nm)
        data = {"variant": np.repeat(np.arange(flat.shape[0]), nm),
                "mode": np.tile(np.arange(1, nm + 1), flat.shape[0]),
                "frequency_hz": flat.reshape(-1)}
        return pd.DataFrame(data)

    @returns_figure
    def plot(self, ax=None):
        """Bar chart of the undamped natural frequencies of a single system."""
        from ..plotting.modal import plot_undamped_frequencies

        return plot_undamped_frequencies(self, ax=ax)
