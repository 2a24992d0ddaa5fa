"""Incompressible (M = 0) unsteady thin-airfoil theory: Theodorsen, Sears, Wagner, Kussner.

Frequency domain
    :func:`theodorsen` C(k), :func:`sears` S(k) (mid-chord or leading-edge
    gust reference), :func:`sears_gust_lift`, and the complete harmonic
    pitch/plunge loads :func:`theodorsen_harmonic_loads` (circulatory plus
    apparent-mass terms).
Time domain
    exact :func:`wagner` (step in angle of attack, circulatory part) and
    :func:`kussner` (sharp-edged gust), computed from C(k) and S(k); and the
    classical exponential / rational approximations :func:`wagner_jones`,
    :func:`wagner_wp_jones`, :func:`wagner_garrick`, :func:`kussner_sears_sparks`,
    :func:`kussner_jones`.

Conventions: reduced frequency ``k = omega c / (2 U)`` (semichord based) and
time convention ``exp(i omega t)``; every time argument is ``chords`` =
U t / c. The literature (and formulas.md Secs. 4.3, 4.4) writes the indicial
functions in semichords ``s = 2 U t / c``; the conversion ``s = 2 * chords`` is
done inside each function. Published exponents come in both units: the Jones
Wagner fit is ``exp(-0.0455 s)`` in semichords, i.e. ``exp(-0.091 chords)``.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
import scipy.special as sp
from scipy.integrate import quad_vec

from ._validation import complex_array, finish, real_array, require_range

__all__ = [
    "theodorsen",
    "sears",
    "sears_gust_lift",
    "TheodorsenLoads",
    "theodorsen_harmonic_loads",
    "wagner",
    "kussner",
    "wagner_jones",
    "wagner_wp_jones",
    "wagner_garrick",
    "kussner_sears_sparks",
    "kussner_jones",
]

# Below this reduced frequency C(k) = S(k) = 1 to double precision (the
# deviation is O(k ln k)); it also avoids overflow of Y_1(k) ~ -2/(pi k).
_K_SMALL = 1e-100
# Above this the Hankel functions are replaced by their large-argument
# expansion (scipy's AMOS routines return NaN beyond ~1e16); error O(k^-2).
_K_LARGE = 1e8
# Above this the scaled Bessel functions of the branch-cut kernel are replaced by
# their asymptotic expansion (scipy returns NaN for x beyond ~1e9).
_X_LARGE = 1e4
_QUAD_TOL = 1e-10


def _reduced_frequency(k) -> np.ndarray:
    kk = real_array(k, "k")
    require_range(kk, "k", low=0.0, regime="reduced frequency omega c / (2 U)")
    return kk


def _hankel2_pair(k: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """``H_0^(2)(k), H_1^(2)(k)`` for ``k >= _K_SMALL``, robust at large k."""
    large = k > _K_LARGE
    kk = np.where(large, 1.0, k)
    h0 = sp.hankel2(0, kk)
    h1 = sp.hankel2(1, kk)
    kl = np.where(large, k, 1.0)
    # H_n^(2)(z) ~ sqrt(2/(pi z)) exp(-i(z - n pi/2 - pi/4)) [1 - i (4n^2 - 1)/(8z)]
    # The common phase exp(-i k) is factored out so that the relative phase of H_0
    # and H_1 stays exact even where k - pi/4 would round.
    common = np.sqrt(2.0 / (np.pi * kl)) * np.exp(-1j * kl)
    h0_a = common * np.exp(0.25j * np.pi) * (1.0 + 1j / (8.0 * kl))
    h1_a = common * np.exp(0.75j * np.pi) * (1.0 - 3j / (8.0 * kl))
    return np.where(large, h0_a, h0), np.where(large, h1_a, h1)


def theodorsen(k):
    """Theodorsen's function ``C(k) = F + iG``.

    ``C(k) = H_1^(2)(k) / (H_1^(2)(k) + i H_0^(2)(k)) = K_1(ik) / (K_0(ik) + K_1(ik))``,
    the ratio of the circulatory lift of a harmonically moving flat plate to its
    quasi-steady value (time convention ``exp(i omega t)``). ``C(0) = 1``;
    ``C(k) -> 1/2 - i/(8k)`` for large k.

    Parameters
    ----------
    k : float or array_like
        Reduced frequency ``omega c / (2 U)``, ``k >= 0`` [-].

    Returns
    -------
    complex or ndarray of complex
        ``C(k)``, same shape as `k` [-].

    References
    ----------
    formulas.md Sec. 4.1; Theodorsen, NACA Rep. 496 (1935); SHARPy
    ``sharpy/utils/analytical.py`` (``theo_fun``).

    Examples
    --------
    >>> c = theodorsen(0.1)
    >>> round(c.real, 5), round(c.imag, 5)
    (0.83192, -0.1723)
    """
    kk = _reduced_frequency(k)
    small = kk < _K_SMALL
    h0, h1 = _hankel2_pair(np.where(small, 1.0, kk))
    c = np.where(small, 1.0 + 0.0j, h1 / (h1 + 1j * h0))
    return finish(c)


def sears(k, reference: str = "midchord"):
    """Sears' function: lift response to a sinusoidal vertical gust.

    ``S(k) = 2 / (pi k [H_0^(2)(k) - i H_1^(2)(k)]) = [J_0(k) - i J_1(k)] C(k) + i J_1(k)``
    with the gust phase referenced to the mid-chord; referenced to the leading
    edge ``S_LE(k) = S(k) exp(-i k)``. ``S(0) = 1``.

    Parameters
    ----------
    k : float or array_like
        Reduced frequency ``omega c / (2 U)``, ``k >= 0`` [-].
    reference : {"midchord", "leading_edge"}
        Chordwise point at which the gust phase is measured.

    Returns
    -------
    complex or ndarray of complex
        ``S(k)`` or ``S_LE(k)``, same shape as `k` [-].

    References
    ----------
    formulas.md Sec. 4.2; Sears, J. Aeronaut. Sci. 8(3) (1941) 104-108; SHARPy
    ``sharpy/utils/analytical.py`` (``sears_fun``, ``sears_lift_sin_gust``).
    """
    if reference not in ("midchord", "leading_edge"):
        raise ValueError(f"reference must be 'midchord' or 'leading_edge'; got {reference!r}")
    kk = _reduced_frequency(k)
    small = kk < _K_SMALL
    ks = np.where(small, 1.0, kk)
    h0, h1 = _hankel2_pair(ks)
    s = np.where(small, 1.0 + 0.0j, 2.0 / (np.pi * ks * (h0 - 1j * h1)))
    if reference == "leading_edge":
        s = s * np.exp(-1j * kk)
    return finish(s)


def sears_gust_lift(k, reference: str = "midchord"):
    """Complex lift amplitude per unit ``w_g/U`` of a sinusoidal gust, ``2 pi S(k)``.

    For the gust ``w_g Re[exp(i omega (t - x/U))]`` with phase measured at the
    `reference` point, ``cl = Re[2 pi S(k) (w_g/U) exp(i omega t)]``.

    Parameters
    ----------
    k : float or array_like
        Reduced frequency ``omega c / (2 U)``, ``k >= 0`` [-].
    reference : {"midchord", "leading_edge"}
        Chordwise point at which the gust phase is measured.

    Returns
    -------
    complex or ndarray of complex
        Lift coefficient per unit ``w_g / U`` [-].

    References
    ----------
    formulas.md Sec. 4.2; Sears, J. Aeronaut. Sci. 8(3) (1941) 104-108.
    """
    return finish(2.0 * np.pi * np.asarray(sears(k, reference)))


@dataclass(frozen=True)
class TheodorsenLoads:
    """Complex load amplitudes of a flat plate in harmonic pitch and plunge.

    Each field is the complex amplitude ``X`` of ``Re[X exp(i omega t)]``;
    moments are nose-up positive, per ``(1/2) rho U^2 c^2``, lift per
    ``(1/2) rho U^2 c``.

    Attributes
    ----------
    cl : complex or ndarray
        Lift coefficient [-].
    cm_pivot : complex or ndarray
        Moment coefficient about the pitch axis [-].
    cm_le : complex or ndarray
        Moment coefficient about the leading edge, ``cm_pivot - pivot * cl`` [-].
    cm_c4 : complex or ndarray
        Moment coefficient about the quarter chord, ``cm_le + cl / 4`` [-].
    """

    cl: Any
    cm_pivot: Any
    cm_le: Any
    cm_c4: Any


def theodorsen_harmonic_loads(k, pitch_amplitude=0.0, plunge_amplitude=0.0, pivot=0.25):
    """Theodorsen's lift and moments for harmonic pitch and plunge (incompressible).

    Motion: ``alpha(t) = Re[pitch_amplitude exp(i omega t)]`` about the axis at
    ``x_p / c = pivot`` from the leading edge, and
    ``h(t) / c = Re[plunge_amplitude exp(i omega t)]``, **positive up**. With
    ``a = 2 pivot - 1`` (Theodorsen's axis position in semichords aft of the
    mid-chord), ``ha = plunge_amplitude``, ``al = pitch_amplitude`` and
    ``Q = al (1 + i k (1/2 - a)) - 2 i k ha`` (the quasi-steady angle at the
    three-quarter chord):

    ``cl = 2 pi k^2 ha + pi i k al + pi a k^2 al + 2 pi C(k) Q``

    ``cm_pivot = pi a k^2 ha - (pi/2)(1/2 - a) i k al + (pi/2)(1/8 + a^2) k^2 al
    + pi (a + 1/2) C(k) Q``

    The first terms are the apparent-mass (non-circulatory) loads, the last the
    circulatory load acting at c/4. This is formulas.md Sec. 4.1 (h positive
    down, b = c/2) rewritten with ``L / (q c)``, ``M / (q c^2)``, time in
    ``c/U`` (``omega c / U = 2 k``) and h positive up.

    Parameters
    ----------
    k : float or array_like
        Reduced frequency ``omega c / (2 U)``, ``k >= 0`` [-].
    pitch_amplitude : complex or array_like, optional
        Complex pitch amplitude [rad].
    plunge_amplitude : complex or array_like, optional
        Complex plunge amplitude, positive up [h/c].
    pivot : float or array_like, optional
        Pitch-axis position from the leading edge (any real value) [x/c].

    Returns
    -------
    TheodorsenLoads
        Frozen dataclass with complex ``cl``, ``cm_pivot``, ``cm_le``,
        ``cm_c4`` of the broadcast shape of the arguments (Python complex for
        scalar input).

    Notes
    -----
    The moment (flagged "recalled, not re-checked" in formulas.md) was checked
    here (tests/reference/test_incompressible.py) by: the quasi-steady limits
    (``cl -> 2 pi alpha``, ``cm_c4 -> 0``); invariance of cl, and the rigid
    transfer ``cm_q = cm_p + (q - p) cl`` of the moment, when the same motion is
    described about another pivot; term-by-term agreement with SHARPy's
    ``theo_CL_freq_resp`` / ``theo_CM_freq_resp`` (Palacios & Cesnik, Ch. 3);
    and an independent frequency-domain lumped-vortex computation with an exact
    continuous wake.

    References
    ----------
    formulas.md Sec. 4.1; Theodorsen, NACA Rep. 496 (1935); Bisplinghoff,
    Ashley & Halfman, *Aeroelasticity* (1955), Sec. 5-6.

    Examples
    --------
    >>> loads = theodorsen_harmonic_loads(0.0, pitch_amplitude=1.0)
    >>> round(loads.cl.real, 6), abs(loads.cm_c4) < 1e-12
    (6.283185, True)
    """
    kk = _reduced_frequency(k)
    al = complex_array(pitch_amplitude, "pitch_amplitude")
    ha = complex_array(plunge_amplitude, "plunge_amplitude")
    xp = real_array(pivot, "pivot")
    kk, al, ha, xp = np.broadcast_arrays(kk, al, ha, xp)
    c = np.asarray(theodorsen(kk))
    a = 2.0 * xp - 1.0
    ik = 1j * kk
    q = al * (1.0 + ik * (0.5 - a)) - 2.0 * ik * ha
    cl = 2.0 * np.pi * kk**2 * ha + np.pi * ik * al + np.pi * a * kk**2 * al + 2.0 * np.pi * c * q
    cm_pivot = (
        np.pi * a * kk**2 * ha
        - 0.5 * np.pi * (0.5 - a) * ik * al
        + 0.5 * np.pi * (0.125 + a**2) * kk**2 * al
        + np.pi * (a + 0.5) * c * q
    )
    cm_le = cm_pivot - xp * cl
    cm_c4 = cm_le + 0.25 * cl
    return TheodorsenLoads(
        cl=finish(cl), cm_pivot=finish(cm_pivot), cm_le=finish(cm_le), cm_c4=finish(cm_c4)
    )


# --------------------------------------------------------------------------
# Exact indicial functions from C(k) and S(k)
# --------------------------------------------------------------------------


def _branch_cut_kernel(x: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Kernel of the branch-cut integrals of :func:`wagner` and :func:`kussner`.

    ``g(x) = e^{2x} / (x^2 [(K_1 - K_0)^2 + pi^2 (I_0 + I_1)^2])``, written with the
    exponentially scaled ``k_n = K_n(x) e^x``, ``i_n = I_n(x) e^{-x}``:
    ``g = 1 / ([x (k1 - k0)]^2 e^{-4x} + pi^2 x^2 (i0 + i1)^2)`` (``g(0) = 1``,
    ``g ~ 1/(2 pi x)`` for large x). Returns ``g`` and ``i0 + i1``.
    """
    x = np.asarray(x, dtype=float)
    big = x > _X_LARGE
    xs = np.where(big, 1.0, np.maximum(x, 1e-300))
    q = xs * (sp.kve(1, xs) - sp.kve(0, xs))
    i01 = sp.ive(0, xs) + sp.ive(1, xs)
    qq = q * q * np.exp(-4.0 * xs)
    xb = np.where(big, x, _X_LARGE)
    # I_0 e^{-x} + I_1 e^{-x} ~ (2 - 1/(4x) - 3/(64 x^2)) / sqrt(2 pi x)
    i01 = np.where(big, (2.0 - 0.25 / xb - 3.0 / (64.0 * xb**2)) / np.sqrt(2.0 * np.pi * xb), i01)
    qq = np.where(big, 0.0, qq)
    xg = np.where(x > 0.0, x, 0.0)
    g = 1.0 / (qq + (np.pi * xg * i01) ** 2)
    return g, i01


