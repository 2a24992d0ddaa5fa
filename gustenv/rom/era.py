"""The Eigensystem Realization Algorithm (ERA).

From the Markov parameters ``Y_k`` (pulse responses) of a discrete linear
time-invariant system, ERA builds the block Hankel matrices ``H0[i, j] = Y_{1+i+j}``
and ``H1[i, j] = Y_{2+i+j}``, takes the singular value decomposition
``H0 = U S V^T`` and, truncated to order ``r``, the balanced realisation

``A = S^-1/2 U^T H1 V S^-1/2``,  ``B = S^1/2 V^T[:, :m]``,  ``C = U[:p] S^1/2``,  ``D = Y_0``.

The singular values of ``H0`` (Hankel singular values) tell how many states matter.

References
----------
J.-N. Juang and R. S. Pappa, "An eigensystem realization algorithm for modal
parameter identification and model reduction", J. Guidance 8(5), 1985, Eqs. (21)-(27).
"""

from __future__ import annotations

import numpy as np

__all__ = ["block_hankel", "era", "pulse_response"]


def block_hankel(markov: np.ndarray, rows: int, cols: int, shift: int = 1) -> np.ndarray:
    """Block Hankel matrix of Markov parameters.

    Parameters
    ----------
    markov : numpy.ndarray
        Markov parameters ``Y_k``, shape ``(K, p, m)`` (``Y_0`` is the feed-through).
    rows, cols : int
        Numbers of block rows and columns; needs ``shift + rows + cols - 1 <= K - 1``.
    shift : int, optional
        Index of the top-left block (1 for ``H0``, 2 for ``H1``).

    Returns
    -------
    numpy.ndarray
        Shape ``(rows p, cols m)``.
    """
    k, p, m = markov.shape
    if shift + rows + cols - 1 > k - 1:
        raise ValueError(
            f"need {shift + rows + cols} Markov parameters for a {rows}x{cols} Hankel matrix, "
            f"have {k}"
        )
    idx = shift + np.arange(rows)[:, None] + np.arange(cols)[None, :]
    blocks = markov[idx]  # (rows, cols, p, m)
    return blocks.transpose(0, 2, 1, 3).reshape(rows * p, cols * m)


def era(markov: np.ndarray, order: int, rows: int, cols: int, svd=None):
    """Balanced realisation of a given order from Markov parameters.

    Parameters
    ----------
    markov : numpy.ndarray
        ``Y_k``, shape ``(K, p, m)``.
    order : int
        Number of states ``r`` [-].
    rows, cols : int
        Hankel block rows and columns.
    svd : tuple, optional
        Precomputed ``(U, S, Vt, H1)`` of the Hankel matrices (to scan orders).

    Returns
    -------
    A, B, C, D : numpy.ndarray
        State-space matrices, shapes ``(r, r)``, ``(r, m)``, ``(p, r)``, ``(p, m)``.

    References
    ----------
    Juang & Pappa (1985), Eqs. (21)-(27).
    """
    _, p, m = markov.shape
    if svd is None:
        svd = hankel_svd(markov, rows, cols)
    u, s, vt, h1 = svd
    if not 1 <= order <= len(s):
        raise ValueError(f"order must be in [1, {len(s)}], got {order}")
    ur, sr, vr = u[:, :order], s[:order], vt[:order]
    isq = 1.0 / np.sqrt(sr)
    a = (isq[:, None] * (ur.T @ h1 @ vr.T)) * isq[None, :]
    b = np.sqrt(sr)[:, None] * vr[:, :m]
    c = ur[:p] * np.sqrt(sr)[None, :]
    return a, b, c, markov[0].copy()


def hankel_svd(markov: np.ndarray, rows: int, cols: int):
    """SVD of ``H0`` and the shifted ``H1``: ``(U, S, Vt, H1)``."""
    h0 = block_hankel(markov, rows, cols, 1)
    h1 = block_hankel(markov, rows, cols, 2)
    u, s, vt = np.linalg.svd(h0, full_matrices=False)
    return u, s, vt, h1


def pulse_response(a, b, c, d, steps: int) -> np.ndarray:
    """Markov parameters ``D, CB, CAB, ...`` of a realisation, shape ``(steps, p, m)``."""
    out = np.empty((steps, c.shape[0], b.shape[1]))
    out[0] = d
    x = b.copy()
    for k in range(1, steps):
        out[k] = c @ x
        x = a @ x
    return out
