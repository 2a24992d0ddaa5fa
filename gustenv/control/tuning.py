"""Design and tuning of the controllers for an env configuration, against its reduced-order model.

The linear algebra of the designs (augmented model, Riccati equations, Kalman filter, condensed
QP) is in :mod:`gustenv.control.design`, written against the :class:`~gustenv.control.plant.Plant`
only; this module picks the weights, runs the closed-loop tuning on the ROM and builds the
runtime controllers of :mod:`gustenv.control.controllers`.

* :func:`closed_loop` - batched closed-loop runs on the ROM core with the nonlinear
  actuator (position and rate limits) and the config's observation noise, one row per gust;
* :func:`tune_pid` - PID gains minimising the mean peak lift over a set of CS-25 1-cos
  tuning gusts (Nelder-Mead on log-gains), with a penalty on actuator-limit hits;
* :func:`design_feedforward` - least-squares FIR inverse from a broadband gust record;
* :func:`design_lqg` - preview LQR (+ Kalman filter), applied as the receding-horizon
  solution of the same problem with the actuator limits as constraints ("lqg") or as the
  linear law ("lqg-linear");
* :func:`design_mpc` - the same receding-horizon controller on the benchmark's own cost J
  ("mpc").

Each design optimises its own weights (:data:`OBJECTIVES`):

=============  ===============================================================================
name           objective of the design
=============  ===============================================================================
zero           none (uncontrolled)
pid            peak and RMS of the primary load on 3 tuning gusts, limit-hit penalty
feedforward    least squares of the lift + 1e-3 command^2
lqg            (c_l/0.03)^2 + 0.1 (c_m/0.25)^2 + 1e-3 (p/p_max)^2 + 1e-2 (rate/rate_max)^2
               + 0.1 (integral of c_l)^2
lqg-linear     as lqg, without the constraints
mpc            J itself: the env's reward weights, no integral action
=============  ===============================================================================
"""

from __future__ import annotations

import functools
import math

import numpy as np
import scipy.optimize as so

from .constrained import ConstrainedPreviewLQ
from .controllers import LQGController, PIDController, PreviewFeedforward, ZeroController
from .design import (
    augmented_kinetic,
    augmented_loads,
    augmented_system,
    design_estimator,
    lqr_closed_loop,
    lqr_gain,
    preview_samples,
    with_integral,
)
from .plant import Plant

# former private names of design functions (now public in gustenv.control.design)
_lqr_closed_loop = lqr_closed_loop
_with_integral = with_integral

__all__ = [
    "closed_loop",
    "tuning_gusts",
    "tune_pid",
    "design_feedforward",
    "design_lqg",
    "design_mpc",
    "mpc_weights",
    "OBJECTIVES",
    "unconstrained_lqg_cost",
    "make_controller",
    "CONTROLLERS",
]

#: CS-25 gradients of the tuning gusts [m] (distinct from the benchmark's 9..107 set)
TUNING_GRADIENTS = (12.0, 40.0, 90.0)


def tuning_gusts(config, gradients=TUNING_GRADIENTS):
    """CS-25 1-cos gusts at the config's altitude, front ``gust_onset`` ahead of the LE."""
    from gustenv.gusts import OneMinusCosineGust

    return [
        OneMinusCosineGust.cs25(h, altitude=config.altitude, onset=config.gust_onset)
        for h in gradients
    ]


def _steps_for(config, gusts, decay_chords=25.0) -> int:
    u = config.flight.airspeed
    extent = max((g.extent or 0.0) for g in gusts)
    seconds = extent / u + decay_chords * config.flight.seconds_per_chord
    return int(math.ceil(seconds / config.control_dt))


