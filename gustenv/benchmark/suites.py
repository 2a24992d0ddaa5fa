r"""Named, fixed benchmark suites: lists of gust cases with every parameter pinned.

A suite is a function ``suite(config_overrides=None) -> list[BenchmarkCase]`` registered in
:data:`SUITES`. Each :class:`BenchmarkCase` holds its own :class:`~gustenv.envs.GustEnvConfig`
(flight condition, actuator, episode length) and its :class:`~gustenv.gusts.GustField`. Nothing is
drawn at random: the only randomness is the seeded turbulence records, so a suite gives the same
numbers on every run.

Common settings (module constants): chord :data:`BENCHMARK_CHORD` = 2 m, ISA altitude
:data:`BENCHMARK_ALTITUDE` = 5000 m, CS-25 flight profile alleviation factor
:data:`BENCHMARK_FG` = 1, trailing-edge flap with the env's default limits (15 deg, 60 deg/s,
20 ms lag), reduced-order model (``fidelity="rom"``; pass ``{"fidelity": "full"}`` for the UVLM).
Discrete gusts start :attr:`GustEnvConfig.gust_onset` upstream of the leading edge at t = 0
(ahead of the furthest preview sensor, so the sensors see them first); turbulence has no front.

Episode length, in chords travelled ``s = U t / c``: the distance the gust needs to pass the
leading edge (onset + gust length) divided by the chord, plus :data:`DECAY_CHORDS` = 30 chords
for the loads to decay (the Kussner/Wagner responses are within about 3 % of their final value
after 60 semichords), capped at :data:`MAX_EPISODE_CHORDS` = 300 chords so that a small chord
override does not make an episode of thousands of steps (the 1-cos peak stays inside the episode
for chords above about 0.4 m). It is converted to seconds with ``c / U`` of the case.

The suites (name, number of cases, cases):

``cs25-1cos`` (18)
    CS-25.341(a) 1-cos gusts, H = 9, 20, 35, 50, 75, 107 m at M = 0.3, 0.5, 0.7;
    U_ds = U_ref(h) F_g (H/107)^(1/6) (TAS) at h = 5000 m, F_g = 1, upward
``von-karman`` (5)
    von Karman turbulence, L = 762 m, sigma_w = 0.2 U_sigma(h) (CS-25.341(b)), seeds 301-305,
    M = 0.5, 60 s each scored after a 5 s burn-in
``sharp-edged`` (6)
    sharp-edged gusts of +5 and +10 m/s at M = 0.3, 0.5, 0.7
``vortex`` (4)
    convected vortex, peak upwash 10 m/s, 0.25, 0.5, 1 and 2 chords above the chord line, core
    radius 0.1 chord, M = 0.5
``smoke`` (2)
    1-cos H = 9 m and sharp-edged +5 m/s at M = 0.5, 5 chords of decay (tests)
``aeroelastic-cs25`` (18)
    the elastic reference section (:mod:`gustenv.envs.presets`, flutter at M = 0.6): CS-25 1-cos
    gusts H = 9 ... 107 m at M = 0.3, 0.4, 0.5 (all at least 1.2 below the flutter speed); the
    tuned gust of each Mach and load is the gradient of the largest peak
    (:func:`~gustenv.benchmark.report.tuned_gust_envelope`)
``aeroelastic-von-karman`` (5)
    the elastic section in von Karman turbulence, sigma_w = 0.2 U_sigma, seeds 311-315, M = 0.5,
    60 s each scored after a 5 s burn-in
``flutter-suppression`` (3)
    the elastic section at 1.05, 1.1 and 1.2 times its flutter speed (M = 0.63, 0.66, 0.72) in
    light turbulence (sigma_w = 0.03 U_sigma, seed 321), 3 s, the limits ``|h| = 0.3 m`` and
    ``|alpha| = 5 deg`` of ``FlutterSuppression-v0``
``aeroelastic-smoke`` (1)
    the elastic section, 1-cos H = 20 m at M = 0.5, 10 chords of decay (tests, the committed
    reference policy of ``AeroelasticGustAlleviation-v0``)
``flutter-smoke`` (1)
    the elastic section at 1.1 U_F in the turbulence of ``flutter-suppression``, 1.5 s: long
    enough for the open loop to reach a limit (after about 1.0 s) (tests, the committed
    reference policy of ``FlutterSuppression-v0``)
``robustness`` (79)
    base cases x named perturbations (off-design Mach, fixed and rescheduled designs, sensor
    noise, LIDAR errors, delays, a degraded actuator, model mismatch), clamped and elastic
    (:mod:`gustenv.benchmark.robustness`)

The elastic suites report the structural loads (``peak_bending``, ``rms_bending``,
``peak_torsion``, ``rms_torsion`` and their reductions) besides the lift; on
``flutter-suppression`` the open loop diverges and ends early (``terminated``), so what counts
there is whether a controller holds the section for the whole episode (``steps``,
``terminated``) and with what loads.

Why 0.2 U_sigma: U_sigma (about 25 m/s at 5000 m) is the limit-load design intensity of the
continuous-turbulence criterion, used with the frequency-domain load ratio A-bar; a time-domain
record at sigma_w = U_sigma reaches 3 sigma_w = 75 m/s, i.e. w/U up to 0.8 rad at M = 0.3, far
outside thin-airfoil theory and far beyond a 15 deg flap. 0.2 U_sigma (about 5.0 m/s, sigma_w/U
of 0.03 at M = 0.5) is severe but linear, and is the level of the env's fixed validation and test
scenarios (:mod:`gustenv.envs.scenarios`) and of ``gustenv simulate``, so benchmark and training
gusts are comparable. The seeds 301-305 are disjoint from those of the scenario sets.

References
----------
.. [1] EASA, *Certification Specifications for Large Aeroplanes CS-25*, CS 25.341(a) discrete
   gust, (b) continuous turbulence.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping
from dataclasses import dataclass, replace
from typing import Any

from gustenv.envs.config import GustEnvConfig
from gustenv.gusts import (
    ConvectedVortex,
    GustField,
    OneMinusCosineGust,
    SharpEdgedGust,
    VonKarmanTurbulence,
    cs25_turbulence_intensity,
)

__all__ = [
    "BenchmarkCase",
    "SUITES",
    "make_suite",
    "cs25_one_minus_cosine_suite",
    "von_karman_suite",
    "sharp_edged_suite",
    "vortex_suite",
    "smoke_suite",
    "aeroelastic_cs25_suite",
    "aeroelastic_von_karman_suite",
    "flutter_suppression_suite",
    "robustness_suite",
    "aeroelastic_smoke_suite",
    "flutter_smoke_suite",
    "AEROELASTIC_CS25_MACHS",
    "AEROELASTIC_TURBULENCE_SEEDS",
    "FLUTTER_SPEED_FACTORS",
    "episode_duration",
    "BENCHMARK_ALTITUDE",
    "BENCHMARK_CHORD",
    "BENCHMARK_FG",
    "DECAY_CHORDS",
    "MAX_EPISODE_CHORDS",
    "CS25_GRADIENTS",
    "CS25_MACHS",
    "TURBULENCE_FRACTION",
    "TURBULENCE_SEEDS",
    "TURBULENCE_MACH",
    "TURBULENCE_DURATION",
    "TURBULENCE_BURN_IN",
    "TURBULENCE_LENGTH_SCALE",
    "SHARP_AMPLITUDES",
    "SHARP_MACHS",
    "VORTEX_MISS_DISTANCES",
    "VORTEX_PEAK_UPWASH",
    "VORTEX_CORE_RADIUS",
    "VORTEX_MACH",
]

#: ISA altitude of every suite (density, speed of sound, CS-25 amplitudes) [m]
BENCHMARK_ALTITUDE = 5000.0
#: chord of every suite [m]
BENCHMARK_CHORD = 2.0
#: CS-25 flight profile alleviation factor F_g of the gust amplitudes [-]
BENCHMARK_FG = 1.0
#: chords travelled after the gust has passed the leading edge, for the loads to decay [chords]
DECAY_CHORDS = 30.0
#: longest episode [chords travelled]
MAX_EPISODE_CHORDS = 300.0

#: 1-cos gust gradients H of "cs25-1cos", spanning the CS-25 range 9-107 m [m]
CS25_GRADIENTS = (9.0, 20.0, 35.0, 50.0, 75.0, 107.0)
#: Mach numbers of "cs25-1cos" [-]
CS25_MACHS = (0.3, 0.5, 0.7)

#: von Karman intensity as a fraction of the CS-25 U_sigma (see the module docstring) [-]
TURBULENCE_FRACTION = 0.2
#: seeds of the "von-karman" records (disjoint from the env's scenario sets)
TURBULENCE_SEEDS = (301, 302, 303, 304, 305)
#: Mach number of "von-karman" [-]
TURBULENCE_MACH = 0.5
#: scored record of each "von-karman" case, after the burn-in [s] (long enough for spectra:
#: about 12 correlation times L/U of the 762 m scale at M = 0.5, and 5000 chords)
TURBULENCE_DURATION = 60.0
#: start of each turbulence episode left out of the metrics [s] (the start-up transient:
#: the airfoil and the controllers' states start at rest inside the turbulence)
TURBULENCE_BURN_IN = 5.0
#: von Karman length scale (CS-25: 2500 ft) [m]
TURBULENCE_LENGTH_SCALE = 762.0
#: turbulence record: samples (a fast FFT size) and spacing per chord [-], [chords]
_TURBULENCE_SAMPLES = 2**18
_TURBULENCE_SPACING = 1.0 / 16.0

#: sharp-edged gust amplitudes (upward) of "sharp-edged" [m/s]
SHARP_AMPLITUDES = (5.0, 10.0)
#: Mach numbers of "sharp-edged" [-]
SHARP_MACHS = (0.3, 0.5, 0.7)

#: vortex heights above the chord line of "vortex" [chords]
VORTEX_MISS_DISTANCES = (0.25, 0.5, 1.0, 2.0)
#: peak upwash Gamma / (4 pi sqrt(z_v^2 + r_c^2)) of "vortex" [m/s]
VORTEX_PEAK_UPWASH = 10.0
#: vortex (Scully) core radius [chords]
VORTEX_CORE_RADIUS = 0.1
#: Mach number of "vortex" [-]
VORTEX_MACH = 0.5
#: vortex start beyond the gust onset, in core-corrected miss distances (upwash 1/4 of peak) [-]
_VORTEX_LEAD = 8.0

#: decay of the "smoke" cases [chords]
_SMOKE_DECAY_CHORDS = 5.0

#: fields a suite sets per case; they cannot be overridden
_SUITE_FIELDS = ("mach", "episode_duration", "episode_steps")
#: fields an elastic suite fixes besides those (the section and its flight condition)
_ELASTIC_FIELDS = ("structure", "chord", "altitude")
#: Mach numbers of ``aeroelastic-cs25`` (the reference section flutters at M = 0.6)
AEROELASTIC_CS25_MACHS = (0.3, 0.4, 0.5)
#: turbulence seeds and record length of ``aeroelastic-von-karman`` [-], [s]
AEROELASTIC_TURBULENCE_SEEDS = (311, 312, 313, 314, 315)
AEROELASTIC_TURBULENCE_DURATION = 60.0
#: airspeeds of ``flutter-suppression`` as multiples of the flutter speed [-]
FLUTTER_SPEED_FACTORS = (1.05, 1.1, 1.2)
#: turbulence of ``flutter-suppression``: fraction of U_sigma, seed, episode [-], [-], [s]
FLUTTER_TURBULENCE_FRACTION = 0.03
FLUTTER_TURBULENCE_SEED = 321
FLUTTER_DURATION = 3.0
#: the elastic smoke cases: 1-cos gradient [m], Mach number [-], decay [chords]; the flutter
#: smoke case's speed factor [-] and episode [s]
AEROELASTIC_SMOKE_GRADIENT = 20.0
AEROELASTIC_SMOKE_MACH = 0.5
AEROELASTIC_SMOKE_DECAY_CHORDS = 10.0
FLUTTER_SMOKE_FACTOR = 1.1
FLUTTER_SMOKE_DURATION = 1.5


@dataclass(frozen=True)
class BenchmarkCase:
    """One benchmark case: an env configuration and the gust flown through.

    Parameters
    ----------
    name : str
        Unique label within the suite (tables, plots).
    config : GustEnvConfig
        Environment settings, including the episode length.
    gust : GustField
        The gust, with its own timing (t = 0 at the env reset).
    family : str
        Gust family: "1cos", "vonkarman", "sharp" or "vortex".
    gradient : float or None, optional
        1-cos gust gradient H [m].
    amplitude : float or None, optional
        Gust amplitude: U_ds (1-cos), sigma_w (turbulence), step (sharp-edged), peak upwash
        (vortex) [m/s].
    seed : int or None, optional
        Turbulence record seed.
    miss_distance : float or None, optional
        Vortex height above the chord line [chords].
    env_seed : int, optional
        Seed of the env reset (observation noise, if any); the same for every controller.
    burn_in : float, optional
        Start of the episode left out of the metrics [s], >= 0 (turbulence: the airfoil
        starts at rest inside the turbulence, and the start-up transient is not a load of
        the flight); the episode is ``burn_in`` longer than the scored record.
    """

    name: str
    config: GustEnvConfig
    gust: GustField
    family: str
    gradient: float | None = None
    amplitude: float | None = None
    seed: int | None = None
    miss_distance: float | None = None
    env_seed: int = 0
    burn_in: float = 0.0

    @property
    def mach(self) -> float:
        """Mach number [-]."""
        return self.config.mach

    @property
    def duration(self) -> float:
        """Episode length, ``max_episode_steps`` control steps [s]."""
        return self.config.max_episode_steps * self.config.control_dt

    @property
    def steps(self) -> int:
        """Episode length [control steps]."""
        return self.config.max_episode_steps


# ---------------------------------------------------------------------- helpers
def _base_config(config_overrides: Mapping[str, Any] | None) -> GustEnvConfig:
    """The common configuration with the user's overrides (not the per-case fields)."""
    overrides = dict(config_overrides or {})
    fixed = sorted(set(overrides) & set(_SUITE_FIELDS))
    if fixed:
        raise ValueError(
            f"config_overrides may not set {fixed}: each suite fixes the Mach number and the "
            "episode length of its cases"
        )
    unknown = sorted(set(overrides) - set(GustEnvConfig.field_names()))
    if unknown:
        raise ValueError(
            f"unknown GustEnvConfig field(s) {unknown} in config_overrides; valid fields are "
            f"{list(GustEnvConfig.field_names())}"
        )
    settings: dict[str, Any] = {
        "chord": BENCHMARK_CHORD,
        "altitude": BENCHMARK_ALTITUDE,
        "fidelity": "rom",
        "actuator": "flap",
    }
    settings.update(overrides)
    return GustEnvConfig(**settings)


