"""Lattice geometry and the influence coefficients of the dipole-panel layers.

The chord ``[0, 1]`` is divided into ``n`` equal panels of length ``h = 1/n``.
Vortex nodes sit at the panel edges ``x_j = j h`` (``j = 0..n``), control points at
the panel midpoints ``(i + 1/2) h``. A layer of dipole panels of potential jumps
``dmu_j`` (upper minus lower) is, panel by panel, a pair of edge vortices: node
``j`` of the layer carries the clockwise circulation ``dmu_j - dmu_{j-1}``.

The influence of a layer of age ``tau`` on the control points is a matrix
``A(tau)[i, j]`` (normal velocity at control point ``i`` per unit ``dmu_j``). The
bound-vortex part depends on ``i - j`` only (Toeplitz); in subsonic flow the
trailing-edge node is a free vortex convected from ``x = 1`` (the wake that
enforces the Kutta condition), which changes the last column only. This module
returns that compact form, ``g[m, d]`` for ``d = i - j`` and the last-column
correction ``c[m, i]``, so that the history sums can exploit it.

References
----------
Hernandes & Soviero, "Compressible unsteady vortex lattice method ...",
numerical model section and Figs. 3-4.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .kernels import bound_vortex_downwash, free_vortex_downwash

__all__ = ["Lattice", "layer_influence", "dense_influence"]


@dataclass(frozen=True)
class Lattice:
    """Uniform lattice on the unit chord.

    Parameters
    ----------
    n_panels : int
        Number of panels, ``>= 2`` [-].
    """

    n_panels: int

    @property
    def h(self) -> float:
        """Panel length [chords]."""
        return 1.0 / self.n_panels

    @property
    def nodes(self) -> np.ndarray:
        """Vortex-node positions ``x_j / c``, shape ``(n_panels + 1,)``."""
        return np.arange(self.n_panels + 1) * self.h

    @property
    def control_points(self) -> np.ndarray:
        """Collocation points ``x_i / c`` at panel midpoints, shape ``(n_panels,)``."""
        return (np.arange(self.n_panels) + 0.5) * self.h


def layer_influence(
    lattice: Lattice, mach: float, ages: np.ndarray, wake_positions: np.ndarray | None
) -> tuple[np.ndarray, np.ndarray]:
    """Compact influence coefficients of dipole layers of the given ages.

    Parameters
    ----------
    lattice : Lattice
        The chord discretisation (``n`` panels).
    mach : float
        Mach number [-].
    ages : numpy.ndarray
        Layer ages ``tau > 0``, shape ``(m,)`` [chords travelled].
    wake_positions : numpy.ndarray or None
        Positions ``x/c >= 1`` of the layers' trailing-edge vortices, free and
        convected at ``U`` (subsonic flow), shape ``(m,)``; ``None`` where all
        vortices are bound (supersonic flow). The free-vortex kernel (Eq. 7) is
        evaluated for a vortex of the given age that has reached the given position.

    Returns
    -------
    g : numpy.ndarray
        Toeplitz part, shape ``(m, 2 n - 1)``; ``g[:, d + n - 1]`` is the influence
        of panel ``j`` on control point ``i = j + d`` [U per (U c)].
    c : numpy.ndarray
        Correction of the last column (panel ``n - 1``) for the free trailing-edge
        vortex, shape ``(m, n)``; zeros without a wake.

    References
    ----------
    Hernandes & Soviero, Eqs. (6) and (7).
    """
    n = lattice.n_panels
    h = lattice.h
    tau = np.asarray(ages, dtype=float)[:, None]
    d = np.arange(-n, n)  # offsets i - j for the node at the upstream panel edge
    f = bound_vortex_downwash((d + 0.5) * h, tau, mach)  # (m, 2n), f[:, d + n]
    # panel j = +1 at node j (offset d = i - j) and -1 at node j + 1 (offset d - 1)
    g = f[:, 1:] - f[:, :-1]
    c = np.zeros((tau.shape[0], n))
    if wake_positions is not None:
        i = np.arange(n)
        pos = np.asarray(wake_positions, dtype=float)[:, None]
        # remove the bound trailing-edge node (offset i - n) and add the free one; the
        # kernel's dx is measured from the point the vortex would have been created at
        dx = lattice.control_points[None, :] - pos + tau
        c = f[:, i] - free_vortex_downwash(dx, tau, mach)
    return g, c


def dense_influence(g: np.ndarray, c: np.ndarray) -> np.ndarray:
    """Expand the compact influence coefficients to full matrices.

    Parameters
    ----------
    g : numpy.ndarray
        Toeplitz part, shape ``(m, 2 n - 1)`` (see :func:`layer_influence`).
    c : numpy.ndarray
        Last-column correction, shape ``(m, n)``.

    Returns
    -------
    numpy.ndarray
        ``A[m, i, j]``, shape ``(m, n, n)`` [U per (U c)].
    """
    n = c.shape[1]
    i = np.arange(n)
    a = g[:, i[:, None] - i[None, :] + n - 1]
    a[:, :, n - 1] += c
    return a
