"""Classical gust-load-alleviation controllers with one interface:
``reset()`` and ``predict(obs, deterministic=True) -> (action, state)`` (the
Stable-Baselines3 signature), for one observation ``(n_obs,)`` or a batch ``(N, n_obs)``.

* :class:`ZeroController` - open loop, the reference every score is measured against;
* :class:`PIDController` - PID on the measured lift with anti-windup, gains tuned
  against the reduced-order model (:func:`gustenv.control.tuning.tune_pid`);
* :class:`PreviewFeedforward` - command from the previewed gust through a least-squares
  inverse of the ROM's gust-to-lift and command-to-lift channels (an FIR filter on the
  gust ``P`` samples ahead to ``M`` samples behind, using the delay the preview buys);
* :class:`LQGController` - LQR on the ROM state augmented with the actuator state and the
  previewed gust samples (the H2-optimal preview controller of the linear model), with a
  steady-state Kalman filter on the measured ``c_l`` and ``c_m``; the command is the first
  move of the same LQ problem solved over a receding horizon with the actuator's rate and
  position limits as constraints (:mod:`gustenv.control.constrained`), which is the linear
  law wherever the limits are inactive (:func:`gustenv.control.tuning.design_lqg`).

References
----------
B. D. O. Anderson and J. B. Moore, *Optimal Control: Linear Quadratic Methods* (1990),
Ch. 3 (discrete LQR), Ch. 8 (Kalman filter); M. Tomizuka, "Optimal continuous finite
preview problem", IEEE TAC 20(3), 1975 (preview control as LQR on a shift register).
"""

from __future__ import annotations

import numpy as np
import scipy.linalg as sla

from .plant import Plant

__all__ = [
    "ZeroController",
    "PIDController",
    "PreviewFeedforward",
    "LQGController",
]


def _batch(obs) -> tuple[np.ndarray, bool]:
    o = np.asarray(obs, dtype=np.float64)
    single = o.ndim == 1
    return (o[None, :] if single else o), single


def _out(action: np.ndarray, single: bool) -> tuple[np.ndarray, None]:
    a = np.clip(action, -1.0, 1.0).astype(np.float32)
    return (a[0] if single else a), None


class ZeroController:
    """Open loop: zero command on every actuator.

    Parameters
    ----------
    n_act : int
        Number of actuators (action size) [-].
    """

    def __init__(self, n_act: int = 1):
        self.n_act = int(n_act)

    def reset(self) -> None:
        """Nothing to reset."""

    def predict(self, obs, state=None, episode_start=None, deterministic: bool = True):
        """Zero action(s), shape ``(n_act,)`` or ``(N, n_act)``."""
        o, single = _batch(obs)
        return _out(np.zeros((o.shape[0], self.n_act)), single)


class PIDController:
    """PID on the measured lift coefficient, commanding the first actuator.

    ``action = -(kp c_l + ki sum(c_l) dT + kd d(c_l)/dT)`` in normalised command units,
    with ``dT`` the control period in chords travelled and the derivative low-pass
    filtered over ``derivative_filter`` samples. Anti-windup by conditional integration:
    the integral is frozen while the command is saturated in the direction the error
    drives it.

    Parameters
    ----------
    plant : Plant
        The env's linear plant (observation layout, sample time).
    kp, ki, kd : float
        Gains [per unit c_l, per (c_l chord), per (c_l / chord)].
    derivative_filter : float, optional
        Time constant of the derivative filter [samples].
    """

    def __init__(self, plant: Plant, kp: float, ki: float, kd: float, derivative_filter=2.0):
        self.layout = plant.layout
        self.n_act = plant.n_act
        self.dT = plant.T / plant.spc
        self.kp, self.ki, self.kd = float(kp), float(ki), float(kd)
        self.alpha = 1.0 / (1.0 + derivative_filter)
        self.reset()

    def reset(self) -> None:
        """Clear the integral and derivative states (call at each episode start)."""
        self._i = None

    def predict(self, obs, state=None, episode_start=None, deterministic: bool = True):
        """Action(s) for the observation(s)."""
        o, single = _batch(obs)
        cl = self.layout.cl(o)
        if self._i is None or self._i.shape != cl.shape:
            self._i = np.zeros_like(cl)
            self._prev = cl.copy()
            self._d = np.zeros_like(cl)
        raw_d = (cl - self._prev) / self.dT
        self._d = self._d + self.alpha * (raw_d - self._d)
        self._prev = cl.copy()
        trial = self._i + cl * self.dT
        u = -(self.kp * cl + self.ki * trial + self.kd * self._d)
        saturated = (np.abs(u) > 1.0) & (np.sign(u) == -np.sign(cl))
        self._i = np.where(saturated, self._i, trial)
        u = -(self.kp * cl + self.ki * self._i + self.kd * self._d)
        action = np.zeros((o.shape[0], self.n_act))
        action[:, 0] = u
        return _out(action, single)