def closed_loop(config, gusts, controller, steps=None, model=None, seed: int = 0):
    """Run a controller on the ROM for a batch of gusts.

    With ``config.observation_noise > 0`` the observations carry the env's noise, drawn from
    one generator per row seeded ``(seed, row)``, so a run (and a tuning objective built on it)
    is deterministic.

    Parameters
    ----------
    config : GustEnvConfig
        Env configuration (episode length is ignored: ``steps`` is used).
    gusts : list of GustField
        One gust per row.
    controller : object
        ``reset()`` / ``predict(obs)`` controller, batched.
    steps : int, optional
        Control steps (default: the gusts' extent plus 25 chords).
    model : ReducedOrderModel, optional
        The ROM (default from the cache).
    seed : int, optional
        Seed of the observation noise, >= 0.

    Returns
    -------
    dict
        ``"cl"``, ``"cm"``, ``"load"`` (the primary load, :meth:`ObservationLayout.load`: ``c_l``
        or the upward bending coefficient) ``(steps, N)``; ``"position"``, ``"rate"``
        ``(steps, N, n_act)``;
        ``"cost"`` ``(N,)`` (sum of the negated reward terms); ``"limit_hits"`` ``(N,)``.
    """
    from dataclasses import replace

    from gustenv.envs.rom_core import RomCore

    steps = _steps_for(config, gusts) if steps is None else steps
    cfg = replace(config, episode_steps=steps, cl_limit=None)
    core = RomCore(cfg, len(gusts), model)
    for i, g in enumerate(gusts):
        core.reset_env(i, g, "tuning")
    controller.reset()
    rngs = [np.random.default_rng([int(seed), i]) for i in range(len(gusts))]
    cl = np.empty((steps, len(gusts)))
    cm = np.empty_like(cl)
    pos = np.empty((steps, len(gusts), len(cfg.surfaces)))
    rate = np.empty_like(pos)
    cost = np.zeros(len(gusts))
    load = cl if core.structure is None else np.empty_like(cl)
    for k in range(steps):
        action, _ = controller.predict(core.observations(rngs))
        core.step(np.asarray(action, dtype=np.float64))
        cl[k], cm[k] = core.cl, core.cm
        if core.structure is not None:
            load[k] = -core.structural_quantities()["bending_coefficient"]
        pos[k], rate[k] = core.positions, core.rates
        for v in core.reward_terms(np.zeros(len(gusts), bool)).values():
            cost -= v
    hits = core.position_hits + core.rate_hits
    return {
        "cl": cl,
        "cm": cm,
        "load": load,
        "position": pos,
        "rate": rate,
        "cost": cost,
        "limit_hits": hits,
    }


def design_config(config):
    """The config with the fields that do not change a design reset (episode, gust draws)."""
    from dataclasses import replace

    from gustenv.envs.config import GustDistribution

    return replace(
        config,
        episode_steps=None,
        episode_duration=None,
        scenario_set="train",
        gusts=GustDistribution(),
        cl_limit=None,
        report_uncontrolled=False,
    )


@functools.lru_cache(maxsize=32)
def _plant(config) -> Plant:
    return Plant(config)


#: starting point of the PID search, ``log10`` of ``(kp, ki, kd)``
_PID_START = (0.5, 1.0, -1.5)


def pid_margin_deficit(evaluate, plant, logk) -> float:
    """How far PID gains are from the margin requirement (<= 0: met).

    ``max(6 dB - GM_up, 6 dB + GM_down, 45 deg - PM)`` in dB or degrees (one unit of each
    counted alike) with the loop broken at the actuator command
    (:class:`~gustenv.control.margins.MarginEvaluator`); ``100 + spectral radius`` for an
    unstable nominal loop.

    Parameters
    ----------
    evaluate : MarginEvaluator
        The margins on ``plant``.
    plant : Plant
        The plant.
    logk : array_like
        ``log10`` of ``(kp, ki, kd)``, ``(3,)``.

    Returns
    -------
    float
        The deficit [dB or deg].
    """
    from .margins import REQUIRED_GAIN_MARGIN_DB, REQUIRED_PHASE_MARGIN_DEG

    m = evaluate(PIDController(plant, *(10.0 ** np.asarray(logk, float))))
    if not m.stable_nominal:
        return 100.0 + float(m.spectral_radius)
    return float(
        max(
            REQUIRED_GAIN_MARGIN_DB - m.gain_margin_db_up,
            REQUIRED_GAIN_MARGIN_DB + m.gain_margin_db_down,
            REQUIRED_PHASE_MARGIN_DEG - m.phase_margin_deg,
        )
    )


