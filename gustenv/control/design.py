"""Linear design of the model-based controllers on a :class:`~gustenv.control.plant.Plant`.

Pure functions of the plant's matrices (state space at the control period, actuator lag and
limits, observation layout) and of the design weights; nothing here runs a controller, and
nothing here knows which airfoil model the plant came from, so a second plant with the same
attributes gets the same design code.

* :func:`augmented_system` - the plant with its actuator state and the previewed-gust shift
  register (the model the preview LQR is designed on);
* :func:`with_integral` - the same with the lift integral appended (integral action);
* :func:`lqr_gain` - discrete LQR gain and Riccati solution;
* :func:`lqr_closed_loop` - the linear closed loop driven by a gust record;
* :func:`rom_kalman_gain` - steady-state Kalman gain of the plant state from ``c_l``, ``c_m``;
* :func:`design_estimator` - the LQG's full estimator (plant state, actuator state, gust
  register) matched to the observation noise;
* :func:`condense_preview_lq` - the receding-horizon LQ problem as a dense QP.

References
----------
B. D. O. Anderson and J. B. Moore, *Optimal Control: Linear Quadratic Methods* (1990),
Sec. 3.3 (discrete LQR); *Optimal Filtering* (1979), Ch. 3-4 (steady-state Kalman filter).
M. Tomizuka, "Optimal continuous finite preview problem", IEEE TAC 20(3), 1975 (preview control
as LQR on a shift register). J. M. Maciejowski, *Predictive Control with Constraints* (2002),
Sec. 3.1 (condensed form of the finite-horizon LQ problem).
"""

from __future__ import annotations

import math

import numpy as np
import scipy.linalg as sla

from .estimator import PreviewStateEstimator

__all__ = [
    "preview_samples",
    "augmented_system",
    "with_integral",
    "lqr_gain",
    "lqr_closed_loop",
    "rom_kalman_gain",
    "design_estimator",
    "condense_preview_lq",
]


def preview_samples(plant) -> int:
    """``P``: the farthest preview sensor in whole samples (0 without preview) [samples]."""
    offsets = np.rint(plant.layout.preview_offsets).astype(int)
    return int(offsets.max()) if offsets.size else 0


def augmented_system(plant, preview: int, persistence: float = 0.0):
    """The augmented linear model of the preview LQR.

    ``z = [x, p_k, p_{k-1}, w_k .. w_{k+P}]``: the plant state, the actuator positions now and
    one sample before (their difference over ``T`` is the rate input of the plant), and the
    gust ``w/U`` at the leading edge from now to ``P`` samples ahead. The plant's gust cells
    of a period follow the line through ``w_k`` with the slope to ``w_{k+1}``
    (:class:`~gustenv.control.plant.Plant`); with ``P = 0`` the register has no ``w_{k+1}``
    and the cells are held at ``w_k`` (``B_gust + B_gust_next``), so the gust's gain stays
    right whatever the plant's preview.

    Parameters
    ----------
    plant : Plant
        The linear plant.
    preview : int
        ``P``: gust samples ahead in the register [samples], >= 0.
    persistence : float, optional
        ``phi`` in [0, 1): the model of the gust beyond the preview,
        ``w_{k+P+1} = phi w_{k+P} + e_k`` (0: a zero-mean unknown; near 1: the gust
        persists, a first-order Markov model with correlation length ``-dx / ln(phi)``).

    Returns
    -------
    Az, Bz : numpy.ndarray
        ``z_{k+1} = Az z_k + Bz c_k``, shapes ``(n_z, n_z)``, ``(n_z, n_act)``.
    Ez : numpy.ndarray
        Entry of the new gust sample ``w_{k+P+1}``, ``(n_z,)``.
    Cy : numpy.ndarray
        The plant outputs (``[c_l, c_m]``) ``= Cy z``, shape ``(n_y, n_z)``.

    References
    ----------
    Tomizuka (1975): preview as a shift register appended to the plant.
    """
    nx, na, ng = plant.nx, plant.n_act, preview + 1
    nz = nx + 2 * na + ng
    az = np.zeros((nz, nz))
    bz = np.zeros((nz, na))
    ix, ip, iq, ig = 0, nx, nx + na, nx + 2 * na
    az[ix:ip, ix:ip] = plant.A
    az[ix:ip, ip:iq] = plant.B_pos + plant.B_rate
    az[ix:ip, iq:ig] = -plant.B_rate
    if ng > 1:
        az[ix:ip, ig] = plant.B_gust
        az[ix:ip, ig + 1] = plant.B_gust_next
    else:  # no w_{k+1} in the register: the period's gust cells held at w_k
        az[ix:ip, ig] = plant.B_gust + plant.B_gust_next
    az[ip:iq, ip:iq] = np.diag(plant.lag)
    bz[ip:iq] = np.diag(1.0 - plant.lag)
    az[iq:ig, ip:iq] = np.eye(na)
    az[ig : ig + ng - 1, ig + 1 : ig + ng] = np.eye(ng - 1)
    az[ig + ng - 1, ig + ng - 1] = persistence
    ez = np.zeros(nz)
    ez[-1] = 1.0
    cy = _register_outputs(
        plant, preview, plant.C, plant.D_pos, plant.D_rate, plant.D_gust, plant.D_gust_next
    )
    return az, bz, ez, cy


