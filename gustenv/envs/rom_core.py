"""The batched reduced-order simulation shared by the single env (``fidelity="rom"``) and
the native vector env: ``N`` airfoils advanced in one numpy operation per control step.

State (``N`` rows): the ROM state ``x`` (``(N, n_x)``), the previous ROM input vector, the
actuator positions, the gust of each episode tabulated once at reset, the step counters. The ROM
(:mod:`gustenv.rom`) is sampled at the control period, so one env step is one state-space update

``x_{k+1} = A x_k + B u_k``, ``y_{k+1} = C x_{k+1} + D u_{k+1}``,

whose input ``u`` holds, for every solver step of the period, what the full solver would see:
each surface's position at the solver-step boundaries (the exact actuator trajectory inside the
period, so a rate limit that engages or a surface that reverses mid-period is represented
exactly) and the gust's leading-edge cell averages (:mod:`gustenv.gusts.sampling`).
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from gustenv.envs.config import GustEnvConfig
from gustenv.envs.reward import (
    CL_SCALE,
    CM_SCALE,
    DCP_SCALE,
    OBS_BOUND,
    UPWASH_SCALE,
    air_data_values,
    reward_terms,
)
from gustenv.envs.structure import StructureView
from gustenv.gusts import GustField
from gustenv.gusts.sampling import boundary_cells, interpolate_cells
from gustenv.kinematics.actuator import actuator_step_batch

__all__ = ["RomCore", "rom_spec", "plant_model", "observation_count", "SURFACE_CHANNELS"]

#: ROM input channel of each control surface
SURFACE_CHANNELS = {"flap": "flap", "camber": "camber", "pitch": "pitch"}


def rom_spec(config: GustEnvConfig):
    """The :class:`~gustenv.rom.RomSpec` of an env configuration.

    The clamped airfoil's ROM is sampled at the control period. With a structure the
    aerodynamic ROM is sampled at the solver step, with the pitch axis at the elastic axis and
    the channels the coupling needs (:func:`gustenv.aeroelastic.rom.coupled_rom`).
    """
    from gustenv.rom import RomSpec

    taps = tuple((np.arange(config.n_taps) + 0.5) / config.n_taps) if config.n_taps else ()
    if config.structure is not None:
        from gustenv.aeroelastic.rom import aero_spec

        return aero_spec(
            config.structure,
            config.mach,
            n_panels=config.n_panels,
            dt=config.dt,
            hinge=config.hinge,
            taps=taps,
            channels=("pitch", "plunge", SURFACE_CHANNELS[config.actuator], "gust"),
        )
    return RomSpec(
        mach=config.mach,
        n_panels=config.n_panels,
        dt=config.dt,
        steps_per_sample=config.control_period,
        hinge=config.hinge,
        pivot=config.pitch_pivot,
        taps=taps,
    )


def observation_count(config: GustEnvConfig) -> int:
    """Length of the observation: loads, actuator states, preview, taps (and sensors)."""
    n_act = len(config.surfaces)
    n = 2 + 2 * n_act + len(config.preview_distances) + config.n_taps
    if config.structure is not None:
        n += len(config.accelerometers) + 2
    if config.air_data:
        n += 2
    return n


def plant_model(config: GustEnvConfig, aero=None):
    """The linear model the ROM core steps: the airfoil's ROM or the coupled aeroelastic ROM.

    Parameters
    ----------
    config : GustEnvConfig
        The configuration.
    aero : gustenv.rom.ReducedOrderModel, optional
        The aerodynamic ROM of :func:`rom_spec` (default: from the cache, identified if needed).

    Returns
    -------
    gustenv.rom.ReducedOrderModel or gustenv.aeroelastic.rom.CoupledModel
        Sampled at the control period; ``matrices``, ``input_slice(channel)`` and ``outputs``
        (names) are what the core uses. The coupled model is reduced by balanced truncation
        unless ``config.reduction_tolerance`` is None.
    """
    from gustenv.rom import load

    if aero is None:
        aero = load(rom_spec(config))
    if config.structure is None:
        return aero
    from gustenv.aeroelastic.rom import coupled_rom

    model = coupled_rom(config.section, aero, config.speed_index).lifted(config.control_period)
    if config.reduction_tolerance is not None:
        model = model.reduced(config.reduction_tolerance)
    return model


class RomCore:
    """``N`` gust-load-alleviation episodes on the reduced-order model.

    Parameters
    ----------
    config : GustEnvConfig
        The env configuration (shared by all ``N`` airfoils).
    num_envs : int
        ``N`` [-].
    model : optional
        The model, :func:`plant_model` of ``config`` by default.
    """

    def __init__(self, config: GustEnvConfig, num_envs: int, model=None):
        if model is None:
            model = plant_model(config)
        self.config = config
        self.model = model
        self.num_envs = int(num_envs)
        a, b, c, d = model.matrices
        # one product per step: [x, u] @ [A^T; B^T]
        self._abt = np.ascontiguousarray(np.vstack([a.T, b.T]))
        self._ct = np.ascontiguousarray(c.T)
        self._dt = np.ascontiguousarray(d.T)
        self.surfaces = config.surfaces
        n_act = len(self.surfaces)
        q = config.control_period
        self._q = q
        # input columns of each surface's positions at the q solver-step boundaries
        self._surface_cols = [model.input_slice(SURFACE_CHANNELS[s]) for s in self.surfaces]
        self._gust_cols = model.input_slice("gust")
        self._n_inputs = b.shape[1]
        pitch = [s == "pitch" for s in self.surfaces]
        deg = math.radians
        self.position_limits = np.array(
            [deg(config.pitch_limit_deg if p else config.flap_limit_deg) for p in pitch]
        )
        self.rate_limits = np.array(
            [deg(config.pitch_rate_limit_deg if p else config.flap_rate_limit_deg) for p in pitch]
        )
        self.time_constants = np.array(
            [config.pitch_time_constant if p else config.flap_time_constant for p in pitch]
        )
        flight = config.flight
        self.airspeed = flight.airspeed
        self.seconds_per_chord = flight.seconds_per_chord
        self.control_dt = config.control_dt
        self.solver_dt = config.solver_dt_seconds
        self.dynamic_pressure = flight.dynamic_pressure
        self.max_steps = config.max_episode_steps
        # the gust table holds the leading edge's cell averages at every solver-step boundary;
        # a sensor d chords upstream reads the table d c / (U dt) boundaries ahead
        chords_per_boundary = self.solver_dt / self.seconds_per_chord
        self._offsets = np.concatenate([[0.0], np.asarray(config.preview_distances, float)])
        self._offsets = self._offsets / chords_per_boundary
        # one period more than the episode: the vector env may step once past the end (autoreset)
        self._table_len = (self.max_steps + 1) * q + int(math.ceil(self._offsets.max())) + 2
        self.scales = (CL_SCALE, CM_SCALE, UPWASH_SCALE, DCP_SCALE)
        self._air_data = np.asarray(air_data_values(config)) if config.air_data else None
        self._reward = reward_terms
        self.n_taps = config.n_taps
        outputs = tuple(model.outputs)
        self._taps_cols = slice(len(outputs) - config.n_taps, len(outputs))
        self.structure = StructureView(config) if config.structure is not None else None
        if self.structure is not None:
            self._state_cols = [outputs.index(n) for n in ("xi", "alpha", "xi_rate", "alpha_rate")]
            self._acc_cols = [outputs.index("xi_acc"), outputs.index("alpha_acc")]
        n_obs = observation_count(config)
        high = np.full(n_obs, OBS_BOUND)
        high[2 : 2 + 2 * n_act] = 1.0
        self.obs_high = high
        n, nx = self.num_envs, a.shape[0]
        self._nx = nx
        # x is the state before the next control period's inputs. It lives in the first nx
        # columns of one of two buffers [x, u] (N, nx + n_inputs); the period's inputs u are
        # written into the other columns, and the product [x, u] [A^T; B^T] goes straight into
        # the other buffer's x columns (no concatenation, no temporaries). The products keep
        # this airfoil-major layout: the state-major one ([A B] [x; u], airfoils as columns) is
        # faster for large N but sums in another order (not bit-identical).
        self._xu = [np.zeros((n, nx + b.shape[1])), np.zeros((n, nx + b.shape[1]))]
        self._cur = 0
        self._gust_start_state = b[:, self._gust_cols.stop - 1].copy()
        self.y = np.zeros((n, c.shape[0]))
        self.positions = np.zeros((n, n_act))
        self.rates = np.zeros((n, n_act))
        self.commands = np.zeros((n, n_act))
        self.steps = np.zeros(n, dtype=np.int64)
        # the gust tables, stored boundary-major (L, N): sub-environments that are at the same
        # step (all of them, unless episodes ended at different steps) read one contiguous run
        self._table_t = np.zeros((self._table_len, n))
        self.clipped = np.zeros(n, dtype=np.int64)
        self.position_hits = np.zeros(n, dtype=np.int64)
        self.rate_hits = np.zeros(n, dtype=np.int64)
        self.sensor_values = np.zeros((n, self._offsets.size))
        self.gusts: list[GustField | None] = [None] * n
        self.scenario_names = [""] * n
        #: ``scenario_names`` as an object array ``(N,)`` (the vector env's info entry)
        self.scenario_array = np.array(self.scenario_names, dtype=object)
        self._init_batch_constants()

    def _init_batch_constants(self) -> None:
        """Index arrays and actuator constants of the batched step (derived, not state)."""
        n, q = self.num_envs, self._q
        self._row_base = np.arange(n, dtype=np.int64)  # flat index: boundary * N + airfoil
        self._period_cols = np.arange(q, dtype=np.int64) * n
        self._sensor_pos = np.empty((n, self._offsets.size))
        self._sq: dict[str, np.ndarray] | None = None
        # the actuators' constants of kinematics.actuator.actuator_step_batch, evaluated once
        # on arrays of its shapes (so that every element is the same number it computes); the
        # fast path covers lagged actuators with finite rate limits (every config default)
        shape = (n, len(self.surfaces))
        tau = np.broadcast_to(self.time_constants, shape)
        r = np.broadcast_to(self.rate_limits, shape)
        self._fast_actuator = bool(np.all(self.time_constants > 0.0)) and bool(
            np.all(np.isfinite(self.rate_limits))
        )
        if self._fast_actuator:
            self._act_linear = r * tau
            self._act_rdt = r * self.solver_dt
            self._act_decay = np.exp(-self.solver_dt / np.where(tau > 0.0, tau, 1.0))
            self._act_tau = np.ascontiguousarray(tau)
            self._act_r = np.ascontiguousarray(r)

    @property
    def table(self) -> np.ndarray:
        """Gust cell averages ``w_g/U`` of every airfoil at the solver-step boundaries of its
        episode, ``(N, L)`` (a view of the boundary-major storage)."""
        return self._table_t.T

    @property
    def x(self) -> np.ndarray:
        """ROM states before the next control period's inputs, ``(N, n_x)`` (a view)."""
        return self._xu[self._cur][:, : self._nx]

    @x.setter
    def x(self, value) -> None:
        self._xu[self._cur][:, : self._nx] = value

    def __getstate__(self) -> dict[str, Any]:
        state = self.__dict__.copy()
        for key in [k for k in state if k.startswith(("_act_", "_row_base", "_period_cols"))]:
            del state[key]
        del state["_sensor_pos"], state["_sq"]
        return state

    def __setstate__(self, state: dict[str, Any]) -> None:
        self.__dict__.update(state)
        self._init_batch_constants()

    # ------------------------------------------------------------------ episodes
    def reset_env(self, i: int, gust: GustField, name: str) -> None:
        """Start episode of airfoil ``i`` in undisturbed flow with the given gust."""
        cells = np.asarray(
            boundary_cells(gust, self.airspeed, self.solver_dt, self._table_len), dtype=float
        )
        self._table_t[:, i] = cells
        # the state before the first period: the period before the start, everything at rest
        # except the gust cell around the start (boundary 0, the last column of that period),
        # which the first solver step already sees
        self.x[i] = self._gust_start_state * cells[0]
        self.y[i] = 0.0
        self.positions[i] = self.rates[i] = self.commands[i] = 0.0
        self.steps[i] = 0
        self.clipped[i] = self.position_hits[i] = self.rate_hits[i] = 0
        # (from the new row itself: reading a row back from the boundary-major table is slow)
        self.sensor_values[i] = self._sample_sensors(np.array([i]), cells[None, :])[0]
        self.gusts[i] = gust
        self.scenario_names[i] = name
        self.scenario_array[i] = name
        self._sq = None

    def _sample_sensors(self, rows, tables=None) -> np.ndarray:
        """Gust ``w_g/U`` at the leading edge and the preview points, ``(len(rows), 1 + P)``
        (from ``tables``, ``(len(rows), L)``, if given: those rows of :attr:`table`)."""
        pos = (self.steps[rows, None] * self._q).astype(float) + self._offsets[None, :]
        return interpolate_cells(self.table[rows] if tables is None else tables, pos)

    def _sample_all_sensors(self) -> np.ndarray:
        """:meth:`_sample_sensors` of every airfoil: the same arithmetic as
        :func:`~gustenv.gusts.sampling.interpolate_cells`, gathering from the flat table."""
        pos = self._sensor_pos
        np.multiply(self.steps[:, None], self._q, out=pos, casting="unsafe")
        pos += self._offsets
        last = self._table_len - 1
        np.clip(pos, 0.0, float(last), out=pos)
        i0 = np.floor(pos).astype(np.int64)
        np.minimum(i0, max(last - 1, 0), out=i0)
        frac = pos - i0
        n = self.num_envs
        i0 *= n
        i0 += self._row_base[:, None]
        flat = self._table_t.reshape(-1)
        lo = flat[i0]
        i0 += n  # the next boundary: i0 + 1 <= last, as i0 <= last - 1 above
        hi = flat[i0]
        hi -= lo
        hi *= frac
        hi += lo
        return hi

    # ------------------------------------------------------------------ stepping
    def step(self, actions: np.ndarray, autoreset: np.ndarray | None = None) -> None:
        """Advance all airfoils one control step with held commands.

        Parameters
        ----------
        actions : numpy.ndarray
            Normalised commands in [-1, 1] (clipped), shape ``(N, n_act)``, finite.
        autoreset : numpy.ndarray, optional
            Boolean mask ``(N,)`` of the airfoils that the caller resets right after this
            step (the vector env's next-step autoreset): they may be stepped once past the
            end of their episode, and their result is discarded.

        Raises
        ------
        RuntimeError
            If an airfoil outside ``autoreset`` has reached ``max_episode_steps``: its gust
            table ends there; call :meth:`reset_env` (the env's ``reset()``) first.
        """
        over = self.steps >= self.max_steps
        if autoreset is not None:
            over &= ~np.asarray(autoreset, dtype=bool)
        if np.any(over):
            raise RuntimeError(
                f"airfoil(s) {np.flatnonzero(over).tolist()} reached the end of their episode "
                f"({self.max_steps} control steps); call reset() (RomCore.reset_env) before "
                "stepping them again"
            )
        clipped = np.clip(actions, -1.0, 1.0)
        self.clipped += np.any(clipped != actions, axis=1)
        self.commands = clipped * self.position_limits
        q, nx = self._q, self._nx
        xu = self._xu[self._cur]
        x, u = xu[:, :nx], xu[:, nx:]
        if self._fast_actuator:
            p, pos_hit, rate_hit = self._actuator_period(u)
        else:
            p = self.positions
            pos_hit = np.zeros(p.shape, dtype=bool)
            rate_hit = np.zeros(p.shape, dtype=bool)
            for i in range(q):
                p, pos_lim, rate_lim = actuator_step_batch(
                    p,
                    self.commands,
                    self.solver_dt,
                    self.position_limits,
                    self.rate_limits,
                    self.time_constants,
                )
                pos_hit |= pos_lim
                rate_hit |= rate_lim
                for j, cols in enumerate(self._surface_cols):
                    u[:, cols.start + i] = p[:, j]
        # the mean rate over the control step, (p_k - p_{k-1}) / T (the full env reports the same)
        self.rates = (p - self.positions) / self.control_dt
        self.positions = p
        self.position_hits += np.any(pos_hit, axis=1)
        self.rate_hits += np.any(rate_hit, axis=1)
        # the gust cells of the period's q solver steps, boundaries steps * q + 1 ... + q
        first = self.steps * q + 1
        first *= self.num_envs
        first += self._row_base
        u[:, self._gust_cols] = self._table_t.reshape(-1)[first[:, None] + self._period_cols]
        self.steps += 1
        self.sensor_values = self._sample_all_sensors()
        y = x @ self._ct
        y += u @ self._dt
        self.y = y
        self._sq = None
        nxt = 1 - self._cur
        np.matmul(xu, self._abt, out=self._xu[nxt][:, :nx])
        self._cur = nxt

    def _actuator_period(self, u: np.ndarray):
        """The ``q`` solver steps of :func:`~gustenv.kinematics.actuator.actuator_step_batch`
        with held commands, for lagged actuators with finite rate limits, bit for bit: the
        positions at the solver-step boundaries go into their input columns of ``u``.

        Returns the end positions ``(N, n_act)`` [rad] and whether the position / rate limit was
        active in any of the solver steps, ``(N, n_act)`` bool each.
        """
        dt = self.solver_dt
        limit = self.position_limits
        command = self.commands
        # the same operations as actuator_step_batch, the step-invariant ones hoisted
        target = np.clip(command, -limit, limit)
        pos_hit = np.abs(command) >= limit
        linear, decay = self._act_linear, self._act_decay
        p = self.positions
        rate_hit = np.zeros(p.shape, dtype=bool)
        # the positions at the q boundaries, written into u once (one pass over its rows)
        boundary = np.empty((self._q,) + p.shape)
        for i in range(self._q):
            error = target - p
            distance = np.abs(error)
            sign = np.where(error >= 0.0, 1.0, -1.0)
            rate_limited = (distance > 0.0) & (distance >= linear)
            remaining = distance * decay
            if rate_limited.any():
                r, tau = self._act_r, self._act_tau
                with np.errstate(invalid="ignore", divide="ignore", over="ignore"):
                    saturated_time = np.where(rate_limited, (distance - linear) / r, 0.0)
                    limited = np.where(
                        saturated_time >= dt,
                        distance - self._act_rdt,
                        linear * np.exp(-(dt - saturated_time) / tau),
                    )
                remaining = np.where(rate_limited, limited, remaining)
                rate_hit |= rate_limited
            remaining *= sign
            p = np.subtract(target, remaining, out=boundary[i])
        for j, cols in enumerate(self._surface_cols):
            u[:, cols] = boundary[:, :, j].T
        return p.copy(), pos_hit, rate_hit

    # ------------------------------------------------------------------ outputs
    @property
    def cl(self) -> np.ndarray:
        """Lift coefficients, ``(N,)``."""
        return self.y[:, 0]

    @property
    def cm(self) -> np.ndarray:
        """Quarter-chord moment coefficients (nose-up), ``(N,)``."""
        return self.y[:, 1]

    @property
    def ch(self) -> np.ndarray:
        """Hinge moment coefficients, ``(N,)``."""
        return self.y[:, 2]

    def load_time(self) -> np.ndarray:
        """Time of the loads: the midpoint of the last solver step of the period [s], ``(N,)``.

        (The model's outputs are those of the last solver step of each control period.)
        """
        dt_s = self.control_dt / self.config.control_period
        return np.where(self.steps > 0, (self.steps * self.config.control_period - 0.5) * dt_s, 0.0)

    def observations(self, rngs=None, rows=None) -> np.ndarray:
        """Scaled float32 observations ``(N, n_obs)``.

        Noise (``observation_noise``) is drawn from ``rngs[i]`` for the airfoils selected by
        the boolean mask ``rows`` (all by default); the other rows carry no noise.
        """
        cl_s, cm_s, up_s, dcp_s = self.scales
        n_act = len(self.surfaces)
        # the scaled parts written side by side into one buffer (the layout of the observation)
        obs = np.empty((self.num_envs, self.obs_high.size))
        np.divide(self.y[:, 0:1], cl_s, out=obs[:, 0:1])
        np.divide(self.y[:, 1:2], cm_s, out=obs[:, 1:2])
        k = 2 + n_act
        np.divide(self.positions, self.position_limits, out=obs[:, 2:k])
        np.divide(self.rates, self.rate_limits, out=obs[:, k : k + n_act])
        k += n_act
        n_prev = self.sensor_values.shape[1] - 1
        np.divide(self.sensor_values[:, 1:], up_s, out=obs[:, k : k + n_prev])
        k += n_prev
        if self.n_taps:
            np.divide(self.y[:, self._taps_cols], dcp_s, out=obs[:, k : k + self.n_taps])
            k += self.n_taps
        if self.structure is not None:
            n_struct = len(self.config.accelerometers) + 2
            obs[:, k : k + n_struct] = self.structure.observation(self.structural_quantities())
            k += n_struct
        if self.config.air_data:
            obs[:, k:] = self._air_data
        noise = self.config.observation_noise
        if noise > 0.0:
            draw = np.ones(self.num_envs, bool) if rows is None else np.asarray(rows, bool)
            eps = np.zeros_like(obs)
            for i in np.flatnonzero(draw):
                eps[i] = rngs[i].standard_normal(obs.shape[1])
            obs = obs + noise * eps
        np.clip(obs, -self.obs_high, self.obs_high, out=obs)
        return obs.astype(np.float32)

    def structural_quantities(self) -> dict[str, np.ndarray] | None:
        """The elastic sections' physical quantities (:class:`StructureView`), or None."""
        if self.structure is None:
            return None
        # evaluated once per step (and after a reset): the reward, the end flags, the
        # observation and the info all read the same numbers; never modified in place
        if self._sq is None:
            self._sq = self.structure.quantities(
                self.y[:, self._state_cols], self.y[:, self._acc_cols]
            )
        return self._sq

    def reward_terms(self, terminated: np.ndarray) -> dict[str, np.ndarray]:
        """Named reward terms, each ``(N,)``; their sum is the reward."""
        sq = self.structural_quantities()
        return self._reward(
            self.config,
            self.y[:, 0],
            self.y[:, 1],
            self.positions / self.position_limits,
            self.rates / self.rate_limits,
            terminated,
            None if sq is None else sq["bending_coefficient"],
            None if sq is None else sq["torsion_coefficient"],
            self._kinetic_loads(sq),
        )

    def _kinetic_loads(self, sq):
        """The kinetic load coefficients of the reward (``reward_kinetic > 0``), or None."""
        if sq is None or not self.config.reward_kinetic > 0.0:
            return None
        return self.structure.kinetic_loads(sq)

    def end_flags(self) -> tuple[np.ndarray, np.ndarray]:
        """``(terminated, truncated)``, each ``(N,)`` bool."""
        limit = self.config.cl_limit
        terminated = (
            np.abs(self.y[:, 0]) > limit if limit is not None else np.zeros(self.num_envs, bool)
        )
        if self.structure is not None:
            terminated = terminated | self.structure.exceeded(self.structural_quantities())
        truncated = ~terminated & (self.steps >= self.max_steps)
        return terminated, truncated

    def info_arrays(self) -> dict[str, Any]:
        """Physical quantities of every airfoil as arrays ``(N,)`` (or ``(N, n_act)``)."""
        c = self.config.chord
        q = self.dynamic_pressure
        time_s = self.load_time()
        return {
            "time_s": time_s,
            "chords_traveled": time_s / self.seconds_per_chord,
            "cl": self.y[:, 0].copy(),
            "cm": self.y[:, 1].copy(),
            "ch": self.y[:, 2].copy(),
            "lift_per_span": q * c * self.y[:, 0],
            "moment_per_span": q * c * c * self.y[:, 1],
            "hinge_moment_per_span": q * c * c * self.y[:, 2],
            "gust_le_mps": self.sensor_values[:, 0] * self.airspeed,
            "actuator_position": self.positions.copy(),
            "actuator_rate": self.rates.copy(),
            "actuator_command": self.commands.copy(),
            "clipped_actions": self.clipped.copy(),
            "position_limit_hits": self.position_hits.copy(),
            "rate_limit_hits": self.rate_hits.copy(),
            **(self.structural_quantities() or {}),
        }