@functools.lru_cache(maxsize=32)
def tune_pid(config) -> tuple[float, float, float]:
    """PID gains for a configuration, tuned on the ROM under stability-margin constraints.

    Minimises ``mean_g(peak|c_l| / peak|c_l|_open) + 0.2 mean_g(rms ratio)`` over the
    tuning gusts (:data:`TUNING_GRADIENTS`), plus a penalty of 0.05 per actuator-limit
    hit fraction, by Nelder-Mead on ``log10`` of the gains, **subject to the usual
    flight-control margin requirement: a gain margin of at least 6 dB (both up and, where the
    loop has one, down) and a phase margin of at least 45 deg**, with the loop broken at the
    actuator command on the linear plant (ROM + linear actuator lag, sampled at the control
    period; :mod:`gustenv.control.margins`, MIL-F-9490D Table I). Gains that miss the
    requirement are not flown: the search sees ``10 +`` their deficit
    (:func:`pid_margin_deficit`). The search starts on the requirement's boundary: the gains
    ``10**_PID_START`` (:data:`_PID_START`) times the largest common factor that meets it
    (within 3 decades; else the least deficit from there). Without the constraints the tuned
    PID at M = 0.5 had a gain margin of 2.6 dB and a delay margin of 0.77 samples.

    (On the elastic section the primary load, the upward bending, replaces ``c_l``.)

    Parameters
    ----------
    config : GustEnvConfig
        Env configuration.

    Returns
    -------
    kp, ki, kd : float
        Gains for :class:`PIDController`.

    Raises
    ------
    RuntimeError
        If no gains meeting the requirement are found (e.g. a plant that a PID on the primary
        load cannot stabilise with these margins).
    """
    from .margins import MarginEvaluator

    plant = _plant(config)
    evaluate = MarginEvaluator(plant)

    def deficit(logk):
        return pid_margin_deficit(evaluate, plant, logk)

    # the start: the largest uniform scaling of _PID_START that meets the requirement (found
    # in steps of 0.25 decades, then by bisection), i.e. on the constraint's boundary
    start = np.array(_PID_START, float)
    ok = deficit(start) <= 0.0
    step = 0.25 if ok else -0.25
    inside = outside = None
    for i in range(1, 13):
        trial = start + i * step
        if (deficit(trial) <= 0.0) != ok:
            inside, outside = (
                (start + (i - 1) * step, trial) if ok else (trial, start + (i - 1) * step)
            )
            break
    if inside is not None:
        for _ in range(20):
            mid = 0.5 * (inside + outside)
            if deficit(mid) <= 0.0:
                inside = mid
            else:
                outside = mid
        start = inside
    if deficit(start) > 0.0:
        res = so.minimize(
            deficit, np.array(_PID_START, float), method="Nelder-Mead", options={"maxfev": 300}
        )
        start = res.x
        if res.fun > 0.0:
            raise RuntimeError(
                f"tune_pid: no PID gains meet the {6:g} dB / {45:g} deg margin requirement at "
                f"M = {config.mach:g} (best deficit {res.fun:.3g})"
            )
    gusts = tuning_gusts(config)
    steps = _steps_for(config, gusts)
    ref = closed_loop(config, gusts, ZeroController(plant.n_act), steps, plant.model)
    peak0 = np.max(np.abs(ref["load"]), axis=0)
    rms0 = np.sqrt(np.mean(ref["load"] ** 2, axis=0))

    def objective(logk):
        short = deficit(logk)
        if short > 0.0:
            return 10.0 + short
        kp, ki, kd = 10.0 ** np.asarray(logk)
        run = closed_loop(config, gusts, PIDController(plant, kp, ki, kd), steps, plant.model)
        if not np.all(np.isfinite(run["load"])):
            return 10.0
        peak = np.max(np.abs(run["load"]), axis=0) / peak0
        rms = np.sqrt(np.mean(run["load"] ** 2, axis=0)) / rms0
        return float(np.mean(peak) + 0.2 * np.mean(rms) + 0.05 * np.mean(run["limit_hits"] > 0))

    res = so.minimize(
        objective,
        start,
        method="Nelder-Mead",
        options={"maxfev": 60, "xatol": 0.02, "fatol": 1e-4},
    )
    best = res.x if res.fun < objective(start) else start
    kp, ki, kd = (float(v) for v in 10.0**best)
    return kp, ki, kd


def _broadband_gust(n: int, seed: int, correlation: float) -> np.ndarray:
    """Low-pass filtered white noise (first order, ``correlation`` samples), unit RMS."""
    rng = np.random.default_rng(seed)
    a = math.exp(-1.0 / correlation)
    w = np.zeros(n)
    e = rng.standard_normal(n)
    for k in range(1, n):
        w[k] = a * w[k - 1] + e[k]
    return w / np.std(w)


