"""Induced-velocity kernels of the compressible point vortex (non-dimensional).

Conventions
-----------
All quantities are non-dimensional: chord ``c = 1``, free stream ``U = 1`` (in the
``+x`` direction), speed of sound ``a = 1/M``, time in chords travelled ``U t / c``.

Circulation is **clockwise-positive** (the sense of the bound circulation of a
lifting airfoil with the flow from left to right). A clockwise vortex of unit
strength induces *downwash* behind itself: in the incompressible limit the normal
velocity on the axis is ``w = -1 / (2 pi dx)`` with ``dx = x - x0``.

The kernels are the velocities induced on the axis ``z = 0`` at time ``age``
after the impulsive creation of a vortex of unit strength at ``x0`` (paper Eqs. 6
and 7). The disturbance is confined to the acoustic circle of radius ``a * age``
centred on ``x0 + U * age`` (the point the creation pulse has drifted to); outside
it the kernels are zero, in subsonic and supersonic flow alike (only the real part
of the square root is kept, paper text after Eq. 7). Written with the factor
``a * age`` divided out, the kernels are exact at ``M = 0``:

``w = -1/(2 pi D) * sqrt(1 - M^2 (dx - age)^2 / age^2)``,

with ``D = dx`` for the bound vortex and ``D = dx - age`` for the free vortex.

References
----------
.. [1] F. Hernandes and P. A. O. Soviero, "Compressible unsteady vortex lattice
   method for arbitrary two-dimensional motion of thin profiles", Eqs. (6)-(8).
"""

from __future__ import annotations

import numpy as np

__all__ = [
    "bound_vortex_downwash",
    "free_vortex_downwash",
    "piston_self_downwash",
    "supersonic_local_factor",
]


def _front_factor(dx: np.ndarray, age: np.ndarray, mach: float) -> np.ndarray:
    """``sqrt(1 - M^2 (dx - age)^2 / age^2)`` inside the acoustic circle, 0 outside."""
    arg = 1.0 - mach**2 * ((dx - age) / age) ** 2
    return np.sqrt(np.maximum(arg, 0.0))


def bound_vortex_downwash(dx, age, mach: float) -> np.ndarray:
    """Normal velocity induced by a bound vortex of unit circulation.

    Parameters
    ----------
    dx : array_like
        Distance ``x - x0`` from the vortex to the field point, non-zero
        [chords].
    age : array_like
        Time since the impulsive creation of the vortex, ``> 0``, broadcast
        against `dx` [chords travelled, c/U].
    mach : float
        Free-stream Mach number ``M >= 0``, ``M != 1`` [-].

    Returns
    -------
    numpy.ndarray
        Upwash-positive normal velocity per unit clockwise circulation, shape of
        ``broadcast(dx, age)`` [U per (U c)].

    References
    ----------
    Hernandes & Soviero, Eq. (6) (bound vortex fixed at ``x0``).
    """
    dx = np.asarray(dx, dtype=float)
    age = np.asarray(age, dtype=float)
    return -_front_factor(dx, age, mach) / (2.0 * np.pi * dx)


def free_vortex_downwash(dx, age, mach: float) -> np.ndarray:
    """Normal velocity induced by a free vortex convected at ``U``.

    The vortex is created at ``x0`` and sits at ``x0 + age`` at the given age.

    Parameters
    ----------
    dx : array_like
        Distance ``x - x0`` from the creation point of the vortex to the field
        point, with ``dx != age`` [chords].
    age : array_like
        Time since creation, ``> 0`` [chords travelled, c/U].
    mach : float
        Free-stream Mach number ``M >= 0`` [-].

    Returns
    -------
    numpy.ndarray
        Upwash-positive normal velocity per unit clockwise circulation
        [U per (U c)].

    References
    ----------
    Hernandes & Soviero, Eq. (7) (free vortex convected with the stream).
    """
    dx = np.asarray(dx, dtype=float)
    age = np.asarray(age, dtype=float)
    return -_front_factor(dx, age, mach) / (2.0 * np.pi * (dx - age))


def piston_self_downwash(mach: float, dt: float) -> float:
    """Impulsive self-influence of a newly created dipole panel.

    A dipole panel of unit potential jump created during a step ``dt`` induces
    on its own control point the normal velocity ``-M / (2 dt)`` (local piston
    theory, ``dcp = 4 w / (M U)`` with ``dcp = 2 d(mu)/dt``).

    Parameters
    ----------
    mach : float
        Mach number [-].
    dt : float
        Time step [chords travelled].

    Returns
    -------
    float
        Diagonal term of the newest layer's influence matrix [U per (U c)].

    References
    ----------
    Hernandes & Soviero, Eq. (8); Bisplinghoff, Ashley & Halfman (1955), piston theory.
    """
    return -mach / (2.0 * dt)


def supersonic_local_factor(mach: float, h: float) -> float:
    """Persistent local (Ackeret) term of a supersonic bound vortex.

    In supersonic flow a steady vortex of circulation ``G`` induces normal velocity
    on the axis only at its own station, ``w = -(beta/2) G delta(x - x0)`` (the
    Ackeret relation ``w = -(beta/2) d(mu)/dx`` for a dipole sheet), which the
    closed form of Eq. (6) loses as a distribution. Discretised upwind, the node
    at the upstream edge of a panel of length ``h`` acts on that panel's control
    point with ``-beta / (2 h)`` per unit circulation.

    Parameters
    ----------
    mach : float
        Mach number, ``M > 1`` [-].
    h : float
        Panel length [chords].

    Returns
    -------
    float
        Influence per unit (cumulative) node circulation [U per (U c)].

    References
    ----------
    Ackeret (1925); design note of this package (supersonic local term).
    """
    beta = np.sqrt(mach**2 - 1.0)
    return -beta / (2.0 * h)
