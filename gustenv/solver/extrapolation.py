"""Convergence acceleration: Richardson extrapolation in the lattice size.

The leading-edge square-root singularity makes the lattice converge like
``h^p`` with ``p ~ 1/2`` (design note, "Accuracy to expect"). Runs on ``levels``
lattices refined by a factor 2 at a fixed ``U dt / h`` give, from the last three,
the measured order

``p = log2(||f_1 - f_2|| / ||f_2 - f_3||)``

and the extrapolated value ``f_3 + (f_3 - f_2) / (2^p - 1)``. Histories are
compared on the time grid of the coarsest run (linear interpolation).

References
----------
L. F. Richardson, "The deferred approach to the limit", Phil. Trans. R. Soc. A 226
(1927); P. J. Roache, *Verification and Validation in Computational Science and
Engineering* (1998), Ch. 5 (observed order of accuracy).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from .uvlm import CompressibleUVLM, SolverResult

__all__ = ["ExtrapolatedResult", "richardson_run", "observed_order"]

#: orders outside this range mean the runs are not in the asymptotic range
ORDER_RANGE = (0.2, 2.0)


@dataclass(frozen=True)
class ExtrapolatedResult:
    """Richardson-extrapolated load histories.

    Attributes
    ----------
    s : numpy.ndarray
        Chords travelled (the coarsest run's step midpoints), shape ``(K,)`` [chords].
    cl, cm_le, cm_c4, ch : numpy.ndarray
        Extrapolated loads, shape ``(K,)`` [-].
    order : dict
        Measured order ``p`` per quantity (``"cl"``, ``"cm_le"``, ``"ch"``) [-].
    runs : tuple of SolverResult
        The underlying runs, coarsest first.
    """

    s: np.ndarray
    cl: np.ndarray
    cm_le: np.ndarray
    cm_c4: np.ndarray
    ch: np.ndarray
    order: dict
    runs: tuple


def observed_order(f1: np.ndarray, f2: np.ndarray, f3: np.ndarray, ratio: float = 2.0) -> float:
    """Observed order of convergence from three refinements.

    Parameters
    ----------
    f1, f2, f3 : numpy.ndarray
        The same quantity on lattices ``h``, ``h/r`` and ``h/r^2``, equal shapes.
    ratio : float, optional
        Refinement ratio ``r`` [-].

    Returns
    -------
    float
        ``log_r(||f1 - f2|| / ||f2 - f3||)``, clipped to ``ORDER_RANGE`` [-].

    References
    ----------
    Roache (1998), Eq. (5.4.1).
    """
    d12 = np.linalg.norm(f1 - f2)
    d23 = np.linalg.norm(f2 - f3)
    if d23 == 0.0 or d12 == 0.0:
        return ORDER_RANGE[1]
    return float(np.clip(np.log(d12 / d23) / np.log(ratio), *ORDER_RANGE))


def richardson_run(
    mach: float,
    incidence: Callable[[np.ndarray, np.ndarray], np.ndarray],
    chords: float,
    *,
    n_panels: int = 100,
    dt: float = 0.005,
    levels: int = 3,
    hinge: float | None = None,
    window: tuple[float, float] | None = None,
    progress: bool = False,
) -> ExtrapolatedResult:
    """Run a case on ``levels`` lattices and extrapolate the loads to ``h -> 0``.

    Parameters
    ----------
    mach : float
        Mach number [-].
    incidence : callable
        ``incidence(s, x) -> (len(s), len(x))`` effective incidence [rad] at chords
        travelled ``s`` and control points ``x/c`` (see :mod:`gustenv.solver.inputs`).
    chords : float
        Length of the run [chords travelled].
    n_panels : int, optional
        Panels of the coarsest lattice; level ``l`` has ``n_panels * 2**l`` [-].
    dt : float, optional
        Time step of the coarsest lattice, halved with ``h`` [chords].
    levels : int, optional
        Number of lattices, ``>= 3`` [-].
    hinge : float, optional
        Flap hinge ``x_h/c`` for the hinge moment [-].
    window : (float, float), optional
        Range of ``s`` over which the order is measured (default: the whole run)
        [chords].
    progress : bool, optional
        Show a progress bar per run.

    Returns
    -------
    ExtrapolatedResult

    References
    ----------
    Richardson (1927); Roache (1998), Ch. 5.
    """
    if levels < 3:
        raise ValueError(f"levels must be >= 3 to measure the order, got {levels}")
    if not chords > 0:
        raise ValueError(f"chords must be > 0, got {chords}")
    runs: list[SolverResult] = []
    for level in range(levels):
        n = n_panels * 2**level
        sol = CompressibleUVLM(mach, n, dt / 2**level, hinge=hinge)
        steps = sol.steps_for(chords)
        s = (np.arange(steps) + 0.5) * sol.dt
        runs.append(sol.run(incidence(s, sol.control_points), progress=progress))
    s = runs[0].s
    sel = np.ones_like(s, dtype=bool) if window is None else (s >= window[0]) & (s <= window[1])
    out = {}
    order = {}
    for q in ("cl", "cm_le", "ch"):
        f1, f2, f3 = (np.interp(s, r.s, getattr(r, q)) for r in runs[-3:])
        p = observed_order(f1[sel], f2[sel], f3[sel])
        order[q] = p
        out[q] = f3 + (f3 - f2) / (2.0**p - 1.0)
    return ExtrapolatedResult(
        s=s,
        cl=out["cl"],
        cm_le=out["cm_le"],
        cm_c4=out["cm_le"] + 0.25 * out["cl"],
        ch=out["ch"],
        order=order,
        runs=tuple(runs),
    )
