"""The reduced-order simulation of ONE airfoil, for the single env's step (``fidelity="rom"``).

:class:`~gustenv.envs.rom_core.RomCore` advances ``N`` airfoils with whole-array numpy
operations; for ``N = 1`` the cost of a step is the fixed overhead of some 150 small numpy
calls (the actuator alone, ``actuator_step_batch`` on ``(1, n_act)`` arrays, is half of it).
:class:`SingleRomCore` is the same simulation written for one airfoil: the actuator, the
counters, the sensor interpolation, the reward and the observation in Python floats, and only
the state-space update as numpy matrix products. Its numbers are those of ``RomCore`` **bit for
bit** (``tests/envs/test_bit_identity.py`` and the vector env's single-env equality test):

* every scalar operation is the IEEE double operation that the corresponding numpy ufunc
  applies element by element (``+ - * /``, ``abs``, ``min``/``max`` for ``clip``), in the same
  order;
* the exponential of the actuator's lag, ``exp(-dt / tau)``, is computed once with
  ``numpy.exp`` (numpy's own SIMD ``exp`` may differ from ``math.exp`` in the last bit), and
  ``numpy.exp`` also evaluates the rare rate-limited transition step;
* ``x**2`` of the reward is ``x * x``, which is what numpy evaluates for an array squared;
* the state-space update ``y = x C^T + u D^T``, ``x' = [x, u] [A^T; B^T]`` is the same numpy
  expression on ``(1, n)`` rows of the same matrices (the same BLAS calls), ``[x, u]`` held in
  two preallocated rows, the product written into the other one's ``x`` (as ``RomCore``'s
  double buffers).

The reference for every formula is :mod:`gustenv.envs.rom_core` (and
:func:`gustenv.kinematics.actuator.actuator_step_batch`, :func:`gustenv.envs.reward.reward_terms`,
:class:`gustenv.envs.structure.StructureView`, :func:`gustenv.gusts.sampling.interpolate_cells`).
"""

from __future__ import annotations

import math
import operator

import numpy as np

from gustenv.envs.config import GustEnvConfig
from gustenv.envs.reward import (
    CL_SCALE,
    CM_SCALE,
    DCP_SCALE,
    OBS_BOUND,
    UPWASH_SCALE,
    air_data_values,
)
from gustenv.envs.rom_core import SURFACE_CHANNELS, observation_count, plant_model
from gustenv.envs.structure import StructureView
from gustenv.gusts import GustField
from gustenv.gusts.sampling import boundary_cells

__all__ = ["SingleRomCore"]