@functools.lru_cache(maxsize=32)
def design_feedforward(config, past: int = 20, effort: float = 1e-3):
    """FIR feed-forward taps by least squares on the linear plant.

    Over a broadband gust record ``w`` (unit RMS, correlated over 10 samples), find ``h``
    minimising ``||cl_gust + Phi h||^2 + effort ||W h||^2`` where column ``j`` of ``Phi`` is
    the lift response (through the actuator lag and the ROM) to the command sequence
    ``w_{k+j}`` and ``W h`` the command itself.

    Parameters
    ----------
    config : GustEnvConfig
        Env configuration.
    past : int, optional
        ``M``, taps on past gust samples [samples].
    effort : float, optional
        Weight of the squared command (per rad^2 vs c_l^2) [-].

    Returns
    -------
    numpy.ndarray
        Taps for ``j = -M .. P`` [rad per unit w/U].
    """
    plant = _plant(config)
    az, bz, ez, _ = augmented_system(plant, 0)
    cy = augmented_loads(plant, 0)
    ahead = preview_samples(plant)
    n = 4000
    w = _broadband_gust(n + ahead + past + 1, seed=1234, correlation=10.0)
    nz = az.shape[0]
    ig = nz - 1  # the gust register of length 1 holds w_k

    def lift(command, gust):
        z = np.zeros(nz)
        out = np.empty(n)
        for k in range(n):
            z[ig] = gust[k]
            out[k] = cy[0] @ z
            z = az @ z + bz[:, 0] * command[k]
        return out

    base = past
    w_now = w[base : base + n]
    cl_gust = lift(np.zeros(n), w_now)
    cols, cmds = [], []
    for j in range(-past, ahead + 1):
        cmd = w[base + j : base + j + n]
        cols.append(lift(cmd, np.zeros(n)))
        cmds.append(cmd)
    phi = np.stack(cols, axis=1)
    cmd_m = np.stack(cmds, axis=1)
    lhs = np.vstack([phi, math.sqrt(effort) * cmd_m])
    rhs = np.concatenate([-cl_gust, np.zeros(n)])
    taps, *_ = np.linalg.lstsq(lhs, rhs, rcond=None)
    return taps