def _semichords(chords) -> np.ndarray:
    sigma = real_array(chords, "chords")
    require_range(sigma, "chords", low=0.0, regime="time in chords travelled, U t / c")
    return 2.0 * sigma


def wagner(chords):
    """Exact Wagner function phi: circulatory lift build-up after a step in alpha.

    ``cl_circulatory = 2 pi alpha phi``; ``phi(0) = 1/2``, ``phi -> 1``
    (``1 - phi ~ 1/s``). Evaluated, with ``s = 2 * chords`` semichords, from the
    Laplace-inversion (branch-cut) form of ``C(p)/p``,
    ``C(p) = K_1(p)/(K_0(p) + K_1(p))``:

    ``phi(s) = 1 - int_0^inf exp(-x s) dx / (x^2 [(K_1(x) - K_0(x))^2 + pi^2 (I_0(x) + I_1(x))^2])``

    which is equivalent to the Fourier forms of formulas.md Sec. 4.3,
    ``phi = (2/pi) int F(k)/k sin(ks) dk = 1 + (2/pi) int G(k)/k cos(ks) dk``
    (checked against both in the tests to 1e-9), but non-oscillatory and
    exponentially convergent. Absolute accuracy about 1e-10.

    Parameters
    ----------
    chords : float or array_like
        Time since the step, ``>= 0`` [chords] (``s = 2 * chords``).

    Returns
    -------
    float or ndarray
        ``phi``, same shape as `chords` [-].

    Notes
    -----
    The kernel follows from deforming the Bromwich contour of ``C(p)/p`` onto
    the cut along the negative real axis, with
    ``K_n(x e^{+-i pi}) = (-1)^n K_n(x) -+ i pi I_n(x)`` and the Wronskian
    ``I_0 K_1 + I_1 K_0 = 1/x``; the pole at p = 0 gives the 1. One
    vectorised adaptive quadrature (``scipy.integrate.quad_vec``) serves all
    times at once; a few hundred times take ~0.1 s.

    References
    ----------
    formulas.md Sec. 4.3; Wagner, ZAMM 5 (1925) 17-35; Theodorsen, NACA Rep. 496
    (1935); Fourier form as in ``byuflowlab/Aeroelasticity.jl`` ``wagner.md``.

    Examples
    --------
    >>> round(wagner(0.5), 5)   # s = 1 semichord
    0.60061
    """
    s = _semichords(chords)
    flat = s.ravel()
    if flat.size == 0:
        return np.empty(s.shape)
    scale = flat + 2.0

    def integrand(u: float) -> np.ndarray:
        # x = u / (s + 2): the factor exp(-x (s + 2)) = exp(-u) is common to all s.
        if not np.isfinite(u):
            return np.zeros_like(flat)
        g, _ = _branch_cut_kernel(u / scale)
        return np.exp(-u) * g / scale

    integral, _ = quad_vec(
        integrand, 0.0, np.inf, epsabs=_QUAD_TOL, epsrel=_QUAD_TOL, norm="max", limit=2000
    )
    return finish((1.0 - integral).reshape(s.shape))


