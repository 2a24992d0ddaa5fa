"""Leishman-Beddoes compressible indicial approximations (attached flow, flat plate).

**Plausibility bands only, not exact theory**: beyond the exact subsonic
interval (:mod:`gustenv.reference.lomax`) these exponential approximations are
the only compressible step responses available here; they can differ from exact
theory by several per cent at early times (formulas.md Secs. 5, 7.2).

Time argument ``chords`` = U t / c; the formulas are written in semichords
``s = 2 U t / c`` (``s = 2 * chords``, converted internally), and
``t / T_I = s / (2 M) = chords / M`` with ``T_I = c / a``.

Lift (per radian of a step in alpha), formulas.md Secs. 5.1-5.2::

    C_N^c  = (2 pi / beta) [1 - A1 exp(-b1 beta^2 s) - A2 exp(-b2 beta^2 s)]
    C_N^nc = (4 / M) exp(-t / T_alpha),   T_alpha = f K_alpha T_I
    K_alpha = 1 / [(1 - M) + pi beta M^2 (A1 b1 + A2 b2)]

with ``f = time_constant_factor``: 1 gives the exact Lomax initial slope
(Leishman's form), 0.75 reproduces OpenFAST AeroDyn (``T_alpha = 0.75 k_alpha T_I``).
"""

from __future__ import annotations

import numpy as np

from ._validation import finish, real_array, require_range

__all__ = [
    "beddoes_k_alpha",
    "beddoes_step_lift",
    "beddoes_step_lift_circulatory",
    "beddoes_step_moment_c4",
]


def _subsonic_mach(mach) -> np.ndarray:
    m = real_array(mach, "mach")
    require_range(
        m,
        "mach",
        low=0.0,
        high=1.0,
        low_inclusive=False,
        high_inclusive=False,
        regime="the Leishman-Beddoes indicial model is subsonic, 0 < M < 1",
    )
    return m


def _time_and_mach(chords, mach) -> tuple[np.ndarray, np.ndarray]:
    m = _subsonic_mach(mach)
    sigma = real_array(chords, "chords")
    require_range(sigma, "chords", low=0.0, regime="time in chords travelled, U t / c")
    sigma, m = np.broadcast_arrays(sigma, m)
    return sigma.astype(float), m.astype(float)


def _constant(value, name: str) -> float:
    arr = real_array(value, name)
    if arr.ndim != 0:
        raise ValueError(f"{name} must be a scalar")
    return float(arr)


def beddoes_k_alpha(mach, a1=0.3, a2=0.7, b1=0.14, b2=0.53):
    """Non-circulatory time-constant factor ``K_alpha`` of the Leishman-Beddoes model.

    ``K_alpha = 1 / [(1 - M) + pi beta M^2 (A1 b1 + A2 b2)]``, ``beta = sqrt(1 - M^2)``
    (``C_N_alpha / 2 = pi`` for a flat plate). It is exactly the condition that
    the total ``C_N^c + C_N^nc`` (with ``T_alpha = K_alpha T_I``) has the exact
    Lomax initial slope ``-2 (1 - M) / M^2`` per semichord.

    Parameters
    ----------
    mach : float or array_like
        Mach number, ``0 < M < 1`` [-].
    a1, a2, b1, b2 : float, optional
        Circulatory indicial constants (Beddoes 1984 defaults) [-].

    Returns
    -------
    float or ndarray
        ``K_alpha`` [-].

    References
    ----------
    formulas.md Secs. 5.2 and A.4; Leishman & Beddoes, JAHS 34(3) (1989) 3-17;
    Damiani & Hayman, NREL/TP-5000-66347 (2019), Eq. 1.11a (OpenFAST
    ``UnsteadyAero.f90``).

    Examples
    --------
    >>> round(beddoes_k_alpha(0.5), 5)
    1.28055
    """
    m = _subsonic_mach(mach)
    a1, a2, b1, b2 = (_constant(v, n) for v, n in ((a1, "a1"), (a2, "a2"), (b1, "b1"), (b2, "b2")))
    beta = np.sqrt(1.0 - m**2)
    return finish(1.0 / ((1.0 - m) + np.pi * beta * m**2 * (a1 * b1 + a2 * b2)))


def beddoes_step_lift_circulatory(chords, mach, *, a1=0.3, a2=0.7, b1=0.14, b2=0.53):
    """Circulatory part of the Leishman-Beddoes step-in-alpha normal force.

    ``C_N^c / alpha = (2 pi / beta) [1 - A1 exp(-b1 beta^2 s) - A2 exp(-b2 beta^2 s)]``
    with ``s = 2 * chords`` semichords.

    Parameters
    ----------
    chords : float or array_like
        Time since the step, ``>= 0`` [chords].
    mach : float or array_like
        Mach number, ``0 < M < 1`` [-].
    a1, a2, b1, b2 : float, optional
        Indicial constants (Beddoes 1984 / OpenFAST defaults) [-].

    Returns
    -------
    float or ndarray
        Approximate circulatory normal-force coefficient per radian [1/rad].

    References
    ----------
    formulas.md Sec. 5.1; Beddoes, Vertica 8(1) (1984) 55-71; Leishman &
    Beddoes, JAHS 34(3) (1989) 3-17; OpenFAST ``UnsteadyAero.f90``.
    """
    sigma, m = _time_and_mach(chords, mach)
    a1, a2, b1, b2 = (_constant(v, n) for v, n in ((a1, "a1"), (a2, "a2"), (b1, "b1"), (b2, "b2")))
    s = 2.0 * sigma
    beta2 = 1.0 - m**2
    out = (
        2.0
        * np.pi
        / np.sqrt(beta2)
        * (1.0 - a1 * np.exp(-b1 * beta2 * s) - a2 * np.exp(-b2 * beta2 * s))
    )
    return finish(out)