@functools.lru_cache(maxsize=32)
def design_lqg(
    config,
    horizon: int | None = None,
    gust_correlation: float = 10.0,
    effort_scale: float = 1.0,
):
    """Preview LQG with integral action, constrained by the actuator limits on a horizon.

    Costs per sample (its own weights, not the benchmark's J: see :data:`OBJECTIVES`):
    ``(c_l/0.03)^2 + (c_m/0.25)^2 / 10`` on the loads (the env's reward shape, the lift scaled
    to a fraction of the gust loads), ``1e-3 (p/p_max)^2`` on the actuator position,
    ``1e-2 (rate/rate_max)^2`` on its rate (both times ``effort_scale``) and ``0.1 s^2`` on the
    lift integral ``s`` (integral action removes the slow residual of the finite preview on
    long gusts). Beyond the preview the gust is modelled as first-order Markov,
    ``w_{k+P+1} = phi w_{k+P} + e_k`` with ``phi = exp(-dx / L)`` (``dx`` the chords per
    sample, ``L = gust_correlation``): the gust persists rather than dropping to zero.

    The LQR gain ``K`` and the Riccati solution ``X`` of this problem (Anderson and Moore
    1990, Sec. 3.3; preview as in Tomizuka 1975) define the controller. With ``horizon > 0``
    the command is the first move of the same problem solved over ``horizon`` samples with
    the rate and position limits as constraints and ``X`` as terminal cost
    (:class:`~gustenv.control.constrained.ConstrainedPreviewLQ`; identical to ``-K z``
    wherever no limit is active): where a short gust needs more than the rate limit, the
    flap starts earlier instead of lagging behind a clipped linear law. With ``horizon=0``
    it is the linear law, whose command the actuator clips like every controller's. The
    integral is frozen while a limit is active (anti-windup). The peak demands of the
    unconstrained linear loop on the tuning gusts, relative to the limits, and its
    unconstrained load cost are reported in ``design`` together with the PID's tuning
    objective for comparison (on the ROM, with the config's observation noise).

    The state is estimated by steady-state Kalman filters matched to the config's
    ``observation_noise`` (:func:`gustenv.control.design.design_estimator`): with noise, the
    actuator positions and rates and the preview samples are filtered (the gust model that of
    the LQR, its intensity the largest ``w/U`` of the tuning gusts) and the ROM state is
    filtered from ``c_l``, ``c_m`` with the gust estimate as its input; without noise the
    channels are used as measured.

    Parameters
    ----------
    config : GustEnvConfig
        Env configuration.
    horizon : int or None, optional
        Constrained horizon [samples], >= 0; None (default) twice the preview (at least
        10); 0: the linear LQR law.
    gust_correlation : float, optional
        ``L``: correlation length of the gust beyond the preview, >= 0 [chords]; 0 models it
        as zero-mean white (``phi = 0``).
    effort_scale : float, optional
        Factor on the position and rate weights, > 0 [-] (the trade-off curves sweep it).

    Returns
    -------
    LQGController
        The controller; ``.design`` holds the weights, the limit margins of the linear
        loop, its unconstrained quadratic load cost per tuning gust and the objective.
    """
    _check_effort_scale(effort_scale)
    plant = _plant(config)
    preview = preview_samples(plant)
    if horizon is None:
        horizon = max(2 * preview, 10)
    if int(horizon) != horizon or horizon < 0:
        raise ValueError(f"horizon must be an integer >= 0 [samples], got {horizon!r}")
    if not (gust_correlation >= 0.0 and math.isfinite(gust_correlation)):
        raise ValueError(
            f"gust_correlation must be finite and >= 0 [chords], got {gust_correlation!r}"
        )
    chords_per_sample = plant.T / plant.spc
    persistence = math.exp(-chords_per_sample / gust_correlation) if gust_correlation > 0 else 0.0
    az, bz, ez, _ = augmented_system(plant, preview, persistence)
    cy = augmented_loads(plant, preview)
    nz = az.shape[0]
    nx, na = plant.nx, plant.n_act
    ip, iq = nx, nx + na
    wy = np.diag(plant.load_weights)
    q_loads = cy.T @ wy @ cy
    sel_p = np.zeros((na, nz))
    sel_p[:, ip:iq] = np.diag(1.0 / plant.limits)
    sel_r = np.zeros((na, nz))
    sel_r[:, ip:iq] = np.diag(1.0 / (plant.rate_limits * plant.T))
    sel_r[:, iq : iq + na] = -np.diag(1.0 / (plant.rate_limits * plant.T))
    r = 1e-6 * np.eye(na)
    # integral action on the lift removes the clamped airfoil's steady lift offsets; the elastic
    # section's springs carry its static loads, and an integral of the bending would trade a
    # zero mean bending for a drifting pitch: none there
    integral = config.structure is None
    a2, b2 = with_integral(az, bz, cy) if integral else (az, bz)
    n2 = a2.shape[0]

    gusts = tuning_gusts(config)
    steps = _steps_for(config, gusts)
    u = config.flight.airspeed
    xs = u * config.control_dt * np.arange(steps)
    records = [np.asarray(g.profile(xs)) / u for g in gusts]
    # steady-state Kalman filter, matched to the declared observation noise; the gust model
    # beyond the preview has the LQR's persistence and the intensity of the tuning gusts
    estimator = design_estimator(
        plant,
        config.observation_noise,
        persistence=persistence,
        gust_std=max(float(np.max(np.abs(rec))) for rec in records),
    )
    gain_l = estimator.rom_gain
    q_p, q_r, q_s = 1e-3 * effort_scale, 1e-2 * effort_scale, 0.1
    q = np.zeros((n2, n2))
    q[:nz, :nz] = q_loads + q_p * sel_p.T @ sel_p + q_r * sel_r.T @ sel_r
    if integral:
        q[nz, nz] = q_s
    q = 0.5 * (q + q.T) + 1e-12 * np.eye(n2)
    k, x_riccati = lqr_gain(a2, b2, q, r, return_riccati=True)
    constrained = None
    if horizon:
        constrained = ConstrainedPreviewLQ(
            a2,
            b2,
            q,
            r,
            x_riccati,
            ip,
            plant.lag,
            plant.T,
            plant.rate_limits,
            plant.limits,
            horizon,
        )
    # the PID's tuning objective on the tuning gusts (same noise), for comparison
    ref = closed_loop(config, gusts, ZeroController(na), steps, plant.model)
    peak0 = np.max(np.abs(ref["load"]), axis=0)
    rms0 = np.sqrt(np.mean(ref["load"] ** 2, axis=0))
    run = closed_loop(
        config,
        gusts,
        LQGController(plant, k, gain_l, integral=integral, estimator=estimator.copy()),
        steps,
        plant.model,
    )
    peak = np.max(np.abs(run["load"]), axis=0) / peak0
    rms = np.sqrt(np.mean(run["load"] ** 2, axis=0)) / rms0
    objective = float(np.mean(peak) + 0.2 * np.mean(rms) + 0.05 * np.mean(run["limit_hits"] > 0))
    # margins and unconstrained load cost of the linear loop (without the integral state)
    k_lin = k[:, :nz]
    pos_margin = rate_margin = 0.0
    costs = []
    for rec in records:
        z = lqr_closed_loop(az, bz, k_lin, rec, preview)
        pos_margin = max(pos_margin, float(np.max(np.abs(z @ sel_p.T))))
        rate_margin = max(rate_margin, float(np.max(np.abs(z @ sel_r.T))))
        costs.append(float(np.sum(np.einsum("ij,jk,ik->i", z, q_loads, z))))
    design = {
        "effort_weight": q_p,
        "rate_weight": q_r,
        "integral_weight": q_s if integral else 0.0,
        "objective": objective,
        "position_margin": pos_margin,
        "rate_margin": rate_margin,
        "linear_cost": costs,
        "preview_samples": preview,
        "horizon": int(horizon),
        "gust_persistence": persistence,
        "observation_noise": float(config.observation_noise),
    }
    return LQGController(
        plant, k, gain_l, design, integral=integral, constrained=constrained, estimator=estimator
    )


