"""Steady and impulsive (piston-theory) limits of flat-plate lift.

* subsonic steady lift slope (Prandtl-Glauert) ``2 pi / sqrt(1 - M^2)``, acting at c/4;
* supersonic steady lift slope (Ackeret) ``4 / sqrt(M^2 - 1)``, acting at c/2;
* local piston theory ``dcp = 4 w / (M U)``: the exact t = 0+ load for any
  ``M > 0``, hence the impulsive step lift ``4/M`` (acting at c/2).

All slopes are per radian; Mach numbers are free-stream values [-].
"""

from __future__ import annotations

import numpy as np

from ._validation import finish, real_array, require_range

__all__ = [
    "prandtl_glauert_lift_slope",
    "ackeret_lift_slope",
    "piston_pressure_jump",
    "piston_step_lift",
    "steady_lift_slope",
]


def prandtl_glauert_lift_slope(mach):
    """Subsonic steady lift slope of a flat plate, ``2 pi / sqrt(1 - M^2)``.

    Parameters
    ----------
    mach : float or array_like
        Mach number, ``0 <= M < 1`` [-].

    Returns
    -------
    float or ndarray
        ``dcl/dalpha`` [1/rad]; the load acts at c/4.

    References
    ----------
    formulas.md Sec. 6; Glauert, Proc. R. Soc. Lond. A 118 (1928) 113-119.

    Examples
    --------
    >>> round(prandtl_glauert_lift_slope(0.5), 5)
    7.2552
    """
    m = real_array(mach, "mach")
    require_range(
        m, "mach", low=0.0, high=1.0, high_inclusive=False, regime="Prandtl-Glauert is subsonic"
    )
    return finish(2.0 * np.pi / np.sqrt(1.0 - m**2))


def ackeret_lift_slope(mach):
    """Supersonic steady lift slope of a flat plate, ``4 / sqrt(M^2 - 1)``.

    Parameters
    ----------
    mach : float or array_like
        Mach number, ``M > 1`` [-].

    Returns
    -------
    float or ndarray
        ``dcl/dalpha`` [1/rad]; the load is uniform and acts at c/2.

    References
    ----------
    formulas.md Sec. 6; Ackeret, Z. Flugtech. Motorluftschiff. 16 (1925) 72-74.
    """
    m = real_array(mach, "mach")
    require_range(m, "mach", low=1.0, low_inclusive=False, regime="Ackeret is supersonic")
    return finish(4.0 / np.sqrt(m**2 - 1.0))


def piston_pressure_jump(normal_velocity_ratio, mach):
    """Local piston-theory lifting pressure jump, ``dcp = 4 w / (M U)``.

    This is the exact linearised load at t = 0+ of any sudden normal-velocity
    change (acoustic piston on both faces), and the high-Mach limit of steady
    flow.

    Parameters
    ----------
    normal_velocity_ratio : float or array_like
        ``w / U``, the normal velocity of the surface relative to the fluid,
        positive when it produces lift (``w/U = alpha`` for a step in angle of
        attack, ``w_g/U`` for an upward gust) [-].
    mach : float or array_like
        Mach number, ``M > 0``, broadcast against the first argument [-].

    Returns
    -------
    float or ndarray
        ``(p_lower - p_upper) / q`` [-].

    References
    ----------
    formulas.md Sec. 6; Lighthill, J. Aeronaut. Sci. 20(6) (1953) 402-406;
    Lomax, Heaslet, Fuller & Sluder, NACA Rep. 1077 (1952).
    """
    w = real_array(normal_velocity_ratio, "normal_velocity_ratio")
    m = real_array(mach, "mach")
    require_range(
        m,
        "mach",
        low=0.0,
        low_inclusive=False,
        regime="piston theory needs a finite speed of sound, M > 0",
    )
    return finish(4.0 * w / m)


def piston_step_lift(mach):
    """Impulsive (t = 0+) lift after a step in angle of attack, ``4 / M``.

    Parameters
    ----------
    mach : float or array_like
        Mach number, ``M > 0`` [-].

    Returns
    -------
    float or ndarray
        ``cl / alpha`` at t = 0+ [1/rad]; the uniform load acts at c/2, so
        ``cm_c4 = -1/M``.

    References
    ----------
    formulas.md Sec. 6 (and Secs. 1.1, 2.2 at t = 0); Lomax, Heaslet, Fuller &
    Sluder, NACA Rep. 1077 (1952).
    """
    m = real_array(mach, "mach")
    require_range(
        m,
        "mach",
        low=0.0,
        low_inclusive=False,
        regime="piston theory needs a finite speed of sound, M > 0",
    )
    return finish(4.0 / m)


def steady_lift_slope(mach):
    """Steady flat-plate lift slope: Prandtl-Glauert for M < 1, Ackeret for M > 1.

    Parameters
    ----------
    mach : float or array_like
        Mach number, ``M >= 0`` and ``M != 1`` (linear theory has no steady
        lift slope at M = 1) [-].

    Returns
    -------
    float or ndarray
        ``dcl/dalpha`` [1/rad].

    Raises
    ------
    ValueError
        If any `mach` is negative, non-finite or equal to 1.

    References
    ----------
    formulas.md Sec. 6; Glauert (1928); Ackeret (1925).
    """
    m = real_array(mach, "mach")
    require_range(m, "mach", low=0.0, regime="Mach number")
    if np.any(m == 1.0):
        raise ValueError(
            "mach must not equal 1: linearised theory has no steady lift slope at M = 1 "
            "(use 0 <= M < 1 or M > 1)"
        )
    with np.errstate(divide="ignore", invalid="ignore"):
        out = np.where(
            m < 1.0, 2.0 * np.pi / np.sqrt(np.abs(1.0 - m**2)), 4.0 / np.sqrt(np.abs(m**2 - 1.0))
        )
    return finish(out)