def beddoes_step_lift(chords, mach, *, time_constant_factor=1.0, a1=0.3, a2=0.7, b1=0.14, b2=0.53):
    """Leishman-Beddoes step-in-alpha normal force, circulatory plus impulsive.

    ``C_N / alpha = C_N^c + (4/M) exp(-s / (2 M f K_alpha))`` with
    ``s = 2 * chords`` semichords, ``f = time_constant_factor``.

    Parameters
    ----------
    chords : float or array_like
        Time since the step, ``>= 0`` [chords].
    mach : float or array_like
        Mach number, ``0 < M < 1`` [-].
    time_constant_factor : float, optional
        ``f`` in ``T_alpha = f K_alpha T_I``, ``f > 0``: 1.0 is Leishman's form
        (exact initial slope), 0.75 reproduces OpenFAST [-].
    a1, a2, b1, b2 : float, optional
        Circulatory indicial constants [-].

    Returns
    -------
    float or ndarray
        Approximate normal-force coefficient per radian [1/rad]. At
        ``chords = 0`` it equals the exact piston value ``4/M`` (plus the
        circulatory ``2 pi (1 - A1 - A2)/beta``, zero for the defaults).

    References
    ----------
    formulas.md Secs. 5.1, 5.2, 7.2; Leishman & Beddoes, JAHS 34(3) (1989);
    Leishman, J. Aircraft 25(10) (1988); Damiani & Hayman,
    NREL/TP-5000-66347 (2019), Eq. 1.10a.
    """
    f = _constant(time_constant_factor, "time_constant_factor")
    if not f > 0.0:
        raise ValueError(f"time_constant_factor must be > 0; got {f:g}")
    sigma, m = _time_and_mach(chords, mach)
    circ = np.asarray(beddoes_step_lift_circulatory(sigma, m, a1=a1, a2=a2, b1=b1, b2=b2))
    k_alpha = np.asarray(beddoes_k_alpha(m, a1, a2, b1, b2))
    s = 2.0 * sigma
    impulsive = 4.0 / m * np.exp(-s / (2.0 * m * f * k_alpha))
    return finish(circ + impulsive)


def beddoes_step_moment_c4(chords, mach, *, a3=1.5, a4=-0.5, b3=0.25, b4=0.1):
    """Leishman-Beddoes quarter-chord moment after a step in alpha (flat plate).

    ``C_M / alpha = -(1/M) [A3 exp(-t/(b3 K_aM T_I)) + A4 exp(-t/(b4 K_aM T_I))]``,
    ``K_aM = (A3 b4 + A4 b3) / (b3 b4 (1 - M))``, ``t / T_I = chords / M``.

    Only the non-circulatory moment is modelled: the circulatory load of a flat
    plate acts at its aerodynamic centre c/4 (``x_ac = 1/4``), so its moment about
    c/4 is zero. This is the choice made here; the full model adds
    ``(1/4 - x_ac) C_N^c`` for a general airfoil. With these constants
    ``K_aM = 1/(1 - M)``, the start value ``-1/M`` is exact (piston) and the
    initial slope reproduces the exact Lomax slope ``+(1 - M)/(2 M^2)`` per
    semichord (formulas.md Secs. 1.2, 5.3).

    Parameters
    ----------
    chords : float or array_like
        Time since the step, ``>= 0`` [chords].
    mach : float or array_like
        Mach number, ``0 < M < 1`` [-].
    a3, a4, b3, b4 : float, optional
        Non-circulatory moment constants (AeroBeams ``BLo`` defaults) [-].

    Returns
    -------
    float or ndarray
        Approximate moment coefficient about c/4, nose-up positive, per radian
        [1/rad].

    References
    ----------
    formulas.md Sec. 5.3; Leishman & Beddoes, JAHS 34(3) (1989);
    ``luizpancini/AeroBeams.jl`` ``src/AeroSolver.jl`` (constants).
    """
    sigma, m = _time_and_mach(chords, mach)
    a3, a4, b3, b4 = (_constant(v, n) for v, n in ((a3, "a3"), (a4, "a4"), (b3, "b3"), (b4, "b4")))
    k_am = (a3 * b4 + a4 * b3) / (b3 * b4 * (1.0 - m))
    t_over_ti = sigma / m
    out = -1.0 / m * (a3 * np.exp(-t_over_ti / (b3 * k_am)) + a4 * np.exp(-t_over_ti / (b4 * k_am)))
    return finish(out)