def episode_duration(
    config: GustEnvConfig, gust_distance: float, decay_chords: float = DECAY_CHORDS
) -> float:
    """Episode length covering a gust's passage plus its decay.

    ``s = min(gust_distance / c + decay_chords, MAX_EPISODE_CHORDS)`` chords travelled,
    converted to seconds with ``c / U``.

    Parameters
    ----------
    config : GustEnvConfig
        Supplies the chord c [m] and the airspeed U [m/s].
    gust_distance : float
        Penetration distance after which the gust has passed the leading edge (onset plus gust
        length), >= 0 [m].
    decay_chords : float, optional
        Chords travelled added for the loads to decay, >= 0 [chords].

    Returns
    -------
    float
        Episode duration [s].
    """
    chords = min(gust_distance / config.chord + decay_chords, MAX_EPISODE_CHORDS)
    return chords * config.flight.seconds_per_chord


def _with_mach(base: GustEnvConfig, mach: float) -> GustEnvConfig:
    # the airspeed follows from M and the ISA; "airspeed" only exists for M = 0
    return replace(base, mach=mach)


def _turbulence(cfg: GustEnvConfig, fraction: float, seed: int) -> VonKarmanTurbulence:
    sigma = fraction * float(cs25_turbulence_intensity(cfg.altitude, BENCHMARK_FG))
    spacing = _TURBULENCE_SPACING * cfg.chord
    return VonKarmanTurbulence(
        intensity=sigma,
        length_scale=TURBULENCE_LENGTH_SCALE,
        seed=seed,
        record_length=_TURBULENCE_SAMPLES * spacing,
        spacing=spacing,
    )


