"""Subsonic exact early-time indicial responses of a flat plate (Lomax et al. 1952).

Step in angle of attack (lift, moments, chordwise loading) and sharp-edged gust
(lift, moments) of a thin flat plate in 2-D linearised compressible flow,
``0 < M < 1``. The closed forms are exact only while the leading-edge wave,
travelling downstream at ``U + a``, has not reached the trailing edge:

    0 <= chords <= M / (1 + M)        (s <= 2 M / (1 + M) semichords)

They must **never** be extrapolated beyond that time; every function raises
``ValueError`` if asked to (see :func:`lomax_validity_limit`).

Time is ``chords`` = sigma = U t / c (chords travelled). The formulas of
formulas.md are written in semichords s = 2 U t / c; the conversion
``s = 2 * chords`` is done internally. Moments are nose-up positive, per
``q c^2``; ``cm_c4 = cm_le + cl / 4``. Responses are per radian of alpha (step)
or per unit w_g / U (gust).
"""

from __future__ import annotations

import numpy as np

from ._validation import finish, real_array, require_range

__all__ = [
    "lomax_validity_limit",
    "lomax_step_lift",
    "lomax_step_moment_c4",
    "lomax_step_moment_le",
    "lomax_step_loading",
    "lomax_gust_lift",
    "lomax_gust_moment_c4",
    "lomax_gust_moment_le",
]

# Relative slack on the validity limit, so that chords computed as M/(1+M) in
# floating point are accepted; it is far below any physical significance.
_LIMIT_RTOL = 1e-12


def _subsonic_mach(mach) -> np.ndarray:
    m = real_array(mach, "mach")
    require_range(
        m,
        "mach",
        low=0.0,
        high=1.0,
        low_inclusive=False,
        high_inclusive=False,
        regime="subsonic exact (Lomax) formulas need 0 < M < 1",
    )
    return m


def _time_and_mach(chords, mach) -> tuple[np.ndarray, np.ndarray]:
    """Validate (chords, mach) for the Lomax interval and broadcast them."""
    m = _subsonic_mach(mach)
    sigma = real_array(chords, "chords")
    require_range(sigma, "chords", low=0.0, regime="time in chords travelled, U t / c")
    sigma, m = np.broadcast_arrays(sigma, m)
    limit = m / (1.0 + m)
    too_late = sigma > limit * (1.0 + _LIMIT_RTOL)
    if np.any(too_late):
        i = np.flatnonzero(too_late.ravel())[0]
        raise ValueError(
            "chords must satisfy 0 <= chords <= M/(1+M) for the subsonic exact (Lomax) "
            f"formulas: at mach = {m.ravel()[i]:g} the validity limit is "
            f"{limit.ravel()[i]:.6g} chords (s = {2 * limit.ravel()[i]:.6g} semichords), "
            f"got chords = {sigma.ravel()[i]:g}. These formulas must not be extrapolated "
            "beyond the time the leading-edge wave reaches the trailing edge."
        )
    return sigma.astype(float), m.astype(float)


def lomax_validity_limit(mach):
    """Time up to which the subsonic exact (Lomax) formulas hold.

    The leading-edge wave travels downstream at ``U + a`` and reaches the
    trailing edge at ``U t / c = M / (1 + M)`` (``s_1 = 2 M / (1 + M)``
    semichords). Beyond it the formulas of this module are invalid.

    Parameters
    ----------
    mach : float or array_like
        Free-stream Mach number, ``0 < M < 1`` [-].

    Returns
    -------
    float or ndarray
        ``M / (1 + M)``, same shape as `mach` [chords].

    References
    ----------
    formulas.md Secs. 1.1 and 6 (characteristic times); Lomax, Heaslet, Fuller
    & Sluder, NACA Rep. 1077 (1952).

    Examples
    --------
    >>> lomax_validity_limit(0.5)
    0.3333333333333333
    """
    m = _subsonic_mach(mach)
    return finish(m / (1.0 + m))


def lomax_step_lift(chords, mach):
    """Exact early-time lift of a flat plate after a step in angle of attack.

    ``cl / alpha = (4/M) [1 - (1-M) s / (2M)]`` with ``s = 2 * chords``
    semichords, i.e. ``(4/M) [1 - (1-M) sigma / M]``. Starts at the piston value
    ``4/M`` and ends at ``8/(1+M)`` at the validity limit.

    Parameters
    ----------
    chords : float or array_like
        Time since the step, ``U t / c``, ``0 <= chords <= M/(1+M)`` [chords].
    mach : float or array_like
        Mach number, ``0 < M < 1``, broadcast against `chords` [-].

    Returns
    -------
    float or ndarray
        Lift coefficient per radian of alpha, broadcast shape [1/rad].

    Raises
    ------
    ValueError
        If `mach` is outside (0, 1), or `chords` is negative, non-finite or
        beyond :func:`lomax_validity_limit`.

    References
    ----------
    formulas.md Sec. 1.1; Lomax, Heaslet, Fuller & Sluder, NACA Rep. 1077
    (1952), as quoted by Leishman, *Principles of Helicopter Aerodynamics*
    (2006).

    Examples
    --------
    >>> lomax_step_lift(0.25, 0.5)   # s = 0.5 semichords
    6.0
    """
    sigma, m = _time_and_mach(chords, mach)
    s = 2.0 * sigma
    return finish(4.0 / m * (1.0 - (1.0 - m) / (2.0 * m) * s))