class _GustRegister:
    """Gust ``w/U`` at the leading edge from ``k - past`` to ``k + P`` samples, rebuilt from
    the preview sensors (the farthest one fills the register, nearer ones overwrite)."""

    def __init__(self, layout, past: int = 0):
        self.layout = layout
        self.offsets = np.rint(layout.preview_offsets).astype(int)
        self.P = int(self.offsets.max()) if self.offsets.size else 0
        self.past = int(past)
        self.g = None

    def reset(self) -> None:
        self.g = None

    def update(self, obs: np.ndarray) -> np.ndarray:
        """Shift in this sample's readings; returns ``(N, past + P + 1)``, index ``past`` = now."""
        n = obs.shape[0]
        if self.g is None or self.g.shape[0] != n:
            self.g = np.zeros((n, self.past + self.P + 1))
        else:
            self.g[:, :-1] = self.g[:, 1:]
            self.g[:, -1] = 0.0
        if self.offsets.size:
            self.g[:, self.past + self.offsets] = self.layout.preview(obs)
        return self.g


class PreviewFeedforward:
    """Feed-forward from the previewed gust: ``c_k = sum_j h_j w_{k+j}``, ``j = -M .. P``.

    Parameters
    ----------
    plant : Plant
        The env's linear plant.
    taps : numpy.ndarray
        FIR coefficients for ``j = -M .. P`` (see :func:`gustenv.control.tuning.design_feedforward`)
        [rad of command per unit w/U].
    past : int
        ``M`` [samples].
    """

    def __init__(self, plant: Plant, taps: np.ndarray, past: int):
        self.plant = plant
        self.n_act = plant.n_act
        self.taps = np.asarray(taps, dtype=float)
        self.register = _GustRegister(plant.layout, past)
        if self.taps.size != self.register.past + self.register.P + 1:
            raise ValueError(
                f"taps must have {self.register.past + self.register.P + 1} entries, "
                f"got {self.taps.size}"
            )

    def reset(self) -> None:
        """Clear the gust register (call at each episode start)."""
        self.register.reset()

    def predict(self, obs, state=None, episode_start=None, deterministic: bool = True):
        """Action(s) for the observation(s)."""
        o, single = _batch(obs)
        g = self.register.update(o)
        action = np.zeros((o.shape[0], self.n_act))
        action[:, 0] = (g @ self.taps) / self.plant.limits[0]
        return _out(action, single)


