"""Receding-horizon (constrained) solution of the preview LQ problem.

The preview LQR of :class:`~gustenv.control.LQGController` is the optimal *linear* law; it
meets the actuator's rate and position limits only through its weights. Where a gust needs
more than the rate limit, the clipped linear law lags behind what the linear model could do
with the same limits. :class:`ConstrainedPreviewLQ` solves the same quadratic problem over a
finite horizon with the limits as constraints, with the Riccati solution of the infinite-
horizon problem as terminal cost, and applies the first move (constrained LQR, Scokaert and
Rawlings 1998; the receding-horizon form of Bemporad, Morari, Dua and Pistikopoulos 2002):

* wherever no limit is active on the horizon, its first move *is* the LQR law (the finite
  horizon with terminal cost ``X`` reproduces the infinite-horizon gain exactly);
* elsewhere it plans the actuator motion inside the limits, e.g. starts a rate-limited flap
  movement earlier, with the gust samples the preview provides (beyond them the gust is zero,
  as in the LQR design).

The decision variables are the actuator position increments ``d_k = p_{k+1} - p_k``; with the
linear lag ``p_{k+1} = a p_k + (1 - a) c_k`` of the design model the command is
``c_k = p_k + d_k / (1 - a)``. Constraints: ``|d_k| <= rate_max T`` (the largest increment
the actuator can make in a step) and ``|p_{k+1}| <= p_max``. The command that realises a
planned increment is found through the exact actuator map (lag toward the command at the
rate limit while the lag would demand more,
:func:`gustenv.kinematics.actuator.actuator_step_batch`):
``c = p + d / (1 - a)`` while ``|d| <= rate_max tau (1 - a)``, and beyond that the
command whose rate-limited-then-lagged response moves the actuator by ``d``
(:func:`command_for_increment`), so that the plan is followed exactly. The quadratic
program is solved by a primal active-set method (Nocedal and Wright, *Numerical
Optimization*, 2nd ed., 2006, Algorithm 16.3), started from the previous plan shifted by one
step (or from rest, which is always feasible).

References
----------
P. O. M. Scokaert and J. B. Rawlings, "Constrained linear quadratic regulation", IEEE TAC
43(8), 1998. A. Bemporad, M. Morari, V. Dua and E. N. Pistikopoulos, "The explicit linear
quadratic regulator for constrained systems", Automatica 38(1), 2002.
"""

from __future__ import annotations

import math

import numpy as np
import scipy.optimize as so

__all__ = ["ConstrainedPreviewLQ", "solve_qp", "command_for_increment"]


def command_for_increment(increment: float, dt: float, rate_limit: float, tau: float) -> float:
    """Command offset ``c - p`` that moves a lagged, rate-limited actuator by ``increment``.

    Inverse of the exact one-step actuator map
    (:func:`gustenv.kinematics.actuator.actuator_step_batch`):
    for ``e = c - p`` and ``tau > 0`` the actuator runs at the rate limit ``r`` while
    ``|e| > r tau`` (for ``t_1 = (|e| - r tau) / r``) and then lags, so a step ``dt`` moves it by
    ``|e| (1 - a)`` if ``|e| <= r tau`` (``a = exp(-dt/tau)``), else by
    ``r t_1 + r tau (1 - exp(-(dt - t_1)/tau))`` (``t_1 < dt``).

    Parameters
    ----------
    increment : float
        Wanted position change over the step [rad], ``|increment| <= rate_limit dt``.
    dt : float
        Step [s], > 0.
    rate_limit : float
        Rate limit [rad/s], > 0.
    tau : float
        Lag time constant [s], >= 0 (0: the actuator moves at the rate limit directly).

    Returns
    -------
    float
        ``c - p`` [rad]; ``|increment| = rate_limit dt`` gives the smallest offset that
        saturates the whole step.
    """
    size = abs(float(increment))
    sign = 1.0 if increment >= 0.0 else -1.0
    full = rate_limit * dt
    if tau <= 0.0:
        return sign * min(size, full)
    a = math.exp(-dt / tau)
    if size <= rate_limit * tau * (1.0 - a):
        return sign * size / (1.0 - a)
    if size >= full:
        return sign * rate_limit * (tau + dt)

    def moved(t1: float) -> float:
        return rate_limit * t1 + rate_limit * tau * (1.0 - math.exp(-(dt - t1) / tau)) - size

    t1 = so.brentq(moved, 0.0, dt, xtol=1e-15 * max(dt, 1.0))
    return sign * rate_limit * (tau + t1)


