"""Gust scenarios of the environment: random draws ("train") and fixed sets ("validation", "test").

A scenario is a gust family with its parameters; :meth:`Scenario.build` turns it into a
:class:`~gustenv.gusts.GustField` for a given :class:`~gustenv.envs.GustEnvConfig` (chord,
altitude for the CS-25 amplitudes, the onset distance ahead of the preview sensors). The families:

============= ==================================================================================
``sharp``     :class:`~gustenv.gusts.SharpEdgedGust` of ``amplitude`` [m/s]
``1cos``      :class:`~gustenv.gusts.OneMinusCosineGust`, gradient H [m], amplitude
              ``cs25_fraction`` x the CS-25 design gust velocity U_ds(H, altitude) (TAS)
``sine``      :class:`~gustenv.gusts.SinusoidalGust` of ``amplitude`` [m/s] and reduced frequency
              k = omega c / (2 U), starting with phase 0 at the onset
``vonkarman`` :class:`~gustenv.gusts.VonKarmanTurbulence`, sigma_w = ``cs25_fraction`` x the CS-25
              design intensity U_sigma(altitude), L = 762 m, seeded record
``dryden``    :class:`~gustenv.gusts.DrydenTurbulence`, same intensity, L = 533.4 m
``vortex``    :class:`~gustenv.gusts.ConvectedVortex` with peak upwash ``amplitude`` [m/s] at
              ``miss_distance`` [chords] above (negative: below) the chord line
``calm``      no gust (a sharp-edged gust of amplitude 0)
============= ==================================================================================

Discrete gusts start :attr:`GustEnvConfig.gust_onset` upstream of the leading edge at t = 0 (the
vortex a further 8 core-corrected miss distances, where its upwash is a quarter of its peak), so
that the preview sensors see them first. Turbulence has no front: it is present from t = 0.

The fixed sets hold parameters disjoint from each other (gradients, frequencies, seeds), so a
policy tuned on "validation" is tested on gusts it has not seen.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from gustenv.envs.config import GUST_FAMILIES, GustEnvConfig
from gustenv.gusts import (
    ConvectedVortex,
    DrydenTurbulence,
    GustField,
    OneMinusCosineGust,
    SharpEdgedGust,
    SinusoidalGust,
    VonKarmanTurbulence,
    cs25_design_gust_velocity,
    cs25_turbulence_intensity,
)

__all__ = [
    "Scenario",
    "VALIDATION_SCENARIOS",
    "TEST_SCENARIOS",
    "scenario_list",
    "draw_scenario",
]

#: samples of a turbulence record (2**16, a fast FFT size: 4096 chords, about 10 L for a 2 m
#: chord, far longer than an episode; the record is periodic)
_TURBULENCE_SAMPLES = 2**16
#: turbulence record spacing per chord [chords]
_TURBULENCE_SPACING = 1.0 / 16.0
#: distance of the vortex beyond the gust onset, in core-corrected miss distances [-]
_VORTEX_LEAD = 8.0


@dataclass(frozen=True)
class Scenario:
    """One gust scenario: a family and its parameters (fields not used by the family are None).

    Parameters
    ----------
    family : str
        One of ``("sharp", "1cos", "sine", "vonkarman", "dryden", "vortex", "calm")``.
    name : str, optional
        Label for tables and ``info["scenario"]``.
    amplitude : float or None, optional
        Signed upwash amplitude of "sharp" and "sine", signed peak upwash of "vortex" [m/s].
    cs25_fraction : float or None, optional
        Signed fraction of the CS-25 U_ds ("1cos") or U_sigma ("vonkarman", "dryden") [-].
    gradient : float or None, optional
        1-cos gust gradient H, in [9, 107] [m].
    reduced_frequency : float or None, optional
        Sinusoidal gust k = omega c / (2 U), > 0 [-].
    seed : int or None, optional
        Turbulence record seed, >= 0.
    miss_distance : float or None, optional
        Vortex height above the chord line, nonzero [chords].
    """

    family: str
    name: str = ""
    amplitude: float | None = None
    cs25_fraction: float | None = None
    gradient: float | None = None
    reduced_frequency: float | None = None
    seed: int | None = None
    miss_distance: float | None = None

    _REQUIRED = {
        "sharp": ("amplitude",),
        "1cos": ("cs25_fraction", "gradient"),
        "sine": ("amplitude", "reduced_frequency"),
        "vonkarman": ("cs25_fraction", "seed"),
        "dryden": ("cs25_fraction", "seed"),
        "vortex": ("amplitude", "miss_distance"),
        "calm": (),
    }

    def __post_init__(self) -> None:
        if self.family not in GUST_FAMILIES:
            raise ValueError(f"family must be one of {GUST_FAMILIES}, got {self.family!r}")
        for name in self._REQUIRED[self.family]:
            if getattr(self, name) is None:
                raise ValueError(f"{name} is required for a {self.family!r} scenario")
        if not self.name:
            object.__setattr__(self, "name", self._default_name())

    def _default_name(self) -> str:
        parts = [self.family]
        for key in (
            "amplitude",
            "cs25_fraction",
            "gradient",
            "reduced_frequency",
            "seed",
            "miss_distance",
        ):
            value = getattr(self, key)
            if value is not None:
                parts.append(f"{key}={value:g}")
        return " ".join(parts)

    def build(self, config: GustEnvConfig) -> GustField:
        """The gust field of this scenario for a configuration.

        Parameters
        ----------
        config : GustEnvConfig
            Supplies the chord [m], the altitude [m] (CS-25 amplitudes), the CS-25 flight profile
            alleviation factor and the onset distance [m].

        Returns
        -------
        GustField
            The gust, with its front (if any) ``config.gust_onset`` upstream of the leading edge
            at t = 0.
        """
        c = config.chord
        onset = config.gust_onset
        altitude = config.altitude
        f_g = config.gusts.flight_profile_alleviation
        family = self.family
        if family == "calm":
            return SharpEdgedGust(amplitude=0.0, onset=onset)
        if family == "sharp":
            return SharpEdgedGust(amplitude=self.amplitude, onset=onset)
        if family == "1cos":
            u_ds = cs25_design_gust_velocity(self.gradient, altitude, f_g)
            return OneMinusCosineGust(
                gradient=self.gradient, amplitude=self.cs25_fraction * u_ds, onset=onset
            )
        if family == "sine":
            return SinusoidalGust.from_reduced_frequency(
                self.amplitude, self.reduced_frequency, c, phase=0.0, onset=onset
            )
        if family in ("vonkarman", "dryden"):
            sigma = abs(self.cs25_fraction) * cs25_turbulence_intensity(altitude, f_g)
            spacing = _TURBULENCE_SPACING * c
            cls = VonKarmanTurbulence if family == "vonkarman" else DrydenTurbulence
            turbulence = cls(
                intensity=sigma,
                seed=self.seed,
                record_length=_TURBULENCE_SAMPLES * spacing,
                spacing=spacing,
            )
            return turbulence
        # vortex: peak upwash Gamma / (4 pi r) with r = sqrt(z_v^2 + r_c^2)
        z = self.miss_distance * c
        core = config.gusts.vortex_core_radius * c
        r = math.hypot(z, core)
        return ConvectedVortex(
            circulation=4.0 * math.pi * r * self.amplitude,
            miss_distance=z,
            onset=onset + _VORTEX_LEAD * r,
            core_radius=core,
        )


def draw_scenario(config: GustEnvConfig, rng: np.random.Generator) -> Scenario:
    """Draw a scenario from ``config.gusts`` (the "train" distribution).

    The sequence of draws from ``rng`` is fixed (family, sign, then the family's parameters in
    the order of the :class:`Scenario` fields), so that a seeded generator gives the same gust.

    Parameters
    ----------
    config : GustEnvConfig
        Configuration with the distribution ``config.gusts``.
    rng : numpy.random.Generator
        Random generator (the env's ``np_random``).

    Returns
    -------
    Scenario
        The drawn scenario.
    """
    dist = config.gusts
    index = int(rng.choice(len(dist.families), p=dist.probabilities))
    family = dist.families[index]
    sign = -1.0 if (dist.random_sign and rng.random() < 0.5) else 1.0

    def uniform(interval: tuple[float, float]) -> float:
        return float(rng.uniform(interval[0], interval[1]))

    if family == "calm":
        return Scenario("calm")
    if family == "sharp":
        return Scenario("sharp", amplitude=sign * uniform(dist.sharp_amplitude))
    if family == "1cos":
        return Scenario(
            "1cos",
            cs25_fraction=sign * uniform(dist.cs25_fraction),
            gradient=uniform(dist.gradient),
        )
    if family == "sine":
        return Scenario(
            "sine",
            amplitude=sign * uniform(dist.sine_amplitude),
            reduced_frequency=uniform(dist.sine_reduced_frequency),
        )
    if family in ("vonkarman", "dryden"):
        fraction = uniform(dist.turbulence_fraction)
        if dist.turbulence_seed is None:
            high = dist.turbulence_seed_pool if dist.turbulence_seed_pool else 2**31 - 1
            seed = int(rng.integers(0, high))
        else:
            seed = dist.turbulence_seed
        return Scenario(family, cs25_fraction=fraction, seed=seed)
    side = -1.0 if (dist.random_sign and rng.random() < 0.5) else 1.0
    return Scenario(
        "vortex",
        amplitude=sign * uniform(dist.vortex_peak_upwash),
        miss_distance=side * uniform(dist.vortex_miss_distance),
    )


#: fixed validation set (parameters disjoint from :data:`TEST_SCENARIOS`)
VALIDATION_SCENARIOS: tuple[Scenario, ...] = (
    Scenario("1cos", "val 1-cos H=15 m up", cs25_fraction=1.0, gradient=15.0),
    Scenario("1cos", "val 1-cos H=45 m down", cs25_fraction=-1.0, gradient=45.0),
    Scenario("1cos", "val 1-cos H=90 m up", cs25_fraction=1.0, gradient=90.0),
    Scenario("sharp", "val sharp-edged +8 m/s", amplitude=8.0),
    Scenario("sharp", "val sharp-edged -12 m/s", amplitude=-12.0),
    Scenario("sine", "val sine k=0.1", amplitude=5.0, reduced_frequency=0.1),
    Scenario("sine", "val sine k=0.3", amplitude=5.0, reduced_frequency=0.3),
    Scenario("vonkarman", "val von Karman seed 101", cs25_fraction=0.2, seed=101),
    Scenario("vonkarman", "val von Karman seed 102", cs25_fraction=0.2, seed=102),
    Scenario("dryden", "val Dryden seed 103", cs25_fraction=0.2, seed=103),
    Scenario("vortex", "val vortex +10 m/s z=0.5c", amplitude=10.0, miss_distance=0.5),
    Scenario("vortex", "val vortex -8 m/s z=-1c", amplitude=-8.0, miss_distance=-1.0),
)

#: fixed test set (held out: not to be used for tuning)
TEST_SCENARIOS: tuple[Scenario, ...] = (
    Scenario("1cos", "test 1-cos H=9 m up", cs25_fraction=1.0, gradient=9.0),
    Scenario("1cos", "test 1-cos H=30 m up", cs25_fraction=1.0, gradient=30.0),
    Scenario("1cos", "test 1-cos H=60 m down", cs25_fraction=-1.0, gradient=60.0),
    Scenario("1cos", "test 1-cos H=107 m up", cs25_fraction=1.0, gradient=107.0),
    Scenario("sharp", "test sharp-edged +10 m/s", amplitude=10.0),
    Scenario("sharp", "test sharp-edged -6 m/s", amplitude=-6.0),
    Scenario("sine", "test sine k=0.05", amplitude=6.0, reduced_frequency=0.05),
    Scenario("sine", "test sine k=0.2", amplitude=4.0, reduced_frequency=0.2),
    Scenario("sine", "test sine k=0.4", amplitude=3.0, reduced_frequency=0.4),
    Scenario("vonkarman", "test von Karman seed 201", cs25_fraction=0.3, seed=201),
    Scenario("vonkarman", "test von Karman seed 202", cs25_fraction=0.2, seed=202),
    Scenario("vonkarman", "test von Karman seed 203", cs25_fraction=0.1, seed=203),
    Scenario("dryden", "test Dryden seed 204", cs25_fraction=0.2, seed=204),
    Scenario("vortex", "test vortex +12 m/s z=0.3c", amplitude=12.0, miss_distance=0.3),
    Scenario("vortex", "test vortex -6 m/s z=1.5c", amplitude=-6.0, miss_distance=1.5),
)

_SETS = {"validation": VALIDATION_SCENARIOS, "test": TEST_SCENARIOS}


def scenario_list(name: str) -> tuple[Scenario, ...]:
    """The fixed scenario set ``"validation"`` or ``"test"``.

    Parameters
    ----------
    name : {"validation", "test"}
        Set name ("train" has no fixed list: it draws from the distribution).

    Returns
    -------
    tuple of Scenario
        The scenarios in order.
    """
    if name not in _SETS:
        raise ValueError(
            f'scenario set must be one of {tuple(_SETS)} ("train" draws at random), got {name!r}'
        )
    return _SETS[name]