# ---------------------------------------------------------------------- suites
def cs25_one_minus_cosine_suite(
    config_overrides: Mapping[str, Any] | None = None,
) -> list[BenchmarkCase]:
    """CS-25.341(a) 1-cos gusts: H = 9, 20, 35, 50, 75, 107 m at M = 0.3, 0.5, 0.7 (18 cases).

    The amplitude is the design gust velocity U_ds = U_ref(h) F_g (H/107)^(1/6), converted from
    EAS to TAS at the case's altitude (default :data:`BENCHMARK_ALTITUDE`), F_g =
    :data:`BENCHMARK_FG`; the gust is upward and starts ``config.gust_onset`` upstream of the
    leading edge. Episode: ``(onset + 2H) / c + 30`` chords (:func:`episode_duration`).

    Parameters
    ----------
    config_overrides : mapping or None, optional
        GustEnvConfig fields applied to every case (e.g. ``{"fidelity": "full"}``), except the
        per-case ``mach``, ``episode_duration`` and ``episode_steps``.

    Returns
    -------
    list of BenchmarkCase
        Mach-major order (all gradients at M = 0.3 first).
    """
    return _one_minus_cosine_cases(_base_config(config_overrides), CS25_MACHS, "")


def _one_minus_cosine_cases(base: GustEnvConfig, machs, prefix: str) -> list[BenchmarkCase]:
    """The CS-25 1-cos cases of every gradient at each Mach number (Mach-major order)."""
    cases = []
    for mach in machs:
        cfg = _with_mach(base, mach)
        onset = cfg.gust_onset
        for gradient in CS25_GRADIENTS:
            gust = OneMinusCosineGust.cs25(
                gradient, cfg.altitude, flight_profile_alleviation=BENCHMARK_FG, onset=onset
            )
            case_cfg = replace(cfg, episode_duration=episode_duration(cfg, onset + 2.0 * gradient))
            cases.append(
                BenchmarkCase(
                    name=f"{prefix}1cos H={gradient:g}m M={mach:g}",
                    config=case_cfg,
                    gust=gust,
                    family="1cos",
                    gradient=gradient,
                    amplitude=gust.amplitude,
                )
            )
    return cases