def _register_outputs(plant, preview, c, d_pos, d_rate, d_gust, d_gust_next) -> np.ndarray:
    nx, na, ng = plant.nx, plant.n_act, preview + 1
    ip, iq, ig = nx, nx + na, nx + 2 * na
    cy = np.zeros((c.shape[0], nx + 2 * na + ng))
    cy[:, :ip] = c
    cy[:, ip:iq] = d_pos + d_rate
    cy[:, iq:ig] = -d_rate
    if ng > 1:
        cy[:, ig] = d_gust
        cy[:, ig + 1] = d_gust_next
    else:  # held at w_k, as in augmented_system
        cy[:, ig] = d_gust + d_gust_next
    return cy


def augmented_loads(plant, preview: int) -> np.ndarray:
    """The loads the controllers reduce (:attr:`Plant.load_names`) on the augmented state.

    Parameters
    ----------
    plant : Plant
        The linear plant.
    preview : int
        ``P`` of :func:`augmented_system` [samples], >= 0.

    Returns
    -------
    numpy.ndarray
        ``Cl`` with loads ``= Cl z``, shape ``(2, n_z)``: ``c_l``, ``c_m`` on the clamped
        airfoil (then equal to ``Cy``), the upward bending and the torsion load coefficients
        on the elastic section.
    """
    return _register_outputs(
        plant,
        preview,
        plant.C_load,
        plant.D_load_pos,
        plant.D_load_rate,
        plant.D_load_gust,
        plant.D_load_gust_next,
    )


def augmented_kinetic(plant, preview: int) -> np.ndarray:
    """The kinetic load coefficients (:attr:`Plant.C_kinetic`) on the augmented state.

    Parameters
    ----------
    plant : Plant
        The linear plant.
    preview : int
        ``P`` of :func:`augmented_system` [samples], >= 0.

    Returns
    -------
    numpy.ndarray
        ``Ck`` with kinetic loads ``= Ck z``, shape ``(2, n_z)`` on the elastic section
        (plunge, pitch), ``(0, n_z)`` on the clamped airfoil.
    """
    return _register_outputs(
        plant,
        preview,
        plant.C_kinetic,
        plant.D_kinetic_pos,
        plant.D_kinetic_rate,
        plant.D_kinetic_gust,
        plant.D_kinetic_gust_next,
    )


def with_integral(az, bz, cy):
    """The augmented model with the lift integral ``s_{k+1} = s_k + c_l(z_k)`` appended.

    Returns ``(A2, B2)``, shapes ``(n_z + 1, n_z + 1)`` and ``(n_z + 1, n_act)``.
    """
    nz, na = bz.shape
    a2 = np.zeros((nz + 1, nz + 1))
    a2[:nz, :nz] = az
    a2[nz, :nz] = cy[0]
    a2[nz, nz] = 1.0
    return a2, np.vstack([bz, np.zeros((1, na))])