def _check_effort_scale(effort_scale) -> None:
    value = float(effort_scale)
    if not (math.isfinite(value) and value > 0.0):
        raise ValueError(f"effort_scale must be finite and > 0 [-], got {effort_scale!r}")


def mpc_weights(config, effort_scale: float = 1.0) -> dict[str, float]:
    """The per-sample weights of the benchmark cost J, as the MPC uses them.

    J (:func:`gustenv.envs.reward.reward_terms`) per control step: ``reward_cl (c_l /
    CL_SCALE)^2 + reward_cm (c_m / CM_SCALE)^2 + reward_effort sum (p / p_max)^2 +
    reward_rate sum (rate / rate_max)^2`` and, with an elastic section, ``reward_bending
    (B / CL_SCALE)^2 + reward_torsion (Tq / CM_SCALE)^2`` (``B = K_h h / (q c)``, ``Tq =
    K_alpha alpha / (q c^2)``) ``+ reward_kinetic ((Kh / CL_SCALE)^2 + (Ka / CM_SCALE)^2)``
    (the kinetic loads ``Kh = m omega_h h_dot / (q c)``, ``Ka = I_alpha omega_alpha alpha_dot
    / (q c^2)``).

    Parameters
    ----------
    config : GustEnvConfig
        Supplies the reward weights.
    effort_scale : float, optional
        Factor on ``reward_effort`` and ``reward_rate``, > 0 [-] (1: J's own weights).

    Returns
    -------
    dict
        ``cl``, ``cm``, ``bending``, ``torsion``, ``kinetic_plunge``, ``kinetic_pitch`` [per
        unit of the squared load],
        ``effort`` [per (p / p_max)^2], ``rate`` [per (rate / rate_max)^2].
    """
    from gustenv.envs.reward import CL_SCALE, CM_SCALE

    _check_effort_scale(effort_scale)
    structure = config.structure is not None
    return {
        "cl": config.reward_cl / CL_SCALE**2,
        "cm": config.reward_cm / CM_SCALE**2,
        "bending": config.reward_bending / CL_SCALE**2 if structure else 0.0,
        "torsion": config.reward_torsion / CM_SCALE**2 if structure else 0.0,
        "kinetic_plunge": config.reward_kinetic / CL_SCALE**2 if structure else 0.0,
        "kinetic_pitch": config.reward_kinetic / CM_SCALE**2 if structure else 0.0,
        "effort": config.reward_effort * float(effort_scale),
        "rate": config.reward_rate * float(effort_scale),
    }


#: LQ weight on the command itself (J has none; it keeps the Riccati equation well posed):
#: 1e-6 per rad^2, below 1e-4 of J's position weight on the default actuator [1/rad^2]
MPC_COMMAND_WEIGHT = 1e-6


