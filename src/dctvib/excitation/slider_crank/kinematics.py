"""Slider-crank kinematics of one cylinder (crank radius r, con-rod length l).

Crank angle theta (rad) from the cylinder's top dead centre, lambda = r / l < 1,
beta the con-rod angle with sin(beta) = lambda sin(theta)::

    x(theta)   = r (1 - cos theta) + l (1 - sqrt(1 - lambda^2 sin^2 theta))        [m]
    x'(theta)  = r sin theta (1 + lambda cos theta / sqrt(1 - lambda^2 sin^2 theta))
               = r sin(theta + beta) / cos(beta)                                   [m/rad]
    x''(theta) = r (cos theta + lambda (cos 2 theta + lambda^2 sin^4 theta)
                                / (1 - lambda^2 sin^2 theta)^(3/2))                [m/rad^2]

x is the piston's travel from TDC (towards the crank), primes are derivatives with
respect to theta; at speed omega the piston velocity is x' omega and, at constant
speed, its acceleration x'' omega^2. Fourier series of the acceleration (Porter 1943)::

    x''/r = cos theta + A2 cos 2 theta - A4 cos 4 theta + A6 cos 6 theta - ...
    A2 = lambda + lambda^3/4 + 15 lambda^5/128,  A4 = lambda^3/4 + 3 lambda^5/16,
    A6 = 9 lambda^5/128

The reciprocating mass m gives the varying inertia J(theta) = m x'(theta)^2 (kg m^2),
with cycle mean m r^2 (1/2 + lambda^2/8 + ...).
"""

from __future__ import annotations

import numpy as np

__all__ = ["piston_displacement", "piston_velocity_factor", "piston_acceleration_factor",
           "acceleration_series", "varying_inertia", "varying_inertia_derivative",
           "inertia_torque"]


def _s(theta, lam):
    return np.sqrt(1.0 - (lam * np.sin(theta)) ** 2)


def piston_displacement(theta, r: float, l: float):
    """Piston travel from TDC x(theta), m; ``theta`` in rad, ``r``, ``l`` in m."""
    theta = np.asarray(theta, dtype=float)
    lam = r / l
    return r * (1.0 - np.cos(theta)) + l * (1.0 - _s(theta, lam))


def piston_velocity_factor(theta, r: float, l: float):
    """dx/dtheta, m/rad (the piston velocity is this times the crank speed in rad/s)."""
    theta = np.asarray(theta, dtype=float)
    lam = r / l
    return r * np.sin(theta) * (1.0 + lam * np.cos(theta) / _s(theta, lam))


def piston_acceleration_factor(theta, r: float, l: float):
    """d^2x/dtheta^2, m/rad^2 (the acceleration at constant speed omega is this
    times omega^2)."""
    theta = np.asarray(theta, dtype=float)
    lam = r / l
    s = _s(theta, lam)
    return r * (np.cos(theta) + lam * (np.cos(2.0 * theta) + lam ** 2 * np.sin(theta) ** 4)
                / s ** 3)


def acceleration_series(lam: float) -> dict[int, float]:
    """The published truncated coefficients of x''/r: ``{1: 1, 2: A2, 4: -A4, 6: A6}``
    (cosine coefficients per crank order, terms up to lambda^5)."""
    return {1: 1.0, 2: lam + lam ** 3 / 4 + 15 * lam ** 5 / 128,
            4: -(lam ** 3 / 4 + 3 * lam ** 5 / 16), 6: 9 * lam ** 5 / 128}


def varying_inertia(theta, r: float, l: float, mass: float):
    """J(theta) = m x'(theta)^2, kg m^2: the reciprocating mass ``mass`` (kg) seen at
    the crank."""
    return mass * piston_velocity_factor(theta, r, l) ** 2


def varying_inertia_derivative(theta, r: float, l: float, mass: float):
    """dJ/dtheta = 2 m x' x'', kg m^2/rad."""
    return 2.0 * mass * piston_velocity_factor(theta, r, l) * piston_acceleration_factor(
        theta, r, l)


def inertia_torque(theta, speed, acceleration, r: float, l: float, mass: float):
    """Torque of the reciprocating mass on the crank, N m, with the varying inertia::

        T_in = -J(theta) theta'' - (1/2) J'(theta) theta'^2

    ``theta`` rad from TDC, ``speed`` theta' in rad/s, ``acceleration`` theta'' in
    rad/s^2. At constant speed omega: -m omega^2 x' x''.
    """
    return (-varying_inertia(theta, r, l, mass) * np.asarray(acceleration, float)
            - 0.5 * varying_inertia_derivative(theta, r, l, mass)
            * np.asarray(speed, float) ** 2)
