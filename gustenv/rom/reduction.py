r"""Balanced truncation of a discrete state-space model, its unstable part kept exactly.

For ``x_{k+1} = A x_k + B u_k``, ``y_k = C x_k + D u_k``:

1. **Stable / unstable split.** The real Schur form ``A = Z T Z^T`` ordered with the
   eigenvalues inside the unit circle first (``|lambda| < 1 -`` :data:`STABILITY_MARGIN`), then block-diagonalised by the solution ``X`` of
   the Sylvester equation ``T11 X - X T22 = -T12``, gives coordinates in which ``A = diag(A_s,
   A_u)``; the unstable (and marginal) part ``A_u`` is kept as it is.
2. **Output scaling.** Each output of the stable part is scaled by the inverse of its H2 norm
   (its RMS response to unit white noise on every input, ``sqrt(c_i P c_i^T + |d_i|^2)``), so
   that the error bound below speaks of every output relative to its own size.
3. **Square-root balanced truncation** of the stable part: with the Gramians ``P = A_s P A_s^T
   + B_s B_s^T`` and ``Q = A_s^T Q A_s + C_s^T C_s`` (scaled outputs), ``P = L_p L_p^T``, ``Q =
   L_q L_q^T``, the SVD ``L_q^T L_p = U Sigma V^T`` gives the Hankel singular values
   ``sigma_i`` and the projections ``T_r = L_p V_r Sigma_r^-1/2``, ``T_l = Sigma_r^-1/2 U_r^T
   L_q^T``; the reduced stable part is ``(T_l A_s T_r, T_l B_s, C_s T_r)``.

The order kept is the smallest ``r`` whose bound ``2 sum_{i > r} sigma_i`` is at most the
tolerance: the H-infinity norm of the error of every scaled output channel, at every frequency,
is below the bound (Enns 1984; Al-Saggaf & Franklin 1987 for discrete time). ``D`` and the
unstable part are unchanged, so the model keeps its feed-through and its unstable eigenvalues
exactly.

References
----------
B. C. Moore, "Principal component analysis in linear systems", IEEE TAC 26(1), 1981;
D. F. Enns, "Model reduction with balanced realizations: an error bound and a frequency
weighted generalization", 23rd IEEE CDC, 1984; U. M. Al-Saggaf and G. F. Franklin, "An error
bound for a discrete reduced order model of a linear multivariable system", IEEE TAC 32(9),
1987; M. S. Tombs and I. Postlethwaite, "Truncated balanced realization of a stable non-minimal
state-space system", Int. J. Control 46(4), 1987 (the square-root method); A. Varga, "Balancing
free square-root algorithm for computing singular perturbation approximations", 30th IEEE CDC,
1991 (the stable/unstable splitting of SLICOT's AB09MD).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import scipy.linalg as sla

__all__ = ["Reduction", "balanced_truncation", "STABILITY_MARGIN"]

#: eigenvalues with ``|lambda| >= 1 - STABILITY_MARGIN`` count as unstable and are kept exactly:
#: a marginal eigenvalue (``|lambda| = 1`` to round-off) would make the Gramians of the stable
#: part unbounded [-]
STABILITY_MARGIN = 1e-6


@dataclass(frozen=True)
class Reduction:
    """What :func:`balanced_truncation` did.

    Attributes
    ----------
    order : int
        States before [-].
    reduced_order : int
        States after (stable ones kept plus the unstable ones) [-].
    unstable : int
        States of the unstable part, kept exactly [-].
    hankel_singular_values : numpy.ndarray
        Of the stable part with the scaled outputs, decreasing, ``(order - unstable,)`` [-].
    error_bound : float
        ``2 sum`` of the discarded Hankel singular values: the bound on the H-infinity norm of
        the error of each scaled output [-].
    tolerance : float
        The tolerance asked for [-].
    output_scales : numpy.ndarray
        The H2 norm of each output of the stable part (its scale), ``(n_y,)``.
    """

    order: int
    reduced_order: int
    unstable: int
    hankel_singular_values: np.ndarray
    error_bound: float
    tolerance: float
    output_scales: np.ndarray


def _psd_factor(m: np.ndarray) -> np.ndarray:
    """``L`` with ``L L^T = m`` for a symmetric positive semidefinite ``m`` (eigenvalues below
    0 from round-off set to 0)."""
    w, v = np.linalg.eigh(0.5 * (m + m.T))
    return v * np.sqrt(np.clip(w, 0.0, None))[None, :]


def _split(a, b, c):
    """Coordinates ``x = V z`` with ``V^-1 A V = diag(A_s, A_u)``; returns ``n_s`` and the
    transformed matrices."""
    n = a.shape[0]
    limit = 1.0 - STABILITY_MARGIN
    t, z, n_s = sla.schur(a, output="real", sort=lambda re, im: np.hypot(re, im) < limit)
    if n_s == n:
        return n_s, t, z.T @ b, c @ z
    x = sla.solve_sylvester(t[:n_s, :n_s], -t[n_s:, n_s:], -t[:n_s, n_s:])
    left = np.eye(n)
    left[:n_s, n_s:] = -x  # [[I, -X], [0, I]] = [[I, X], [0, I]]^-1
    right = np.eye(n)
    right[:n_s, n_s:] = x
    ab = left @ t @ right
    ab[:n_s, n_s:] = 0.0  # zero by construction (round-off removed)
    ab[n_s:, :n_s] = 0.0
    return n_s, ab, left @ (z.T @ b), (c @ z) @ right


def balanced_truncation(a, b, c, d, tolerance: float) -> tuple:
    """Reduce a discrete model by balanced truncation (module docstring).

    Parameters
    ----------
    a, b, c, d : array_like
        The model, shapes ``(n, n)``, ``(n, m)``, ``(p, n)``, ``(p, m)``; the sample time
        does not enter.
    tolerance : float
        Largest bound ``2 sum`` of the discarded Hankel singular values, > 0, in units of each
        output's H2 norm [-].

    Returns
    -------
    tuple
        ``(A_r, B_r, C_r, D, Reduction)``: the reduced model (stable part first, then the
        unstable part) and what was done.

    Raises
    ------
    ValueError
        For a tolerance that is not finite and > 0, or matrices of inconsistent shapes.
    """
    tolerance = float(tolerance)
    if not (math.isfinite(tolerance) and tolerance > 0.0):
        raise ValueError(f"tolerance must be finite and > 0 [-], got {tolerance!r}")
    a, b, c, d = (np.asarray(m, dtype=np.float64) for m in (a, b, c, d))
    n = a.shape[0]
    consistent = a.shape == (n, n) and b.shape[0] == n and c.shape[1] == n
    if not consistent or d.shape != (c.shape[0], b.shape[1]):
        raise ValueError(f"inconsistent shapes: A {a.shape}, B {b.shape}, C {c.shape}, D {d.shape}")
    n_s, ab, bb, cb = _split(a, b, c)
    a_s, b_s, c_s = ab[:n_s, :n_s], bb[:n_s], cb[:, :n_s]
    p = sla.solve_discrete_lyapunov(a_s, b_s @ b_s.T)
    h2 = np.sqrt(np.clip(np.einsum("ij,jk,ik->i", c_s, p, c_s), 0.0, None) + np.sum(d * d, 1))
    weights = np.where(h2 > 0.0, 1.0 / np.where(h2 > 0.0, h2, 1.0), 0.0)
    c_w = c_s * weights[:, None]
    q = sla.solve_discrete_lyapunov(a_s.T, c_w.T @ c_w)
    lp, lq = _psd_factor(p), _psd_factor(q)
    u, sigma, vt = np.linalg.svd(lq.T @ lp)
    # tail[r] = sum of sigma_i for i >= r (0-based): the bound of keeping r states is 2 tail[r]
    tail = np.append(np.cumsum(sigma[::-1])[::-1], 0.0)
    r = next(k for k in range(n_s + 1) if 2.0 * tail[k] <= tolerance)
    if r == 0 and n_s > 0 and sigma[0] > 0.0:
        r = 1  # at least one state of a stable part that does something
    isq = 1.0 / np.sqrt(sigma[:r])
    t_r = lp @ vt[:r].T * isq[None, :]
    t_l = isq[:, None] * (u[:, :r].T @ lq.T)
    n_u = n - n_s
    a_r = np.zeros((r + n_u, r + n_u))
    a_r[:r, :r] = t_l @ a_s @ t_r
    a_r[r:, r:] = ab[n_s:, n_s:]
    b_r = np.vstack([t_l @ b_s, bb[n_s:]])
    c_r = np.hstack([c_s @ t_r, cb[:, n_s:]])
    info = Reduction(
        order=n,
        reduced_order=r + n_u,
        unstable=n_u,
        hankel_singular_values=sigma,
        error_bound=float(2.0 * tail[r]),
        tolerance=tolerance,
        output_scales=h2,
    )
    return a_r, b_r, c_r, d.copy(), info