@functools.lru_cache(maxsize=32)
def design_mpc(
    config,
    horizon: int | None = None,
    gust_correlation: float = 10.0,
    effort_scale: float = 1.0,
):
    """The constrained receding-horizon preview controller designed on J's own weights.

    The LQ problem of :func:`design_lqg` (same augmented model: ROM, linear actuator lag,
    previewed-gust register, first-order Markov gust beyond the preview) with the stage cost
    of the benchmark's J (:func:`mpc_weights`): the squared loads with the env's reward weights
    and scales, ``reward_effort (p/p_max)^2`` and ``reward_rate ((p_k - p_{k-1})/(T
    rate_max))^2``, no integral action (J has no integral term) and a regularising command
    weight :data:`MPC_COMMAND_WEIGHT`. Each step the command is the first move of this problem
    solved over ``horizon`` samples with the actuator's rate and position limits as
    constraints and the Riccati solution as terminal cost
    (:class:`~gustenv.control.constrained.ConstrainedPreviewLQ`, DAQP), from the state of the
    same Kalman estimator as the LQG (:func:`gustenv.control.design.design_estimator`).

    Parameters
    ----------
    config : GustEnvConfig
        Env configuration (weights, actuator, flight condition).
    horizon : int or None, optional
        Constrained horizon [samples], >= 1; None: twice the preview (at least 10).
    gust_correlation : float, optional
        Correlation length of the gust beyond the preview, >= 0 [chords] (0: white).
    effort_scale : float, optional
        Factor on J's effort and rate weights, > 0 [-]; 1 is the benchmark's J (the
        trade-off curves sweep it).

    Returns
    -------
    LQGController
        The controller (its ``design`` holds the weights).

    References
    ----------
    J. M. Maciejowski, *Predictive Control with Constraints* (2002), Ch. 3 (receding horizon
    with a terminal cost from the Riccati equation); Tomizuka (1975) for the preview.
    """
    _check_effort_scale(effort_scale)
    plant = _plant(config)
    preview = preview_samples(plant)
    if horizon is None:
        horizon = max(2 * preview, 10)
    if int(horizon) != horizon or horizon < 1:
        raise ValueError(f"horizon must be an integer >= 1 [samples], got {horizon!r}")
    if not (gust_correlation >= 0.0 and math.isfinite(gust_correlation)):
        raise ValueError(
            f"gust_correlation must be finite and >= 0 [chords], got {gust_correlation!r}"
        )
    chords_per_sample = plant.T / plant.spc
    persistence = math.exp(-chords_per_sample / gust_correlation) if gust_correlation > 0 else 0.0
    az, bz, _, cy = augmented_system(plant, preview, persistence)
    cy_load = augmented_loads(plant, preview)
    nz = az.shape[0]
    nx, na = plant.nx, plant.n_act
    ip, iq = nx, nx + na
    w = mpc_weights(config, effort_scale)
    q = cy.T @ np.diag([w["cl"], w["cm"]]) @ cy
    if config.structure is not None:  # cy_load: upward bending (sign irrelevant) and torsion
        q = q + cy_load.T @ np.diag([w["bending"], w["torsion"]]) @ cy_load
        if w["kinetic_plunge"] > 0.0:  # the reward's kinetic term
            cy_kin = augmented_kinetic(plant, preview)
            q = q + cy_kin.T @ np.diag([w["kinetic_plunge"], w["kinetic_pitch"]]) @ cy_kin
    sel_p = np.zeros((na, nz))
    sel_p[:, ip:iq] = np.diag(1.0 / plant.limits)
    sel_r = np.zeros((na, nz))
    sel_r[:, ip:iq] = np.diag(1.0 / (plant.rate_limits * plant.T))
    sel_r[:, iq : iq + na] = -np.diag(1.0 / (plant.rate_limits * plant.T))
    q = q + w["effort"] * sel_p.T @ sel_p + w["rate"] * sel_r.T @ sel_r
    q = 0.5 * (q + q.T) + 1e-12 * np.eye(nz)
    r = MPC_COMMAND_WEIGHT * np.eye(na)
    k, x_riccati = lqr_gain(az, bz, q, r, return_riccati=True)
    constrained = ConstrainedPreviewLQ(
        az, bz, q, r, x_riccati, ip, plant.lag, plant.T, plant.rate_limits, plant.limits, horizon
    )
    gusts = tuning_gusts(config)
    steps = _steps_for(config, gusts)
    u = config.flight.airspeed
    xs = u * config.control_dt * np.arange(steps)
    gust_std = max(float(np.max(np.abs(np.asarray(g.profile(xs)) / u))) for g in gusts)
    estimator = design_estimator(
        plant, config.observation_noise, persistence=persistence, gust_std=gust_std
    )
    design = {
        "weights": w,
        "command_weight": MPC_COMMAND_WEIGHT,
        "effort_scale": float(effort_scale),
        "preview_samples": preview,
        "horizon": int(horizon),
        "gust_persistence": persistence,
        "observation_noise": float(config.observation_noise),
    }
    return LQGController(
        plant,
        k,
        estimator.rom_gain,
        design,
        integral=False,
        constrained=constrained,
        estimator=estimator,
    )