def kussner(chords):
    """Exact Kussner function psi: lift build-up during sharp-edged gust penetration.

    ``cl = 2 pi (w_g/U) psi``, gust front at the leading edge at ``chords = 0``;
    ``psi(0) = 0``, ``psi -> 1``. Evaluated, with ``s = 2 * chords``
    semichords, from the branch-cut form of ``S_LE(p)/p``,
    ``S_LE(p) = e^{-p} / (p (K_0(p) + K_1(p)))``:

    ``psi(s) = 1 - int_0^inf exp(-x s) (I_0 + I_1) e^x dx /
    (x^2 [(K_1 - K_0)^2 + pi^2 (I_0 + I_1)^2])`` (Bessel functions of x),

    equivalent to the Fourier form of formulas.md Sec. 4.4,
    ``psi = (2/pi) int Re[S(k) e^{-ik}]/k sin(ks) dk`` (checked in the tests).
    Absolute accuracy about 1e-10.

    Parameters
    ----------
    chords : float or array_like
        Time since the gust front reached the LE, ``>= 0`` [chords]
        (``s = 2 * chords``).

    Returns
    -------
    float or ndarray
        ``psi``, same shape as `chords` [-].

    References
    ----------
    formulas.md Sec. 4.4; Kussner, Luftfahrtforschung 13(12) (1936) 410-424;
    Sears, J. Aeronaut. Sci. 8(3) (1941) 104-108.

    Examples
    --------
    >>> round(kussner(0.5), 5)   # s = 1 semichord
    0.41669
    """
    s = _semichords(chords)
    flat = s.ravel()
    if flat.size == 0:
        return np.empty(s.shape)
    scale = flat + 1.0

    def integrand(u: float) -> np.ndarray:
        # x = u / (s + 1); at s = 0 the integrand decays only like x^(-3/2).
        if not np.isfinite(u):
            return np.zeros_like(flat)
        x = u / scale
        g, i01 = _branch_cut_kernel(x)
        return np.exp(-x * flat) * i01 * g / scale

    integral, _ = quad_vec(
        integrand, 0.0, np.inf, epsabs=_QUAD_TOL, epsrel=_QUAD_TOL, norm="max", limit=2000
    )
    return finish((1.0 - integral).reshape(s.shape))