def von_karman_suite(config_overrides: Mapping[str, Any] | None = None) -> list[BenchmarkCase]:
    """Von Karman turbulence, sigma_w = 0.2 U_sigma(h), 5 seeds at M = 0.5, 60 s each.

    Each episode is :data:`TURBULENCE_BURN_IN` + :data:`TURBULENCE_DURATION` long; the metrics
    leave out the burn-in (``BenchmarkCase.burn_in``), and report the load ratios A-bar =
    sigma_load / sigma_w of CS-25.341(b) (``a_bar_*``).

    U_sigma is the CS-25.341(b) design intensity at the case's altitude with F_g =
    :data:`BENCHMARK_FG`; L = 762 m; the record has 2^18 samples spaced c/16. See the module
    docstring for the choice of the fraction :data:`TURBULENCE_FRACTION`.

    Parameters
    ----------
    config_overrides : mapping or None, optional
        As for :func:`cs25_one_minus_cosine_suite`.

    Returns
    -------
    list of BenchmarkCase
        One case per seed of :data:`TURBULENCE_SEEDS`.
    """
    base = _base_config(config_overrides)
    cfg = replace(
        _with_mach(base, TURBULENCE_MACH),
        episode_duration=TURBULENCE_BURN_IN + TURBULENCE_DURATION,
    )
    return _turbulence_cases(cfg, TURBULENCE_SEEDS, "")