def lqr_gain(az, bz, q, r, return_riccati: bool = False):
    """Discrete LQR gain ``K = (R + B^T X B)^-1 B^T X A`` from the Riccati solution ``X``.

    Anderson and Moore (1990), Sec. 3.3; ``X`` from :func:`scipy.linalg.solve_discrete_are`.
    Returns ``K`` ``(n_u, n_z)``, and ``X`` ``(n_z, n_z)`` too with ``return_riccati=True``.
    """
    x = sla.solve_discrete_are(az, bz, q, r)
    k = np.linalg.solve(r + bz.T @ x @ bz, bz.T @ x @ az)
    return (k, x) if return_riccati else k


def lqr_closed_loop(az, bz, k, gust: np.ndarray, preview: int, last: int = -1) -> np.ndarray:
    """States of the linear preview-LQR loop ``z_{k+1} = (A - B K) z_k`` driven by a gust.

    Parameters
    ----------
    az, bz, k : numpy.ndarray
        Model and gain, ``(n_z, n_z)``, ``(n_z, n_u)``, ``(n_u, n_z)``.
    gust : numpy.ndarray
        ``w/U`` at the leading edge per sample, ``(K,)``.
    preview : int
        ``P`` [samples]; the register of ``P + 1`` samples ends at state index ``last`` (its
        newest sample). At each step the newest sample replaces the model's prediction of it.
    last : int, optional
        Index of the newest register entry in ``z``.

    Returns
    -------
    numpy.ndarray
        ``z_0 .. z_{K-1}``, ``(K, n_z)``.
    """
    acl = az - bz @ k
    nz = az.shape[0]
    last = last % nz
    z = np.zeros(nz)
    n = gust.size
    out = np.empty((n, nz))
    padded = np.concatenate([gust, np.zeros(preview + 1)])
    z[last - preview : last + 1] = padded[: preview + 1]
    for i in range(n):
        out[i] = z
        z = acl @ z
        z[last] = padded[i + preview + 1]
    return out


def rom_kalman_gain(
    plant, noise: float, floor: float = 1e-3, gust_variance: float = 1e-2
) -> np.ndarray:
    """Steady-state Kalman gain of the plant state from the measured ``c_l``, ``c_m``.

    Process noise ``q_w B_gust B_gust^T + 1e-8 I``: the error of the gust input the filter is
    given (``q_w = gust_variance`` per sample), and a small floor for the identification error
    of the model; measurement noise the declared observation noise in the observation's units,
    ``(sigma cl_scale)^2`` and ``(sigma cm_scale)^2``, with ``sigma = max(noise, floor)`` (the
    floor keeps the filter well posed for noise-free observations).

    Parameters
    ----------
    plant : Plant
        The linear plant.
    noise : float
        Observation noise standard deviation in scaled units, >= 0 [-].
    floor : float, optional
        Smallest ``sigma`` used [-].
    gust_variance : float, optional
        ``q_w``, variance of the gust input's error per sample, > 0 [(w/U)^2]. The default
        1e-2 (an unknown gust of 0.1 w/U) makes the filter follow the measured loads closely;
        :func:`design_estimator` passes the error variance of its gust estimate instead.

    Returns
    -------
    numpy.ndarray
        ``L`` of ``x_post = x_prior + L (y - y_prior)``, ``(n_x, 2)``.

    References
    ----------
    Anderson and Moore (1979), Sec. 3.3 (filtered form of the steady-state gain).
    """
    sigma = max(float(noise), floor)
    layout = plant.layout
    wn = gust_variance * np.outer(plant.B_gust, plant.B_gust) + 1e-8 * np.eye(plant.nx)
    vn = np.diag([(sigma * layout.cl_scale) ** 2, (sigma * layout.cm_scale) ** 2])
    pf = sla.solve_discrete_are(plant.A.T, plant.C.T, wn, vn)
    return pf @ plant.C.T @ np.linalg.inv(plant.C @ pf @ plant.C.T + vn)


