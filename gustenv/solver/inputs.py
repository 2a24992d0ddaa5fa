"""Standard boundary-condition inputs of the non-dimensional solver.

Each function returns the effective incidence ``alpha_eff(s_k, x_i)`` [rad] at the
control points ``x`` (``x/c``) and the step midpoints ``s`` (chords travelled),
shape ``(len(s), len(x))``, ready for :meth:`CompressibleUVLM.run`. The boundary
condition is paper Eq. (2): ``w_a = dz_a/dt + U dz_a/dx``; the effective incidence
is ``-w_a / U`` plus the gust upwash ``w_g / U``.
"""

from __future__ import annotations

import numpy as np

__all__ = [
    "step_alpha",
    "sharp_edged_gust",
    "harmonic_pitch",
    "harmonic_plunge",
    "sinusoidal_gust",
    "INDICIAL_INPUTS",
]


def _grid(s, x) -> tuple[np.ndarray, np.ndarray]:
    s = np.asarray(s, dtype=float)[:, None]
    x = np.asarray(x, dtype=float)[None, :]
    return s, x


def step_alpha(s, x) -> np.ndarray:
    """Unit step in angle of attack at ``s = 0``: 1 rad on the whole chord.

    Parameters
    ----------
    s : array_like
        Chords travelled at the step midpoints, shape ``(K,)`` [chords].
    x : array_like
        Control points ``x/c``, shape ``(n,)`` [-].

    Returns
    -------
    numpy.ndarray
        Incidence, shape ``(K, n)`` [rad].
    """
    s, x = _grid(s, x)
    return np.ones((s.shape[0], x.shape[1]))


def sharp_edged_gust(s, x) -> np.ndarray:
    """Sharp-edged gust of unit ``w_g/U`` whose front reaches the leading edge at ``s = 0``.

    The upwash is ``H(U t - x)`` (formulas.md Sec. 0): the front convects with the
    stream and covers control point ``x`` from ``s = x``.

    Parameters
    ----------
    s : array_like
        Chords travelled, shape ``(K,)`` [chords].
    x : array_like
        Control points ``x/c``, shape ``(n,)`` [-].

    Returns
    -------
    numpy.ndarray
        Incidence ``w_g / U``, shape ``(K, n)`` [rad].
    """
    s, x = _grid(s, x)
    return (s >= x).astype(float)


def harmonic_pitch(s, x, reduced_frequency: float, pivot: float = 0.25) -> np.ndarray:
    """Harmonic pitch ``alpha = cos(omega t)`` (1 rad amplitude) about ``x_p``.

    Effective incidence ``alpha + alpha_dot (x - x_p) / U`` with ``omega c / U = 2 k``.

    Parameters
    ----------
    s, x : array_like
        Chords travelled ``(K,)`` [chords] and control points ``(n,)`` [x/c].
    reduced_frequency : float
        ``k = omega c / (2 U)`` [-].
    pivot : float, optional
        Pitch axis ``x_p / c`` [-].

    Returns
    -------
    numpy.ndarray
        Incidence, shape ``(K, n)`` [rad].
    """
    s, x = _grid(s, x)
    w = 2.0 * reduced_frequency
    return np.cos(w * s) - w * np.sin(w * s) * (x - pivot)


def harmonic_plunge(s, x, reduced_frequency: float) -> np.ndarray:
    """Harmonic plunge ``h/c = cos(omega t)``, positive up: incidence ``-h_dot / U``.

    Parameters
    ----------
    s, x : array_like
        Chords travelled ``(K,)`` [chords] and control points ``(n,)`` [x/c].
    reduced_frequency : float
        ``k = omega c / (2 U)`` [-].

    Returns
    -------
    numpy.ndarray
        Incidence, shape ``(K, n)`` [rad].
    """
    s, x = _grid(s, x)
    w = 2.0 * reduced_frequency
    return np.broadcast_to(w * np.sin(w * s), (s.shape[0], x.shape[1])).copy()


def sinusoidal_gust(s, x, reduced_frequency: float) -> np.ndarray:
    """Sinusoidal gust ``w_g/U = cos(omega (t - x/U))``, phase referenced to the leading edge.

    Parameters
    ----------
    s, x : array_like
        Chords travelled ``(K,)`` [chords] and control points ``(n,)`` [x/c].
    reduced_frequency : float
        ``k = omega c / (2 U)`` [-].

    Returns
    -------
    numpy.ndarray
        Incidence ``w_g / U``, shape ``(K, n)`` [rad].
    """
    s, x = _grid(s, x)
    return np.cos(2.0 * reduced_frequency * (s - x))


#: the indicial inputs by name (CLI ``--input``)
INDICIAL_INPUTS = {"alpha": step_alpha, "gust": sharp_edged_gust}