def lomax_step_moment_c4(chords, mach):
    """Exact early-time quarter-chord moment after a step in angle of attack.

    ``cm_c4 / alpha = -(1/M) [1 - (1-M) s/(2M) + (M-2) s^2/(4M)]`` with
    ``s = 2 * chords`` semichords (nose-up positive, per ``q c^2``). Ends at
    ``-3M/(1+M)^2`` at the validity limit.

    Parameters
    ----------
    chords : float or array_like
        Time since the step, ``0 <= chords <= M/(1+M)`` [chords].
    mach : float or array_like
        Mach number, ``0 < M < 1`` [-].

    Returns
    -------
    float or ndarray
        Moment coefficient about c/4 per radian of alpha [1/rad].

    References
    ----------
    formulas.md Sec. 1.2 (derived there by integrating the loading of Sec. 1.3;
    believed to match Lomax et al., NACA Rep. 1077 (1952), as reproduced in
    Leishman (2006)).
    """
    sigma, m = _time_and_mach(chords, mach)
    s = 2.0 * sigma
    return finish(-1.0 / m * (1.0 - (1.0 - m) / (2.0 * m) * s + (m - 2.0) / (4.0 * m) * s**2))


def lomax_step_moment_le(chords, mach):
    """Exact early-time leading-edge moment after a step in angle of attack.

    ``cm_le / alpha = -(2/M) [1 - (1-M) s/(2M) + (M-2) s^2/(8M)]`` with
    ``s = 2 * chords`` semichords (nose-up positive, per ``q c^2``).

    Parameters
    ----------
    chords : float or array_like
        Time since the step, ``0 <= chords <= M/(1+M)`` [chords].
    mach : float or array_like
        Mach number, ``0 < M < 1`` [-].

    Returns
    -------
    float or ndarray
        Moment coefficient about the leading edge per radian of alpha [1/rad].

    References
    ----------
    formulas.md Sec. 1.2; Lomax, Heaslet, Fuller & Sluder, NACA Rep. 1077 (1952).
    """
    sigma, m = _time_and_mach(chords, mach)
    s = 2.0 * sigma
    return finish(-2.0 / m * (1.0 - (1.0 - m) / (2.0 * m) * s + (m - 2.0) / (8.0 * m) * s**2))


def lomax_step_loading(x, chords, mach):
    """Exact early-time chordwise loading after a step in angle of attack.

    ``dcp / alpha = (4/M) {1 + [F_LE(X) - 1] H(1 - X) + [F_TE(d/l_TE) - 1] H(l_TE - d)}``
    with ``l_LE = (1+M) a t``, ``l_TE = (1-M) a t`` (here ``a t / c = chords / M``),
    ``X = x / l_LE``, ``d = 1 - x`` and

    ``F_LE(X) = (2/pi) [arcsin sqrt(X) + M/(1+M) sqrt((1-X)/X)]``,
    ``F_TE(u) = (2/pi) arcsin sqrt(u)``.

    The load is singular like ``x^(-1/2)`` at the leading edge for
    ``chords > 0``, so ``x = 0`` is excluded. At ``chords = 0`` the t = 0+
    value, the uniform piston load ``4/M`` on ``0 < x < 1``, is returned. The
    trailing-edge value ``x = 1`` is 0 (Kutta condition) for every time.

    Parameters
    ----------
    x : float or array_like
        Chordwise position from the leading edge, ``0 < x <= 1`` [x/c].
    chords : float or array_like
        Time since the step, ``0 <= chords <= M/(1+M)``, broadcast against `x`
        [chords].
    mach : float or array_like
        Mach number, ``0 < M < 1`` [-].

    Returns
    -------
    float or ndarray
        Lifting pressure jump ``(p_lower - p_upper)/q`` per radian of alpha,
        broadcast shape of (x, chords, mach) [1/rad].

    References
    ----------
    formulas.md Sec. 1.3 and Appendix A.2, A.3 (derived there with Evvard's
    reduced-area method and conical flow; cf. Evvard, NACA Rep. 951 (1950);
    Lomax, Heaslet, Fuller & Sluder, NACA Rep. 1077 (1952)).
    """
    sigma, m = _time_and_mach(chords, mach)
    xc = real_array(x, "x")
    require_range(
        xc,
        "x",
        low=0.0,
        high=1.0,
        low_inclusive=False,
        regime="x/c from the leading edge; the LE load is singular",
    )
    xc, sigma, m = np.broadcast_arrays(xc, sigma, m)
    at = sigma / m  # a t / c
    l_le = (1.0 + m) * at
    l_te = (1.0 - m) * at
    d = 1.0 - xc

    in_le = xc < l_le
    in_te = d < l_te
    with np.errstate(divide="ignore", invalid="ignore"):
        big_x = np.where(in_le, xc / np.where(in_le, l_le, 1.0), 1.0)
        u = np.where(in_te, d / np.where(in_te, l_te, 1.0), 1.0)
    big_x = np.clip(big_x, 0.0, 1.0)
    u = np.clip(u, 0.0, 1.0)
    f_le = (2.0 / np.pi) * (
        np.arcsin(np.sqrt(big_x)) + m / (1.0 + m) * np.sqrt((1.0 - big_x) / big_x)
    )
    f_te = (2.0 / np.pi) * np.arcsin(np.sqrt(u))
    load = 1.0 + np.where(in_le, f_le - 1.0, 0.0) + np.where(in_te, f_te - 1.0, 0.0)
    load = np.where(d == 0.0, 0.0, load)  # Kutta condition at the trailing edge
    return finish(4.0 / m * load)