class SingleRomCore:
    """One gust-load-alleviation episode on the reduced-order model, stepped with low overhead.

    Parameters
    ----------
    config : GustEnvConfig
        The env configuration (``fidelity="rom"``).
    model : optional
        The model, :func:`~gustenv.envs.rom_core.plant_model` of ``config`` by default.

    Attributes
    ----------
    y : numpy.ndarray
        Model outputs of the last step, ``(n_y,)`` (``c_l``, ``c_m``, ``c_h``, ..., taps).
    positions, rates, commands : list of float
        Actuator positions [rad] at the end of the step, mean rates over it [rad/s], commands
        [rad], one per surface.
    steps : int
        Control steps taken in the episode.
    clipped, position_hits, rate_hits : int
        Counters of the episode (as :class:`~gustenv.envs.rom_core.RomCore`'s).
    sensor_values : list of float
        Gust ``w_g/U`` at the leading edge and the preview points [rad].
    """

    def __init__(self, config: GustEnvConfig, model=None):
        if model is None:
            model = plant_model(config)
        self.config = config
        self.model = model
        a, b, c, d = model.matrices
        # the same matrices, laid out as RomCore's
        self._abt = np.ascontiguousarray(np.vstack([a.T, b.T]))
        self._ct = np.ascontiguousarray(c.T)
        self._dt = np.ascontiguousarray(d.T)
        self.surfaces = config.surfaces
        q = config.control_period
        self._q = q
        self._n_inputs = b.shape[1]
        self._surface_start = [model.input_slice(SURFACE_CHANNELS[s]).start for s in self.surfaces]
        self._gust_cols = model.input_slice("gust")
        pitch = [s == "pitch" for s in self.surfaces]
        deg = math.radians
        self.position_limits = [
            deg(config.pitch_limit_deg if p else config.flap_limit_deg) for p in pitch
        ]
        self.rate_limits = [
            deg(config.pitch_rate_limit_deg if p else config.flap_rate_limit_deg) for p in pitch
        ]
        self.time_constants = [
            float(config.pitch_time_constant if p else config.flap_time_constant) for p in pitch
        ]
        flight = config.flight
        self.airspeed = flight.airspeed
        self.seconds_per_chord = flight.seconds_per_chord
        self.control_dt = config.control_dt
        self.solver_dt = config.solver_dt_seconds
        self.max_steps = config.max_episode_steps
        # actuator constants of actuator_step_batch: tau > 0 uses the lag, exp(-dt/tau) by numpy
        dt = self.solver_dt
        self._lag_decay = []
        for tau in self.time_constants:
            safe_tau = np.array([tau if tau > 0.0 else 1.0])
            self._lag_decay.append(float(np.exp(-dt / safe_tau)[0]))
        # r tau: the distance below which the lag alone moves the surface (the same product
        # as _actuator's)
        self._linear = [
            r * tau for r, tau in zip(self.rate_limits, self.time_constants, strict=True)
        ]
        # per surface: its first input column, position limit, tau, rate limit, r tau, lag decay
        self._surface_constants = list(
            zip(
                self._surface_start,
                self.position_limits,
                self.time_constants,
                self.rate_limits,
                self._linear,
                self._lag_decay,
                strict=True,
            )
        )
        # sensor offsets in solver-step boundaries (leading edge first), as RomCore's
        chords_per_boundary = self.solver_dt / self.seconds_per_chord
        offsets = np.concatenate([[0.0], np.asarray(config.preview_distances, float)])
        offsets = offsets / chords_per_boundary
        self._offsets = offsets.tolist()
        self._table_len = (self.max_steps + 1) * q + int(math.ceil(offsets.max())) + 2
        self._table: list[float] = []
        self._table_bounds = (-1, -1.0, 0)  # last index, as a float, last interval's start
        self._table_array = np.zeros(self._table_len)
        outputs = tuple(model.outputs)
        self.n_taps = config.n_taps
        self._taps_cols = slice(len(outputs) - config.n_taps, len(outputs))
        self.structure = StructureView(config) if config.structure is not None else None
        if self.structure is not None:
            self._state_cols = [outputs.index(n) for n in ("xi", "alpha", "xi_rate", "alpha_rate")]
            self._acc_cols = [outputs.index("xi_acc"), outputs.index("alpha_acc")]
            self._state_of = operator.itemgetter(*self._state_cols)
            self._acc_of = operator.itemgetter(*self._acc_cols)
        n_obs = observation_count(config)
        high = np.full(n_obs, OBS_BOUND)
        high[2 : 2 + 2 * len(self.surfaces)] = 1.0
        self._high_list = high.tolist()
        self._low_list = [-v for v in self._high_list]
        self._gust_start_state = b[:, self._gust_cols.stop - 1].copy()
        # reward weights
        self._w = (
            -config.reward_cl,
            -config.reward_cm,
            -config.reward_effort,
            -config.reward_rate,
            -config.reward_bending,
            -config.reward_torsion,
            -config.termination_penalty,
        )
        # the kinetic term's weight, when the reward has it (reward_kinetic > 0)
        self._w_kinetic = -config.reward_kinetic if config.reward_kinetic > 0.0 else None
        self._noise = config.observation_noise
        self._air_data = air_data_values(config) if config.air_data else None
        self._cl_limit = config.cl_limit
        self.gust: GustField | None = None
        # the state and the step's inputs side by side, [x, u] (1, n_x + n_u), in two buffers:
        # the product [x, u] [A^T; B^T] is written into the other one's x (no concatenation).
        # The input columns that no surface and no gust writes stay 0, as in a fresh u.
        self._nx = nx = a.shape[0]
        self._buffers = [np.zeros((1, nx + self._n_inputs)) for _ in range(2)]
        self._make_views()
        self._current = 0
        self.y = np.zeros(c.shape[0])
        self._y_list = self.y.tolist()
        self.reset_state()

    def _make_views(self) -> None:
        """Per buffer: ``[x, u]``, its ``x`` and ``u`` parts and the row of ``u``."""
        nx = self._nx
        self._views = [(xu, xu[:, :nx], xu[:, nx:], xu[0, nx:]) for xu in self._buffers]

    def __getstate__(self) -> dict:
        state = self.__dict__.copy()
        del state["_views"]  # views do not survive a copy as views; rebuilt from the buffers
        return state

    def __setstate__(self, state: dict) -> None:
        self.__dict__.update(state)
        self._make_views()

    # ------------------------------------------------------------------ episodes
    def reset_state(self) -> None:
        """Everything at rest, counters 0 (the state before :meth:`reset`)."""
        n_act = len(self.surfaces)
        self.positions = [0.0] * n_act
        self.rates = [0.0] * n_act
        self.commands = [0.0] * n_act
        self.steps = 0
        self.clipped = self.position_hits = self.rate_hits = 0
        self.sensor_values = [0.0] * len(self._offsets)

    def reset(self, gust: GustField) -> None:
        """Start an episode in undisturbed flow with the given gust (as ``RomCore.reset_env``)."""
        table = boundary_cells(gust, self.airspeed, self.solver_dt, self._table_len)
        self._table_array = table
        self._table = table.tolist()
        last = len(self._table) - 1
        self._table_bounds = (last, float(last), max(last - 1, 0))
        self.x = (self._gust_start_state * table[0])[None, :]
        self.y = np.zeros(self.y.shape)
        self._y_list = self.y.tolist()
        self.reset_state()
        self.sensor_values = self._sample_sensors()
        self.gust = gust

    def _sample_sensors(self) -> list[float]:
        """Gust ``w_g/U`` at the leading edge and the preview points (``interpolate_cells``)."""
        table = self._table
        last, top, i_max = self._table_bounds
        base = float(self.steps * self._q)
        out = []
        for off in self._offsets:
            pos = base + off
            if pos < 0.0:
                pos = 0.0
            elif pos > top:
                pos = top
            i0 = math.floor(pos)
            if i0 > i_max:
                i0 = i_max
            frac = pos - i0
            lo = table[i0]
            i1 = i0 + 1 if i0 < last else last
            out.append(lo + frac * (table[i1] - lo))
        return out

    # ------------------------------------------------------------------ stepping
    def _actuator(self, j: int, p0: float, command: float) -> tuple[float, bool, bool]:
        """One solver step of surface ``j`` (``actuator_step_batch`` for one actuator)."""
        limit = self.position_limits[j]
        target = min(max(command, -limit), limit)
        position_limited = abs(command) >= limit
        error = target - p0
        distance = abs(error)
        sign = 1.0 if error >= 0.0 else -1.0
        tau = self.time_constants[j]
        r = self.rate_limits[j]
        dt = self.solver_dt
        if tau > 0.0:
            linear = r * tau
            rate_limited = distance > 0.0 and distance >= linear
            if rate_limited:
                saturated_time = (distance - linear) / r if math.isfinite(r) else 0.0
                if saturated_time >= dt:
                    remaining = distance - r * dt
                else:
                    decay = np.exp(np.array([-(dt - saturated_time) / tau]))[0]
                    remaining = linear * float(decay)
            else:
                remaining = distance * self._lag_decay[j]
        else:
            rate_limited = distance > 0.0 and math.isfinite(r)
            remaining = distance - min(distance, r * dt)
        return target - sign * remaining, position_limited, rate_limited

    def step(self, action: list[float]) -> None:
        """Advance one control step with held commands.

        Parameters
        ----------
        action : list of float
            Finite normalised commands, one per surface; clipped to [-1, 1].

        Raises
        ------
        RuntimeError
            If the episode has reached ``max_episode_steps`` (its gust table ends there).
        """
        if self.steps >= self.max_steps:
            raise RuntimeError(
                f"the airfoil reached the end of its episode ({self.max_steps} control steps); "
                "call reset() before stepping it again"
            )
        # clipped to [-1, 1] and scaled to the limits (loops: a comprehension's own frame costs
        # more than its work for one or two surfaces on Python 3.11)
        limits = self.position_limits
        commands = []
        was_clipped = False
        for v, lim in zip(action, limits, strict=True):
            c = min(max(v, -1.0), 1.0)
            if c != v:
                was_clipped = True
            commands.append(c * lim)
        if was_clipped:
            self.clipped += 1
        self.commands = commands
        q = self._q
        # this step's inputs go into the current [x, u] buffer, the new state into the other
        xu, x, u, row = self._views[self._current]
        pos_hit = rate_hit = False
        start = self.positions
        dt = self.solver_dt
        new = []
        for j, p in enumerate(start):
            command = commands[j]
            col, limit, tau, r, linear, decay = self._surface_constants[j]
            # the command is held: its clipped value and the position limit flag are fixed
            target = min(max(command, -limit), limit)
            if abs(command) >= limit:
                pos_hit = True
            for i in range(q):
                error = target - p
                distance = abs(error)
                if tau > 0.0 and error != 0.0 and distance < linear:
                    # the lag without the rate limit (the common case), inline
                    if error >= 0.0:
                        p = target - distance * decay
                    else:
                        p = target - -1.0 * (distance * decay)
                elif tau > 0.0 and error != 0.0 and (distance - linear) / r >= dt:
                    # at the rate limit for the whole step (r is finite here: distance is
                    # at least r tau), inline: _actuator's saturated branch
                    remaining = distance - r * dt
                    if error >= 0.0:
                        p = target - remaining
                    else:
                        p = target - -1.0 * remaining
                    rate_hit = True
                else:
                    p, _, rate_lim = self._actuator(j, p, command)
                    rate_hit = rate_hit or rate_lim
                row[col + i] = p
            new.append(p)
        control_dt = self.control_dt
        rates = []
        for p0, p1 in zip(start, new, strict=True):
            rates.append((p1 - p0) / control_dt)
        self.rates = rates
        self.positions = new
        self.position_hits += pos_hit
        self.rate_hits += rate_hit
        first = self.steps * q + 1
        row[self._gust_cols] = self._table_array[first : first + q]
        self.steps += 1
        self.sensor_values = self._sample_sensors()
        y = x @ self._ct + u @ self._dt
        # [x, u] [A^T; B^T] (np.hstack of the two rows, as before: the same product)
        self._current = other = 1 - self._current
        np.matmul(xu, self._abt, out=self._views[other][1])
        self.y = y[0]
        self._y_list = self.y.tolist()

    @property
    def x(self) -> np.ndarray:
        """The model state after the last step, ``(1, n_x)`` (a view of the current buffer)."""
        return self._views[self._current][1]

    @x.setter
    def x(self, value: np.ndarray) -> None:
        self._views[self._current][1][...] = value

    # ------------------------------------------------------------------ outputs
    @property
    def cl(self) -> float:
        """Lift coefficient of the last step [-]."""
        return self._y_list[0]

    @property
    def cm(self) -> float:
        """Quarter-chord moment coefficient (nose up) of the last step [-]."""
        return self._y_list[1]

    @property
    def ch(self) -> float:
        """Hinge moment coefficient of the last step [-]."""
        return self._y_list[2]

    def load_time(self) -> float:
        """Time of the loads: the midpoint of the last solver step of the period [s]."""
        if self.steps > 0:
            dt_s = self.control_dt / self.config.control_period
            return (self.steps * self.config.control_period - 0.5) * dt_s
        return 0.0

    def taps(self) -> np.ndarray:
        """The pressure taps' ``dcp`` of the last step, ``(n_taps,)``."""
        return self.y[self._taps_cols]

    def structural_quantities(self) -> dict[str, np.ndarray] | None:
        """The section's quantities as :meth:`StructureView.quantities` gives them, ``(1,)``."""
        if self.structure is None:
            return None
        y = self.y[None, :]
        return self.structure.quantities(y[:, self._state_cols], y[:, self._acc_cols])

    def structure_scalars(self) -> dict[str, float | list[float]] | None:
        """The section's quantities for one airfoil: floats, and ``acceleration_up`` a list.

        The arithmetic of :meth:`StructureView.quantities`, element by element.
        """
        s = self.structure
        if s is None:
            return None
        y = self._y_list
        return s.scalars(self._state_of(y), self._acc_of(y))

    def end_flags(self, sq: dict | None) -> tuple[bool, bool]:
        """``(terminated, truncated)`` of the last step (``sq``: :meth:`structure_scalars`)."""
        limit = self._cl_limit
        terminated = limit is not None and abs(self._y_list[0]) > limit
        if sq is not None and self.structure.exceeded_scalars(sq):
            terminated = True
        truncated = (not terminated) and self.steps >= self.max_steps
        return terminated, truncated

    def reward_terms(self, terminated: bool, sq: dict | None) -> dict[str, float]:
        """Named reward terms (:func:`~gustenv.envs.reward.reward_terms`), summing to the reward."""
        w_cl, w_cm, w_effort, w_rate, w_bending, w_torsion, w_end = self._w
        cl = self._y_list[0] / CL_SCALE
        cm = self._y_list[1] / CM_SCALE
        effort = rate = None
        for p, lim in zip(self.positions, self.position_limits, strict=True):
            v = p / lim
            effort = v * v if effort is None else effort + v * v
        for r, lim in zip(self.rates, self.rate_limits, strict=True):
            v = r / lim
            rate = v * v if rate is None else rate + v * v
        terms = {
            "cl": w_cl * (cl * cl),
            "cm": w_cm * (cm * cm),
            "effort": w_effort * effort,
            "rate": w_rate * rate,
        }
        if sq is not None:
            bending = sq["bending_coefficient"] / CL_SCALE
            torsion = sq["torsion_coefficient"] / CM_SCALE
            terms["bending"] = w_bending * (bending * bending)
            terms["torsion"] = w_torsion * (torsion * torsion)
            if self._w_kinetic is not None:
                plunge, pitch = self.structure.kinetic_loads(sq)
                plunge, pitch = plunge / CL_SCALE, pitch / CM_SCALE
                terms["kinetic"] = self._w_kinetic * (plunge * plunge + pitch * pitch)
        terms["termination"] = w_end if terminated else 0.0
        return terms

    def observation(self, rng: np.random.Generator, sq: dict | None) -> np.ndarray:
        """The scaled float32 observation (noise from ``rng``), as ``RomCore.observations``."""
        y = self._y_list
        values = [y[0] / CL_SCALE, y[1] / CM_SCALE]
        for p, lim in zip(self.positions, self.position_limits, strict=True):
            values.append(p / lim)
        for r, lim in zip(self.rates, self.rate_limits, strict=True):
            values.append(r / lim)
        sensors = self.sensor_values
        for k in range(1, len(sensors)):
            values.append(sensors[k] / UPWASH_SCALE)
        if self.n_taps:
            values += (self.y[self._taps_cols] / DCP_SCALE).tolist()
        if sq is not None:
            values += self.structure.observation_scalars(sq)
        if self._air_data is not None:
            values += self._air_data
        noise = self._noise
        if noise > 0.0:  # obs + noise * eps, element by element
            eps = rng.standard_normal(len(values)).tolist()
            values = [v + noise * e for v, e in zip(values, eps, strict=True)]
        # np.clip(obs, -high, high) (finite values: max then min), then the float32 cast
        # that astype applies (the same C cast of each double)
        out = []
        for v, hi, low in zip(values, self._high_list, self._low_list, strict=True):
            out.append(hi if v > hi else low if v < low else v)
        return np.array(out, dtype=np.float32)