def solve_qp(hess, grad0, g, h, x0, max_iter: int = 200, tol: float = 1e-10):
    """Minimise ``x^T H x / 2 + f^T x`` subject to ``G x <= h`` (primal active set).

    Nocedal and Wright (2006), Algorithm 16.3, with the equality-constrained subproblems
    solved through their KKT system (least squares where the working set is degenerate).

    Parameters
    ----------
    hess : numpy.ndarray
        ``H``, symmetric positive definite, shape ``(n, n)``.
    grad0 : numpy.ndarray
        ``f``, shape ``(n,)``.
    g, h : numpy.ndarray
        Constraints ``G x <= h``, shapes ``(m, n)`` and ``(m,)``.
    x0 : numpy.ndarray
        A feasible start, shape ``(n,)``.
    max_iter : int, optional
        Iteration cap; the last feasible iterate is returned if reached.
    tol : float, optional
        Tolerance on steps and multipliers (scaled by the problem).

    Returns
    -------
    x : numpy.ndarray
        The minimiser (feasible), shape ``(n,)``.
    converged : bool
        Whether the optimality conditions were met within ``max_iter``.
    """
    x = np.array(x0, dtype=float)
    n = x.size
    slack = h - g @ x
    scale = max(1.0, float(np.max(np.abs(h)))) if h.size else 1.0
    working = [int(i) for i in np.flatnonzero(slack <= 1e-12 * scale)]
    # drop linearly dependent rows from the initial working set
    working = _independent(g, working)
    for _ in range(max_iter):
        grad = hess @ x + grad0
        if working:
            gw = g[working]
            m = len(working)
            kkt = np.zeros((n + m, n + m))
            kkt[:n, :n] = hess
            kkt[:n, n:] = gw.T
            kkt[n:, :n] = gw
            rhs = np.concatenate([-grad, np.zeros(m)])
            try:
                sol = np.linalg.solve(kkt, rhs)
            except np.linalg.LinAlgError:
                sol = np.linalg.lstsq(kkt, rhs, rcond=None)[0]
            step, lam = sol[:n], sol[n:]
        else:
            step, lam = np.linalg.solve(hess, -grad), np.zeros(0)
        if np.max(np.abs(step), initial=0.0) <= tol * max(1.0, np.max(np.abs(x), initial=0.0)):
            if lam.size == 0 or np.min(lam) >= -tol * max(1.0, np.max(np.abs(lam))):
                return x, True
            working.pop(int(np.argmin(lam)))
            continue
        gp = g @ step
        alpha, block = 1.0, -1
        candidates = np.flatnonzero(gp > 1e-14)
        if candidates.size:
            active = np.zeros(g.shape[0], bool)
            active[working] = True
            candidates = candidates[~active[candidates]]
            if candidates.size:
                ratios = (h[candidates] - g[candidates] @ x) / gp[candidates]
                j = int(np.argmin(ratios))
                if ratios[j] < 1.0:
                    alpha, block = max(float(ratios[j]), 0.0), int(candidates[j])
        x = x + alpha * step
        if block >= 0:
            working.append(block)
    return x, False


def _independent(g: np.ndarray, rows: list[int]) -> list[int]:
    keep: list[int] = []
    for i in rows:
        trial = keep + [i]
        if np.linalg.matrix_rank(g[trial]) == len(trial):
            keep = trial
    return keep