def _turbulence_cases(cfg: GustEnvConfig, seeds, prefix: str) -> list[BenchmarkCase]:
    """One von Karman case per seed at ``TURBULENCE_FRACTION`` U_sigma."""
    cases = []
    for seed in seeds:
        gust = _turbulence(cfg, TURBULENCE_FRACTION, seed)
        cases.append(
            BenchmarkCase(
                name=f"{prefix}von Karman seed {seed} M={cfg.mach:g}",
                config=cfg,
                gust=gust,
                family="vonkarman",
                amplitude=gust.intensity,
                seed=seed,
                burn_in=TURBULENCE_BURN_IN,
            )
        )
    return cases


def sharp_edged_suite(config_overrides: Mapping[str, Any] | None = None) -> list[BenchmarkCase]:
    """Sharp-edged gusts of +5 and +10 m/s at M = 0.3, 0.5, 0.7 (6 cases).

    Episode: ``onset / c + 30`` chords, so the lift reaches about 97 % of its steady value.

    Parameters
    ----------
    config_overrides : mapping or None, optional
        As for :func:`cs25_one_minus_cosine_suite`.

    Returns
    -------
    list of BenchmarkCase
        Mach-major order.
    """
    base = _base_config(config_overrides)
    cases = []
    for mach in SHARP_MACHS:
        cfg = _with_mach(base, mach)
        onset = cfg.gust_onset
        case_cfg = replace(cfg, episode_duration=episode_duration(cfg, onset))
        for amplitude in SHARP_AMPLITUDES:
            cases.append(
                BenchmarkCase(
                    name=f"sharp {amplitude:g}m/s M={mach:g}",
                    config=case_cfg,
                    gust=SharpEdgedGust(amplitude=amplitude, onset=onset),
                    family="sharp",
                    amplitude=amplitude,
                )
            )
    return cases