# --------------------------------------------------------------------------
# Approximations (all constants in semichords, s = 2 * chords)
# --------------------------------------------------------------------------


def _exponential_sum(chords, amplitudes, exponents) -> Any:
    s = _semichords(chords)
    out = np.ones_like(s)
    for amp, rate in zip(amplitudes, exponents, strict=True):
        out = out - amp * np.exp(-rate * s)
    return finish(out)


def wagner_jones(chords):
    """R.T. Jones' approximation of the Wagner function.

    ``phi ~ 1 - 0.165 exp(-0.0455 s) - 0.335 exp(-0.3 s)`` with ``s = 2 * chords``
    semichords (i.e. exponents 0.091 and 0.6 per chord).

    Parameters
    ----------
    chords : float or array_like
        Time since the step, ``>= 0`` [chords].

    Returns
    -------
    float or ndarray
        Approximate ``phi`` [-].

    References
    ----------
    formulas.md Sec. 4.3; R.T. Jones, NACA Rep. 681 (1940); SHARPy
    ``wagner_imp_start``.
    """
    return _exponential_sum(chords, (0.165, 0.335), (0.0455, 0.3))


def wagner_wp_jones(chords):
    """W.P. Jones' approximation of the Wagner function.

    ``phi ~ 1 - 0.165 exp(-0.041 s) - 0.335 exp(-0.32 s)``, ``s = 2 * chords``.

    Parameters
    ----------
    chords : float or array_like
        Time since the step, ``>= 0`` [chords].

    Returns
    -------
    float or ndarray
        Approximate ``phi`` [-].

    References
    ----------
    formulas.md Sec. 4.3; W.P. Jones, ARC R&M 2117 (1945), as quoted by
    Leishman, *Principles of Helicopter Aerodynamics*, 2nd ed. (2006).
    """
    return _exponential_sum(chords, (0.165, 0.335), (0.041, 0.32))


