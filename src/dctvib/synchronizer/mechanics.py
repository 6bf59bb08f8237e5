"""Closed-form mechanics of a cone synchronizer: cone and index torques, lock ratio,
speed-synchronization time and friction work, wear measures.

Conventions (research notes, section 1):

    cone torque   T_c = F_a n_f R_c mu / sin(alpha)                     (N m)
    index torque  T_i = F_a R_i (1 - mu_i tan(beta)) / (mu_i + tan(beta)) (N m)

with F_a the axial force (N), n_f the number of friction faces, R_c the mean cone radius
(m), alpha the cone half-angle (rad), R_i the pitch radius of the blocking teeth (m),
beta the chamfer angle measured from the shaft axis (rad) and mu_i the chamfer friction.
The ring blocks while the lock ratio T_c / T_i exceeds 1; F_a cancels from it.
"""

from __future__ import annotations

import math

import numpy as np

__all__ = ["cone_torque_per_force", "index_torque_per_force", "lock_ratio",
           "sync_time_closed_form", "sync_work_closed_form", "cone_area"]


def cone_torque_per_force(mu, radius, half_angle, faces=1):
    """Cone torque per axial force, m: ``n_f R_c mu / sin(alpha)``."""
    return np.asarray(faces) * np.asarray(radius) * np.asarray(mu) / np.sin(half_angle)


def index_torque_per_force(radius, chamfer_angle, mu_index=0.0):
    """Index (blocking) torque per axial force, m:
    ``R_i (1 - mu_i tan(beta)) / (mu_i + tan(beta))`` (beta from the shaft axis)."""
    tb = np.tan(chamfer_angle)
    return np.asarray(radius) * (1.0 - np.asarray(mu_index) * tb) / (
        np.asarray(mu_index) + tb)


def lock_ratio(mu_cone, cone_radius, half_angle, index_radius, chamfer_angle,
               mu_index=0.0, faces=1):
    """Lock ratio T_c / T_i (dimensionless); > 1 means the ring blocks."""
    return cone_torque_per_force(mu_cone, cone_radius, half_angle, faces) / \
        index_torque_per_force(index_radius, chamfer_angle, mu_index)


def sync_time_closed_form(inertia, slip, cone_torque, drag_torque=0.0):
    """Speed-synchronization time, s, for a constant cone torque T_c (N m) and a constant
    drag T_d (N m, > 0 when it helps the cone) on a target of inertia J (kg m^2) with
    initial slip |dw0| (rad/s): ``t_s = J |dw0| / (T_c + T_d)``."""
    return inertia * abs(slip) / (cone_torque + drag_torque)


def sync_work_closed_form(inertia, slip, cone_torque, drag_torque=0.0):
    """Cone friction work over the synchronization, J:
    ``W = T_c J dw0^2 / (2 (T_c + T_d))`` (``J dw0^2 / 2`` without drag)."""
    return cone_torque * inertia * slip**2 / (2.0 * (cone_torque + drag_torque))


def cone_area(radius, face_width, faces=1):
    """Friction area of the cone, m^2: ``n_f 2 pi R_c b``."""
    return faces * 2.0 * math.pi * radius * face_width