class LQGController:
    """LQR on the ROM state, actuator state and previewed gust, with a Kalman filter.

    The augmented state is ``z = [x, p_k, p_{k-1}, w_k .. w_{k+P}]`` and, with
    ``integral=True``, the sum of the measured lift ``s_k`` (integral action, frozen
    while the actuator saturates: conditional-integration anti-windup); the feedback
    ``c_k = -K z_k`` minimises ``sum z^T Q z + c^T R c`` on the linear model
    (:func:`gustenv.control.tuning.design_lqg` builds ``K``, ``Q``, ``R`` and the filter
    gain ``L``). The ROM state is estimated from the measured ``c_l``, ``c_m``.

    Parameters
    ----------
    plant : Plant
        The env's linear plant.
    gain : numpy.ndarray
        LQR gain ``K``, shape ``(n_act, n_z)``.
    filter_gain : numpy.ndarray
        Kalman gain ``L``, shape ``(n_x, 2)``.
    design : dict, optional
        The design weights and figures (reported).
    integral : bool, optional
        Whether ``K`` includes the lift-integral state (last column).
    constrained : ConstrainedPreviewLQ or None, optional
        If given, the command is the first move of the same LQ problem solved over a receding
        horizon with the actuator limits as constraints
        (:class:`~gustenv.control.constrained.ConstrainedPreviewLQ`); it equals ``-K z``
        wherever no limit is active on the horizon. None: the linear law ``-K z``.
    """

    def __init__(
        self, plant: Plant, gain, filter_gain, design=None, integral=False, constrained=None
    ):
        self.plant = plant
        self.n_act = plant.n_act
        self.K = np.asarray(gain)
        self.L = np.asarray(filter_gain)
        self.design = design or {}
        self.integral = bool(integral)
        self.constrained = constrained
        self.register = _GustRegister(plant.layout, 0)
        self.reset()

    def reset(self) -> None:
        """Start from rest: zero state estimate, empty gust register and lift integral."""
        self.register.reset()
        self._xpred = None
        self._s = None
        self._plans: list = []

    def predict(self, obs, state=None, episode_start=None, deterministic: bool = True):
        """Action(s) for the observation(s)."""
        pl = self.plant
        o, single = _batch(obs)
        n = o.shape[0]
        g = self.register.update(o)
        p = pl.layout.positions(o) * pl.limits
        rate = pl.layout.rates(o) * pl.rate_limits
        pprev = p - rate * pl.T
        if self._xpred is None or self._xpred.shape[0] != n:
            self._xpred = np.zeros((n, pl.nx))
        y = np.stack([pl.layout.cl(o), pl.layout.cm(o)], axis=1)
        w0 = g[:, 0]
        feed = p @ (pl.D_pos + pl.D_rate).T - pprev @ pl.D_rate.T + w0[:, None] * pl.D_gust[None]
        yhat = self._xpred @ pl.C.T + feed
        x = self._xpred + (y - yhat) @ self.L.T
        parts = [x, p, pprev, g]
        if self.integral:
            if self._s is None or self._s.shape[0] != n:
                self._s = np.zeros(n)
            parts.append(self._s[:, None])
        z = np.concatenate(parts, axis=1)
        if self.constrained is None:
            c = -z @ self.K.T
        else:
            if len(self._plans) != n:
                self._plans = [None] * n
            c = np.empty((n, self.n_act))
            for i in range(n):
                c[i], self._plans[i] = self.constrained.first_move(z[i], p[i], self._plans[i])
        if self.integral:
            saturated = np.any(np.abs(c) >= pl.limits, axis=1) | np.any(
                np.abs(pl.layout.rates(o)) > 0.98, axis=1
            )
            if self.constrained is not None:
                # the plan's first move at its rate bound: the rate limit is active
                rho = self.constrained.rho[: self.n_act]
                first = np.array([plan[: self.n_act] for plan in self._plans])
                saturated |= np.any(np.abs(first) >= (1.0 - 1e-6) * rho, axis=1)
            self._s = np.where(saturated, self._s, self._s + y[:, 0])
        self._xpred = (
            x @ pl.A.T
            + p @ (pl.B_pos + pl.B_rate).T
            - pprev @ pl.B_rate.T
            + w0[:, None] * pl.B_gust[None]
        )
        return _out(c / pl.limits, single)


def augmented_system(plant: Plant, preview: int, persistence: float = 0.0):
    """The augmented linear model of the preview LQR.

    Parameters
    ----------
    plant : Plant
        The env's linear plant.
    preview : int
        ``P``: gust samples ahead in the register [samples].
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
        ``[c_l, c_m] = Cy z``, shape ``(2, n_z)``.
    """
    nx, na, ng = plant.nx, plant.n_act, preview + 1
    nz = nx + 2 * na + ng
    az = np.zeros((nz, nz))
    bz = np.zeros((nz, na))
    ix, ip, iq, ig = 0, nx, nx + na, nx + 2 * na
    az[ix:ip, ix:ip] = plant.A
    az[ix:ip, ip:iq] = plant.B_pos + plant.B_rate
    az[ix:ip, iq:ig] = -plant.B_rate
    az[ix:ip, ig] = plant.B_gust
    az[ip:iq, ip:iq] = np.diag(plant.lag)
    bz[ip:iq] = np.diag(1.0 - plant.lag)
    az[iq:ig, ip:iq] = np.eye(na)
    az[ig : ig + ng - 1, ig + 1 : ig + ng] = np.eye(ng - 1)
    az[ig + ng - 1, ig + ng - 1] = persistence
    ez = np.zeros(nz)
    ez[-1] = 1.0
    cy = np.zeros((2, nz))
    cy[:, ix:ip] = plant.C
    cy[:, ip:iq] = plant.D_pos + plant.D_rate
    cy[:, iq:ig] = -plant.D_rate
    cy[:, ig] = plant.D_gust
    return az, bz, ez, cy


def lqr_gain(az, bz, q, r, return_riccati: bool = False):
    """Discrete LQR gain ``K = (R + B^T X B)^-1 B^T X A`` from the Riccati solution ``X``.

    Anderson and Moore (1990), Sec. 3.3. Returns ``K`` ``(n_u, n_z)``, and ``X``
    ``(n_z, n_z)`` too with ``return_riccati=True``.
    """
    x = sla.solve_discrete_are(az, bz, q, r)
    k = np.linalg.solve(r + bz.T @ x @ bz, bz.T @ x @ az)
    return (k, x) if return_riccati else k
