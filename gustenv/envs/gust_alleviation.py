"""The gust-load-alleviation environment: a thin airfoil in a convected gust, controlled by
a trailing-edge flap, a morphing camber mode and/or pitch.

The physics core (:mod:`gustenv.solver`, :mod:`gustenv.gusts`, :mod:`gustenv.kinematics`) knows
nothing of reinforcement learning; this module adapts it to Gymnasium. The aerodynamic model is a
swappable object with ``reset()`` and ``step(incidence) -> StepLoads`` (:class:`AeroModel`), made
by :func:`make_aero_model` from the config's ``fidelity``.
"""

from __future__ import annotations

import math
from collections import deque
from typing import Any, Protocol

import gymnasium as gym
import numpy as np
from gymnasium import spaces

from gustenv.envs._checks import real_action, reset_options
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
from gustenv.envs.rom_core import observation_count
from gustenv.envs.scenarios import Scenario, draw_scenario, scenario_list
from gustenv.envs.structure import StructureView
from gustenv.gusts import GustField
from gustenv.gusts.sampling import boundary_cells, interpolate_cells, panel_means
from gustenv.kinematics import MODES, Actuator
from gustenv.solver import CompressibleUVLM, StepLoads

__all__ = [
    "GustAlleviationEnv",
    "AeroModel",
    "FullAeroModel",
    "make_aero_model",
    "CL_SCALE",
    "CM_SCALE",
    "UPWASH_SCALE",
    "DCP_SCALE",
    "OBS_BOUND",
    "reward_terms",
]

#: control steps kept for the lift history of the rendering
_HISTORY = 400
#: solver steps of gust panel means tabulated at once by the full-fidelity env
_GUST_BLOCK = 256


def _sum_of_squares(values: list[float]) -> float:
    """``v_0^2 + v_1^2 + ...`` added left to right (``numpy.sum`` of up to 7 entries)."""
    total = 0.0
    for v in values:
        total = total + v * v
    return total


def _has_antiderivative(gust: GustField) -> bool:
    """Whether the gust's means come from its antiderivative (element by element)."""
    return gust._antiderivative(np.zeros(1)) is not None


#: action dtypes of the single env's fast path (other inputs, other byte orders included,
#: take the general checks)
_FLOAT32 = np.dtype(np.float32)
_FLOAT64 = np.dtype(np.float64)


# ---------------------------------------------------------------------- aerodynamic models
class AeroModel(Protocol):
    """What the env needs of an aerodynamic model (the full UVLM now, a ROM later).

    Attributes
    ----------
    control_points : numpy.ndarray
        ``x/c`` where the incidence is given, shape ``(n,)`` [-].
    """

    control_points: np.ndarray

    def reset(self) -> None:
        """Return to the undisturbed state at time 0."""

    def step(self, incidence: np.ndarray) -> StepLoads:
        """Advance one solver step; ``incidence`` (n,) [rad] at the step midpoint."""


class FullAeroModel:
    """The compressible UVLM (:class:`~gustenv.solver.CompressibleUVLM`) as an env model.

    Parameters
    ----------
    mach : float
        Mach number [-].
    n_panels : int
        Chordwise panels [-].
    dt : float
        Time step [chords travelled].
    hinge : float
        Hinge ``x_h/c`` of the hinge moment [-].
    """

    def __init__(self, mach: float, n_panels: int, dt: float, hinge: float):
        self._solver = CompressibleUVLM(mach, n_panels, dt, hinge=hinge)
        self.control_points = self._solver.control_points

    def reset(self) -> None:
        """Return to the undisturbed state at time 0."""
        self._solver.reset()

    def step(self, incidence: np.ndarray) -> StepLoads:
        """Advance one solver step.

        Parameters
        ----------
        incidence : numpy.ndarray
            Effective incidence at the control points at the step midpoint, ``(n,)`` [rad].

        Returns
        -------
        StepLoads
            Loads at the step midpoint.
        """
        return self._solver.step(incidence)

    def step_unchecked(self, incidence: np.ndarray) -> StepLoads:
        """:meth:`step` for a finite float64 ``(n,)`` incidence, unchecked (the env's)."""
        return self._solver.step_unchecked(incidence)

    def advance_unchecked(self, incidence: np.ndarray) -> None:
        """:meth:`step_unchecked` without the loads (the same state afterwards)."""
        self._solver.advance_unchecked(incidence)


class FullAeroelasticModel:
    """The section coupled to the UVLM (:class:`~gustenv.aeroelastic.CoupledSection`) as an env
    model: each step also moves the structure, whose state and accelerations it keeps.

    Parameters
    ----------
    config : GustEnvConfig
        A configuration with a ``structure`` (its section, speed index, lattice, step, hinge).
    """

    def __init__(self, config: GustEnvConfig):
        from gustenv.aeroelastic import CoupledSection

        self._sim = CoupledSection(
            config.section,
            config.mach,
            config.speed_index,
            config.n_panels,
            config.dt,
            hinge=config.hinge,
        )
        self.control_points = self._sim.solver.control_points
        self._minv = np.linalg.inv(config.section.mass_matrix())
        self._kc = np.hstack(config.section.stiffness_damping(config.speed_index))
        self._moved = False  # whether a step was taken since the reset (else at rest)

    @property
    def acceleration(self) -> np.ndarray:
        """``(xi'', alpha'')`` at the end of the last step, from the equations of motion with
        its force, ``(2,)`` (zeros at rest); computed when read."""
        if not self._moved:
            return np.zeros(2)
        sim = self._sim
        return self._minv @ (sim.force - self._kc @ sim.state)

    @property
    def state(self) -> np.ndarray:
        """``(xi, alpha, xi', alpha')`` at the end of the last step, ``(4,)``."""
        return self._sim.state

    def reset(self) -> None:
        """Undisturbed flow, the structure at rest."""
        self._sim.reset()
        self._moved = False

    def step(self, incidence: np.ndarray) -> StepLoads:
        """One coupled solver step (flap and gust incidence in, the motion added inside)."""
        out = self._sim.step(incidence)
        self._moved = True
        return out.loads

    def step_unchecked(self, incidence: np.ndarray) -> StepLoads:
        """:meth:`step` for a finite float64 ``(n,)`` incidence, unchecked (the env's)."""
        loads = self._sim.step_unchecked(incidence)
        self._moved = True
        return loads

    def advance_unchecked(self, incidence: np.ndarray) -> None:
        """:meth:`step_unchecked` without the loads (the same state afterwards)."""
        self._sim.advance_unchecked(incidence)
        self._moved = True