def unconstrained_lqg_cost(config, gust, steps: int) -> float:
    """Quadratic cost J of the preview LQ law on the linear model, without actuator limits.

    The reference of the issue's benchmark for learned controllers: the LQR law of
    :func:`design_lqg` (with its integral state, full state knowledge) drives the augmented
    linear model (ROM + linear actuator lag + gust register, :func:`augmented_system`) through
    the gust's upwash samples at the leading edge, with no position or rate limit; J is the
    env's cost on that run (minus the sum of its reward terms, weights ``reward_cl``,
    ``reward_cm``, ``reward_effort``, ``reward_rate`` of ``config``; see
    :class:`~gustenv.envs.GustAlleviationEnv`).

    Parameters
    ----------
    config : GustEnvConfig
        Env configuration (its weights and flight condition).
    gust : GustField
        The gust, timed as the env's reset places it (``config.gust_onset`` ahead).
    steps : int
        Control steps [-], >= 1.

    Returns
    -------
    float
        J [-].
    """
    from gustenv.envs.reward import reward_terms

    design = design_config(config)
    ctrl = design_lqg(design)  # K is that of every horizon; shares the cache
    plant = _plant(design)
    preview = ctrl.design["preview_samples"]
    az, bz, _, cy = augmented_system(plant, preview, ctrl.design["gust_persistence"])
    cy_load = augmented_loads(plant, preview)
    a2, b2 = with_integral(az, bz, cy_load) if ctrl.integral else (az, bz)
    nz, na, nx = az.shape[0], plant.n_act, plant.nx
    u = config.flight.airspeed
    xs = u * config.control_dt * np.arange(int(steps) + preview + 1)
    record = np.asarray(gust.profile(xs), dtype=float) / u
    z = lqr_closed_loop(a2, b2, ctrl.K, record, preview, last=nz - 1)[: int(steps), :nz]
    loads = z @ cy.T
    p = z[:, nx : nx + na]
    rate = (p - z[:, nx + na : nx + 2 * na]) / plant.T
    structural = {}
    if config.structure is not None:  # cy_load: the upward bending and the torsion
        structural = {"bending": -(z @ cy_load[0]), "torsion": z @ cy_load[1]}
    terms = reward_terms(
        config,
        loads[:, 0],
        loads[:, 1],
        p / plant.limits,
        rate / plant.rate_limits,
        False,
        **structural,
    )
    return float(-sum(np.sum(v) for v in terms.values()))


def make_controller(name: str, config):
    """A controller by name for an env configuration.

    Each design optimises its own objective (:data:`OBJECTIVES`, also the controller's
    ``objective`` attribute); only "mpc" is designed on the benchmark's cost J.

    Parameters
    ----------
    name : {"zero", "pid", "feedforward", "lqg", "lqg-linear", "mpc"}
        Controller name.
    config : GustEnvConfig
        The env configuration it will run in.

    Returns
    -------
    object
        A controller with ``reset()`` and ``predict(obs, deterministic=True)``, and an
        ``objective`` attribute (a one-line description of the weights it optimises).
    """
    if name not in CONTROLLERS:
        raise ValueError(f"unknown controller {name!r}; known: {sorted(CONTROLLERS)}")
    controller = CONTROLLERS[name](config)
    controller.objective = OBJECTIVES[name]
    return controller


def _pid(config):
    config = design_config(config)
    return PIDController(_plant(config), *tune_pid(config))


def _ff(config):
    config = design_config(config)
    return PreviewFeedforward(_plant(config), design_feedforward(config), past=20)


def _lqg(config, horizon=None):
    # a fresh controller object per call (state, estimator and QP workspace are per instance)
    return design_lqg(design_config(config), horizon).copy()


def _mpc(config):
    return design_mpc(design_config(config)).copy()


CONTROLLERS = {
    "zero": lambda config: ZeroController(len(config.surfaces)),
    "pid": _pid,
    "feedforward": _ff,
    "lqg": _lqg,
    "lqg-linear": functools.partial(_lqg, horizon=0),
    "mpc": _mpc,
}

#: what each design optimises (its weights), per controller name of :data:`CONTROLLERS`
OBJECTIVES = {
    "zero": "nothing (surfaces held at 0: the uncontrolled reference)",
    "pid": "mean over 3 tuning gusts of peak|load|/open loop + 0.2 RMS ratio + 0.05 per "
    "limit-hit fraction (Nelder-Mead on the gains)",
    "feedforward": "least squares of the lift + 1e-3 command^2 [rad^2] on a broadband record",
    "lqg": "(c_l/0.03)^2 + 0.1 (c_m/0.25)^2 + 1e-3 (p/p_max)^2 + 1e-2 (rate/rate_max)^2 + "
    "0.1 (integral of c_l)^2 (integral action); elastic section: (B/0.03)^2 + rho (Tq/0.0075)^2",
    "lqg-linear": "as lqg, the linear law (no constraints on a horizon)",
    "mpc": "the benchmark's J: reward_cl (c_l/CL_SCALE)^2 + reward_cm (c_m/CM_SCALE)^2 + "
    "reward_effort (p/p_max)^2 + reward_rate (rate/rate_max)^2 (+ reward_bending, "
    "reward_torsion), no integral action",
}