class ConstrainedPreviewLQ:
    """The preview LQ problem over a receding horizon with actuator limits as constraints.

    For the augmented model ``z_{k+1} = A z_k + B c_k`` (ROM, actuator, gust register and
    lift integral), stage cost ``z^T Q z + c^T R c`` and terminal cost ``z_N^T X z_N`` (``X``
    the solution of the discrete algebraic Riccati equation of ``(A, B, Q, R)``), the plan
    ``d_0 .. d_{N-1}`` (position increments, see the module docstring) minimises

    ``J = sum_{k<N} (z_k^T Q z_k + c_k^T R c_k) + z_N^T X z_N``

    subject to the rate and position limits; the condensed form (prediction matrices built
    once) is a dense QP of ``N n_act`` variables and ``4 N n_act`` inequalities.

    Parameters
    ----------
    az, bz : numpy.ndarray
        Augmented model, ``(n_z, n_z)`` and ``(n_z, n_act)``.
    q, r, x_terminal : numpy.ndarray
        Stage weights ``(n_z, n_z)``, ``(n_act, n_act)`` and terminal weight ``(n_z, n_z)``.
    position_index : int
        Index of the first actuator position in ``z`` (``n_act`` consecutive entries).
    lag : numpy.ndarray
        Actuator lag factors ``a = exp(-T/tau)`` of the design model (0 without lag),
        ``(n_act,)``.
    dt : float
        Control period ``T`` [s].
    rate_limits : numpy.ndarray
        Rate limits [rad/s], ``(n_act,)``.
    limits : numpy.ndarray
        Position limits [rad], ``(n_act,)``.
    horizon : int
        ``N``: planned steps [-], >= 1.

    Attributes
    ----------
    stats : dict
        Counters: ``solves`` (calls), ``constrained`` (calls whose unconstrained plan broke a
        limit, solved as a QP) and ``not_converged`` (QPs stopped at the iteration cap).
    """

    def __init__(
        self, az, bz, q, r, x_terminal, position_index, lag, dt, rate_limits, limits, horizon
    ):
        if int(horizon) < 1:
            raise ValueError(f"horizon must be >= 1 [steps], got {horizon!r}")
        n, m = bz.shape
        big_n = int(horizon)
        self.horizon, self.n_act = big_n, m
        lag = np.asarray(lag, float)
        if np.any(lag >= 1.0):
            raise ValueError(f"lag must be < 1 (finite actuator bandwidth), got {lag.tolist()}")
        sel = np.zeros((m, n))
        sel[:, position_index : position_index + m] = np.eye(m)
        lam = np.diag(1.0 / (1.0 - lag))
        a_d = az + bz @ sel  # z_{k+1} = a_d z_k + b_d d_k  with  c_k = S z_k + lam d_k
        b_d = bz @ lam
        # prediction z_k = phi_k z_0 + gamma_k D, k = 0..N
        phi = np.zeros(((big_n + 1) * n, n))
        gamma = np.zeros(((big_n + 1) * n, big_n * m))
        phi[:n] = np.eye(n)
        for k in range(1, big_n + 1):
            rows, prev = slice(k * n, (k + 1) * n), slice((k - 1) * n, k * n)
            phi[rows] = a_d @ phi[prev]
            gamma[rows] = a_d @ gamma[prev]
            gamma[rows, (k - 1) * m : k * m] += b_d
        hess = np.zeros((big_n * m, big_n * m))
        lin = np.zeros((big_n * m, n))
        for k in range(big_n + 1):
            rows = slice(k * n, (k + 1) * n)
            w = x_terminal if k == big_n else q
            hess += gamma[rows].T @ w @ gamma[rows]
            lin += gamma[rows].T @ w @ phi[rows]
            if k < big_n:
                # c_k = S phi_k z0 + (S gamma_k + lam e_k) D
                gc = sel @ gamma[rows]
                gc[:, k * m : (k + 1) * m] += lam
                hess += gc.T @ r @ gc
                lin += gc.T @ r @ (sel @ phi[rows])
        self.hess = 0.5 * (hess + hess.T) * 2.0
        self.lin = 2.0 * lin
        self._hinv_lin = np.linalg.solve(self.hess, self.lin)
        self.sel = sel
        # constraints: |d| <= rho, |p_0 + cumsum d| <= p_max (per actuator)
        eye = np.eye(big_n * m)
        cum = np.kron(np.tril(np.ones((big_n, big_n))), np.eye(m))
        self.g = np.vstack([eye, -eye, cum, -cum])
        self.dt = float(dt)
        self.rate_limits = np.asarray(rate_limits, float)
        self.taus = np.where(lag > 0.0, -self.dt / np.log(np.where(lag > 0.0, lag, 0.5)), 0.0)
        self.rho = np.tile(self.rate_limits * self.dt, big_n)
        self.pmax = np.tile(np.asarray(limits, float), big_n)
        self.stats = {"solves": 0, "constrained": 0, "not_converged": 0}

    def first_move(self, z0: np.ndarray, p0: np.ndarray, previous=None):
        """Solve the QP for one state; the first command ``c_0`` and the plan.

        Parameters
        ----------
        z0 : numpy.ndarray
            Augmented state, ``(n_z,)``.
        p0 : numpy.ndarray
            Measured actuator positions [rad], ``(n_act,)`` (clipped into the limits).
        previous : numpy.ndarray or None, optional
            The plan of the previous step, ``(N n_act,)``: shifted by one step, it starts
            the active-set iteration where it is feasible.

        Returns
        -------
        command : numpy.ndarray
            The command realising ``d_0`` (:func:`command_for_increment`) [rad], ``(n_act,)``.
        plan : numpy.ndarray
            The planned increments ``d_0 .. d_{N-1}`` [rad], ``(N n_act,)``.
        """
        m = self.n_act
        p0 = np.clip(p0, -self.pmax[:m], self.pmax[:m])
        h = np.concatenate(
            [
                self.rho,
                self.rho,
                self.pmax - np.tile(p0, self.horizon),
                self.pmax + np.tile(p0, self.horizon),
            ]
        )
        self.stats["solves"] += 1
        plan = -self._hinv_lin @ z0
        if np.any(self.g @ plan > h):
            self.stats["constrained"] += 1
            start = np.zeros_like(plan)
            if previous is not None:
                shifted = np.concatenate([previous[m:], np.zeros(m)])
                if np.all(self.g @ shifted <= h):
                    start = shifted
            plan, ok = solve_qp(self.hess, self.lin @ z0, self.g, h, start)
            if not ok:
                self.stats["not_converged"] += 1
        offsets = [
            command_for_increment(plan[j], self.dt, self.rate_limits[j], self.taus[j])
            for j in range(m)
        ]
        return p0 + np.asarray(offsets), plan