def design_estimator(
    plant,
    noise: float,
    persistence: float = 0.0,
    gust_std: float = 0.1,
    actuator_model_error: float = 0.01,
    model_error: float = 1e-3,
) -> PreviewStateEstimator:
    """The LQG's state estimator, matched to the declared observation noise.

    Two steady-state Kalman filters in cascade (Anderson and Moore 1979, Ch. 3-4):

    1. **Actuator and gust register** ``e = [p_k, p_{k-1}, w_k .. w_{k+Pe}]`` from the measured
       positions, rates and preview samples. The model: the actuator lag driven by the known
       command (the runtime predicts with the exact nonlinear actuator,
       :func:`gustenv.kinematics.actuator.actuator_step_batch`), with a process noise of
       ``actuator_model_error`` times the largest step ``rate_limit T`` as allowance for model
       error; the frozen gust shifting one sample per step, the newest entry a first-order
       Markov process ``w_{k+Pe+1} = phi w_{k+Pe} + e_k`` of stationary standard deviation
       ``gust_std`` (``var e = (1 - phi^2) gust_std^2``), the gust model of the LQR. A preview
       sensor at ``d`` samples (not a whole number) reads the linear interpolation of the
       register entries ``floor(d)`` and ``floor(d) + 1``, which is how the env samples it.
       ``Pe = ceil(max d)``. Measurement noise: ``sigma`` times each channel's observation
       scale (position and rate limits, ``upwash_scale``).
    2. **Plant state** from ``c_l``, ``c_m`` (:func:`rom_kalman_gain`), with the estimates of
       stage 1 as the plant's inputs; its process noise through the gust channel is the
       error variance of stage 1's gust estimate at the leading edge (the posterior variance
       of ``w_k``; ``gust_std^2`` without preview, where it is never measured) plus
       ``model_error^2``, an allowance for the plant model's own error.

    The cascade ignores what ``c_l`` and ``c_m`` tell about the actuator and the gust; the
    dedicated channels measure those directly. With ``noise = 0`` the channels are exact: the
    estimator takes them as measured (stage 1 is skipped), the register is filled from the
    sensors, and the plant filter is that of :func:`rom_kalman_gain` with its default gust
    variance.

    Parameters
    ----------
    plant : Plant
        The linear plant.
    noise : float
        ``sigma``: observation noise standard deviation in scaled units, >= 0 [-].
    persistence : float, optional
        ``phi`` in [0, 1) [-].
    gust_std : float, optional
        Stationary standard deviation of the gust model, > 0 [w/U].
    actuator_model_error : float, optional
        Process noise of the actuator per step as a fraction of ``rate_limit T``, > 0 [-].
    model_error : float, optional
        Gust-equivalent model error of the plant per sample, > 0 [w/U]. On the ROM env
        (where the model is exact) the loads do not change between 1e-4 and 1e-3.

    Returns
    -------
    PreviewStateEstimator
        The runtime estimator.
    """
    sigma = float(noise)
    if not (sigma >= 0.0 and math.isfinite(sigma)):
        raise ValueError(f"noise must be finite and >= 0 [-], got {noise!r}")
    if not (0.0 <= persistence < 1.0):
        raise ValueError(f"persistence must be in [0, 1), got {persistence!r}")
    if not (gust_std > 0.0 and math.isfinite(gust_std)):
        raise ValueError(f"gust_std must be finite and > 0 [w/U], got {gust_std!r}")
    if not (actuator_model_error > 0.0 and math.isfinite(actuator_model_error)):
        raise ValueError(
            f"actuator_model_error must be finite and > 0, got {actuator_model_error!r}"
        )
    if not (model_error > 0.0 and math.isfinite(model_error)):
        raise ValueError(f"model_error must be finite and > 0 [w/U], got {model_error!r}")
    if sigma == 0.0:
        return PreviewStateEstimator(plant, rom_kalman_gain(plant, sigma))
    layout = plant.layout
    na = plant.n_act
    offsets = np.asarray(layout.preview_offsets, float)
    n_reg = (int(math.ceil(offsets.max() - 1e-9)) if offsets.size else 0) + 1
    weights = np.zeros((offsets.size, n_reg))
    for i, d in enumerate(offsets):
        j = int(math.floor(d + 1e-9))
        frac = d - j
        if frac <= 1e-9:
            weights[i, j] = 1.0
        else:
            weights[i, j], weights[i, j + 1] = 1.0 - frac, frac
    n_e = 2 * na + n_reg
    f = np.zeros((n_e, n_e))
    f[:na, :na] = np.diag(plant.lag)
    f[na : 2 * na, :na] = np.eye(na)
    ig = 2 * na
    f[ig : ig + n_reg - 1, ig + 1 : ig + n_reg] = np.eye(n_reg - 1)
    f[ig + n_reg - 1, ig + n_reg - 1] = persistence
    q = np.zeros((n_e, n_e))
    q[:na, :na] = np.diag((actuator_model_error * plant.rate_limits * plant.T) ** 2)
    q[ig + n_reg - 1, ig + n_reg - 1] = (1.0 - persistence**2) * gust_std**2
    n_m = 2 * na + offsets.size
    h = np.zeros((n_m, n_e))
    h[:na, :na] = np.eye(na)
    h[na : 2 * na, :na] = np.eye(na) / plant.T
    h[na : 2 * na, na : 2 * na] = -np.eye(na) / plant.T
    h[2 * na :, ig:] = weights
    r = np.diag(
        np.concatenate(
            [
                (sigma * plant.limits) ** 2,
                (sigma * plant.rate_limits) ** 2,
                np.full(offsets.size, (sigma * layout.upwash_scale) ** 2),
            ]
        )
    )
    prior = sla.solve_discrete_are(f.T, h.T, q, r)
    gain = prior @ h.T @ np.linalg.inv(h @ prior @ h.T + r)
    posterior = prior - gain @ h @ prior
    rom_gain = rom_kalman_gain(
        plant, sigma, gust_variance=max(posterior[ig, ig], 0.0) + model_error**2
    )
    return PreviewStateEstimator(
        plant,
        rom_gain,
        channel_gain=gain,
        preview_weights=weights,
        persistence=persistence,
        channel_covariance=0.5 * (posterior + posterior.T),
        measurement_std=np.sqrt(np.diag(r)),
    )