def vortex_suite(config_overrides: Mapping[str, Any] | None = None) -> list[BenchmarkCase]:
    """Convected vortices passing 0.25, 0.5, 1 and 2 chords above the chord line, M = 0.5.

    Peak upwash Gamma / (4 pi r) = 10 m/s with r = sqrt(z_v^2 + r_c^2), Scully core r_c = 0.1 c.
    The vortex starts ``gust_onset + 8 r`` upstream of the leading edge (its upwash there a
    quarter of the peak, as in the env's scenarios); the episode ends 30 chords after it is
    ``8 r`` past the trailing edge.

    Parameters
    ----------
    config_overrides : mapping or None, optional
        As for :func:`cs25_one_minus_cosine_suite`.

    Returns
    -------
    list of BenchmarkCase
        One case per miss distance of :data:`VORTEX_MISS_DISTANCES`.
    """
    base = _base_config(config_overrides)
    cfg = _with_mach(base, VORTEX_MACH)
    c = cfg.chord
    cases = []
    for miss in VORTEX_MISS_DISTANCES:
        z = miss * c
        core = VORTEX_CORE_RADIUS * c
        r = math.hypot(z, core)
        onset = cfg.gust_onset + _VORTEX_LEAD * r
        gust = ConvectedVortex(
            circulation=4.0 * math.pi * r * VORTEX_PEAK_UPWASH,
            miss_distance=z,
            onset=onset,
            core_radius=core,
        )
        case_cfg = replace(
            cfg, episode_duration=episode_duration(cfg, onset + c + _VORTEX_LEAD * r)
        )
        cases.append(
            BenchmarkCase(
                name=f"vortex z={miss:g}c M={VORTEX_MACH:g}",
                config=case_cfg,
                gust=gust,
                family="vortex",
                amplitude=VORTEX_PEAK_UPWASH,
                miss_distance=miss,
            )
        )
    return cases


def smoke_suite(config_overrides: Mapping[str, Any] | None = None) -> list[BenchmarkCase]:
    """Two short cases for tests: CS-25 1-cos H = 9 m and sharp-edged +5 m/s at M = 0.5.

    Parameters
    ----------
    config_overrides : mapping or None, optional
        As for :func:`cs25_one_minus_cosine_suite`.

    Returns
    -------
    list of BenchmarkCase
        The two cases, each with only 5 chords of decay (about 165 and 75 control steps).
    """
    base = _base_config(config_overrides)
    cfg = _with_mach(base, 0.5)
    onset = cfg.gust_onset
    gradient = 9.0
    gust = OneMinusCosineGust.cs25(
        gradient, cfg.altitude, flight_profile_alleviation=BENCHMARK_FG, onset=onset
    )
    cos_cfg = replace(
        cfg,
        episode_duration=episode_duration(cfg, onset + 2.0 * gradient, _SMOKE_DECAY_CHORDS),
    )
    sharp_cfg = replace(cfg, episode_duration=episode_duration(cfg, onset, _SMOKE_DECAY_CHORDS))
    return [
        BenchmarkCase(
            "smoke 1cos H=9m M=0.5",
            cos_cfg,
            gust,
            "1cos",
            gradient=gradient,
            amplitude=gust.amplitude,
        ),
        BenchmarkCase(
            "smoke sharp 5m/s M=0.5",
            sharp_cfg,
            SharpEdgedGust(5.0, onset=onset),
            "sharp",
            amplitude=5.0,
        ),
    ]


# ---------------------------------------------------------------------- elastic section
def _elastic_base(preset, config_overrides: Mapping[str, Any] | None) -> GustEnvConfig:
    overrides = dict(config_overrides or {})
    fixed = sorted(set(overrides) & set(_SUITE_FIELDS + _ELASTIC_FIELDS))
    if fixed:
        raise ValueError(
            f"config_overrides may not set {fixed}: the elastic suites fix the section, its "
            "flight condition and the episode length of their cases"
        )
    _base_config(overrides)  # the same checks of the field names
    return preset(**overrides)


