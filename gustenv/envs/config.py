"""Configuration of the gust-alleviation environment: frozen, validated dataclasses.

:class:`GustEnvConfig` holds every setting of :class:`~gustenv.envs.GustAlleviationEnv`: the
flight condition (dimensional: Mach number, chord [m], ISA altitude [m]), the aerodynamic model and
its time step (in chords travelled), the control rate, the actuators, the gusts
(:class:`GustDistribution`), the observation and the reward. Every field is checked in
``__post_init__``; a bad value raises :class:`ValueError` naming the field and its allowed range.
Derived quantities (airspeed, time steps in seconds, episode length in control steps) are
properties.

Pass a config to ``gymnasium.make("gustenv/GustAlleviation-v0", config=GustEnvConfig(...))`` or
override single fields, ``gymnasium.make("gustenv/GustAlleviation-v0", mach=0.7,
actuator="pitch")`` (the overrides are applied with :func:`dataclasses.replace` on ``config`` or
on the defaults).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, fields, replace
from typing import Any

import numpy as np

from gustenv.aeroelastic.section import TypicalSection
from gustenv.atmosphere import MAX_ALTITUDE
from gustenv.gusts.certification import CS25_MAX_ALTITUDE, CS25_MAX_GRADIENT, CS25_MIN_GRADIENT
from gustenv.kinematics import FlightCondition

__all__ = [
    "GustEnvConfig",
    "GustDistribution",
    "ACTUATORS",
    "FIDELITIES",
    "GUST_FAMILIES",
    "SCENARIO_SETS",
    "DEFAULT_EPISODE_DURATION",
    "MAX_EPISODE_STEPS",
    "MAX_EPISODE_MEMORY",
]

#: actuator layouts: the action has one entry per listed surface
ACTUATORS = {
    "flap": ("flap",),
    "camber": ("camber",),
    "pitch": ("pitch",),
    "flap+pitch": ("flap", "pitch"),
}
#: aerodynamic models; a later issue adds "rom"
FIDELITIES = ("rom", "full")
#: gust families that :class:`GustDistribution` can draw ("calm" is no gust at all)
GUST_FAMILIES = ("sharp", "1cos", "sine", "vonkarman", "dryden", "vortex", "calm")
#: named scenario sets: "train" draws from the distribution, the others are fixed lists
SCENARIO_SETS = ("train", "validation", "test")
#: episode length used when neither ``episode_duration`` nor ``episode_steps`` is given [s]
DEFAULT_EPISODE_DURATION = 1.5
#: longest episode accepted [control steps]: 3.5 h of flight at the default 1.25 ms control step
MAX_EPISODE_STEPS = 10_000_000
#: most memory per env that the episode's growing state may need
#: (:attr:`GustEnvConfig.episode_memory_bytes`) [bytes]
MAX_EPISODE_MEMORY = 4 * 2**30
#: bytes per solver step of the full-fidelity history, per panel: the layer strengths and the
#: pending history sums, 8 bytes each (:class:`~gustenv.solver.history.DyadicFFTHistory`)
_FULL_BYTES_PER_STEP_PER_PANEL = 16
#: the fixed part of that history: its kernel-spectra budget [bytes]
_FULL_FIXED_BYTES = 16 * 2**20
#: while the history adds its largest block (at solver step c = 2**floor(log2 K)) its FFTs hold
#: up to this many arrays of (2 c, n + 1) complex numbers (3.3 to 3.4 measured, n = 16 to 100)
_FULL_FFT_ARRAYS = 4


# ---------------------------------------------------------------------- checks
def _fail(name: str, requirement: str, value: Any) -> ValueError:
    return ValueError(f"{name} must be {requirement}, got {value!r}")


def _real(name: str, value: Any, requirement: str) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float, np.integer, np.floating)):
        raise _fail(name, requirement, value)
    result = float(value)
    if not math.isfinite(result):
        raise _fail(name, requirement, value)
    return result


def _positive(name: str, value: Any, unit: str) -> float:
    requirement = f"finite and > 0 [{unit}]" if unit else "finite and > 0"
    result = _real(name, value, requirement)
    if result <= 0.0:
        raise _fail(name, requirement, value)
    return result


def _nonnegative(name: str, value: Any, unit: str = "") -> float:
    requirement = f"finite and >= 0 [{unit}]" if unit else "finite and >= 0"
    result = _real(name, value, requirement)
    if result < 0.0:
        raise _fail(name, requirement, value)
    return result


def _in_range(name: str, value: Any, low: float, high: float, unit: str, open_low=False) -> float:
    bracket = "(" if open_low else "["
    requirement = (
        f"in {bracket}{low:g}, {high:g}] [{unit}]" if unit else f"in {bracket}{low:g}, {high:g}]"
    )
    result = _real(name, value, requirement)
    if (result <= low if open_low else result < low) or result > high:
        raise _fail(name, requirement, value)
    return result


def _integer(name: str, value: Any, low: int, high: int | None = None) -> int:
    requirement = f"an integer >= {low}" if high is None else f"an integer in [{low}, {high}]"
    if isinstance(value, bool) or not isinstance(value, (int, np.integer)):
        raise _fail(name, requirement, value)
    if value < low or (high is not None and value > high):
        raise _fail(name, requirement, value)
    return int(value)


def _choice(name: str, value: Any, allowed) -> str:
    if not isinstance(value, str) or value not in allowed:
        raise ValueError(f"{name} must be one of {tuple(allowed)}, got {value!r}")
    return value


def _interval(
    name: str,
    value: Any,
    unit: str,
    *,
    low: float = -math.inf,
    high: float = math.inf,
    open_low: bool = False,
) -> tuple[float, float]:
    bound = "(" if open_low else "["
    requirement = f"a pair (low, high) with low <= high, both in {bound}{low:g}, {high:g}] [{unit}]"
    try:
        pair = tuple(value)
    except TypeError:
        raise _fail(name, requirement, value) from None
    if len(pair) != 2:
        raise _fail(name, requirement, value)
    lo = _real(name, pair[0], requirement)
    hi = _real(name, pair[1], requirement)
    below = (lo <= low) if open_low else (lo < low)
    if lo > hi or below or hi > high:
        raise _fail(name, requirement, value)
    return lo, hi


# ---------------------------------------------------------------------- gusts
@dataclass(frozen=True)
class GustDistribution:
    """How the "train" scenario set draws one gust per episode (from the env's ``np_random``).

    A family is drawn first (``families`` with ``weights``), then its parameters uniformly in the
    ranges below; ``random_sign`` flips the gust's sign with probability 1/2. Discrete gusts start
    :attr:`GustEnvConfig.gust_onset_chords` upstream of the leading edge, so that the preview
    sensors see them before the airfoil does.

    Parameters
    ----------
    families : tuple of str, optional
        Families to draw from, a non-empty subset of ``("sharp", "1cos", "sine", "vonkarman",
        "dryden", "vortex", "calm")``, without repetitions.
    weights : tuple of float or None, optional
        Relative probabilities of ``families`` (>= 0, not all 0), or None for equal ones [-].
    random_sign : bool, optional
        Draw the sign of the gust (up or down) at random; if False all gusts are upward.
    sharp_amplitude : (float, float), optional
        Range of the sharp-edged gust's upwash magnitude, >= 0 [m/s].
    gradient : (float, float), optional
        Range of the 1-cos gust gradient H, within the CS-25 range [9, 107] [m].
    cs25_fraction : (float, float), optional
        Range of the 1-cos amplitude as a fraction of the CS-25 design gust velocity
        U_ds(H, altitude) (true airspeed), >= 0 [-].
    flight_profile_alleviation : float, optional
        CS-25 flight profile alleviation factor F_g, in (0, 1] [-].
    sine_amplitude : (float, float), optional
        Range of the sinusoidal gust amplitude, >= 0 [m/s].
    sine_reduced_frequency : (float, float), optional
        Range of the sinusoidal gust's reduced frequency k = omega c / (2 U) = pi c / lambda,
        > 0 [-].
    turbulence_fraction : (float, float), optional
        Range of the von Karman / Dryden intensity sigma_w as a fraction of the CS-25 design
        turbulence intensity U_sigma(altitude), >= 0. U_sigma (about 25 m/s) is a limit-load
        design value; the default (0.1, 0.3) gives sigma_w of about 2.5 to 7.5 m/s [-].
    turbulence_seed : int or None, optional
        Seed of the turbulence record: None draws a new one per episode from ``np_random``
        (reproducible under ``reset(seed=...)``); an integer >= 0 uses the same record in every
        episode.
    turbulence_seed_pool : int or None, optional
        Draw the per-episode seeds from ``[0, pool)`` (default 64 records, each 2**16 samples
        long and generated once per process, so that resets stay cheap in large vector envs);
        None draws from ``[0, 2**31 - 1)`` [-].
    vortex_peak_upwash : (float, float), optional
        Range of the convected vortex's peak upwash Gamma / (4 pi sqrt(z_v^2 + r_c^2)), >= 0
        [m/s].
    vortex_miss_distance : (float, float), optional
        Range of the height of the vortex path above the chord line (its sign drawn with
        ``random_sign``), > 0 [chords].
    vortex_core_radius : float, optional
        Vortex core radius (Scully), >= 0 [chords].
    """

    families: tuple[str, ...] = ("sharp", "1cos", "sine", "vonkarman", "vortex")
    weights: tuple[float, ...] | None = None
    random_sign: bool = True
    sharp_amplitude: tuple[float, float] = (2.0, 15.0)
    gradient: tuple[float, float] = (CS25_MIN_GRADIENT, CS25_MAX_GRADIENT)
    cs25_fraction: tuple[float, float] = (0.5, 1.0)
    flight_profile_alleviation: float = 1.0
    sine_amplitude: tuple[float, float] = (1.0, 10.0)
    sine_reduced_frequency: tuple[float, float] = (0.05, 0.5)
    turbulence_fraction: tuple[float, float] = (0.1, 0.3)
    turbulence_seed: int | None = None
    turbulence_seed_pool: int | None = 64
    vortex_peak_upwash: tuple[float, float] = (2.0, 15.0)
    vortex_miss_distance: tuple[float, float] = (0.25, 2.0)
    vortex_core_radius: float = 0.1

    def __post_init__(self) -> None:
        try:
            families = tuple(self.families)
        except TypeError:
            raise _fail(
                "families", f"a tuple of names from {GUST_FAMILIES}", self.families
            ) from None
        if isinstance(self.families, str) or not families:
            raise _fail(
                "families", f"a non-empty tuple of names from {GUST_FAMILIES}", self.families
            )
        for name in families:
            _choice("families entry", name, GUST_FAMILIES)
        if len(set(families)) != len(families):
            raise _fail("families", "free of repetitions", self.families)
        object.__setattr__(self, "families", families)
        if self.weights is not None:
            try:
                weights = tuple(_nonnegative("weights entry", w) for w in self.weights)
            except TypeError:
                raise _fail("weights", "None or a tuple of numbers >= 0", self.weights) from None
            if len(weights) != len(families) or sum(weights) <= 0.0:
                raise _fail(
                    "weights",
                    f"None or {len(families)} numbers >= 0 (one per family), not all 0",
                    self.weights,
                )
            object.__setattr__(self, "weights", weights)
        if not isinstance(self.random_sign, (bool, np.bool_)):
            raise _fail("random_sign", "a bool", self.random_sign)
        object.__setattr__(self, "random_sign", bool(self.random_sign))
        ranges = {
            "sharp_amplitude": dict(unit="m/s", low=0.0),
            "gradient": dict(unit="m", low=CS25_MIN_GRADIENT, high=CS25_MAX_GRADIENT),
            "cs25_fraction": dict(unit="-", low=0.0),
            "sine_amplitude": dict(unit="m/s", low=0.0),
            "sine_reduced_frequency": dict(unit="-", low=0.0, open_low=True),
            "turbulence_fraction": dict(unit="-", low=0.0),
            "vortex_peak_upwash": dict(unit="m/s", low=0.0),
            "vortex_miss_distance": dict(unit="chords", low=0.0, open_low=True),
        }
        for name, spec in ranges.items():
            object.__setattr__(self, name, _interval(name, getattr(self, name), **spec))
        object.__setattr__(
            self,
            "flight_profile_alleviation",
            _in_range(
                "flight_profile_alleviation",
                self.flight_profile_alleviation,
                0.0,
                1.0,
                "-",
                open_low=True,
            ),
        )
        if self.turbulence_seed_pool is not None:
            object.__setattr__(
                self,
                "turbulence_seed_pool",
                _integer("turbulence_seed_pool", self.turbulence_seed_pool, 1),
            )
        if self.turbulence_seed is not None:
            object.__setattr__(
                self, "turbulence_seed", _integer("turbulence_seed", self.turbulence_seed, 0)
            )
        object.__setattr__(
            self,
            "vortex_core_radius",
            _nonnegative("vortex_core_radius", self.vortex_core_radius, "chords"),
        )

    @property
    def probabilities(self) -> np.ndarray:
        """Probability of each family, shape ``(len(families),)`` [-]."""
        w = np.ones(len(self.families)) if self.weights is None else np.asarray(self.weights)
        return w / w.sum()


# ---------------------------------------------------------------------- the env
@dataclass(frozen=True)
class GustEnvConfig:
    """Settings of :class:`~gustenv.envs.GustAlleviationEnv` (frozen, validated).

    Parameters
    ----------
    mach : float, optional
        Free-stream Mach number, ``0 <= M <= 0.99`` or ``M >= 1.01``; 0 is the incompressible
        limit and needs ``airspeed`` [-].
    chord : float, optional
        Chord c, > 0 [m].
    altitude : float, optional
        ISA altitude for density, speed of sound and the CS-25 gust amplitudes, in [0, 20000];
        at most 18288 when the gusts use CS-25 amplitudes ("1cos", "vonkarman", "dryden") [m].
    speed_of_sound : float or None, optional
        Speed of sound overriding the ISA value, > 0 [m/s].
    airspeed : float or None, optional
        True airspeed, only for ``mach = 0`` (required there), > 0 [m/s].
    fidelity : {"rom", "full"}, optional
        Aerodynamic model: "rom" (default) is the reduced-order model identified from the UVLM
        (:mod:`gustenv.rom`, cached on disk, one state-space update per control step); "full"
        is the compressible UVLM itself, stepped ``control_period`` times per control step.
    n_panels : int, optional
        Chordwise panels of the UVLM, in [2, 400] [-].
    dt : float, optional
        Solver time step, in (0, 1] [chords travelled]; the default 0.025 gives U dt / h = 1 at
        40 panels.
    control_period : int, optional
        Solver steps per control step (per action), in [1, 1000] [-].
    episode_duration : float or None, optional
        Episode length, > 0 [s]; default :data:`DEFAULT_EPISODE_DURATION` if ``episode_steps`` is
        None too. Give at most one of the two.
    episode_steps : int or None, optional
        Episode length, in [1, :data:`MAX_EPISODE_STEPS`] = [1, 1e7] [control steps]. Either
        length is refused where the episode would need more than :data:`MAX_EPISODE_MEMORY`
        (4 GiB) per env (:attr:`episode_memory_bytes`).
    actuator : {"flap", "camber", "pitch", "flap+pitch"}, optional
        Control surfaces; the action has one entry per surface (flap first).
    hinge : float, optional
        Flap hinge / start of the camber mode, and hinge-moment axis, ``x_h / c`` in (0, 1) [-].
    pitch_pivot : float, optional
        Pitch axis ``x_p / c``, in [0, 1] [-].
    flap_limit_deg : float, optional
        Flap (or camber mode) deflection limit, in (0, 45] [deg].
    flap_rate_limit_deg : float, optional
        Flap rate limit, > 0 [deg/s].
    flap_time_constant : float, optional
        Flap actuator lag time constant, >= 0 (0: no lag) [s].
    pitch_limit_deg : float, optional
        Pitch angle limit, in (0, 20] [deg].
    pitch_rate_limit_deg : float, optional
        Pitch rate limit, > 0 [deg/s].
    pitch_time_constant : float, optional
        Pitch actuator lag time constant, >= 0 [s].
    scenario_set : {"train", "validation", "test"}, optional
        "train" draws a gust per episode from ``gusts``; "validation" and "test" cycle through
        fixed lists (:mod:`gustenv.envs.scenarios`), or take ``reset(options={"scenario_index":
        i})``.
    gusts : GustDistribution, optional
        Distribution of the "train" gusts.
    gust_onset_chords : float, optional
        Distance of a discrete gust's start ahead of the furthest preview sensor at ``t = 0``,
        >= 0 [chords].
    preview_distances : tuple of float, optional
        Upstream distances of the preview (LIDAR-like) gust sensors from the leading edge, each in
        [0, 50], at most 16 [chords].
    n_taps : int, optional
        Number of pressure taps (chordwise dcp at equally spaced stations) in the observation,
        in [0, 64] [-].
    observation_noise : float, optional
        Standard deviation of Gaussian noise added to the scaled observation, >= 0 [-].
    air_data : bool, optional
        Append the air data to the observation: the Mach number ``M / 1`` and the dynamic
        pressure ``q / 10 kPa`` (the last two entries; constant over an episode, they tell a
        policy trained over several flight conditions which one it flies) [-].
    reward_cl, reward_cm, reward_effort, reward_rate : float, optional
        Weights, >= 0, of the squared scaled lift deviation, moment, actuator positions and
        actuator rates in the reward [-].
    cl_limit : float or None, optional
        Terminate the episode when ``|c_l|`` exceeds this, > 0; None (default) never [-].
    termination_penalty : float, optional
        Reward subtracted once on such a termination, >= 0 [-].
    report_uncontrolled : bool, optional
        Also run the uncontrolled airfoil on the same gust and report its loads in ``info``
        (doubles the cost).
    structure : TypicalSection or None, optional
        None (default): the clamped airfoil. A dimensional
        :class:`~gustenv.aeroelastic.TypicalSection` (``pitch_frequency`` and ``semichord =
        chord / 2`` set, e.g. from :meth:`~gustenv.aeroelastic.TypicalSection.from_dimensional`):
        the airfoil plunges and pitches about its elastic axis on springs, flown at the speed
        index ``U / (b omega_alpha)`` of the flight condition, its mass ratio taken at the
        altitude's density when its mass per span is known. Needs ``actuator`` "flap" or
        "camber".
    reward_bending, reward_torsion : float, optional
        Weights, >= 0, of the squared bending and torsion load coefficients
        ``K_h h / (q c)`` and ``K_alpha alpha / (q c^2)`` (scaled like c_l and c_m) in the
        reward; their terms are 0 without a structure [-].
    reward_kinetic : float, optional
        Weight, >= 0, of the kinetic energy of the section in the reward (default 0: none; 1 in
        ``FlutterSuppression-v0``): the term ``-reward_kinetic ((m omega_h h_dot / (q c)) ^ 2 +
        (I_alpha omega_alpha alpha_dot / (0.25 q c^2)) ^ 2)``, the squared "kinetic loads" that
        equal the spring loads' amplitudes in a free oscillation of each degree of freedom. With
        ``reward_kinetic = reward_bending = reward_torsion`` the structural terms price the
        energy of each degree of freedom, ``(K_h h^2 + m h_dot^2)`` and ``(K_alpha alpha^2 +
        I_alpha alpha_dot^2)``, each weighted as its load (the inertial coupling ``S_alpha
        h_dot alpha_dot`` is not priced) [-]. Needs a structure if > 0.
    reduction_tolerance : float or None, optional
        With a structure and ``fidelity="rom"``: the coupled ROM (sampled at the control
        period) is reduced by balanced truncation to the smallest order whose error bound is at
        most this, in units of each output's H2 norm (its RMS response to unit white noise),
        its unstable part kept exactly (:meth:`gustenv.aeroelastic.rom.CoupledModel.reduced`);
        in (0, 0.01], default 1e-4, 20 times below the aerodynamic ROM's own error target
        (2e-3). None: the unreduced coupled ROM (95 to 207 states; the reduced one has about
        60 % of them, and the vector env steps about twice as fast). Unused without a
        structure [-].
    accelerometers : tuple of float, optional
        Chord stations ``x/c`` of the vertical accelerometers in the observation with a
        structure, 1 to 4 entries in [0, 1] [-].
    max_plunge : float or None, optional
        With a structure: terminate when ``|h|`` exceeds this, > 0 [m]; None never.
    max_pitch_deg : float or None, optional
        With a structure: terminate when ``|alpha|`` exceeds this, > 0 [deg]; None never.
    """

    # flight condition
    mach: float = 0.5
    chord: float = 2.0
    altitude: float = 5000.0
    speed_of_sound: float | None = None
    airspeed: float | None = None
    # aerodynamic model
    fidelity: str = "rom"
    n_panels: int = 40
    dt: float = 0.025
    control_period: int = 4
    episode_duration: float | None = None
    episode_steps: int | None = None
    # actuators
    actuator: str = "flap"
    hinge: float = 0.75
    pitch_pivot: float = 0.25
    flap_limit_deg: float = 15.0
    flap_rate_limit_deg: float = 60.0
    flap_time_constant: float = 0.02
    pitch_limit_deg: float = 5.0
    pitch_rate_limit_deg: float = 30.0
    pitch_time_constant: float = 0.02
    # gusts
    scenario_set: str = "train"
    gusts: GustDistribution = field(default_factory=GustDistribution)
    gust_onset_chords: float = 0.5
    # observation
    preview_distances: tuple[float, ...] = (0.5, 1.0, 2.0)
    n_taps: int = 0
    observation_noise: float = 0.0
    air_data: bool = False
    # reward and termination
    reward_cl: float = 1.0
    reward_cm: float = 0.1
    reward_effort: float = 0.01
    reward_rate: float = 0.001
    cl_limit: float | None = None
    termination_penalty: float = 10.0
    report_uncontrolled: bool = False
    # elastic section
    structure: TypicalSection | None = None
    reward_bending: float = 1.0
    reward_torsion: float = 1.0
    reward_kinetic: float = 0.0
    reduction_tolerance: float | None = 1e-4
    accelerometers: tuple[float, ...] = (0.1, 0.9)
    max_plunge: float | None = None
    max_pitch_deg: float | None = None

    def __post_init__(self) -> None:
        s = object.__setattr__
        s(self, "altitude", _in_range("altitude", self.altitude, 0.0, MAX_ALTITUDE, "m"))
        if not isinstance(self.gusts, GustDistribution):
            raise _fail("gusts", "a GustDistribution", self.gusts)
        uses_cs25 = {"1cos", "vonkarman", "dryden"} & set(self.gusts.families)
        if uses_cs25 and self.altitude > CS25_MAX_ALTITUDE:
            raise ValueError(
                f"altitude must be in [0, {CS25_MAX_ALTITUDE:g}] [m] when the gust families "
                f"{sorted(uses_cs25)} use CS-25 amplitudes, got {self.altitude!r}"
            )
        # the flight condition validates mach, chord, speed_of_sound and airspeed
        self.flight  # noqa: B018
        s(self, "fidelity", _choice("fidelity", self.fidelity, FIDELITIES))
        s(self, "n_panels", _integer("n_panels", self.n_panels, 2, 400))
        s(self, "dt", _in_range("dt", self.dt, 0.0, 1.0, "chords travelled", open_low=True))
        s(self, "control_period", _integer("control_period", self.control_period, 1, 1000))
        if self.episode_duration is not None and self.episode_steps is not None:
            raise ValueError(
                "episode_duration [s] and episode_steps [control steps] are alternatives: give at "
                f"most one, got {self.episode_duration!r} and {self.episode_steps!r}"
            )
        if self.episode_duration is not None:
            s(self, "episode_duration", _positive("episode_duration", self.episode_duration, "s"))
        if self.episode_steps is not None:
            s(self, "episode_steps", _integer("episode_steps", self.episode_steps, 1))
        s(self, "actuator", _choice("actuator", self.actuator, ACTUATORS))
        hinge = _real("hinge", self.hinge, "in (0, 1) [x/c]")
        if not 0.0 < hinge < 1.0:
            raise _fail("hinge", "in (0, 1) [x/c]", self.hinge)
        s(self, "hinge", hinge)
        s(self, "pitch_pivot", _in_range("pitch_pivot", self.pitch_pivot, 0.0, 1.0, "x/c"))
        s(
            self,
            "flap_limit_deg",
            _in_range("flap_limit_deg", self.flap_limit_deg, 0.0, 45.0, "deg", open_low=True),
        )
        s(
            self,
            "pitch_limit_deg",
            _in_range("pitch_limit_deg", self.pitch_limit_deg, 0.0, 20.0, "deg", open_low=True),
        )
        for name in ("flap_rate_limit_deg", "pitch_rate_limit_deg"):
            s(self, name, _positive(name, getattr(self, name), "deg/s"))
        for name in ("flap_time_constant", "pitch_time_constant"):
            s(self, name, _nonnegative(name, getattr(self, name), "s"))
        s(self, "scenario_set", _choice("scenario_set", self.scenario_set, SCENARIO_SETS))
        s(
            self,
            "gust_onset_chords",
            _nonnegative("gust_onset_chords", self.gust_onset_chords, "chords"),
        )
        requirement = "a tuple of at most 16 distances, each in [0, 50] [chords upstream]"
        try:
            preview = tuple(self.preview_distances)
        except TypeError:
            raise _fail("preview_distances", requirement, self.preview_distances) from None
        if isinstance(self.preview_distances, str) or len(preview) > 16:
            raise _fail("preview_distances", requirement, self.preview_distances)
        s(
            self,
            "preview_distances",
            tuple(_in_range("preview_distances entry", d, 0.0, 50.0, "chords") for d in preview),
        )
        s(self, "n_taps", _integer("n_taps", self.n_taps, 0, 64))
        s(self, "observation_noise", _nonnegative("observation_noise", self.observation_noise))
        for name in (
            "reward_cl",
            "reward_cm",
            "reward_effort",
            "reward_rate",
            "termination_penalty",
            "reward_bending",
            "reward_torsion",
            "reward_kinetic",
        ):
            s(self, name, _nonnegative(name, getattr(self, name)))
        self._check_structure()
        if self.cl_limit is not None:
            s(self, "cl_limit", _positive("cl_limit", self.cl_limit, ""))
        if self.reduction_tolerance is not None:
            s(
                self,
                "reduction_tolerance",
                _in_range(
                    "reduction_tolerance", self.reduction_tolerance, 0.0, 0.01, "-", open_low=True
                ),
            )
        if not isinstance(self.air_data, (bool, np.bool_)):
            raise _fail("air_data", "a bool", self.air_data)
        s(self, "air_data", bool(self.air_data))
        if not isinstance(self.report_uncontrolled, (bool, np.bool_)):
            raise _fail("report_uncontrolled", "a bool", self.report_uncontrolled)
        s(self, "report_uncontrolled", bool(self.report_uncontrolled))

        # ------------------------------------------------------------------ derived
        from gustenv.rom.model import MIN_SAMPLE_TIME

        if self.fidelity == "rom" and self.control_period * self.dt < MIN_SAMPLE_TIME:
            raise ValueError(
                f"fidelity 'rom' needs a control period control_period * dt >= "
                f"{MIN_SAMPLE_TIME:g} chords (got {self.control_period} * {self.dt:g}); use "
                "fidelity='full' for finer steps"
            )
        self._check_episode_size()

    def _check_structure(self) -> None:
        s = object.__setattr__
        requirement = "a tuple of 1 to 4 chord stations, each in [0, 1] [x/c]"
        try:
            stations = tuple(self.accelerometers)
        except TypeError:
            raise _fail("accelerometers", requirement, self.accelerometers) from None
        if isinstance(self.accelerometers, str) or not 1 <= len(stations) <= 4:
            raise _fail("accelerometers", requirement, self.accelerometers)
        s(
            self,
            "accelerometers",
            tuple(_in_range("accelerometers entry", x, 0.0, 1.0, "x/c") for x in stations),
        )
        for name, unit in (("max_plunge", "m"), ("max_pitch_deg", "deg")):
            if getattr(self, name) is not None:
                s(self, name, _positive(name, getattr(self, name), unit))
        sec = self.structure
        if sec is None:
            for name in ("max_plunge", "max_pitch_deg"):
                if getattr(self, name) is not None:
                    raise ValueError(f"{name} needs a structure (the elastic section), got None")
            if self.reward_kinetic > 0.0:
                raise ValueError(
                    f"reward_kinetic must be 0 without a structure (it prices the elastic "
                    f"section's kinetic energy), got {self.reward_kinetic!r}"
                )
            return
        if not isinstance(sec, TypicalSection):
            raise _fail("structure", "None or a gustenv.aeroelastic.TypicalSection", sec)
        if sec.pitch_frequency is None:
            raise ValueError(
                "structure must be a dimensional TypicalSection (pitch_frequency and semichord "
                "set, e.g. TypicalSection.from_dimensional): the env flies it at an airspeed"
            )
        if not math.isclose(2.0 * sec.semichord, self.chord, rel_tol=1e-9):
            raise ValueError(
                f"structure's semichord ({sec.semichord:.6g} m) must be half the chord "
                f"({self.chord:.6g} m)"
            )
        if self.actuator not in ("flap", "camber"):
            raise ValueError(
                f"actuator must be 'flap' or 'camber' with a structure (the section pitches on "
                f"its spring), got {self.actuator!r}"
            )

    @property
    def section(self) -> TypicalSection | None:
        """The structure at the flight condition's air density (None for the clamped airfoil)."""
        if self.structure is None:
            return None
        return self.structure.at_density(self.flight.density)

    @property
    def speed_index(self) -> float | None:
        """``U / (b omega_alpha)`` of the structure at this flight condition (None if clamped)."""
        return None if self.structure is None else self.structure.speed_index(self.flight.airspeed)

    def _episode_steps_real(self) -> float:
        """The episode length as a real number (no overflow for absurd durations) [steps]."""
        if self.episode_steps is not None:
            return float(self.episode_steps)
        duration = (
            DEFAULT_EPISODE_DURATION if self.episode_duration is None else self.episode_duration
        )
        steps = duration / self.control_dt - 1e-9
        return max(1.0, float(math.ceil(steps))) if math.isfinite(steps) else math.inf

    def _episode_bytes(self, steps: float) -> float:
        """Memory per env that an episode of ``steps`` control steps needs [bytes]."""
        # the gust table (both fidelities): one float per solver-step boundary of the episode
        # (and one control period more), plus the preview reach
        furthest = max(self.preview_distances, default=0.0) * self.flight.seconds_per_chord
        table = 8.0 * (
            (steps + 1) * self.control_period + math.ceil(furthest / self.solver_dt_seconds) + 2
        )
        if self.fidelity == "rom":
            size = table
        else:
            solver_steps = steps * self.control_period
            size = _FULL_BYTES_PER_STEP_PER_PANEL * self.n_panels * solver_steps
            size += _FULL_FIXED_BYTES
            if math.isfinite(solver_steps):
                largest = 2.0 ** math.floor(math.log2(solver_steps))
                size += _FULL_FFT_ARRAYS * 16.0 * (self.n_panels + 1) * 2.0 * largest
            else:
                size = math.inf
            size += table
        return size * (2 if self.report_uncontrolled else 1)

    def _check_episode_size(self) -> None:
        from gustenv.solver.uvlm import format_bytes

        steps = self._episode_steps_real()
        size = self._episode_bytes(steps)
        if steps <= MAX_EPISODE_STEPS and size <= MAX_EPISODE_MEMORY:
            return
        if self.episode_steps is not None:
            given = f"episode_steps = {self.episode_steps}"
        else:
            name = "episode_duration" if self.episode_duration is not None else "the default"
            duration = (
                DEFAULT_EPISODE_DURATION if self.episode_duration is None else self.episode_duration
            )
            given = f"{name} = {duration:g} s ({steps:.3g} control steps)"
        what = (
            "the gust table, 8 bytes per solver step"
            if self.fidelity == "rom"
            else f"the UVLM history, {_FULL_BYTES_PER_STEP_PER_PANEL} n_panels bytes per solver "
            "step, and its FFTs at the peak"
        )
        raise ValueError(
            f"{given} would need about {format_bytes(size) if math.isfinite(size) else 'inf B'} "
            f"per env ({what}"
            f"{', twice with report_uncontrolled' if self.report_uncontrolled else ''}); "
            f"allowed are at most {MAX_EPISODE_STEPS} control steps and "
            f"{format_bytes(MAX_EPISODE_MEMORY)} per env"
        )

    @property
    def episode_memory_bytes(self) -> int:
        """Estimated peak memory per env of the state that grows with the episode [bytes].

        Both fidelities: the gust table (8 bytes per solver-step boundary and preview sample).
        "rom": nothing more. "full": the UVLM
        history (:class:`~gustenv.solver.history.DyadicFFTHistory`) after ``K`` solver steps,
        ``16 n K`` bytes (layers and pending sums), its 16 MiB kernel-spectra budget, and the
        FFT work arrays of its largest block, added at step ``c = 2**floor(log2 K)``: at most
        ``4 x 16 (n + 1) 2 c`` bytes for a moment (3.3 to 3.4 measured). Doubled with
        ``report_uncontrolled``. At most :data:`MAX_EPISODE_MEMORY` (checked at construction).
        """
        return int(self._episode_bytes(float(self.max_episode_steps)))

    @property
    def flight(self) -> FlightCondition:
        """The dimensional flight condition (airspeed, c/U, dynamic pressure, ...)."""
        return FlightCondition(
            mach=self.mach,
            chord=self.chord,
            altitude=self.altitude,
            speed_of_sound=self.speed_of_sound,
            airspeed=self.airspeed,
        )

    @property
    def surfaces(self) -> tuple[str, ...]:
        """Control surfaces in action order, e.g. ``("flap", "pitch")``."""
        return ACTUATORS[self.actuator]

    @property
    def solver_dt_seconds(self) -> float:
        """Solver time step ``dt c / U`` [s]."""
        return self.dt * self.flight.seconds_per_chord

    @property
    def control_dt(self) -> float:
        """Control step ``control_period dt c / U`` [s]."""
        return self.control_period * self.solver_dt_seconds

    @property
    def max_episode_steps(self) -> int:
        """Episode length [control steps]."""
        if self.episode_steps is not None:
            return self.episode_steps
        duration = (
            DEFAULT_EPISODE_DURATION if self.episode_duration is None else self.episode_duration
        )
        return max(1, math.ceil(duration / self.control_dt - 1e-9))

    @property
    def gust_onset(self) -> float:
        """Distance of a discrete gust's start upstream of the leading edge at t = 0 [m]."""
        furthest = max(self.preview_distances, default=0.0)
        return (furthest + self.gust_onset_chords) * self.chord

    @classmethod
    def resolve(cls, config: GustEnvConfig | None, overrides: dict) -> GustEnvConfig:
        """A config from an optional base config and keyword overrides of its fields.

        Parameters
        ----------
        config : GustEnvConfig or None
            Base configuration (default: all defaults).
        overrides : dict
            Field names and values replacing those of the base (validated again).

        Returns
        -------
        GustEnvConfig

        Raises
        ------
        TypeError
            If ``config`` is not a GustEnvConfig or an override is not a field.
        """
        if config is None:
            config = cls()
        elif not isinstance(config, cls):
            raise TypeError(f"config must be a GustEnvConfig or None, got {type(config).__name__}")
        if overrides:
            unknown = sorted(set(overrides) - set(cls.field_names()))
            if unknown:
                raise TypeError(
                    f"unknown GustEnvConfig field(s) {unknown}; valid fields are "
                    f"{list(cls.field_names())}"
                )
            config = replace(config, **overrides)
        return config

    @classmethod
    def field_names(cls) -> tuple[str, ...]:
        """Names of all fields (the keyword overrides accepted by the env)."""
        return tuple(f.name for f in fields(cls))
