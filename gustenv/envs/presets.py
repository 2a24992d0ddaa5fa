"""The elastic airfoil's envs: the reference section, its flight conditions and their configs.

Two registered ids fly a pitch-plunge typical section (:class:`~gustenv.aeroelastic.TypicalSection`)
with a trailing-edge flap on the compressible UVLM (:class:`GustAlleviationEnv` with a
``structure``):

* ``"gustenv/AeroelasticGustAlleviation-v0"`` (:func:`aeroelastic_config`): gust load
  alleviation on the flexible section below its flutter speed; the reward penalises the
  structural loads (bending ``K_h h`` and torsion ``K_alpha alpha``), not the lift;
* ``"gustenv/FlutterSuppression-v0"`` (:func:`flutter_suppression_config`): the same section
  flown above its flutter speed, where the open loop diverges from any disturbance (here light
  continuous turbulence); the episode ends when the plunge or the pitch exceeds its limit.

The reference section (:func:`reference_section`) is a light transport-wing station at 5000 m
altitude: chord 2 m, 150 kg/m, elastic axis at 40 % chord (``a = -0.2``), centre of gravity
0.1 c behind it (``x_alpha = 0.2``), ``r_alpha = 0.5``, ``omega_h / omega_alpha = 0.4``, and a
pitch frequency of 9.839 Hz chosen so that it flutters at M = 0.6 at 5000 m (the matched
flutter point: ``V_F = 3.111`` at M = 0.6 from :func:`gustenv.aeroelastic.flutter` with the
envs' lattice, 40 panels and ``U dt / c = 0.025``; ``gustenv flutter`` recomputes it).
"""

from __future__ import annotations

from typing import Any

from gustenv.aeroelastic.section import TypicalSection
from gustenv.envs.config import GustDistribution, GustEnvConfig

__all__ = [
    "reference_section",
    "aeroelastic_config",
    "flutter_suppression_config",
    "AEROELASTIC_ENV_ID",
    "FLUTTER_ENV_ID",
    "REFERENCE_ALTITUDE",
    "REFERENCE_FLUTTER_MACH",
    "REFERENCE_PITCH_FREQUENCY",
]

#: Gymnasium id of the gust-load-alleviation env on the elastic section
AEROELASTIC_ENV_ID = "gustenv/AeroelasticGustAlleviation-v0"
#: Gymnasium id of the flutter-suppression env
FLUTTER_ENV_ID = "gustenv/FlutterSuppression-v0"
#: altitude of the reference flight condition [m]
REFERENCE_ALTITUDE = 5000.0
#: Mach number at which the reference section flutters at :data:`REFERENCE_ALTITUDE` [-]
REFERENCE_FLUTTER_MACH = 0.6
#: pitch frequency of the reference section [Hz]
REFERENCE_PITCH_FREQUENCY = 9.839


def reference_section(chord: float = 2.0) -> TypicalSection:
    """The reference typical section of the elastic envs (see the module docstring).

    Parameters
    ----------
    chord : float, optional
        Chord, > 0 [m]; the mass per span scales with its square so that the mass ratio is
        kept (150 kg/m at 2 m).

    Returns
    -------
    TypicalSection
        Dimensional (mass per span, frequencies, semichord).
    """
    scale = (float(chord) / 2.0) ** 2
    return TypicalSection.from_dimensional(
        mass_per_span=150.0 * scale,
        plunge_frequency=0.4 * REFERENCE_PITCH_FREQUENCY,
        pitch_frequency=REFERENCE_PITCH_FREQUENCY,
        chord=float(chord),
        altitude=REFERENCE_ALTITUDE,
        elastic_axis=-0.2,
        static_unbalance=0.2,
        radius_of_gyration=0.5,
    )


def _config(defaults: dict[str, Any], overrides: dict[str, Any]) -> GustEnvConfig:
    overrides = dict(overrides)
    if "chord" in overrides and "structure" not in overrides:
        # the chord's own check first (a clear error), then the section scaled to it
        chord = GustEnvConfig.resolve(None, {"chord": overrides["chord"]}).chord
        overrides["structure"] = reference_section(chord)
    base = GustEnvConfig(**defaults, structure=reference_section(defaults["chord"]))
    return GustEnvConfig.resolve(base, overrides)


