"""The linear plant the model-based controllers are designed on: the env's reduced-order
model with its linear actuator lag, the observation layout, and a batched closed-loop
simulator on the ROM used for tuning.

Sample ``k`` (control period ``T``): the observation holds ``c_l``, ``c_m``, the actuator
positions ``p_k`` and mean rates ``(p_k - p_{k-1})/T``, and the gust ``w/U`` at the
preview sensors. A command ``c_k`` moves the actuator, without saturation, as
``p_{k+1} = a p_k + (1 - a) c_k`` with ``a = exp(-T/tau)`` (exact for the first-order lag).
The ROM is ``x_{k+1} = A x_k + B u_k``, ``y_k = C x_k + D u_k`` with
``u_k = [p_k, rate_k c/U, w_k]`` on its channels (see :mod:`gustenv.envs.rom_core`).

The design code (:mod:`gustenv.control.design`, :mod:`gustenv.control.tuning`) and the runtime
controllers use only the attributes listed in :class:`Plant` (state-space matrices at the control
period, input and output names, actuator model, observation layout), never the airfoil model
behind them: another plant (e.g. an elastic section) provides the same attributes.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass

import numpy as np

__all__ = ["Plant", "ObservationLayout"]


@dataclass(frozen=True)
class ObservationLayout:
    """Where things are in the env observation, and their scales.

    Attributes
    ----------
    n_act : int
        Number of actuators.
    preview_offsets : numpy.ndarray
        Preview sensor positions ahead of the leading edge in samples, ``(P,)``.
    cl_scale, cm_scale, upwash_scale : float
        Observation scales (observed = value / scale).
    load_index : int, optional
        Observation entry of the primary load (:meth:`load`): 0 (``c_l``, the clamped
        airfoil) or that of the plunge strain (the elastic section).
    load_scale : float or None, optional
        Primary load per unit of that entry; None: ``cl_scale``.
    """

    n_act: int
    preview_offsets: np.ndarray
    cl_scale: float
    cm_scale: float
    upwash_scale: float
    load_index: int = 0
    load_scale: float | None = None

    def cl(self, obs: np.ndarray) -> np.ndarray:
        """Lift coefficient, ``(N,)``."""
        return obs[:, 0] * self.cl_scale

    def cm(self, obs: np.ndarray) -> np.ndarray:
        """Quarter-chord moment coefficient, ``(N,)``."""
        return obs[:, 1] * self.cm_scale

    def positions(self, obs: np.ndarray) -> np.ndarray:
        """Actuator positions as fractions of their limits, ``(N, n_act)``."""
        return obs[:, 2 : 2 + self.n_act]

    def rates(self, obs: np.ndarray) -> np.ndarray:
        """Actuator rates as fractions of their rate limits, ``(N, n_act)``."""
        return obs[:, 2 + self.n_act : 2 + 2 * self.n_act]

    def load(self, obs: np.ndarray) -> np.ndarray:
        """The primary load, positive like the lift, ``(N,)``: ``c_l`` on the clamped airfoil,
        the upward bending load coefficient ``-K_h h / (q c)`` on the elastic section."""
        scale = self.cl_scale if self.load_scale is None else self.load_scale
        return obs[:, self.load_index] * scale

    def preview(self, obs: np.ndarray) -> np.ndarray:
        """Gust ``w/U`` at the preview sensors, ``(N, P)``."""
        start = 2 + 2 * self.n_act
        return obs[:, start : start + self.preview_offsets.size] * self.upwash_scale


class Plant:
    """The env's linear model for controller design: the clamped airfoil's ROM or the elastic
    section's coupled ROM (:func:`gustenv.envs.rom_core.plant_model`), with the actuators.

    Parameters
    ----------
    config : GustEnvConfig
        The env configuration.
    model : optional
        Its model, :func:`~gustenv.envs.rom_core.plant_model` of ``config`` by default (from
        the cache, identified if needed). With a structure the default is the **unreduced**
        coupled ROM (``reduction_tolerance=None``), not the reduced one the envs step: the
        designs regularise in the model's coordinates (``1e-8 I`` in the Kalman filter's
        process noise, ``1e-12 I`` in the LQ weights), so on the reduced model's other
        coordinates the LQG would change by more than the reduction changes the plant
        (measured: 0.15 % of J on ``flutter-suppression``, against trajectories within
        3.5e-6 of the peaks for the same commands). The oracle poses its QP on the env's own,
        reduced model.

    Attributes
    ----------
    A, C : numpy.ndarray
        Plant state matrix ``(n_x, n_x)`` and output matrix of ``[c_l, c_m]`` ``(2, n_x)``.
    B_pos, B_rate : numpy.ndarray
        Input matrices of the actuator positions [per rad] and of the rates as position
        differences over one sample, ``(p_k - p_{k-1})`` [per rad], ``(n_x, n_act)``.
    B_gust, B_gust_next : numpy.ndarray
        Input vectors of the gust ``w/U`` at the leading edge now (``w_k``) and one sample
        ahead (``w_{k+1}``, zero without a preview), ``(n_x,)``.
    D_pos, D_rate, D_gust, D_gust_next : numpy.ndarray
        Feed-through to ``[c_l, c_m]``, ``(2, n_act)``, ``(2, n_act)``, ``(2,)``, ``(2,)``.
    C_load, D_load_pos, D_load_rate, D_load_gust, D_load_gust_next : numpy.ndarray
        The same for the loads the controllers reduce (rows :attr:`load_names`): ``c_l``,
        ``c_m`` on the clamped airfoil; on the elastic section the upward bending and the
        torsion load coefficients ``-K_h h / (q c)`` and ``K_alpha alpha / (q c^2)``.
    load_weights : numpy.ndarray
        LQ weights of the squared loads, ``(2,)``: ``(1 / 0.03^2, 0.1 / CM_SCALE^2)`` on the
        clamped airfoil; on the elastic section ``(1, rho (CL_SCALE / CM_SCALE)^2) / 0.03^2``
        with ``rho = reward_torsion / reward_bending``, the reward's ratio.
    C_kinetic, D_kinetic_pos, D_kinetic_rate, D_kinetic_gust, D_kinetic_gust_next : numpy.ndarray
        The same for the kinetic load coefficients of the reward's "kinetic" term
        (:meth:`gustenv.envs.structure.StructureView.kinetic_loads`), ``m omega_h h_dot / (q
        c)`` and ``I_alpha omega_alpha alpha_dot / (q c^2)``: two rows on the elastic
        section, none (shape ``(0, ...)``) on the clamped airfoil.
    input_names, output_names : tuple of str
        The actuated surfaces (columns of ``B_pos``) and the measured outputs (rows of ``C``).
    load_names : tuple of str
        The loads (rows of ``C_load``).
    n_act : int
        Number of actuators.
    T : float
        Control period [s].
    spc : float
        Seconds per chord travelled, ``c / U`` [s].
    limits, rate_limits : numpy.ndarray
        Actuator position [rad] and rate [rad/s] limits, ``(n_act,)``.
    time_constants : numpy.ndarray
        Actuator lag time constants [s] (0: no lag), ``(n_act,)``.
    lag : numpy.ndarray
        ``a = exp(-T / tau)`` (0 without lag), ``(n_act,)``.
    layout : ObservationLayout
        The observation layout and scales.
    """

    output_names = ("cl", "cm")

    def __init__(self, config, model=None):
        from gustenv.envs.reward import CL_SCALE, CM_SCALE, UPWASH_SCALE
        from gustenv.envs.rom_core import SURFACE_CHANNELS, observation_count, plant_model

        self.config = config
        if model is None:
            if config.structure is not None and config.reduction_tolerance is not None:
                # the unreduced coupled ROM (class docstring, "model")
                config_full = dataclasses.replace(config, reduction_tolerance=None)
                model = plant_model(config_full)
            else:
                model = plant_model(config)
        self.model = model
        a, b, c, d = self.model.matrices
        # output rows: measured (c_l, c_m) and loads (see the class docstring)
        meas = np.zeros((2, c.shape[0]))
        meas[0, 0] = meas[1, 1] = 1.0
        load_index, load_scale = 0, None
        # the kinetic loads of the reward's "kinetic" term (elastic section; none clamped)
        kinetic = np.zeros((0, c.shape[0]))
        if config.structure is None:
            self.load_names = ("cl", "cm")
            loads = meas
        else:
            from gustenv.envs.structure import PLUNGE_SCALE, StructureView

            view = StructureView(config)
            outputs = tuple(self.model.outputs)
            self.load_names = ("bending_up", "torsion")
            loads = np.zeros((2, c.shape[0]))
            loads[0, outputs.index("xi")] = -view.bending_coefficient * view.semichord
            loads[1, outputs.index("alpha")] = view.torsion_coefficient
            kinetic = view.kinetic_rows(outputs)
            # the plunge strain h / (PLUNGE_SCALE b), second to last entry of the observation
            load_index = observation_count(config) - 2
            load_scale = -view.bending_coefficient * PLUNGE_SCALE * view.semichord
            # the reward's ratio of the torsion to the bending weight (equal if either is 0)
            ratio = (
                config.reward_torsion / config.reward_bending
                if config.reward_bending > 0 and config.reward_torsion > 0
                else 1.0
            )
            self.load_weights = np.array([1.0, ratio * (CL_SCALE / CM_SCALE) ** 2]) / 0.03**2
        if config.structure is None:
            self.load_weights = np.array([1.0 / 0.03**2, 0.1 / CM_SCALE**2])
        self.A, self.C = a, meas @ c
        self.C_load = loads @ c
        self.C_kinetic = kinetic @ c
        self.surfaces = config.surfaces
        self.input_names = tuple(self.surfaces)
        self.n_act = len(self.surfaces)
        flight = config.flight
        self.T = config.control_dt
        self.spc = flight.seconds_per_chord
        deg = math.radians
        pitch = [s == "pitch" for s in self.surfaces]
        self.limits = np.array(
            [deg(config.pitch_limit_deg if p else config.flap_limit_deg) for p in pitch]
        )
        self.rate_limits = np.array(
            [deg(config.pitch_rate_limit_deg if p else config.flap_rate_limit_deg) for p in pitch]
        )
        taus = np.array(
            [config.pitch_time_constant if p else config.flap_time_constant for p in pitch]
        )
        self.time_constants = taus
        self.lag = np.where(taus > 0, np.exp(-self.T / np.where(taus > 0, taus, 1.0)), 0.0)
        # The ROM's input of period k holds each surface's positions at the q solver-step
        # boundaries inside it. Under the linear lag with the command c held over the period,
        # boundary i is lam^i p_{k-1} + (1 - lam^i) c, lam = exp(-dt/tau); eliminating c with
        # p_k = a p_{k-1} + (1 - a) c (a = lam^q) gives w1_i p_k + w0_i p_{k-1}, which is the
        # [p_k, rate_k] form of the design code: B_pos + B_rate = B w1, B_rate = -B w0.
        q = config.control_period
        dt_s = config.solver_dt_seconds
        i = np.arange(1, q + 1)
        b_pos, b_rate, d_pos, d_rate = [], [], [], []
        for s_name, tau, a_lag in zip(self.surfaces, taus, self.lag, strict=True):
            cols = self.model.input_slice(SURFACE_CHANNELS[s_name])
            lam_i = np.exp(-i * dt_s / tau) if tau > 0 else np.zeros(q)
            w1 = (1.0 - lam_i) / (1.0 - a_lag)
            w0 = lam_i - a_lag * w1
            b_pos.append(b[:, cols] @ (w1 + w0))
            b_rate.append(-(b[:, cols] @ w0))
            d_pos.append(d[:, cols] @ (w1 + w0))
            d_rate.append(-(d[:, cols] @ w0))
        self.B_pos, self.B_rate = np.stack(b_pos, axis=1), np.stack(b_rate, axis=1)
        d_pos, d_rate = np.stack(d_pos, axis=1), np.stack(d_rate, axis=1)
        self.D_pos, self.D_rate = meas @ d_pos, meas @ d_rate
        self.D_load_pos, self.D_load_rate = loads @ d_pos, loads @ d_rate
        self.D_kinetic_pos, self.D_kinetic_rate = kinetic @ d_pos, kinetic @ d_rate
        chords_per_sample = self.T / self.spc
        # The gust cells of period k lie between the samples w_{k-1} and w_k (the leading edge
        # at the ends of the period). The design model's register holds w_k .. w_{k+P}: with a
        # preview the cells are w_k + (i/q - 1)(w_{k+1} - w_k), the line through w_k with the
        # slope ahead (second order); without, the cells are held at w_k.
        g = self.model.input_slice("gust")
        offsets = np.asarray(config.preview_distances, float) / chords_per_sample
        if offsets.size and np.rint(offsets).max() >= 1:
            frac = i / q - 1.0
        else:
            frac = np.zeros(q)
        self.B_gust, self.B_gust_next = b[:, g] @ (1.0 - frac), b[:, g] @ frac
        d_gust, d_gust_next = d[:, g] @ (1.0 - frac), d[:, g] @ frac
        self.D_gust, self.D_gust_next = meas @ d_gust, meas @ d_gust_next
        self.D_load_gust, self.D_load_gust_next = loads @ d_gust, loads @ d_gust_next
        self.D_kinetic_gust, self.D_kinetic_gust_next = kinetic @ d_gust, kinetic @ d_gust_next
        self.layout = ObservationLayout(
            n_act=self.n_act,
            preview_offsets=np.asarray(config.preview_distances, float) / chords_per_sample,
            cl_scale=CL_SCALE,
            cm_scale=CM_SCALE,
            upwash_scale=UPWASH_SCALE,
            load_index=load_index,
            load_scale=load_scale,
        )

    @property
    def nx(self) -> int:
        """ROM states."""
        return self.A.shape[0]