def wagner_garrick(chords):
    """Garrick's rational approximation of the Wagner function, ``(s + 2)/(s + 4)``.

    ``s = 2 * chords`` semichords. Recalled from the literature, not sourced
    (formulas.md Sec. 4.3).

    Parameters
    ----------
    chords : float or array_like
        Time since the step, ``>= 0`` [chords].

    Returns
    -------
    float or ndarray
        Approximate ``phi`` [-].

    References
    ----------
    formulas.md Sec. 4.3; Garrick, NACA Rep. 629 (1938).
    """
    s = _semichords(chords)
    return finish((s + 2.0) / (s + 4.0))


def kussner_sears_sparks(chords):
    """Sears & Sparks' approximation of the Kussner function.

    ``psi ~ 1 - 0.5 exp(-0.13 s) - 0.5 exp(-s)``, ``s = 2 * chords``. Good for
    ``s <~ 10``, poor at large s.

    Parameters
    ----------
    chords : float or array_like
        Time since the gust front reached the LE, ``>= 0`` [chords].

    Returns
    -------
    float or ndarray
        Approximate ``psi`` [-].

    References
    ----------
    formulas.md Sec. 4.4; Sears & Sparks, J. Aeronaut. Sci. 8(2) (1941) 64-67;
    ``luizpancini/AeroBeams.jl`` ``src/AeroSolver.jl``.
    """
    return _exponential_sum(chords, (0.5, 0.5), (0.13, 1.0))


def kussner_jones(chords):
    """R.T. Jones' three-term approximation of the Kussner function.

    ``psi ~ 1 - 0.236 exp(-0.058 s) - 0.513 exp(-0.364 s) - 0.171 exp(-2.42 s)``
    with ``s = 2 * chords`` semichords (``psi(0) = 0.08``, not 0). The doubled
    exponents 0.116/0.728/4.84 found in some codes are the same fit per chord.

    Parameters
    ----------
    chords : float or array_like
        Time since the gust front reached the LE, ``>= 0`` [chords].

    Returns
    -------
    float or ndarray
        Approximate ``psi`` [-].

    References
    ----------
    formulas.md Sec. 4.4 (R.T. Jones' fit, as attributed there; the per-chord
    form is in ``mxyzplk/gust_kussner_wagner``, after T. Lomax, *Structural Loads
    Analysis for Commercial Transport Aircraft*).
    """
    return _exponential_sum(chords, (0.236, 0.513, 0.171), (0.058, 0.364, 2.42))