def aeroelastic_config(**overrides: Any) -> GustEnvConfig:
    """Config of ``"gustenv/AeroelasticGustAlleviation-v0"``.

    M = 0.5 at 5000 m (83 % of the airspeed of the matched flutter point), chord 2 m, the reference
    section, the flap, accelerometers at 10 % and 90 % chord; the reward weighs the bending and
    torsion load coefficients (1 each), the flap effort and rate as the clamped env, and not the
    lift (``reward_cl = reward_cm = 0``); the gusts are the clamped env's "train" distribution.

    Parameters
    ----------
    **overrides
        Any :class:`GustEnvConfig` field.

    Returns
    -------
    GustEnvConfig
    """
    defaults = {
        "mach": 0.5,
        "altitude": REFERENCE_ALTITUDE,
        "chord": 2.0,
        "actuator": "flap",
        "reward_cl": 0.0,
        "reward_cm": 0.0,
        "reward_bending": 1.0,
        "reward_torsion": 1.0,
    }
    return _config(defaults, overrides)


def flutter_suppression_config(**overrides: Any) -> GustEnvConfig:
    """Config of ``"gustenv/FlutterSuppression-v0"``.

    M = 0.66 at 5000 m: 10 % above the airspeed of the matched flutter point (M = 0.6) of the
    reference section, where the open loop is unstable. The disturbance is light
    von Karman turbulence (2 % to 5 % of the CS-25 design intensity); the episode (3 s)
    ends (``termination_penalty`` 10) when ``|h| > 0.3 m`` or ``|alpha| > 5 deg``. The reward
    prices the structural energy, i.e. the squared bending and torsion load coefficients and
    the squared kinetic loads (``reward_kinetic = 1``: with the equal bending and torsion
    weights, the energy of each degree of freedom weighted as its load), and the flap effort
    and rate.

    Parameters
    ----------
    **overrides
        Any :class:`GustEnvConfig` field.

    Returns
    -------
    GustEnvConfig
    """
    defaults = {
        "mach": round(1.1 * REFERENCE_FLUTTER_MACH, 6),
        "altitude": REFERENCE_ALTITUDE,
        "chord": 2.0,
        "actuator": "flap",
        "reward_cl": 0.0,
        "reward_cm": 0.0,
        "reward_bending": 1.0,
        "reward_torsion": 1.0,
        "reward_kinetic": 1.0,
        "gusts": GustDistribution(families=("vonkarman",), turbulence_fraction=(0.02, 0.05)),
        "episode_duration": 3.0,
        "max_plunge": 0.3,
        "max_pitch_deg": 5.0,
    }
    return _config(defaults, overrides)


def _resolve(preset, config: GustEnvConfig | None, overrides: dict[str, Any]) -> GustEnvConfig:
    if config is None:
        return preset(**overrides)
    return GustEnvConfig.resolve(config, overrides)


def make_aeroelastic_env(
    config: GustEnvConfig | None = None, render_mode=None, randomization=None, **overrides
):
    """``"gustenv/AeroelasticGustAlleviation-v0"``: a :class:`GustAlleviationEnv` on
    :func:`aeroelastic_config` (``overrides`` are its fields; ``config`` replaces it)."""
    from gustenv.envs.randomization import make_env

    return make_env(_resolve(aeroelastic_config, config, overrides), render_mode, randomization)


def make_aeroelastic_vector_env(num_envs: int = 1, config: GustEnvConfig | None = None, **kw):
    """The native vector env of ``"gustenv/AeroelasticGustAlleviation-v0"``."""
    from gustenv.envs.vector import GustAlleviationVectorEnv

    render_mode = kw.pop("render_mode", None)
    cfg = _resolve(aeroelastic_config, config, kw)
    return GustAlleviationVectorEnv(num_envs, cfg, render_mode)


def make_flutter_env(
    config: GustEnvConfig | None = None, render_mode=None, randomization=None, **overrides
):
    """``"gustenv/FlutterSuppression-v0"``: a :class:`GustAlleviationEnv` on
    :func:`flutter_suppression_config` (``overrides`` are its fields; ``config`` replaces
    it)."""
    from gustenv.envs.randomization import make_env

    cfg = _resolve(flutter_suppression_config, config, overrides)
    return make_env(cfg, render_mode, randomization)


def make_flutter_vector_env(num_envs: int = 1, config: GustEnvConfig | None = None, **kw):
    """The native vector env of ``"gustenv/FlutterSuppression-v0"``."""
    from gustenv.envs.vector import GustAlleviationVectorEnv

    render_mode = kw.pop("render_mode", None)
    cfg = _resolve(flutter_suppression_config, config, kw)
    return GustAlleviationVectorEnv(num_envs, cfg, render_mode)
