r"""The oracle bound: the least benchmark cost J over a whole episode with the gust known.

For one benchmark case (an env configuration and a gust) on the reduced-order model the env
steps (``fidelity="rom"``), :func:`solve_oracle` minimises the env's cost

.. math:: J = -\sum_{k=1}^{K} \sum_i r_{i,k}
          = \sum_k \Big[ w_{cl} \Big(\frac{c_{l,k}}{s_{cl}}\Big)^2
          + w_{cm} \Big(\frac{c_{m,k}}{s_{cm}}\Big)^2
          + w_p \sum_j \Big(\frac{p_{j,k}}{p_{j,max}}\Big)^2
          + w_r \sum_j \Big(\frac{p_{j,k} - p_{j,k-1}}{T r_j}\Big)^2
          + w_b (\ldots)^2 + w_t (\ldots)^2 \Big]

(:func:`gustenv.envs.reward.reward_terms`; bending and torsion only with an elastic section)
over every sequence of actuator positions the real actuator could follow, knowing the whole gust
in advance. It is one convex QP per case:

* **decision variables**: per control period ``k`` and surface ``j`` the ``q`` positions at the
  solver-step boundaries ``s_{k,1..q}`` (what the ROM's input holds, :mod:`gustenv.envs.rom_core`;
  ``p_k = s_{k,q}``), the ROM state ``x_k`` before the period's input, and the weighted cost
  outputs ``z_k`` (``J = sum z^2`` plus the actuator terms);
* **equalities**: the ROM, ``x_{k+1} = A x_k + B u_k``, ``y_k = C x_k + D u_k``, with the gust's
  cell averages tabulated by the env's own code (:meth:`RomCore.reset_env`) and the start state
  the env uses;
* **inequalities**: the actuator's position and rate limits and its lag, as the linear
  inequalities of :class:`~gustenv.control.relaxation.ActuatorRelaxation`. The rate-saturated lag
  makes the set of reachable trajectories nonconvex; those inequalities describe a convex
  superset of it (exact for the period increments up to a tangent slack of 2e-7 rad, a
  sliver of order 1e-5 rad for the interior boundaries). Because every trajectory the actuator can
  produce - under any command sequence, causal or not - satisfies them, **the QP's minimum is a
  lower bound on J for every controller flown on the ROM**.

**Termination.** With ``cl_limit`` (or an elastic section's ``max_plunge`` / ``max_pitch_deg``)
set, an episode that reaches the limit ends and pays ``termination_penalty``: a nonconvex term.
It is bounded as follows: a trajectory that never terminates keeps every load inside the limits
(linear inequalities added to the QP, J >= the QP's minimum), one that terminates pays at least
the penalty, so ``J >= min(J_QP, termination_penalty)``; :class:`OracleResult` says when the
penalty is the bound. The benchmark suites set no limit (no termination), where the bound is the
QP's minimum itself.

**Solver.** Clarabel (an interior-point method for conic programs, with a sparse LDL^T
factorisation of the KKT system): the episode QP has ``K (n_x + q n_act + ...)`` variables (up to
``1e5``) and sparse, banded constraints, far from the small dense QPs of the receding-horizon
controller (DAQP, :mod:`gustenv.control.qp`). Its primal objective is ``J_oracle``; its dual
objective (a certified bound where the dual residual is small) and their difference are reported.

References
----------
P. J. Goulart and Y. Chen, "Clarabel: An interior-point solver for conic programs with quadratic
objectives", arXiv:2405.12762 (2024). S. Boyd and L. Vandenberghe, *Convex Optimization* (2004),
Sec. 4.4 (QP) and 5.2 (weak duality: the dual objective bounds the primal). The actuator's
relaxation: :mod:`gustenv.control.relaxation`.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, replace

import numpy as np
import scipy.sparse as sp

from .relaxation import ActuatorRelaxation, period_response

__all__ = [
    "OracleResult",
    "EpisodeQP",
    "solve_oracle",
    "actuator_boundaries",
    "commands_for_positions",
]


@dataclass(frozen=True)
class OracleResult:
    """The solution of the episode QP of one case.

    Attributes
    ----------
    cost : float
        ``J_oracle``: the lower bound on J, ``min(QP minimum, termination_penalty)`` (the QP's
        primal objective where no termination is possible) [-].
    qp_cost : float
        The QP's primal objective (NaN if the QP is infeasible) [-].
    dual_bound : float
        The QP's dual objective [-]; ``qp_cost - dual_bound`` is the solver's duality gap.
    tolerance : float
        Accuracy of ``cost`` as a bound: the duality gap plus a relative round-off allowance
        ``1e-9 max(1, J)`` [-]. A controller below ``cost - tolerance`` would contradict it.
    boundaries : numpy.ndarray
        The plan: positions at the solver-step boundaries, ``(K, n_act, q)`` [rad].
    positions : numpy.ndarray
        Positions at the ends of the control periods, ``(K, n_act)`` [rad].
    actions : numpy.ndarray
        Normalised commands in [-1, 1] that the real actuator follows closest to the plan
        (:func:`commands_for_positions`), ``(K, n_act)`` [-].
    rate_limited_periods : int
        Periods where the plan's increment is within 1e-6 of the per-period rate limit [-].
    status : str
        The solver's status ("Solved", ...).
    iterations : int
        Interior-point iterations [-].
    solve_seconds : float
        Wall time of the solve (setup included) [s].
    penalty_bound : bool
        ``cost`` is the termination penalty (terminating is cheaper than any non-terminating
        trajectory, or the QP is infeasible).
    """

    cost: float
    qp_cost: float
    dual_bound: float
    tolerance: float
    boundaries: np.ndarray
    positions: np.ndarray
    actions: np.ndarray
    rate_limited_periods: int
    status: str
    iterations: int
    solve_seconds: float
    penalty_bound: bool = False


def _actuator_params(config):
    deg = math.radians
    pitch = [s == "pitch" for s in config.surfaces]
    limits = np.array([deg(config.pitch_limit_deg if p else config.flap_limit_deg) for p in pitch])
    rates = np.array(
        [deg(config.pitch_rate_limit_deg if p else config.flap_rate_limit_deg) for p in pitch]
    )
    taus = np.array([config.pitch_time_constant if p else config.flap_time_constant for p in pitch])
    return limits, rates, taus


def actuator_boundaries(config, actions) -> np.ndarray:
    """Positions of the real actuator at every solver-step boundary for a command sequence.

    The same stepping as the env (:meth:`gustenv.envs.rom_core.RomCore.step`: the action
    clipped to [-1, 1] times the position limit, held over the ``q`` solver steps of the period,
    :func:`gustenv.kinematics.actuator.actuator_step_batch`), from rest.

    Parameters
    ----------
    config : GustEnvConfig
        The env configuration (actuator and time steps).
    actions : array_like
        Normalised actions, ``(K, n_act)`` [-].

    Returns
    -------
    numpy.ndarray
        ``(K, n_act, q)`` [rad].
    """
    from gustenv.kinematics.actuator import actuator_step_batch

    limits, rates, taus = _actuator_params(config)
    a = np.asarray(actions, dtype=np.float64)
    if a.ndim != 2 or a.shape[1] != limits.size:
        raise ValueError(f"actions must have shape (K, {limits.size}), got {a.shape}")
    q = config.control_period
    out = np.empty((a.shape[0], limits.size, q))
    p = np.zeros((1, limits.size))
    for k in range(a.shape[0]):
        command = np.clip(a[k], -1.0, 1.0)[None, :] * limits
        for i in range(q):
            p, _, _ = actuator_step_batch(p, command, config.solver_dt_seconds, limits, rates, taus)
            out[k, :, i] = p[0]
    return out


def _error_for_increment(relax: ActuatorRelaxation, increment: float) -> float:
    """``e >= 0`` with ``G(e) = increment`` for ``0 <= increment < D`` (bisection; ``G``
    increasing), ``e_sat`` from ``D`` on."""
    r, tau, big_t = relax.rate_limit, relax.tau, relax.period
    if increment <= 0.0:
        return 0.0
    if increment >= relax.D * (1.0 - 1e-12):
        return relax.saturating_error
    if tau > 0.0:
        lin = -math.expm1(-big_t / tau)
        if increment <= lin * r * tau:
            return increment / lin
        lo, hi = r * tau, relax.saturating_error
    else:
        return increment
    for _ in range(100):
        mid = 0.5 * (lo + hi)
        if float(period_response(mid, big_t, tau, r)) < increment:
            lo = mid
        else:
            hi = mid
        if hi - lo <= 1e-16 * hi:
            break
    return 0.5 * (lo + hi)


def commands_for_positions(config, positions) -> np.ndarray:
    """Commands with which the real actuator ends each control period closest to a plan.

    Period by period from the actuator's actual position ``p`` (simulated as the env steps
    it): the increment to the planned end position, clipped to what one period can reach
    (``[-G(p_max + p), G(p_max - p)]``, :class:`~gustenv.control.relaxation.ActuatorRelaxation`),
    is inverted for the command ``p + G^{-1}(d)`` (a whole-period rate limit: ``p + e_sat``).
    The result is an open-loop command sequence (it depends on the plan only).

    Parameters
    ----------
    config : GustEnvConfig
        The env configuration.
    positions : array_like
        Planned positions at the ends of the periods, ``(K, n_act)`` [rad].

    Returns
    -------
    numpy.ndarray
        Normalised actions in [-1, 1], ``(K, n_act)`` [-].
    """
    from gustenv.kinematics.actuator import actuator_step_batch

    limits, rates, taus = _actuator_params(config)
    plan = np.asarray(positions, dtype=np.float64)
    q, dt = config.control_period, config.solver_dt_seconds
    relax = [
        ActuatorRelaxation(dt, q, float(t), float(r), float(m))
        for t, r, m in zip(taus, rates, limits, strict=True)
    ]
    actions = np.zeros(plan.shape)
    p = np.zeros((1, limits.size))
    for k in range(plan.shape[0]):
        command = np.empty(limits.size)
        for j, rel in enumerate(relax):
            pj = float(p[0, j])
            up = float(rel.increment(limits[j] - pj))
            down = float(rel.increment(limits[j] + pj))
            d = min(max(plan[k, j] - pj, -down), up)
            e = _error_for_increment(rel, abs(d))
            command[j] = min(max(pj + math.copysign(e, d), -limits[j]), limits[j])
        actions[k] = command / limits
        for _ in range(q):
            p, _, _ = actuator_step_batch(p, command[None, :], dt, limits, rates, taus)
    return actions


def _real_modal_basis(a: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """``V`` and the block-diagonal ``V^-1 A V`` (real modal form; columns of ``V`` unit norm).

    Raises
    ------
    ValueError
        If ``A`` is defective (its eigenvector matrix is numerically singular).
    """
    import scipy.linalg as sla

    w, v = np.linalg.eig(a)
    v = v / np.linalg.norm(v, axis=0)
    wr, vr = sla.cdf2rdf(w, v)
    cond = np.linalg.cond(vr)
    if not np.isfinite(cond) or cond > 1e10:
        raise ValueError(f"the ROM's A has no well-conditioned eigenbasis (cond {cond:.3g})")
    return vr, wr


class EpisodeQP:
    """The episode QP of one case (module docstring): its matrices and its cost function.

    Parameters
    ----------
    config : GustEnvConfig
        The env configuration (``fidelity`` is ignored: the model is the ROM the env steps at
        ``fidelity="rom"``).
    gust : GustField
        The gust, timed as the env's reset places it.
    steps : int, optional
        Control steps ``K`` (default ``config.max_episode_steps``), >= 1.
    model : optional
        The plant model, :func:`gustenv.envs.rom_core.plant_model` of ``config`` by default.
    tangents : int, optional
        Tangent points of the actuator relaxation, >= 2.

    Attributes
    ----------
    n : int
        Number of decision variables.
    """

    def __init__(self, config, gust, steps: int | None = None, model=None, tangents: int = 8):
        from gustenv.envs.reward import CL_SCALE, CM_SCALE
        from gustenv.envs.rom_core import SURFACE_CHANNELS, RomCore, plant_model

        steps = config.max_episode_steps if steps is None else steps
        if int(steps) != steps or steps < 1:
            raise ValueError(f"steps must be an integer >= 1 [control steps], got {steps!r}")
        k_steps = int(steps)
        cfg = replace(config, fidelity="rom", episode_steps=k_steps, episode_duration=None)
        if model is None:
            model = plant_model(cfg)
        core = RomCore(cfg, 1, model)
        core.reset_env(0, gust, "oracle")
        self.config, self.model, self.steps = cfg, model, k_steps
        a, b, c, d = (np.asarray(m, dtype=np.float64) for m in model.matrices)
        # the QP is posed in the ROM's real modal coordinates x = V xi (A block diagonal with
        # 1x1 and 2x2 blocks): the same model, but each state row of the dynamics couples one
        # mode with itself, which keeps the sparse factorisation of the KKT system small (ten
        # times fewer nonzeros than with the dense A, and linear in K)
        self.V, a_modal = _real_modal_basis(a)
        self.V_inv = np.linalg.inv(self.V)
        self.A_rom, self.B_rom, self.C_rom = a, b, c
        self.A, self.B, self.C, self.D = a_modal, self.V_inv @ b, c @ self.V, d
        q = cfg.control_period
        self.q = q
        self.limits, self.rate_limits, self.taus = _actuator_params(cfg)
        na = self.limits.size
        self.n_act = na
        self.relaxations = [
            ActuatorRelaxation(cfg.solver_dt_seconds, q, float(t), float(r), float(m), tangents)
            for t, r, m in zip(self.taus, self.rate_limits, self.limits, strict=True)
        ]
        # input columns of the surfaces' boundary positions and of the gust cells
        self.surface_cols = [
            np.arange(
                model.input_slice(SURFACE_CHANNELS[s]).start,
                model.input_slice(SURFACE_CHANNELS[s]).stop,
            )
            for s in cfg.surfaces
        ]
        g = model.input_slice("gust")
        first = np.arange(k_steps) * q + 1
        cells = core.table[0][first[:, None] + np.arange(q)[None, :]]  # (K, q)
        u_gust = np.zeros((k_steps, b.shape[1]))
        u_gust[:, g] = cells
        self.u_gust = u_gust
        self.x0 = self.V_inv @ core.x[0]
        # cost rows on the outputs y: stage cost sum_j w_j (rows_j . y)^2
        outputs = tuple(model.outputs)
        rows, weights, names = [], [], []

        def add(name, row, weight):
            if weight > 0.0:
                rows.append(row)
                weights.append(weight)
                names.append(name)

        e = np.eye(c.shape[0])
        add("cl", e[0], cfg.reward_cl / CL_SCALE**2)
        add("cm", e[1], cfg.reward_cm / CM_SCALE**2)
        limit_rows = []
        if cfg.structure is not None:
            view = core.structure
            ixi, ial = outputs.index("xi"), outputs.index("alpha")
            add(
                "bending",
                e[ixi] * view.bending_coefficient * view.semichord,
                cfg.reward_bending / CL_SCALE**2,
            )
            add("torsion", e[ial] * view.torsion_coefficient, cfg.reward_torsion / CM_SCALE**2)
            kinetic = view.kinetic_rows(outputs)  # the reward's kinetic term
            add("kinetic_plunge", kinetic[0], cfg.reward_kinetic / CL_SCALE**2)
            add("kinetic_pitch", kinetic[1], cfg.reward_kinetic / CM_SCALE**2)
            if view.max_plunge is not None:
                limit_rows.append((e[ixi] * view.semichord, view.max_plunge))
            if view.max_pitch is not None:
                limit_rows.append((e[ial], view.max_pitch))
        if cfg.cl_limit is not None:
            limit_rows.append((e[0], float(cfg.cl_limit)))
        self.cost_names = tuple(names)
        self.cost_rows = np.array(rows).reshape(-1, c.shape[0])
        self.cost_weights = np.array(weights)
        self.limit_rows = limit_rows
        self.effort_weights = cfg.reward_effort / self.limits**2
        self.rate_weights = cfg.reward_rate / (cfg.control_dt * self.rate_limits) ** 2
        self._build()

    # ------------------------------------------------------------------ layout
    def _build(self) -> None:
        k_steps, q, na = self.steps, self.q, self.n_act
        nx = self.A.shape[0]
        nz = self.cost_rows.shape[0]
        ns = na * q
        per = nx + ns + nz
        self._per, self._nx, self._ns, self._nz = per, nx, ns, nz
        self.n = k_steps * per
        k = np.arange(k_steps)
        ix = k[:, None] * per + np.arange(nx)[None, :]  # (K, nx)
        is_ = k[:, None] * per + nx + np.arange(ns)[None, :]  # (K, ns), actuator-major
        iz = k[:, None] * per + nx + ns + np.arange(nz)[None, :]
        self._ix, self._is, self._iz = ix, is_, iz
        # B and D restricted to the surfaces' columns, in the order of s (actuator-major)
        cols = np.concatenate(self.surface_cols)
        bs, ds = self.B[:, cols], self.D[:, cols]
        bg = self.u_gust @ self.B.T  # (K, nx): the gust's input per period
        dg = self.u_gust @ self.D.T  # (K, ny)

        # ---- objective: 1/2 v^T P v with P = 2 diag on z, and the actuator terms on p = s_q
        pr, pc, pv = [], [], []
        pr.append(iz.ravel())
        pc.append(iz.ravel())
        pv.append(np.full(iz.size, 2.0))
        for j in range(na):
            ip = is_[:, j * q + q - 1]  # p_{j,k}
            we, wr = float(self.effort_weights[j]), float(self.rate_weights[j])
            # effort w_e p_k^2 and rate w_r (p_k - p_{k-1})^2 with p_0 = 0
            diag = np.full(k_steps, 2.0 * (we + wr))
            diag[:-1] += 2.0 * wr
            pr.append(ip)
            pc.append(ip)
            pv.append(diag)
            pr.append(ip[:-1])
            pc.append(ip[1:])
            pv.append(np.full(k_steps - 1, -2.0 * wr))
        rows_p = np.concatenate(pr)
        cols_p = np.concatenate(pc)
        vals_p = np.concatenate(pv)
        upper = rows_p <= cols_p
        self.P = sp.csc_matrix(
            (vals_p[upper], (rows_p[upper], cols_p[upper])), shape=(self.n, self.n)
        )

        # ---- equalities E v = f
        er, ec, ev, f = [], [], [], []
        n_eq = 0

        def block(rows0, cols_idx, mat):
            # rows rows0 + arange(mat.shape[0]) x columns cols_idx
            rr, cc = np.nonzero(mat)
            er.append(rows0 + rr)
            ec.append(cols_idx[cc])
            ev.append(mat[rr, cc])

        # x_1 = x0
        eye = np.eye(nx)
        for kk in range(k_steps):
            base = n_eq
            block(base, ix[kk], eye)
            if kk == 0:
                f.append(self.x0)
            else:
                block(base, ix[kk - 1], -self.A)
                block(base, is_[kk - 1], -bs)
                f.append(bg[kk - 1])
            n_eq += nx
        # z_k = sqrt(w) (R (C x_k + D_s s_k + d_g,k))
        if nz:
            sw = np.sqrt(self.cost_weights)[:, None]
            rc = sw * (self.cost_rows @ self.C)
            rd = sw * (self.cost_rows @ ds)
            rz = -np.eye(nz)
            zg = (sw * self.cost_rows) @ dg.T  # (nz, K)
            for kk in range(k_steps):
                base = n_eq
                block(base, ix[kk], rc)
                block(base, is_[kk], rd)
                block(base, iz[kk], rz)
                f.append(-zg[:, kk])
                n_eq += nz
        self.E = sp.csc_matrix(
            (np.concatenate(ev), (np.concatenate(er), np.concatenate(ec))), shape=(n_eq, self.n)
        )
        self.f = np.concatenate(f)

        # ---- inequalities G v <= h
        gr, gc, gv, h = [], [], [], []
        n_in = 0

        def rows_of(coef_cols, coef_vals, rhs):
            # one row per period: sum coef_vals[i] * v[coef_cols[:, i]] <= rhs (K,)
            nonlocal n_in
            kk = coef_cols.shape[0]
            r_idx = n_in + np.arange(kk)
            for i in range(coef_cols.shape[1]):
                keep = coef_cols[:, i] >= 0
                gr.append(r_idx[keep])
                gc.append(coef_cols[keep, i])
                gv.append(np.broadcast_to(coef_vals[i], (kk,))[keep])
            h.append(np.broadcast_to(rhs, (kk,)).astype(float))
            n_in += kk

        for j, rel in enumerate(self.relaxations):
            pmax = float(self.limits[j])
            step = rel.rate_limit * rel.dt
            sj = is_[:, j * q : (j + 1) * q]  # (K, q)
            prev = np.concatenate([[-1], sj[:-1, q - 1]])  # p_{k-1}; -1: p_0 = 0 (constant)
            for i in range(q):
                rows_of(sj[:, i : i + 1], [1.0], pmax)
                rows_of(sj[:, i : i + 1], [-1.0], pmax)
                before = prev if i == 0 else sj[:, i - 1]
                both = np.stack([sj[:, i], before], axis=1)
                rows_of(both, [1.0, -1.0], step)
                rows_of(both, [-1.0, 1.0], step)
            end = np.stack([sj[:, q - 1], prev], axis=1)
            for alpha, beta in rel.increment_lines:
                # d <= alpha + beta (pmax - p)  <=>  s_q - p + beta p <= alpha + beta pmax
                rows_of(end, [1.0, beta - 1.0], alpha + beta * pmax)
                rows_of(end, [-1.0, 1.0 - beta], alpha + beta * pmax)
            for i, lines in enumerate(rel.interior_lines):
                tri = np.stack([sj[:, i], sj[:, q - 1], prev], axis=1)
                for slope, icpt in lines:
                    # (y_i - slope d), y_i = s_i - p, d = s_q - p
                    rows_of(tri, [1.0, -slope, slope - 1.0], icpt)
                    rows_of(tri, [-1.0, slope, 1.0 - slope], icpt)
        if self.limit_rows:
            for row, bound in self.limit_rows:
                rc = row @ self.C
                rd = row @ ds
                rg = dg @ row
                for sign in (1.0, -1.0):
                    for kk in range(k_steps):
                        nzc = np.flatnonzero(rc)
                        nzd = np.flatnonzero(rd)
                        gr.append(np.full(nzc.size + nzd.size, n_in))
                        gc.append(np.concatenate([ix[kk, nzc], is_[kk, nzd]]))
                        gv.append(sign * np.concatenate([rc[nzc], rd[nzd]]))
                        h.append(np.array([bound - sign * rg[kk]]))
                        n_in += 1
        self.G = sp.csc_matrix(
            (np.concatenate(gv), (np.concatenate(gr), np.concatenate(gc))), shape=(n_in, self.n)
        )
        self.h = np.concatenate(h)

    # ------------------------------------------------------------------ evaluation
    def variables(self, boundaries) -> np.ndarray:
        """The full variable vector of a trajectory: states and cost outputs from the equalities.

        Parameters
        ----------
        boundaries : array_like
            Positions at the solver-step boundaries, ``(K, n_act, q)`` [rad].

        Returns
        -------
        numpy.ndarray
            ``v``, ``(n,)``, with ``E v = f`` (to round-off).
        """
        s = np.asarray(boundaries, dtype=np.float64)
        if s.shape != (self.steps, self.n_act, self.q):
            raise ValueError(
                f"boundaries must have shape {(self.steps, self.n_act, self.q)}, got {s.shape}"
            )
        s = s.reshape(self.steps, -1)
        cols = np.concatenate(self.surface_cols)
        v = np.zeros(self.n)
        x = self.x0.copy()
        sw = np.sqrt(self.cost_weights)[:, None]
        for kk in range(self.steps):
            u = self.u_gust[kk].copy()
            u[cols] = s[kk]
            y = self.C @ x + self.D @ u
            v[self._ix[kk]] = x
            v[self._is[kk]] = s[kk]
            v[self._iz[kk]] = (sw * self.cost_rows) @ y
            x = self.A @ x + self.B @ u
        return v

    def cost_of(self, boundaries) -> float:
        """The QP's objective ``v^T P v / 2`` at a trajectory (:meth:`variables`) [-].

        On a trajectory of the env this is the env's J (to round-off): the test that the QP's
        model and cost are the env's.
        """
        v = self.variables(boundaries)
        full = self.P + self.P.T - sp.diags(self.P.diagonal())
        return float(0.5 * v @ (full @ v))

    def violation(self, boundaries) -> float:
        """Largest violation of the inequalities by a trajectory (<= 0: inside) [rad or -]."""
        v = self.variables(boundaries)
        return float(np.max(self.G @ v - self.h)) if self.h.size else -math.inf

    # ------------------------------------------------------------------ solve
    def solve(self, verbose: bool = False) -> OracleResult:
        """Solve the QP with Clarabel.

        Parameters
        ----------
        verbose : bool, optional
            Print the solver's iterations.

        Returns
        -------
        OracleResult
            The bound and the plan.
        """
        import clarabel

        t0 = time.perf_counter()
        a = sp.vstack([self.E, self.G]).tocsc()
        b = np.concatenate([self.f, self.h])
        cones = [clarabel.ZeroConeT(self.E.shape[0]), clarabel.NonnegativeConeT(self.G.shape[0])]
        settings = clarabel.DefaultSettings()
        settings.verbose = bool(verbose)
        settings.tol_gap_abs = 1e-10
        settings.tol_gap_rel = 1e-10
        settings.tol_feas = 1e-10
        settings.max_iter = 200
        # one thread: the result is then the same bit for bit on every run and machine load
        # (the parallel factorisation's summation order is not fixed)
        settings.max_threads = 1
        solver = clarabel.DefaultSolver(self.P, np.zeros(self.n), a, b, cones, settings)
        sol = solver.solve()
        seconds = time.perf_counter() - t0
        status = str(sol.status)
        penalty = float(self.config.termination_penalty)
        can_end = bool(self.limit_rows)
        v = np.asarray(sol.x, dtype=np.float64)
        solved = status in ("Solved", "AlmostSolved")
        if not solved and not (can_end and "Infeasible" in status):
            raise RuntimeError(f"the oracle QP was not solved: Clarabel status {status}")
        qp_cost = float(sol.obj_val) if solved else math.nan
        dual = float(sol.obj_val_dual) if solved else math.nan
        boundaries = v[self._is].reshape(self.steps, self.n_act, self.q)
        positions = boundaries[:, :, -1]
        cost, penalty_bound = qp_cost, False
        if can_end and (not solved or penalty < qp_cost):
            cost, penalty_bound = penalty, True
        gap = abs(qp_cost - dual) if solved else 0.0
        increments = np.diff(np.concatenate([np.zeros((1, self.n_act)), positions]), axis=0)
        d_max = np.array([rel.D for rel in self.relaxations])
        limited = int(np.sum(np.any(np.abs(increments) >= d_max * (1 - 1e-6), axis=1)))
        return OracleResult(
            cost=cost,
            qp_cost=qp_cost,
            dual_bound=dual,
            tolerance=gap + 1e-9 * max(1.0, abs(cost)),
            boundaries=boundaries,
            positions=positions,
            actions=commands_for_positions(self.config, positions),
            rate_limited_periods=limited,
            status=status,
            iterations=int(sol.iterations),
            solve_seconds=seconds,
            penalty_bound=penalty_bound,
        )


def solve_oracle(config, gust, steps: int | None = None, model=None) -> OracleResult:
    """``J_oracle`` of one case: the episode QP (:class:`EpisodeQP`) solved.

    Parameters
    ----------
    config : GustEnvConfig
        The env configuration (its weights, actuator, flight condition, episode length).
    gust : GustField
        The gust, timed as the env's reset places it.
    steps : int, optional
        Control steps (default ``config.max_episode_steps``).
    model : optional
        The plant model (default from the cache).

    Returns
    -------
    OracleResult
        The bound, its tolerance, and the plan with the commands that fly it.
    """
    return EpisodeQP(config, gust, steps, model).solve()