def make_aero_model(config: GustEnvConfig) -> AeroModel:
    """The aerodynamic model selected by ``config.fidelity``.

    Parameters
    ----------
    config : GustEnvConfig
        Configuration (fidelity, Mach number, panels, time step, hinge).

    Returns
    -------
    AeroModel
        A fresh model in its undisturbed state.
    """
    if config.fidelity == "full":
        if config.structure is not None:
            return FullAeroelasticModel(config)
        return FullAeroModel(config.mach, config.n_panels, config.dt, config.hinge)
    raise ValueError(f"fidelity must be one of ('full',), got {config.fidelity!r}")


# ---------------------------------------------------------------------- the env
class GustAlleviationEnv(gym.Env[np.ndarray, np.ndarray]):
    r"""
    ## Description

    A thin airfoil (chord `c` [m]) flies at Mach `M` and altitude `h` (ISA) through a vertical gust
    frozen in the air and convected at the airspeed `U`. The unsteady compressible aerodynamics
    are those of the compressible unsteady vortex-lattice method (Hernandes & Soviero), marched in
    steps of `dt` chords travelled; the agent commands control surfaces once every
    `control_period` solver steps to keep the lift and pitching moment at their undisturbed values
    (0) with little actuator effort. LIDAR-like preview sensors measure the gust at fixed
    distances upstream of the leading edge.

    The surfaces (`actuator`): a plain trailing-edge flap hinged at `x_h` ("flap"), a smooth
    morphing trailing edge of the same extent ("camber", a parabolic arc with no kink whose
    trailing-edge angle is the command), rigid pitch about `x_p` ("pitch"), or flap and pitch
    ("flap+pitch"). Each is driven through an actuator with a first-order lag, a rate limit and a
    position limit (exactly integrated, :class:`~gustenv.kinematics.Actuator`).

    ## Action Space

    `Box(-1, 1, (n_act,), float32)`, one entry per surface (flap before pitch): the position
    command as a fraction of the surface's position limit (`flap_limit_deg`, `pitch_limit_deg`).
    Out-of-range actions are clipped (counted in `info["clipped_actions"]`); a NaN or infinite
    action raises `ValueError`.

    | Num | Action                                | Scale (command = action x scale)     |
    |-----|---------------------------------------|--------------------------------------|
    | 0   | flap / camber command (pitch command) | `flap_limit_deg` (`pitch_limit_deg`) |
    | 1   | pitch command (only "flap+pitch")     | `pitch_limit_deg`                    |

    ## Observation Space

    `Box(low, high, (n_obs,), float32)` with finite bounds, every entry scaled to order 1 and
    clipped to the bounds:

    | Num | Observation                                   | Scaling            | Min | Max |
    |-----|-----------------------------------------------|--------------------|-----|-----|
    | 0   | lift coefficient `c_l` [-]                    | `c_l / 1.0`        | -10 | 10  |
    | 1   | quarter-chord moment `c_m` (nose up) [-]      | `c_m / 0.25`       | -10 | 10  |
    | 2.. | actuator positions [rad], one per surface     | / position limit   | -1  | 1   |
    | ..  | actuator mean rates [rad/s] over the step     | / rate limit       | -1  | 1   |
    | ..  | preview upwash `w_g/U` [-], one per distance  | `(w_g/U) / 0.1`    | -10 | 10  |
    | ..  | `n_taps` pressure taps `dcp(x)` [-]           | `dcp / 2.0`        | -10 | 10  |

    With a `structure` (the elastic section) the observation ends with the section's sensors:
    vertical accelerometers at the chord stations `accelerometers` (up positive, / 9.80665
    m/s^2), the plunge strain `h / (0.1 b)` and the pitch strain `alpha / 0.02` (bounds ±10).
    With `air_data` it ends with the air data: the Mach number `M / 1` and the dynamic pressure
    `q / 10 kPa` (bounds ±10), constant over an episode.

    The preview distances are `preview_distances` chords upstream of the leading edge (default
    0.5, 1 and 2); the taps are equally spaced at `x/c = (i + 1/2) / n_taps` (linear
    interpolation of the panel values). Loads are at the midpoint of the last solver step of the
    control step, actuator state and preview samples at its end. Optional Gaussian noise
    (`observation_noise`, in scaled units) is added before clipping. `env.observation_names`
    lists the entries.

    ## Rewards

    `r = -(w_cl (c_l/1.0)^2 + w_cm (c_m/0.25)^2 + w_effort sum (p_i/p_max,i)^2
    + w_rate sum (r_i/r_max,i)^2) - penalty * terminated`, with the weights `reward_cl`,
    `reward_cm`, `reward_effort`, `reward_rate` and `termination_penalty`. The terms are in
    `info["reward_terms"]` ("cl", "cm", "effort", "rate", "termination"), and sum to the reward.
    With a `structure` two terms are added, "bending" `-w_bending (K_h h / (q c))^2` and
    "torsion" `-w_torsion (K_alpha alpha / (0.25 q c^2))^2` (weights `reward_bending`,
    `reward_torsion`): the squared spring loads, i.e. the strain energy of each spring. With
    `reward_kinetic > 0` (1 in `FlutterSuppression-v0`) the term "kinetic"
    `-w_kinetic ((m omega_h h_dot / (q c))^2 + (I_alpha omega_alpha alpha_dot / (0.25 q c^2))^2)`
    prices the kinetic energy alike, so that with equal weights the structural terms price
    the energy of each degree of freedom (`gustenv.envs.structure`).

    ## Starting State

    Undisturbed flow at rest (no wake), surfaces at 0. The gust of the episode is drawn from
    `np_random` ("train", see `GustDistribution`) or taken from the fixed "validation" / "test"
    sets; discrete gusts start `gust_onset_chords` ahead of the furthest preview sensor. A gust
    can be injected with `reset(options={"gust": gust_field})` (its own timing: t = 0 at reset),
    a fixed scenario picked with `reset(options={"scenario_index": i})`.

    ## Episode End

    Truncation after `max_episode_steps` control steps (`episode_steps`, or
    `episode_duration` [s], default 1.5 s). Termination, only if `cl_limit` is set, when
    `|c_l|` exceeds it during a control step; with a `structure` also when `|h|` exceeds
    `max_plunge` [m] or `|alpha|` exceeds `max_pitch_deg` at the end of a control step.

    Once `step()` has returned `terminated` or `truncated`, the episode is over: a further
    `step()` raises `RuntimeError` ("the episode has ended ...; call reset() before step()")
    and changes nothing, on both fidelities alike; `reset()` starts the next episode. The
    env checks this itself (Gymnasium's `OrderEnforcing` wrapper of `gymnasium.make` only
    checks the first `reset()`). The native vector env instead resets an ended sub-env on
    its next step (next-step autoreset, see `GustAlleviationVectorEnv`).

    ## Arguments

    ```python
    import gymnasium as gym
    from gustenv.envs import GustEnvConfig  # importing gustenv.envs registers the id
    env = gym.make("gustenv/GustAlleviation-v0", mach=0.6, actuator="flap+pitch")
    env = gym.make("gustenv/GustAlleviation-v0", config=GustEnvConfig(n_panels=60))
    ```

    `config` is a `GustEnvConfig`; keyword overrides replace its fields (see `GustEnvConfig` for
    every field, its unit and range). `render_mode` is None, "rgb_array" or "human".

    `info` holds the loads (`cl` up, `cm` about c/4 nose up, `ch` about the hinge, positive
    when it tends to deflect the trailing edge down, as stated in `gustenv.solver.uvlm`;
    `lift_per_span` [N/m], `moment_per_span` and `hinge_moment_per_span` [N m/m] through
    `q = rho U^2 / 2`), `gust_le_mps` (upwash at the
    leading edge [m/s], averaged over one solver step of flight), `time_s` [s] and
    `chords_traveled` of the loads, the actuator state (`actuator_position` [rad] at the end of
    the step, `actuator_rate` [rad/s], its mean over the control step, `actuator_command` [rad]),
    the counters `clipped_actions`, `position_limit_hits` and `rate_limit_hits` (control steps
    during which a limit was active on any surface), `scenario` and, with
    `report_uncontrolled`, `cl_uncontrolled` and `cm_uncontrolled`. With a `structure`:
    `plunge` [m] (down), `pitch` [rad] (nose up, about the elastic axis), `plunge_rate`,
    `pitch_rate`, `plunge_acceleration`, `pitch_acceleration` [m/s, rad/s, m/s^2, rad/s^2],
    the spring loads `bending_per_span` `K_h h` [N/m] and `torsion_per_span` `K_alpha alpha`
    [N m/m], their coefficients `bending_coefficient` `K_h h / (q c)` and
    `torsion_coefficient` `K_alpha alpha / (q c^2)`, and `acceleration_up` [m/s^2] at the
    accelerometers. The registered ids "gustenv/AeroelasticGustAlleviation-v0" and
    "gustenv/FlutterSuppression-v0" fly the reference section (`gustenv.envs.presets`).

    Accuracy of the full solver at the defaults (40 panels, `dt` = 0.025 chords, U dt/h = 1),
    against exact linear theory (`gustenv resolution`: Kussner at M = 0, the exact supersonic
    gust functions at M = 2), in percent of the peak lift: 1-cos gusts 0.6 (H = 4.5 c) and 0.05
    (H = 53.5 c) at M = 0, 0.3 and 0.03 at M = 2; von Karman turbulence 0.8; the sharp-edged
    gust 2.8 (M = 0, at its entry and as the front crosses the trailing edge) and 2.1 (M = 2); a
    vortex 0.25 c from the chord (core 0.1 c) 5.3 (M = 0) and 4.2 (M = 2), 1 c away 2.5 and 1.9,
    largest as the vortex passes the trailing edge. The quarter-chord moment errors are about
    twice these (in percent of the peak leading-edge moment). The 1-cos, turbulence and
    close-vortex errors are first order (they halve with each doubling of `n_panels` at
    U dt/h = 1); the sharp-edged gust's converges like h^(1/2) (2.84, 2.01, 1.43 % at 40, 80,
    160 panels, M = 0), and so does the 1-chord vortex's beyond 80 panels at M = 0. Keep
    U dt/h = 1 (`dt = 1 / n_panels`): at M = 0 a smaller step on the same lattice makes the
    trailing-edge passage worse (at U dt/h =
    0.5 the vortex error is 13.5 %). For vortex encounters within 1 % of the peak lift use
    `n_panels=320, dt=0.003125` (measured 0.7 % at M = 0 and 2 for the closest vortex of the
    "train" draws, 1.5 % and 1.1 % for the moment) with `fidelity="full"`, for evaluation
    rather than training (about 2 s per chord travelled, 150 times the default). No exact reference
    exists for 0 < M < 1 beyond `s = M/(1+M)` chords, so the default M = 0.5 is not covered by
    these figures; the ROM adds its own error against the full solver (`gustenv.envs.accuracy`).

    ## Version History

    * v0: Initial version (full-order compressible UVLM; flap, camber, pitch actuators); the
      elastic section (`structure`) added as an option, the clamped airfoil unchanged.
    """

    metadata = {"render_modes": ["human", "rgb_array"], "render_fps": 30}

    def __init__(
        self,
        config: GustEnvConfig | None = None,
        render_mode: str | None = None,
        **overrides: Any,
    ):
        config = GustEnvConfig.resolve(config, overrides)
        if render_mode is not None and render_mode not in self.metadata["render_modes"]:
            raise ValueError(
                f"render_mode must be None or one of {self.metadata['render_modes']}, "
                f"got {render_mode!r}"
            )
        self.config = config
        self.render_mode = render_mode
        self.flight = config.flight

        # aerodynamics and geometry
        self._rom = config.fidelity == "rom"
        if self._rom:
            from gustenv.envs.rom_single import SingleRomCore
            from gustenv.solver.lattice import Lattice

            # one airfoil of the ROM, stepped in Python floats (RomCore's numbers bit for bit)
            self._core = SingleRomCore(config)
            self._core_uncontrolled = (
                SingleRomCore(config, self._core.model) if config.report_uncontrolled else None
            )
            self._aero = self._aero_uncontrolled = None
            x = Lattice(config.n_panels).control_points
        else:
            self._core = self._core_uncontrolled = None
            self._aero = make_aero_model(config)
            self._aero_uncontrolled = (
                make_aero_model(config) if config.report_uncontrolled else None
            )
            x = np.asarray(self._aero.control_points, dtype=np.float64)
            # the models' unchecked steps where they have one (the env's incidence is finite)
            self._aero_step = getattr(self._aero, "step_unchecked", self._aero.step)
            # the loads of a control step's earlier solver steps are only read by cl_limit
            self._aero_advance = (
                getattr(self._aero, "advance_unchecked", None) if config.cl_limit is None else None
            )
            if self._aero_uncontrolled is not None:
                self._aero_uncontrolled_step = getattr(
                    self._aero_uncontrolled, "step_unchecked", self._aero_uncontrolled.step
                )
                self._aero_uncontrolled_advance = getattr(
                    self._aero_uncontrolled, "advance_unchecked", None
                )
        self._x = x
        self._x_m = x * config.chord  # control points from the leading edge [m]
        # panel edges from the leading edge [m] (equal panels, control points at their middles)
        self._edges_m = np.linspace(0.0, config.chord, x.size + 1)
        self._dt_s = config.solver_dt_seconds
        self._spc = self.flight.seconds_per_chord
        self._airspeed = self.flight.airspeed
        self._q = self.flight.dynamic_pressure
        self._control_dt = config.control_dt
        self._report_uncontrolled = config.report_uncontrolled

        # surfaces: mode shapes f (per rad) and g (per rad/chord), actuators
        self.surfaces = config.surfaces
        modes, actuators, limits = [], [], []
        for name in self.surfaces:
            if name == "pitch":
                mode = MODES["pitch"](config.pitch_pivot)
                act = Actuator(
                    math.radians(config.pitch_limit_deg),
                    math.radians(config.pitch_rate_limit_deg),
                    config.pitch_time_constant,
                )
            else:
                mode = MODES[name](config.hinge)
                act = Actuator(
                    math.radians(config.flap_limit_deg),
                    math.radians(config.flap_rate_limit_deg),
                    config.flap_time_constant,
                )
            modes.append(mode)
            actuators.append(act)
            limits.append(act.position_limit)
        self._modes = tuple(modes)
        self._actuators = tuple(actuators)
        # panel averages of the mode shapes (as the ROM's), per rad and per rad/chord
        shapes = [m.panel_shapes(np.linspace(0.0, 1.0, x.size + 1)) for m in modes]
        self._position_shapes = np.stack([f for f, _ in shapes])  # (n_act, n)
        self._rate_shapes = np.stack([g for _, g in shapes])
        self._limits = np.asarray(limits)
        self._limit_list = self._limits.tolist()
        self._rate_limits = np.asarray([a.rate_limit for a in actuators])
        # per surface: its actuator's unchecked step and mode shapes (the full fidelity's loop)
        self._surface_shapes = tuple(
            (act.advance, self._position_shapes[i], self._rate_shapes[i])
            for i, act in enumerate(actuators)
        )
        n_act = len(self.surfaces)

        # sensors
        self._preview_m = -np.asarray(config.preview_distances, dtype=np.float64) * config.chord
        # preview sensors in solver-step boundaries ahead of the leading edge
        self._preview_offsets = -self._preview_m / (self._airspeed * self._dt_s)
        self._cells = np.zeros(1)
        self._cells_list = [0.0]
        self._preview_list = self._preview_offsets.tolist()
        self._taps = (np.arange(config.n_taps) + 0.5) / config.n_taps if config.n_taps else None
        self._max_steps = config.max_episode_steps

        # spaces
        n_obs = observation_count(config)
        high = np.full(n_obs, OBS_BOUND, dtype=np.float32)
        high[2 : 2 + 2 * n_act] = 1.0
        self.observation_space = spaces.Box(-high, high, dtype=np.float32)
        self.action_space = spaces.Box(-1.0, 1.0, shape=(n_act,), dtype=np.float32)
        self._obs_high = high.astype(np.float64)
        self._obs_high_list = self._obs_high.tolist()
        self._obs_low_list = [-v for v in self._obs_high_list]
        self._air_data = air_data_values(config) if config.air_data else None
        # the elastic section (None: the clamped airfoil)
        self._struct = StructureView(config) if config.structure is not None else None
        self.observation_names = (
            ["cl", "cm"]
            + [f"{s}_position" for s in self.surfaces]
            + [f"{s}_rate" for s in self.surfaces]
            + [f"preview_{d:g}c" for d in config.preview_distances]
            + [f"tap_{t:.3f}" for t in (self._taps if self._taps is not None else [])]
            + (self._struct.observation_names() if self._struct is not None else [])
            + (["mach", "dynamic_pressure"] if config.air_data else [])
        )

        self._renderer = None
        self._cursor = 0
        self._init_episode_state(gust=None, scenario_name="")

    # ------------------------------------------------------------------ state
    def _init_episode_state(self, gust: GustField | None, scenario_name: str) -> None:
        n_act = len(self.surfaces)
        self._gust = gust
        self._scenario_name = scenario_name
        self._k = 0  # solver steps
        self._steps = 0  # control steps
        self._ended = ""  # "terminated" or "truncated" once the episode has ended
        self._sq = self._struct.scalars([0.0] * 4, [0.0] * 2) if self._struct is not None else None
        self._positions = np.zeros(n_act)
        self._rates = np.zeros(n_act)
        self._commands = np.zeros(n_act)
        self._cl = self._cm = self._ch = 0.0
        self._dcp = np.zeros(self._x.size)
        self._load_time = 0.0
        self._gust_le = 0.0
        self._cl_u = self._cm_u = 0.0
        self._clipped = 0
        self._position_hits = 0
        self._rate_hits = 0
        self._history_t: deque[float] = deque(maxlen=_HISTORY)
        self._history_cl: deque[float] = deque(maxlen=_HISTORY)
        self._history_cl_u: deque[float] = deque(maxlen=_HISTORY)
        self._last_frame_time = -math.inf
        # the gust's panel means tabulated ahead (full fidelity, :meth:`_panel_rows`)
        self._gust_block: np.ndarray | None = None
        self._gust_block_start = 0
        self._tabulate_gust = gust is not None and _has_antiderivative(gust)

    def _panel_rows(self, k: int, count: int) -> np.ndarray:
        """Panel means of the gust over solver steps ``k .. k + count - 1`` (at their
        midpoints), ``(count, n)``: ``_panel_upwash`` of those times.

        Tabulated ahead in blocks of :data:`_GUST_BLOCK` solver steps when the gust has an
        antiderivative (every built-in gust): :func:`~gustenv.gusts.sampling.panel_means` is
        then element by element, so a block's rows are bit for bit those of separate calls.
        Other gusts (a user's ``GustField`` averaged by quadrature) are sampled per step.
        """
        dt_s = self._dt_s
        if not self._tabulate_gust:
            return self._panel_upwash((k + np.arange(count) + 0.5) * dt_s)
        start = self._gust_block_start
        block = self._gust_block
        if block is None or k < start or k + count > start + block.shape[0]:
            size = max(_GUST_BLOCK, count)
            self._gust_block = block = self._panel_upwash((k + np.arange(size) + 0.5) * dt_s)
            self._gust_block_start = start = k
        return block[k - start : k - start + count]

    def _panel_upwash(self, t: np.ndarray) -> np.ndarray:
        """Gust w_g/U [rad] averaged over each panel at times t [s], shape ``(len(t), n)``."""
        if self._gust is None:
            return np.zeros((t.size, self._x.size))
        return panel_means(self._gust, self._airspeed, t, self._edges_m)

    def _cells_list_value(self, position: float) -> float:
        """``interpolate_cells`` of the cell table at one fractional boundary index."""
        table = self._cells_list
        last = len(table) - 1
        pos = min(max(position, 0.0), float(last))
        i0 = min(math.floor(pos), max(last - 1, 0))
        lo = table[i0]
        return lo + (pos - i0) * (table[min(i0 + 1, last)] - lo)

    def _sensor_upwash(self, offsets: np.ndarray) -> np.ndarray:
        """Gust w_g/U [rad] read by sensors ``offsets`` boundaries ahead of the leading edge now.

        The same cell table as the ROM's (:func:`~gustenv.gusts.sampling.boundary_cells`),
        so both fidelities observe the same gust.
        """
        return interpolate_cells(self._cells[None, :], self._k + offsets[None, :])[0]

    def _upwash(self, x_m: np.ndarray, t: np.ndarray) -> np.ndarray:
        """Gust w_g/U [rad] at positions x [m] and times t [s] (broadcast)."""
        if self._gust is None:
            return np.zeros(np.broadcast_shapes(x_m.shape, t.shape))
        return np.asarray(self._gust.upwash(x_m, t, self._airspeed)) / self._airspeed

    # ------------------------------------------------------------------ gym API
    def reset(
        self, *, seed: int | None = None, options: dict[str, Any] | None = None
    ) -> tuple[np.ndarray, dict[str, Any]]:
        """Start an episode in undisturbed flow with a new gust.

        Parameters
        ----------
        seed : int or None, optional
            Seed of ``np_random`` (gust draws, noise); a seed also restarts the cycle through a
            fixed scenario set.
        options : dict or None, optional
            ``{"gust": GustField}`` to fly through a given gust (time 0 at the reset), or
            ``{"scenario_index": i}`` to pick scenario ``i`` of the "validation" / "test" set.

        Returns
        -------
        observation : numpy.ndarray
            Initial observation, float32.
        info : dict
            As for :meth:`step`, at time 0 (plus ``"scenario"``).

        Raises
        ------
        ValueError
            If ``options`` is not a dict (or None), has other keys than ``"gust"`` and
            ``"scenario_index"``, or an invalid value.
        """
        super().reset(seed=seed)
        if seed is not None:
            self._cursor = 0
        options = reset_options(options, ("gust", "scenario_index"))
        if "gust" in options and "scenario_index" in options:
            raise ValueError("give at most one of the reset options 'gust' and 'scenario_index'")
        cfg = self.config
        if "gust" in options:
            gust = options["gust"]
            if not isinstance(gust, GustField):
                raise ValueError(
                    f"options['gust'] must be a gustenv.gusts.GustField, got {type(gust).__name__}"
                )
            name = f"custom {type(gust).__name__}"
        else:
            if cfg.scenario_set == "train":
                if "scenario_index" in options:
                    raise ValueError(
                        "options['scenario_index'] needs scenario_set 'validation' or 'test'; "
                        "the 'train' set draws its gusts at random"
                    )
                scenario = draw_scenario(cfg, self.np_random)
            else:
                scenario = self._fixed_scenario(options.get("scenario_index"))
            gust = scenario.build(cfg)
            name = scenario.name
        self._init_episode_state(gust, name)
        if self._rom:
            self._core.reset(gust)
            if self._core_uncontrolled is not None:
                self._core_uncontrolled.reset(gust)
            self._sync_from_core()
        else:
            self._aero.reset()
            if self._aero_uncontrolled is not None:
                self._aero_uncontrolled.reset()
            q = cfg.control_period
            count = self._max_steps * q + int(math.ceil(self._preview_offsets.max(initial=0.0))) + 2
            self._cells = boundary_cells(gust, self._airspeed, self._dt_s, count)
            self._cells_list = self._cells.tolist()
            self._gust_le = float(self._cells[0]) * self._airspeed
        observation = self._observation()
        terms = {"cl": 0.0, "cm": 0.0, "effort": 0.0, "rate": 0.0}
        if self._struct is not None:
            terms.update(bending=0.0, torsion=0.0)
            if self.config.reward_kinetic > 0.0:
                terms["kinetic"] = 0.0
        terms = {**terms, "termination": 0.0}
        info = self._info_rom(terms) if self._rom else self._info(terms)
        if self.render_mode == "human":
            self.render()
        return observation, info

    def _fixed_scenario(self, index: Any) -> Scenario:
        scenarios = scenario_list(self.config.scenario_set)
        if index is None:
            index = self._cursor
        elif (
            isinstance(index, bool)
            or not isinstance(index, (int, np.integer))
            or not (0 <= index < len(scenarios))
        ):
            raise ValueError(
                f"options['scenario_index'] must be an integer in [0, {len(scenarios) - 1}] for "
                f"the {self.config.scenario_set!r} set, got {index!r}"
            )
        index = int(index)
        self._cursor = (index + 1) % len(scenarios)
        return scenarios[index]

    def step(self, action: np.ndarray) -> tuple[np.ndarray, float, bool, bool, dict[str, Any]]:
        """Hold the actuator commands for one control step (``control_period`` solver steps).

        Parameters
        ----------
        action : array_like
            Commands in [-1, 1] as fractions of the position limits, shape ``(n_act,)``; clipped
            if outside.

        Returns
        -------
        observation : numpy.ndarray
            Scaled observation, float32.
        reward : float
            Negative weighted squared loads and effort (see the class docstring).
        terminated : bool
            ``|c_l| > cl_limit`` (if set) during this step.
        truncated : bool
            The episode reached ``max_episode_steps``.
        info : dict
            Physical loads, gust, time, actuator state, counters, ``reward_terms``.

        Raises
        ------
        ValueError
            If ``action`` is not real-valued (bool, complex, str, objects), has the wrong size
            or holds NaN or infinite values.
        RuntimeError
            Before the first :meth:`reset`, and after the episode has ended (terminated or
            truncated) until the next :meth:`reset`.
        """
        if self._gust is None:
            raise RuntimeError("call reset() before step()")
        if self._ended:
            raise RuntimeError(
                f"the episode has ended ({self._ended}) after {self._steps} control steps; call "
                "reset() before step()"
            )
        n_act = len(self.surfaces)
        if (
            type(action) is np.ndarray
            and (action.dtype is _FLOAT32 or action.dtype is _FLOAT64)
            and action.shape == (n_act,)
        ):
            # the common case (an agent's float array of the right shape): the checks of the
            # general path below, on python floats
            values = action.tolist()
            for v in values:
                if not math.isfinite(v):
                    raise ValueError(f"action must be finite (in [-1, 1]), got {values}")
        else:
            a = real_action(action, "action", f"({n_act},)").reshape(-1)
            if a.size != n_act:
                raise ValueError(
                    f"action must have shape ({n_act},) for actuator {self.config.actuator!r}, "
                    f"got {np.shape(action)}"
                )
            if not np.all(np.isfinite(a)):
                raise ValueError(f"action must be finite (in [-1, 1]), got {a.tolist()}")
            values = a.tolist()
        if self._rom:
            return self._step_rom(values)
        return self._step_full(values)

    # ------------------------------------------------------------------ full fidelity
    def _step_full(self, action: list[float]):
        """:meth:`step` of the full fidelity for finite commands ``action`` (python floats)."""
        # np.clip (max, then min) and the products with the limits, element by element
        clipped = [min(max(v, -1.0), 1.0) for v in action]
        if clipped != action:
            self._clipped += 1
        commands = [v * lim for v, lim in zip(clipped, self._limit_list, strict=True)]
        self._commands = np.array(commands)

        cfg = self.config
        period = cfg.control_period
        dt_s = self._dt_s
        spc = self._spc
        gust = self._panel_rows(self._k, period)  # (period, n) panel means
        max_abs_cl = 0.0
        loads = None
        start = self._positions
        positions = start.tolist()
        surfaces = self._surface_shapes
        aero_step = self._aero_step
        aero_advance = self._aero_advance
        last = period - 1
        position_limited = rate_limited = False
        for j in range(period):
            # the incidence gust + sum_i (mean position_i f_i + (rate_i c/U) g_i), the terms
            # added in this order (the actuator's exact solution, Actuator.step unchecked)
            incidence = gust[j]
            for i, (advance, f, g) in enumerate(surfaces):
                p1, rate, mean, pos_lim, rate_lim = advance(positions[i], commands[i], dt_s)
                positions[i] = p1
                position_limited |= pos_lim
                rate_limited |= rate_lim
                incidence = incidence + mean * f
                incidence += (rate * spc) * g
            if j < last and aero_advance is not None:
                # only the last solver step's loads are read (no cl_limit): the same state
                aero_advance(incidence)
                if self._aero_uncontrolled is not None:
                    self._aero_uncontrolled_advance(gust[j])
                self._k += 1
                continue
            loads = aero_step(incidence)
            max_abs_cl = max(max_abs_cl, abs(loads.cl))
            if self._aero_uncontrolled is not None:
                loads_u = self._aero_uncontrolled_step(gust[j])
                self._cl_u, self._cm_u = loads_u.cl, loads_u.cm_c4
            self._k += 1
        self._positions = np.array(positions)
        self._steps += 1
        # the mean rate over the control step and the control steps with a limit active, as
        # the ROM core reports them
        self._rates = (self._positions - start) / self._control_dt
        self._position_hits += position_limited
        self._rate_hits += rate_limited
        self._cl, self._cm, self._ch = loads.cl, loads.cm_c4, loads.ch
        self._dcp = loads.dcp
        self._load_time = float((self._k - 1 + 0.5) * dt_s)
        self._gust_le = self._cells_list_value(float(self._k)) * self._airspeed
        if not (math.isfinite(self._cl) and math.isfinite(self._cm)):
            raise RuntimeError(
                f"the aerodynamic model diverged (c_l = {self._cl}) at t = {self._load_time} s"
            )

        terminated = cfg.cl_limit is not None and max_abs_cl > cfg.cl_limit
        if self._struct is not None:
            # StructureView.quantities of the one section, on python floats (the same values)
            aero = self._aero
            self._sq = self._struct.scalars(aero.state.tolist(), aero.acceleration.tolist())
            terminated = terminated or self._struct.exceeded_scalars(self._sq)
        truncated = (not terminated) and self._steps >= self._max_steps
        self._ended = "terminated" if terminated else "truncated" if truncated else ""
        terms = self._reward_terms(terminated)
        reward = float(sum(terms.values()))
        self._history_t.append(self._load_time)
        self._history_cl.append(self._cl)
        self._history_cl_u.append(self._cl_u)
        observation = self._observation()
        info = self._info(terms)
        if self.render_mode == "human":
            self.render()
        return observation, reward, bool(terminated), bool(truncated), info

    # ------------------------------------------------------------------ reduced-order model
    def _sync_from_core(self) -> None:
        """Copy the state of the ROM (:class:`~gustenv.envs.rom_single.SingleRomCore`)."""
        core = self._core
        self._steps = core.steps
        self._k = self._steps * self.config.control_period
        self._load_time = core.load_time()
        self._positions = core.positions
        self._rates = core.rates
        self._commands = core.commands
        y = core._y_list
        self._cl, self._cm, self._ch = y[0], y[1], y[2]
        self._dcp = None  # the panel values are interpolated from the taps when rendering
        if self._struct is not None:
            self._sq = core.structure_scalars()
        self._gust_le = core.sensor_values[0] * self._airspeed
        self._clipped = core.clipped
        self._position_hits = core.position_hits
        self._rate_hits = core.rate_hits
        if self._core_uncontrolled is not None:
            self._cl_u = self._core_uncontrolled.cl
            self._cm_u = self._core_uncontrolled.cm

    def _step_rom(self, action: list[float]):
        core = self._core
        core.step(action)
        if self._core_uncontrolled is not None:
            self._core_uncontrolled.step([0.0] * len(action))
        self._sync_from_core()
        if not (math.isfinite(self._cl) and math.isfinite(self._cm)):
            raise RuntimeError(f"the reduced-order model diverged (c_l = {self._cl})")
        sq = self._sq
        terminated, truncated = core.end_flags(sq)
        self._ended = "terminated" if terminated else "truncated" if truncated else ""
        terms = core.reward_terms(terminated, sq)
        reward = 0.0
        for value in terms.values():
            reward = reward + value
        self._history_t.append(self._load_time)
        self._history_cl.append(self._cl)
        self._history_cl_u.append(self._cl_u)
        observation = core.observation(self.np_random, sq)
        info = self._info_rom(terms)
        if self.render_mode == "human":
            self.render()
        return observation, reward, terminated, truncated, info

    def _info_rom(self, terms: dict[str, float]) -> dict[str, Any]:
        """:meth:`_info` of the ROM fidelity, from the core's python floats (same values)."""
        c = self.config.chord
        q = self._q
        t = self._load_time
        cl, cm, ch = self._cl, self._cm, self._ch
        info: dict[str, Any] = {
            "time_s": t,
            "chords_traveled": t / self._spc,
            "cl": cl,
            "cm": cm,
            "ch": ch,
            "lift_per_span": q * c * cl,
            "moment_per_span": q * c * c * cm,
            "hinge_moment_per_span": q * c * c * ch,
            "gust_le_mps": self._gust_le,
            "actuator_position": np.array(self._positions),
            "actuator_rate": np.array(self._rates),
            "actuator_command": np.array(self._commands),
            "reward_terms": terms,
            "clipped_actions": self._clipped,
            "position_limit_hits": self._position_hits,
            "rate_limit_hits": self._rate_hits,
            "scenario": self._scenario_name,
        }
        if self._report_uncontrolled:
            info["cl_uncontrolled"] = self._cl_u
            info["cm_uncontrolled"] = self._cm_u
        sq = self._sq
        if sq is not None:
            info.update(sq)  # floats, in the order of StructureView.quantities
            info["acceleration_up"] = np.array(sq["acceleration_up"])
        return info

    # ------------------------------------------------------------------ pieces
    def _reward_terms(self, terminated: bool) -> dict[str, float]:
        """:func:`~gustenv.envs.reward.reward_terms` of this step (full fidelity), the same
        operations on python floats (``np.sum`` of one or two squares is their sum, added
        left to right here: not ``sum()``, which compensates its rounding from Python 3.12)."""
        cfg = self.config
        sq = self._sq
        effort = _sum_of_squares((self._positions / self._limits).tolist())
        rate = _sum_of_squares((self._rates / self._rate_limits).tolist())
        terms = {
            "cl": -cfg.reward_cl * (self._cl / CL_SCALE) ** 2,
            "cm": -cfg.reward_cm * (self._cm / CM_SCALE) ** 2,
            "effort": -cfg.reward_effort * effort,
            "rate": -cfg.reward_rate * rate,
        }
        if sq is not None:
            bending = sq["bending_coefficient"]
            torsion = sq["torsion_coefficient"]
            terms["bending"] = -cfg.reward_bending * (bending / CL_SCALE) ** 2
            terms["torsion"] = -cfg.reward_torsion * (torsion / CM_SCALE) ** 2
            if cfg.reward_kinetic > 0.0:
                plunge, pitch = self._struct.kinetic_loads(sq)
                plunge, pitch = plunge / CL_SCALE, pitch / CM_SCALE
                terms["kinetic"] = -cfg.reward_kinetic * (plunge * plunge + pitch * pitch)
        terms["termination"] = -cfg.termination_penalty if terminated else 0.0
        return {k: float(v) for k, v in terms.items()}

    def _observation(self) -> np.ndarray:
        if self._rom:
            return self._core.observation(self.np_random, self._sq)
        # _sensor_upwash(self._preview_offsets), one sensor at a time
        # the entries as python floats (the same divisions), then one array
        values = [float(self._cl) / CL_SCALE, float(self._cm) / CM_SCALE]
        values += (self._positions / self._limits).tolist()
        values += (self._rates / self._rate_limits).tolist()
        cell = self._cells_list_value
        values += [cell(self._k + off) / UPWASH_SCALE for off in self._preview_list]
        if self._taps is not None:
            values += (np.interp(self._taps, self._x, self._dcp) / DCP_SCALE).tolist()
        if self._struct is not None:
            values += self._struct.observation_scalars(self._sq)
        if self._air_data is not None:
            values += self._air_data
        noise = self.config.observation_noise
        if noise > 0.0:  # obs + noise * eps, element by element
            eps = self.np_random.standard_normal(len(values)).tolist()
            values = [v + noise * e for v, e in zip(values, eps, strict=True)]
        # np.clip(obs, -high, high) (max, then min), then the float32 cast of astype
        out = []
        for v, hi, low in zip(values, self._obs_high_list, self._obs_low_list, strict=True):
            out.append(hi if v > hi else low if v < low else v)
        return np.array(out, dtype=np.float32)

    def _info(self, terms: dict[str, float]) -> dict[str, Any]:
        c = self.config.chord
        info: dict[str, Any] = {
            "time_s": self._load_time,
            "chords_traveled": self._load_time / self._spc,
            "cl": float(self._cl),
            "cm": float(self._cm),
            "ch": float(self._ch),
            "lift_per_span": self._q * c * float(self._cl),
            "moment_per_span": self._q * c * c * float(self._cm),
            "hinge_moment_per_span": self._q * c * c * float(self._ch),
            "gust_le_mps": self._gust_le,
            "actuator_position": self._positions.copy(),
            "actuator_rate": self._rates.copy(),
            "actuator_command": self._commands.copy(),
            "reward_terms": dict(terms),
            "clipped_actions": self._clipped,
            "position_limit_hits": int(self._position_hits),
            "rate_limit_hits": int(self._rate_hits),
            "scenario": self._scenario_name,
        }
        if self.config.report_uncontrolled:
            info["cl_uncontrolled"] = float(self._cl_u)
            info["cm_uncontrolled"] = float(self._cm_u)
        sq = self._sq
        if sq is not None:
            info.update(sq)  # floats, in the order of StructureView.quantities
            info["acceleration_up"] = np.array(sq["acceleration_up"])
        return info

    @property
    def gust(self) -> GustField | None:
        """The gust of the current episode (None before the first reset)."""
        return self._gust

    @property
    def max_episode_steps(self) -> int:
        """Episode length [control steps]."""
        return self._max_steps

    # ------------------------------------------------------------------ rendering
    def _frame(self):
        from gustenv.envs.render import RenderFrame

        cfg = self.config
        x_line = np.linspace(0.0, 1.0, 101)
        z_line = np.zeros_like(x_line)
        for mode, position in zip(self._modes, self._positions, strict=True):
            z_line = z_line + mode.camber_line(x_line, float(position))
        furthest = max(cfg.preview_distances, default=0.0)
        x_gust = np.linspace(-(furthest + 1.0), 1.0, 241)
        t_now = self._k * self._dt_s
        w_gust = self._upwash(x_gust * cfg.chord, np.full(x_gust.shape, t_now))
        x_prev = self._preview_m / cfg.chord
        w_prev = (
            self._upwash(self._preview_m, np.full(self._preview_m.shape, t_now))
            if self._preview_m.size
            else np.zeros(0)
        )
        degrees = ", ".join(
            f"{s} {math.degrees(p):+.1f}°"
            for s, p in zip(self.surfaces, self._positions, strict=True)
        )
        return RenderFrame(
            time=self._load_time,
            x=self._x.copy(),
            dcp=self._panel_dcp(),
            x_line=x_line,
            z_line=z_line,
            hinge=cfg.hinge if any(s != "pitch" for s in self.surfaces) else None,
            x_gust=x_gust,
            w_gust=np.asarray(w_gust).reshape(-1),
            x_preview=x_prev,
            w_preview=np.asarray(w_prev).reshape(-1),
            t_history=np.asarray(self._history_t),
            cl_history=np.asarray(self._history_cl),
            cl_uncontrolled=(
                np.asarray(self._history_cl_u) if self.config.report_uncontrolled else None
            ),
            title=f"{self._scenario_name}   t = {self._load_time:.3f} s   {degrees}",
        )

    def _panel_dcp(self) -> np.ndarray:
        """``dcp`` at the control points for the rendering, ``(n,)``."""
        if self._dcp is not None:
            return np.asarray(self._dcp, dtype=np.float64).copy()
        if self._taps is None:  # the ROM without taps has no pressure distribution
            return np.zeros(self._x.size)
        return np.interp(self._x, self._taps, self._core.taps())

    def render(self) -> np.ndarray | None:
        """Render the current state.

        Returns
        -------
        numpy.ndarray or None
            ``(H, W, 3)`` uint8 image for ``render_mode="rgb_array"``; None for "human" (drawn in
            a window, or off-screen on a headless machine) and for ``render_mode=None``.
        """
        if self.render_mode is None:
            gym.logger.warn(
                "render() called with render_mode=None; pass render_mode='rgb_array' or 'human' "
                "to gymnasium.make"
            )
            return None
        if self.render_mode == "human":
            # draw at most render_fps frames per simulated second
            if self._load_time - self._last_frame_time < 1.0 / self.metadata["render_fps"] and (
                self._steps > 0
            ):
                return None
            self._last_frame_time = self._load_time
        if self._renderer is None:
            from gustenv.envs.render import EnvRenderer

            self._renderer = EnvRenderer(self.render_mode)
        return self._renderer.draw(self._frame())

    def close(self) -> None:
        """Release the rendering resources (safe to call more than once)."""
        if self._renderer is not None:
            self._renderer.close()
            self._renderer = None

    # ------------------------------------------------------------------ pickling
    def __getstate__(self) -> dict[str, Any]:
        state = self.__dict__.copy()
        state["_renderer"] = None  # figures do not pickle; a copy opens its own
        return state

    def __setstate__(self, state: dict[str, Any]) -> None:
        self.__dict__.update(state)