def condense_preview_lq(az, bz, q, r, x_terminal, position_index, lag, horizon):
    """The finite-horizon LQ problem in the actuator increments as a dense QP.

    With the increments ``d_k = p_{k+1} - p_k`` as decision variables and the linear lag
    ``p_{k+1} = a p_k + (1 - a) c_k``, the command is ``c_k = p_k + d_k / (1 - a)``, so
    ``z_{k+1} = (A + B S) z_k + B diag(1/(1 - a)) d_k`` (``S`` selects ``p`` from ``z``). The
    cost ``sum_{k<N} (z_k^T Q z_k + c_k^T R c_k) + z_N^T X z_N`` becomes
    ``D^T H D / 2 + z_0^T F^T D + const`` over the plan ``D = [d_0 .. d_{N-1}]``
    (Maciejowski 2002, Sec. 3.1).

    Parameters
    ----------
    az, bz : numpy.ndarray
        Augmented model, ``(n_z, n_z)`` and ``(n_z, n_act)``.
    q, r, x_terminal : numpy.ndarray
        Stage weights ``(n_z, n_z)``, ``(n_act, n_act)``, terminal weight ``(n_z, n_z)``.
    position_index : int
        Index of the first actuator position in ``z``.
    lag : numpy.ndarray
        Lag factors ``a`` in [0, 1), ``(n_act,)``.
    horizon : int
        ``N`` >= 1 [samples].

    Returns
    -------
    hess : numpy.ndarray
        ``H``, ``(N n_act, N n_act)``.
    lin : numpy.ndarray
        ``F``: the linear term is ``F z_0``, ``(N n_act, n_z)``.
    sel : numpy.ndarray
        ``S``, ``(n_act, n_z)``.
    """
    if int(horizon) != horizon or int(horizon) < 1:
        raise ValueError(f"horizon must be an integer >= 1 [steps], got {horizon!r}")
    n, m = bz.shape
    big_n = int(horizon)
    lag = np.asarray(lag, float)
    if np.any(lag >= 1.0) or np.any(lag < 0.0):
        raise ValueError(f"lag must be in [0, 1) (finite actuator bandwidth), got {lag.tolist()}")
    sel = np.zeros((m, n))
    sel[:, position_index : position_index + m] = np.eye(m)
    lam = np.diag(1.0 / (1.0 - lag))
    a_d = az + bz @ sel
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
    return (hess + hess.T), 2.0 * lin, sel