def aeroelastic_cs25_suite(
    config_overrides: Mapping[str, Any] | None = None,
) -> list[BenchmarkCase]:
    """CS-25 1-cos gusts on the elastic reference section: H = 9 ... 107 m at M = 0.3, 0.4, 0.5.

    The configuration is :func:`gustenv.envs.presets.aeroelastic_config` (the section of
    ``AeroelasticGustAlleviation-v0``, reward on the bending and torsion loads) at each Mach
    number; amplitudes and episode lengths as in :func:`cs25_one_minus_cosine_suite`. The
    tuned-gust search of CS-25.341(a) is the maximum over the gradients of each Mach number
    (:func:`~gustenv.benchmark.report.tuned_gust_envelope`).

    Parameters
    ----------
    config_overrides : mapping or None, optional
        GustEnvConfig fields applied to every case, except ``mach``, ``episode_duration``,
        ``episode_steps``, ``structure``, ``chord`` and ``altitude``.

    Returns
    -------
    list of BenchmarkCase
        Mach-major order.
    """
    from gustenv.envs.presets import aeroelastic_config

    base = _elastic_base(aeroelastic_config, config_overrides)
    return _one_minus_cosine_cases(base, AEROELASTIC_CS25_MACHS, "elastic ")


def aeroelastic_von_karman_suite(
    config_overrides: Mapping[str, Any] | None = None,
) -> list[BenchmarkCase]:
    """Von Karman turbulence on the elastic reference section: 5 seeds at M = 0.5, 60 s each
    scored after a :data:`TURBULENCE_BURN_IN` burn-in.

    sigma_w = :data:`TURBULENCE_FRACTION` U_sigma(h) as in :func:`von_karman_suite`; the
    configuration is :func:`gustenv.envs.presets.aeroelastic_config`.

    Parameters
    ----------
    config_overrides : mapping or None, optional
        As for :func:`aeroelastic_cs25_suite`.

    Returns
    -------
    list of BenchmarkCase
        One case per seed of :data:`AEROELASTIC_TURBULENCE_SEEDS`.
    """
    from gustenv.envs.presets import aeroelastic_config

    base = _elastic_base(aeroelastic_config, config_overrides)
    cfg = replace(base, episode_duration=TURBULENCE_BURN_IN + AEROELASTIC_TURBULENCE_DURATION)
    return _turbulence_cases(cfg, AEROELASTIC_TURBULENCE_SEEDS, "elastic ")


def flutter_suppression_suite(
    config_overrides: Mapping[str, Any] | None = None,
) -> list[BenchmarkCase]:
    """The elastic section beyond its flutter speed: 1.05, 1.1 and 1.2 U_F in light turbulence.

    The configuration is :func:`gustenv.envs.presets.flutter_suppression_config` (limits,
    termination, reward) at ``M = factor M_F`` (the same altitude, so the airspeed is
    ``factor U_F``), with one turbulence record (sigma_w = :data:`FLUTTER_TURBULENCE_FRACTION`
    U_sigma, seed :data:`FLUTTER_TURBULENCE_SEED`) of :data:`FLUTTER_DURATION` s.

    Parameters
    ----------
    config_overrides : mapping or None, optional
        As for :func:`aeroelastic_cs25_suite`.

    Returns
    -------
    list of BenchmarkCase
        One case per factor of :data:`FLUTTER_SPEED_FACTORS`.
    """
    from gustenv.envs.presets import flutter_suppression_config

    base = _elastic_base(flutter_suppression_config, config_overrides)
    return [_flutter_case(base, f, FLUTTER_DURATION, "flutter") for f in FLUTTER_SPEED_FACTORS]


def _flutter_case(base: GustEnvConfig, factor: float, duration: float, label: str):
    """The section at ``factor`` U_F (same altitude) in the flutter suites' turbulence."""
    from gustenv.envs.presets import REFERENCE_FLUTTER_MACH

    cfg = replace(
        _with_mach(base, round(factor * REFERENCE_FLUTTER_MACH, 6)), episode_duration=duration
    )
    gust = _turbulence(cfg, FLUTTER_TURBULENCE_FRACTION, FLUTTER_TURBULENCE_SEED)
    return BenchmarkCase(
        name=f"{label} {factor:g} U_F M={cfg.mach:g}",
        config=cfg,
        gust=gust,
        family="vonkarman",
        amplitude=gust.intensity,
        seed=FLUTTER_TURBULENCE_SEED,
    )