def lomax_gust_lift(chords, mach):
    """Exact early-time lift during penetration of a sharp-edged gust.

    ``cl / (w_g/U) = 2 s / sqrt(M) = 4 chords / sqrt(M)`` (``s = 2 * chords``
    semichords; gust front at the leading edge at ``chords = 0``).

    Parameters
    ----------
    chords : float or array_like
        Time since the gust front reached the LE, ``0 <= chords <= M/(1+M)``
        [chords].
    mach : float or array_like
        Mach number, ``0 < M < 1`` [-].

    Returns
    -------
    float or ndarray
        Lift coefficient per unit ``w_g / U`` [-].

    References
    ----------
    formulas.md Sec. 3.1 (derived; believed to be the form quoted by Leishman,
    J. Aircraft 33(5) (1996) from Lomax et al., NACA Rep. 1077 (1952)).
    """
    sigma, m = _time_and_mach(chords, mach)
    s = 2.0 * sigma
    return finish(2.0 * s / np.sqrt(m))


def lomax_gust_moment_c4(chords, mach):
    """Exact early-time quarter-chord moment during sharp-edged gust penetration.

    ``cm_c4 / (w_g/U) = s/(2 sqrt(M)) [1 - (1+M) s/(2M)]`` with ``s = 2 * chords``
    semichords (nose-up positive). It is zero again at the validity limit,
    where the centre of pressure reaches c/4.

    Parameters
    ----------
    chords : float or array_like
        Time since the gust front reached the LE, ``0 <= chords <= M/(1+M)``
        [chords].
    mach : float or array_like
        Mach number, ``0 < M < 1`` [-].

    Returns
    -------
    float or ndarray
        Moment coefficient about c/4 per unit ``w_g / U`` [-].

    References
    ----------
    formulas.md Sec. 3.1; Lomax, Heaslet, Fuller & Sluder, NACA Rep. 1077 (1952).
    """
    sigma, m = _time_and_mach(chords, mach)
    s = 2.0 * sigma
    return finish(s / (2.0 * np.sqrt(m)) * (1.0 - (1.0 + m) / (2.0 * m) * s))


def lomax_gust_moment_le(chords, mach):
    """Exact early-time leading-edge moment during sharp-edged gust penetration.

    ``cm_le / (w_g/U) = -(1+M) s^2 / (4 M^(3/2))`` with ``s = 2 * chords``
    semichords (centre of pressure at ``(1+M) a t / 4``).

    Parameters
    ----------
    chords : float or array_like
        Time since the gust front reached the LE, ``0 <= chords <= M/(1+M)``
        [chords].
    mach : float or array_like
        Mach number, ``0 < M < 1`` [-].

    Returns
    -------
    float or ndarray
        Moment coefficient about the LE per unit ``w_g / U`` [-].

    References
    ----------
    formulas.md Sec. 3.1; Lomax, Heaslet, Fuller & Sluder, NACA Rep. 1077 (1952).
    """
    sigma, m = _time_and_mach(chords, mach)
    s = 2.0 * sigma
    return finish(-(1.0 + m) * s**2 / (4.0 * m**1.5))
