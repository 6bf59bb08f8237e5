"""State-space form of an assembled system (interop with python-control and others).

With the state ``x = [q, q']`` (rad, rad/s) and the inputs u (N m, the system's inputs:
engine and road-load torques for the presets), Eq. 14 reads

    x' = A x + B u,   A = [[0, I], [-J^-1 K, -J^-1 C]],   B = [[0], [J^-1 B_in]],
    y  = C x + D u,

with outputs chosen by DOF name: angles (rad) and, optionally, speeds (rad/s); D = 0.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..errors import ModelError

__all__ = ["StateSpace", "to_statespace"]


@dataclass(frozen=True)
class StateSpace:
    """``x' = A x + B u``, ``y = C x + D u`` (SI units; see the module docstring).

    Attributes
    ----------
    A, B, C, D : ndarray
        With leading batch axes for a batched system.
    states, inputs, outputs : tuple of str
        Names: ``<dof>_angle_rad`` / ``<dof>_speed_rad_s``, the system's inputs (N m),
        the outputs.
    """

    A: np.ndarray
    B: np.ndarray
    C: np.ndarray
    D: np.ndarray
    states: tuple[str, ...]
    inputs: tuple[str, ...]
    outputs: tuple[str, ...]

    def __repr__(self) -> str:
        shape = self.A.shape[:-2]
        batch = f", batch {shape}" if shape else ""
        return (f"StateSpace({len(self.states)} states, inputs {list(self.inputs)}, "
                f"outputs {list(self.outputs)}{batch})")

    def frequency_response(self, omega) -> np.ndarray:
        """``C (i w I - A)^-1 B + D`` at the angular frequencies ``omega`` (rad/s),
        shape (..., W, outputs, inputs)."""
        w = np.atleast_1d(np.asarray(omega, float))
        n = self.A.shape[-1]
        M = 1j * w[:, None, None] * np.eye(n) - self.A[..., None, :, :]
        X = np.linalg.solve(M, np.broadcast_to(self.B[..., None, :, :],
                                               M.shape[:-1] + self.B.shape[-1:]))
        return self.C[..., None, :, :] @ X + self.D[..., None, :, :]

    def to_control(self):
        """A ``control.StateSpace`` (python-control must be installed; one variant)."""
        try:
            import control
        except ImportError:
            raise ModelError("python-control is not installed (pip install control)",
                             field="to_control", value="control") from None
        if self.A.ndim != 2:
            raise ModelError("one variant at a time", field="batch", value=self.A.shape[:-2])
        return control.StateSpace(self.A, self.B, self.C, self.D,
                                  inputs=list(self.inputs), outputs=list(self.outputs),
                                  states=list(self.states))


def to_statespace(system, outputs=None, speeds: bool = False) -> StateSpace:
    """State-space form of ``system`` (an :class:`~dctvib.model.AssembledSystem`).

    Parameters
    ----------
    outputs : sequence of str, optional
        DOF names whose angles (rad) are outputs; default every DOF.
    speeds : bool
        Also output the speeds (rad/s) of those DOFs.

    Raises
    ------
    ModelError
        For an unknown DOF name.
    """
    n = system.n
    names = list(system.dofs) if outputs is None else list(outputs)
    idx = [system.dof_index(nm) for nm in names]
    J = np.asarray(system.J, float)
    Jinv = np.linalg.inv(J)
    K = np.asarray(system.K, float)
    Cm = np.asarray(system.C, float)
    Bin = np.asarray(system.B, float)
    batch = J.shape[:-2]
    m = Bin.shape[-1]
    A = np.zeros(batch + (2 * n, 2 * n))
    A[..., :n, n:] = np.eye(n)
    A[..., n:, :n] = -Jinv @ K
    A[..., n:, n:] = -Jinv @ Cm
    B = np.zeros(batch + (2 * n, m))
    B[..., n:, :] = Jinv @ Bin
    rows = [(i, f"{system.dofs[i]}_angle_rad") for i in idx]
    if speeds:
        rows += [(n + i, f"{system.dofs[i]}_speed_rad_s") for i in idx]
    C = np.zeros(batch + (len(rows), 2 * n))
    for r, (col, _) in enumerate(rows):
        C[..., r, col] = 1.0
    D = np.zeros(batch + (len(rows), m))
    states = tuple(f"{d}_angle_rad" for d in system.dofs) + tuple(
        f"{d}_speed_rad_s" for d in system.dofs)
    return StateSpace(A, B, C, D, states, tuple(system.inputs), tuple(nm for _, nm in rows))