def aeroelastic_smoke_suite(
    config_overrides: Mapping[str, Any] | None = None,
) -> list[BenchmarkCase]:
    """One short elastic case for tests: CS-25 1-cos H = 20 m at M = 0.5, 10 chords of decay.

    Parameters
    ----------
    config_overrides : mapping or None, optional
        As for :func:`aeroelastic_cs25_suite`.

    Returns
    -------
    list of BenchmarkCase
        The case (about 350 control steps), amplitude as in :func:`cs25_one_minus_cosine_suite`.
    """
    from gustenv.envs.presets import aeroelastic_config

    base = _elastic_base(aeroelastic_config, config_overrides)
    cfg = _with_mach(base, AEROELASTIC_SMOKE_MACH)
    onset = cfg.gust_onset
    gradient = AEROELASTIC_SMOKE_GRADIENT
    gust = OneMinusCosineGust.cs25(
        gradient, cfg.altitude, flight_profile_alleviation=BENCHMARK_FG, onset=onset
    )
    cfg = replace(
        cfg,
        episode_duration=episode_duration(
            cfg, onset + 2.0 * gradient, AEROELASTIC_SMOKE_DECAY_CHORDS
        ),
    )
    name = f"elastic smoke 1cos H={gradient:g}m M={cfg.mach:g}"
    return [BenchmarkCase(name, cfg, gust, "1cos", gradient=gradient, amplitude=gust.amplitude)]


def flutter_smoke_suite(
    config_overrides: Mapping[str, Any] | None = None,
) -> list[BenchmarkCase]:
    """One short flutter case for tests: 1.1 U_F in the turbulence of ``flutter-suppression``.

    Parameters
    ----------
    config_overrides : mapping or None, optional
        As for :func:`aeroelastic_cs25_suite`.

    Returns
    -------
    list of BenchmarkCase
        The case, :data:`FLUTTER_SMOKE_DURATION` s (about 1590 control steps); the open loop
        reaches a limit after about 1090 of them.
    """
    from gustenv.envs.presets import flutter_suppression_config

    base = _elastic_base(flutter_suppression_config, config_overrides)
    return [_flutter_case(base, FLUTTER_SMOKE_FACTOR, FLUTTER_SMOKE_DURATION, "flutter smoke")]


def robustness_suite(config_overrides: Mapping[str, Any] | None = None) -> list[BenchmarkCase]:
    """The robustness grid, :func:`gustenv.benchmark.robustness.robustness_suite` (seed 0).

    Parameters
    ----------
    config_overrides : mapping or None, optional
        As for :func:`cs25_one_minus_cosine_suite`.

    Returns
    -------
    list of BenchmarkCase
        :class:`~gustenv.benchmark.robustness.RobustnessCase` objects.
    """
    from gustenv.benchmark.robustness import robustness_suite as grid

    return grid(config_overrides)


#: the named suites: name -> function(config_overrides) -> list of BenchmarkCase
SUITES: dict[str, Callable[..., list[BenchmarkCase]]] = {
    "cs25-1cos": cs25_one_minus_cosine_suite,
    "von-karman": von_karman_suite,
    "sharp-edged": sharp_edged_suite,
    "vortex": vortex_suite,
    "smoke": smoke_suite,
    "aeroelastic-cs25": aeroelastic_cs25_suite,
    "aeroelastic-von-karman": aeroelastic_von_karman_suite,
    "flutter-suppression": flutter_suppression_suite,
    "robustness": robustness_suite,
    "aeroelastic-smoke": aeroelastic_smoke_suite,
    "flutter-smoke": flutter_smoke_suite,
}


def make_suite(
    name: str,
    config_overrides: Mapping[str, Any] | None = None,
    fidelity: str | None = None,
) -> list[BenchmarkCase]:
    """The cases of a named suite.

    Parameters
    ----------
    name : str
        A key of :data:`SUITES`.
    config_overrides : mapping or None, optional
        GustEnvConfig fields applied to every case (not ``mach``, ``episode_duration``,
        ``episode_steps``).
    fidelity : {"rom", "full"} or None, optional
        Aerodynamic model; None keeps the suite's ("rom" unless overridden).

    Returns
    -------
    list of BenchmarkCase
        The cases.
    """
    if name not in SUITES:
        raise ValueError(f"suite must be one of {tuple(SUITES)}, got {name!r}")
    overrides = dict(config_overrides or {})
    if fidelity is not None:
        overrides["fidelity"] = fidelity
    return SUITES[name](overrides)
