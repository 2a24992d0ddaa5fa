r"""Robustness protocol: benchmark cases flown under named, seeded perturbations.

A *perturbation* changes what a controller meets relative to what it was designed for, in one
of two ways, and nothing in :mod:`gustenv.envs` is changed for it:

* the **flown configuration** (:meth:`Perturbation.flown_config`): the env of the episode flies
  at another Mach number, with a degraded actuator, at full fidelity or on a finer lattice, while
  the controller factory is called with the **design configuration**
  (:meth:`Perturbation.design_config`, the nominal one unless the design is rescheduled);
* **wrappers between the env and the controller** (:meth:`Perturbation.wrap`):
  :class:`ObservationCorruption` adds sensor errors to the observation the controller reads
  (it knows the layout of the observation, :class:`ObservationChannels`), :class:`ActionDelay`
  applies each action ``k`` control steps late.

The named perturbations (:func:`parse_perturbation` reads the names; parameters in brackets are
the defaults of the classes):

========================= ==========================================================================
name                      what it does
========================= ==========================================================================
``nominal``               nothing (the reference of every other row)
``mach-M-fixed``          flown at Mach ``M``, the same altitude and chords travelled, the
                          controller designed at the case's nominal Mach number
``mach-M-rescheduled``    flown at Mach ``M``, the controller designed at ``M`` (gain scheduling)
``sensor-noise``          white Gaussian noise on every measured channel, standard deviations in
                          physical units (:class:`SensorNoise`): c_l 0.01, c_m 0.0025, actuator
                          position 0.5 % of its limit, rate 1 % of its rate limit, taps dcp 0.01,
                          accelerometers 0.01 g, plunge 0.001 b, pitch 0.0002 rad
``lidar``                 the preview (LIDAR) error model (:class:`LidarError`): noise of
                          0.3 m/s + 0.1 m/s per chord of range, a bias of +0.3 m/s, 5 % dropouts
                          (the sensor then holds its last return)
``delay-K``               ``K`` control steps of compute delay (:class:`ComputeDelay`), K >= 0
``rate-limit-F``          every actuator's rate limit times ``F`` in (0, 1] (``rate-limit-0.7`` is
                          the -30 % degradation), the controller designed on the nominal actuator
``full-fidelity``         flown on the full compressible UVLM, the controller designed on the ROM
``fine-lattice``          flown on the ROM of a lattice twice as fine (``n_panels`` x 2, ``dt`` / 2,
                          ``control_period`` x 2: the same control step), designed on the nominal
========================= ==========================================================================

Noise, bias and dropouts are drawn from a generator seeded per case
(:func:`case_seed`: the base case, the perturbation and the suite's seed): every controller on a
case meets the same error sequence, and a rerun gives the same numbers.

The ``robustness`` suite (:func:`robustness_suite`) is a grid of base cases x perturbations
(:data:`CLAMPED_GRID`, :data:`ELASTIC_GRID`), each case labelled ``in_distribution``: whether its
gust and flight condition lie inside the training distribution of the reference agents
(:data:`REFERENCE_TRAINING`, the ``configs/env/cs25.yaml`` of the repository), with the reason in
``distribution_note``. :func:`perturb_cases` applies perturbations to the cases of any suite
(``gustenv benchmark --robustness ...``). :func:`robustness_rows` and
:func:`format_robustness_table` make the ``summary.md`` table; :func:`write_robustness_csv`
writes ``results.csv`` with the columns :data:`ROBUSTNESS_COLUMNS` appended.
"""

from __future__ import annotations

import csv
import math
import re
import zlib
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any

import numpy as np

from gustenv.benchmark.suites import (
    BENCHMARK_FG,
    BenchmarkCase,
    episode_duration,
)
from gustenv.envs.config import GustDistribution, GustEnvConfig
from gustenv.envs.observation import SENSOR_NOISE, ObservationChannels, sensor_noise_std

__all__ = [
    "Perturbation",
    "Nominal",
    "OffDesignMach",
    "SensorNoise",
    "LidarError",
    "ComputeDelay",
    "ActuatorDegradation",
    "ModelMismatch",
    "ObservationChannels",
    "ObservationCorruption",
    "ActionDelay",
    "RobustnessCase",
    "TrainingDistribution",
    "REFERENCE_TRAINING",
    "PERTURBATION_NAMES",
    "parse_perturbation",
    "parse_perturbations",
    "case_seed",
    "perturb_case",
    "perturb_cases",
    "robustness_suite",
    "robustness_base_cases",
    "CLAMPED_GRID",
    "ELASTIC_GRID",
    "CLAMPED_NOMINAL_MACH",
    "ELASTIC_NOMINAL_MACH",
    "in_training_distribution",
    "diverged",
    "actuator_cycling",
    "ROBUSTNESS_COLUMNS",
    "robustness_columns",
    "write_robustness_csv",
    "robustness_rows",
    "format_robustness_table",
    "write_robustness_report",
    "cli_cases",
]


# ---------------------------------------------------------------------- observation models
class _ObservationModel:
    """One error source acting on the (scaled) observation vector."""

    def reset(self) -> None:
        """Forget the state of the last episode."""

    def apply(self, obs: np.ndarray, rng: np.random.Generator) -> np.ndarray:
        """The corrupted observation, ``(n_obs,)``."""
        raise NotImplementedError


class _GaussianNoise(_ObservationModel):
    def __init__(self, std: np.ndarray):
        self.std = np.asarray(std, dtype=np.float64)

    def apply(self, obs, rng):
        # always draw the full vector: the sequence does not depend on the observation
        return obs + self.std * rng.standard_normal(self.std.size)


class _Lidar(_ObservationModel):
    def __init__(self, channels: ObservationChannels, std: np.ndarray, bias: float, dropout: float):
        self.slice = channels.preview
        self.std = np.asarray(std, dtype=np.float64)
        self.bias = float(bias)
        self.dropout = float(dropout)
        self.held = np.zeros(self.std.size)

    def reset(self):
        # before the first return a dropped sample reads 0 (no information)
        self.held = np.zeros(self.std.size)

    def apply(self, obs, rng):
        noise = rng.standard_normal(self.std.size)
        lost = rng.random(self.std.size) < self.dropout
        out = obs.copy()
        measured = obs[self.slice] + self.bias + self.std * noise
        delivered = np.where(lost, self.held, measured)
        self.held = delivered
        out[self.slice] = delivered
        return out


class _Scale(_ObservationModel):
    def __init__(self, factors: np.ndarray):
        self.factors = np.asarray(factors, dtype=np.float64)

    def apply(self, obs, rng):
        return obs * self.factors


class ObservationCorruption:
    """A controller that reads a corrupted observation: sensor errors between env and controller.

    Each step the observation of the env passes the error models in order, is clipped to the
    env's observation bounds, and is handed to the wrapped controller. The generator is
    re-seeded with ``seed`` at every :meth:`reset`, so every episode (and every controller given
    the same seed) meets the same error sequence.

    Parameters
    ----------
    controller : object
        ``predict(obs, deterministic=True) -> (action, state)``, optional ``reset()``.
    models : sequence
        Error models (:meth:`SensorNoise.models`, :meth:`LidarError.models`,
        :meth:`ActuatorDegradation.models`).
    channels : ObservationChannels
        Layout of the observation (its bounds clip the result).
    seed : int
        Seed of the error sequence, >= 0.
    """

    def __init__(self, controller: Any, models: Sequence[Any], channels: ObservationChannels,
                 seed: int):  # fmt: skip
        self.controller = controller
        self.models = list(models)
        self.channels = channels
        self.seed = int(seed)
        self._rng = np.random.default_rng(self.seed)

    def reset(self) -> None:
        """Re-seed the errors, reset their state and the wrapped controller."""
        self._rng = np.random.default_rng(self.seed)
        for model in self.models:
            model.reset()
        reset = getattr(self.controller, "reset", None)
        if callable(reset):
            reset()

    def corrupt(self, obs: np.ndarray) -> np.ndarray:
        """The observation the controller reads, float32 ``(n_obs,)``.

        Parameters
        ----------
        obs : numpy.ndarray
            The env's observation, ``(n_obs,)``.

        Returns
        -------
        numpy.ndarray
            The corrupted, clipped observation.
        """
        x = np.asarray(obs, dtype=np.float64).reshape(-1)
        if x.size != self.channels.n_obs:
            raise ValueError(
                f"observation has {x.size} entries, the layout of the configuration "
                f"{self.channels.n_obs}"
            )
        for model in self.models:
            x = model.apply(x, self._rng)
        high = self.channels.high
        return np.clip(x, -high, high).astype(np.float32)

    def predict(self, obs, deterministic: bool = True):
        """The wrapped controller's output for the corrupted observation."""
        return self.controller.predict(self.corrupt(obs), deterministic=deterministic)


class ActionDelay:
    """A controller whose actions reach the env ``samples`` control steps late.

    The wrapped controller is asked every step (it sees every observation); the action returned
    at step ``n`` is the one it computed at step ``n - samples``; the first ``samples`` actions
    are zero (the surfaces held at their trim). This is a pure transport delay of whole control
    steps (compute latency), the discrete ``z^-k``.

    Parameters
    ----------
    controller : object
        ``predict(obs, deterministic=True) -> (action, state)``, optional ``reset()``.
    samples : int
        Delay, >= 0 [control steps].
    n_act : int
        Action size [-].
    """

    def __init__(self, controller: Any, samples: int, n_act: int):
        self.controller = controller
        self.samples = _delay_samples(samples)
        self.n_act = int(n_act)
        self._queue: list[np.ndarray] = []
        self.reset_queue()

    def reset_queue(self) -> None:
        """Fill the delay line with zero actions."""
        self._queue = [np.zeros(self.n_act) for _ in range(self.samples)]

    def reset(self) -> None:
        """Empty the delay line and reset the wrapped controller."""
        self.reset_queue()
        reset = getattr(self.controller, "reset", None)
        if callable(reset):
            reset()

    def predict(self, obs, deterministic: bool = True):
        """The action computed ``samples`` steps ago, shape ``(n_act,)``, and the state."""
        action, state = self.controller.predict(obs, deterministic=deterministic)
        if self.samples == 0:
            return action, state
        self._queue.append(np.asarray(action, dtype=np.float64).reshape(-1).copy())
        return self._queue.pop(0), state


def _delay_samples(samples: Any) -> int:
    if isinstance(samples, bool) or not isinstance(samples, (int, np.integer)):
        if not (isinstance(samples, float) and samples.is_integer()):
            raise ValueError(
                f"delay samples must be a whole number of control steps >= 0, got {samples!r}"
            )
    if samples < 0:
        raise ValueError(f"delay samples must be >= 0 control steps, got {samples!r}")
    return int(samples)


# ---------------------------------------------------------------------- perturbations
@dataclass(frozen=True)
class Perturbation:
    """A named change between what a controller is designed for and what it flies.

    Subclasses override :meth:`flown_config`, :meth:`design_config` and :meth:`wrap`; the base
    class changes nothing.
    """

    @property
    def name(self) -> str:
        """Name in tables and case names."""
        raise NotImplementedError

    def describe(self) -> str:
        """One line: what it does, with its parameters."""
        raise NotImplementedError

    def flown_config(self, config: GustEnvConfig, steps: int) -> GustEnvConfig:
        """The configuration of the env flown, from the case's nominal one.

        Parameters
        ----------
        config : GustEnvConfig
            The nominal configuration of the case.
        steps : int
            The case's episode length [control steps].

        Returns
        -------
        GustEnvConfig
            The flown configuration.
        """
        return config

    def design_config(self, nominal: GustEnvConfig, flown: GustEnvConfig) -> GustEnvConfig:
        """The configuration a controller factory is called with (default: the nominal)."""
        return nominal

    def wrap(self, controller: Any, nominal: GustEnvConfig, flown: GustEnvConfig,
             seed: int) -> Any:  # fmt: skip
        """The controller as the env meets it (default: unchanged)."""
        return controller


@dataclass(frozen=True)
class Nominal(Perturbation):
    """No perturbation: the case as designed."""

    @property
    def name(self) -> str:
        return "nominal"

    def describe(self) -> str:
        return "the case as designed (reference of the other rows)"


@dataclass(frozen=True)
class OffDesignMach(Perturbation):
    """Flight at another Mach number, the design fixed at the nominal one or rescheduled.

    The flown configuration is the nominal one at ``mach`` (same altitude, so the airspeed
    follows; the same gust in space; the same number of control steps, i.e. the same chords
    travelled, since the control step is fixed in chords).

    Parameters
    ----------
    mach : float
        Flown Mach number, in (0, 1) [-].
    rescheduled : bool, optional
        False: the controller is designed at the nominal Mach number (fixed design); True: at
        ``mach`` (a gain-scheduled design).
    """

    mach: float = 0.6
    rescheduled: bool = False

    def __post_init__(self) -> None:
        m = float(self.mach)
        if not (math.isfinite(m) and 0.0 < m < 1.0):
            raise ValueError(f"mach must be in (0, 1) (subsonic), got {self.mach!r}")
        object.__setattr__(self, "mach", m)

    @property
    def name(self) -> str:
        return f"mach-{self.mach:g}-{'rescheduled' if self.rescheduled else 'fixed'}"

    def describe(self) -> str:
        design = "redesigned at the flown Mach" if self.rescheduled else "designed at nominal"
        return f"flown at M = {self.mach:g}, {design}"

    def flown_config(self, config, steps):
        return replace(config, mach=self.mach, episode_duration=None, episode_steps=int(steps))

    def design_config(self, nominal, flown):
        return flown if self.rescheduled else nominal


@dataclass(frozen=True)
class SensorNoise(Perturbation):
    """White Gaussian noise on every measured channel (not the preview: see :class:`LidarError`).

    Standard deviations in physical units; they are divided by the observation scales of the
    env (:mod:`gustenv.envs.reward`, :mod:`gustenv.envs.structure`).

    Parameters
    ----------
    cl : float, optional
        Lift coefficient [-].
    cm : float, optional
        Quarter-chord moment coefficient [-].
    position : float, optional
        Actuator position, fraction of its position limit [-].
    rate : float, optional
        Actuator rate, fraction of its rate limit [-].
    tap : float, optional
        Pressure-tap ``dcp`` [-].
    acceleration : float, optional
        Accelerometers (elastic section) [g].
    plunge : float, optional
        Plunge strain gauge, fraction of the semichord b [-].
    pitch : float, optional
        Pitch strain gauge [rad].
    """

    cl: float = SENSOR_NOISE["cl"]
    cm: float = SENSOR_NOISE["cm"]
    position: float = SENSOR_NOISE["position"]
    rate: float = SENSOR_NOISE["rate"]
    tap: float = SENSOR_NOISE["tap"]
    acceleration: float = SENSOR_NOISE["acceleration"]
    plunge: float = SENSOR_NOISE["plunge"]
    pitch: float = SENSOR_NOISE["pitch"]

    def __post_init__(self) -> None:
        for f in ("cl", "cm", "position", "rate", "tap", "acceleration", "plunge", "pitch"):
            value = float(getattr(self, f))
            if not (math.isfinite(value) and value >= 0.0):
                raise ValueError(f"sensor noise {f} must be finite and >= 0, got {value!r}")
            object.__setattr__(self, f, value)

    @property
    def name(self) -> str:
        return "sensor-noise"

    def describe(self) -> str:
        return (
            f"white noise: c_l {self.cl:g}, c_m {self.cm:g}, position {self.position:g} and "
            f"rate {self.rate:g} of their limits, taps {self.tap:g}, accelerometers "
            f"{self.acceleration:g} g, plunge {self.plunge:g} b, pitch {self.pitch:g} rad"
        )

    def std(self, channels: ObservationChannels) -> np.ndarray:
        """Standard deviation of each observation entry in scaled units, ``(n_obs,)``."""
        return sensor_noise_std(channels, **{f: getattr(self, f) for f in SENSOR_NOISE})

    def models(self, channels: ObservationChannels) -> list:
        """The error model for a layout."""
        return [_GaussianNoise(self.std(channels))]

    def wrap(self, controller, nominal, flown, seed):
        channels = ObservationChannels.from_config(flown)
        return ObservationCorruption(controller, self.models(channels), channels, seed)


@dataclass(frozen=True)
class LidarError(Perturbation):
    """Error model of the preview (LIDAR) sensors: noise growing with range, bias, dropouts.

    The sensor at range ``d`` [chords] reports ``w + b + (sigma_0 + sigma_1 d) n`` [m/s] with
    ``n`` standard normal, independent per sensor and step, and is turned into the observation's
    ``(w/U) / 0.1``. With probability ``dropout`` per sensor and step no return arrives and the
    sensor holds the last value it delivered (0 before its first return).

    Parameters
    ----------
    noise_mps : float, optional
        sigma_0, noise at zero range, >= 0 [m/s].
    noise_per_chord_mps : float, optional
        sigma_1, growth of the noise with range, >= 0 [m/s per chord].
    bias_mps : float, optional
        b, constant bias of every sensor (positive: upwash) [m/s].
    dropout : float, optional
        Probability of a lost return per sensor and step, in [0, 1) [-].
    """

    noise_mps: float = 0.3
    noise_per_chord_mps: float = 0.1
    bias_mps: float = 0.3
    dropout: float = 0.05

    def __post_init__(self) -> None:
        for f in ("noise_mps", "noise_per_chord_mps"):
            value = float(getattr(self, f))
            if not (math.isfinite(value) and value >= 0.0):
                raise ValueError(f"LIDAR {f} must be finite and >= 0, got {value!r}")
            object.__setattr__(self, f, value)
        bias = float(self.bias_mps)
        if not math.isfinite(bias):
            raise ValueError(f"LIDAR bias_mps must be finite, got {self.bias_mps!r}")
        object.__setattr__(self, "bias_mps", bias)
        p = float(self.dropout)
        if not (0.0 <= p < 1.0):
            raise ValueError(f"LIDAR dropout must be in [0, 1), got {self.dropout!r}")
        object.__setattr__(self, "dropout", p)

    @property
    def name(self) -> str:
        return "lidar"

    def describe(self) -> str:
        return (
            f"preview error: noise {self.noise_mps:g} + {self.noise_per_chord_mps:g} m/s per "
            f"chord of range, bias {self.bias_mps:+g} m/s, {100 * self.dropout:g} % dropouts (held)"
        )

    def std(self, channels: ObservationChannels) -> np.ndarray:
        """Noise of each preview entry in observation units, ``(P,)``."""
        from gustenv.envs.reward import UPWASH_SCALE

        mps = self.noise_mps + self.noise_per_chord_mps * channels.preview_distances
        return mps / channels.airspeed / UPWASH_SCALE

    def bias(self, channels: ObservationChannels) -> float:
        """The bias in observation units [-]."""
        from gustenv.envs.reward import UPWASH_SCALE

        return self.bias_mps / channels.airspeed / UPWASH_SCALE

    def models(self, channels: ObservationChannels) -> list:
        """The error model for a layout."""
        return [_Lidar(channels, self.std(channels), self.bias(channels), self.dropout)]

    def wrap(self, controller, nominal, flown, seed):
        channels = ObservationChannels.from_config(flown)
        return ObservationCorruption(controller, self.models(channels), channels, seed)


@dataclass(frozen=True)
class ComputeDelay(Perturbation):
    """``samples`` control steps between the measurement and the action (:class:`ActionDelay`).

    Parameters
    ----------
    samples : int, optional
        Delay, >= 0 [control steps].
    """

    samples: int = 1

    def __post_init__(self) -> None:
        object.__setattr__(self, "samples", _delay_samples(self.samples))

    @property
    def name(self) -> str:
        return f"delay-{self.samples}"

    def describe(self) -> str:
        return f"{self.samples} control step(s) of compute delay"

    def wrap(self, controller, nominal, flown, seed):
        return ActionDelay(controller, self.samples, len(flown.surfaces))


@dataclass(frozen=True)
class ActuatorDegradation(Perturbation):
    """Every actuator's rate limit times ``rate_factor`` in the flown env; designed on nominal.

    The env scales the rate observation by the flown rate limit; the wrapper rescales it to the
    nominal one, so the controller reads the rate in the units it was designed for (a real rate
    sensor does not know that the actuator has degraded).

    Parameters
    ----------
    rate_factor : float, optional
        Flown rate limit over the nominal one, in (0, 1] [-] (0.7: -30 %).
    """

    rate_factor: float = 0.7

    def __post_init__(self) -> None:
        f = float(self.rate_factor)
        if not (math.isfinite(f) and 0.0 < f <= 1.0):
            raise ValueError(f"rate_factor must be in (0, 1], got {self.rate_factor!r}")
        object.__setattr__(self, "rate_factor", f)

    @property
    def name(self) -> str:
        return f"rate-limit-{self.rate_factor:g}"

    def describe(self) -> str:
        return (
            f"actuator rate limits x {self.rate_factor:g} "
            f"({100 * (self.rate_factor - 1):+.0f} %), designed on the nominal actuator"
        )

    def flown_config(self, config, steps):
        return replace(
            config,
            flap_rate_limit_deg=config.flap_rate_limit_deg * self.rate_factor,
            pitch_rate_limit_deg=config.pitch_rate_limit_deg * self.rate_factor,
        )

    def models(self, channels: ObservationChannels) -> list:
        """The rescaling of the rate entries to the nominal rate limits."""
        factors = np.ones(channels.n_obs)
        factors[channels.rates] = self.rate_factor
        return [_Scale(factors)]

    def wrap(self, controller, nominal, flown, seed):
        channels = ObservationChannels.from_config(flown)
        return ObservationCorruption(controller, self.models(channels), channels, seed)


@dataclass(frozen=True)
class ModelMismatch(Perturbation):
    """The controller designed on the case's model, flown on another aerodynamic model.

    Parameters
    ----------
    fidelity : {"full", "rom"}, optional
        Flown fidelity: "full" (the compressible UVLM) or "rom".
    refine : int, optional
        Lattice refinement: ``n_panels`` x refine, ``dt`` / refine and ``control_period`` x
        refine (the same control step and U dt / h), >= 1 [-].
    """

    fidelity: str = "full"
    refine: int = 1

    def __post_init__(self) -> None:
        if self.fidelity not in ("full", "rom"):
            raise ValueError(f"fidelity must be 'full' or 'rom', got {self.fidelity!r}")
        if isinstance(self.refine, bool) or not isinstance(self.refine, (int, np.integer)):
            raise ValueError(f"refine must be an integer >= 1, got {self.refine!r}")
        if self.refine < 1:
            raise ValueError(f"refine must be an integer >= 1, got {self.refine!r}")
        object.__setattr__(self, "refine", int(self.refine))

    @property
    def name(self) -> str:
        if self.refine == 1:
            return f"{self.fidelity}-fidelity"
        if self.refine == 2 and self.fidelity == "rom":
            return "fine-lattice"
        return f"{self.fidelity}-lattice-x{self.refine}"

    def describe(self) -> str:
        where = "the full UVLM" if self.fidelity == "full" else "the ROM"
        lattice = f" of a lattice {self.refine} x finer" if self.refine > 1 else ""
        return f"flown on {where}{lattice}, designed on the nominal model"

    def flown_config(self, config, steps):
        r = self.refine
        return replace(
            config,
            fidelity=self.fidelity,
            n_panels=config.n_panels * r,
            dt=config.dt / r,
            control_period=config.control_period * r,
        )


#: names accepted by :func:`parse_perturbation` (M, K, F are numbers)
PERTURBATION_NAMES = (
    "nominal",
    "mach-M-fixed",
    "mach-M-rescheduled",
    "sensor-noise",
    "lidar",
    "delay-K",
    "rate-limit-F",
    "full-fidelity",
    "fine-lattice",
)


def parse_perturbation(name: str) -> Perturbation:
    """The perturbation of a name (see the module docstring).

    Parameters
    ----------
    name : str
        E.g. "nominal", "mach-0.6-fixed", "mach-0.8-rescheduled", "sensor-noise", "lidar",
        "delay-2", "rate-limit-0.7", "full-fidelity", "fine-lattice".

    Returns
    -------
    Perturbation
        With the default parameters of its class.

    Raises
    ------
    ValueError
        For an unknown name or a parameter out of range (naming it and the allowed range).
    """
    text = str(name).strip()
    fixed = {
        "nominal": Nominal(),
        "sensor-noise": SensorNoise(),
        "lidar": LidarError(),
        "full-fidelity": ModelMismatch("full"),
        "fine-lattice": ModelMismatch("rom", refine=2),
    }
    if text in fixed:
        return fixed[text]
    m = re.fullmatch(r"mach-(.+)-(fixed|rescheduled)", text)
    if m:
        try:
            mach = float(m.group(1))
        except ValueError:
            raise ValueError(
                f"perturbation {text!r}: the Mach number {m.group(1)!r} is not a number"
            ) from None
        try:
            return OffDesignMach(mach, rescheduled=m.group(2) == "rescheduled")
        except ValueError as exc:
            raise ValueError(f"perturbation {text!r}: {exc}") from None
    m = re.fullmatch(r"delay-(.+)", text)
    if m:
        try:
            samples = int(m.group(1))
        except ValueError:
            raise ValueError(
                f"perturbation {text!r}: the delay must be a whole number of control steps >= 0,"
                f" got {m.group(1)!r}"
            ) from None
        try:
            return ComputeDelay(samples)
        except ValueError as exc:
            raise ValueError(f"perturbation {text!r}: {exc}") from None
    m = re.fullmatch(r"rate-limit-(.+)", text)
    if m:
        try:
            factor = float(m.group(1))
        except ValueError:
            raise ValueError(
                f"perturbation {text!r}: the rate-limit factor {m.group(1)!r} is not a number"
            ) from None
        try:
            return ActuatorDegradation(factor)
        except ValueError as exc:
            raise ValueError(f"perturbation {text!r}: {exc}") from None
    raise ValueError(
        f"unknown perturbation {text!r}; choose from {', '.join(PERTURBATION_NAMES)} "
        "(M a Mach number in (0, 1), K a delay >= 0 in control steps, F a factor in (0, 1])"
    )


def parse_perturbations(text: str) -> list[Perturbation]:
    """Parse a comma-separated list of names (:func:`parse_perturbation`); no repetitions.

    Parameters
    ----------
    text : str
        E.g. ``"delay-1,delay-2,lidar"``.

    Returns
    -------
    list of Perturbation
        In order.
    """
    names = [n.strip() for n in str(text).split(",") if n.strip()]
    if not names:
        raise ValueError("no perturbation given; choose from " + ", ".join(PERTURBATION_NAMES))
    out = [parse_perturbation(n) for n in names]
    seen = [p.name for p in out]
    duplicates = sorted({n for n in seen if seen.count(n) > 1})
    if duplicates:
        raise ValueError(f"perturbations given more than once: {duplicates}")
    return out


# ---------------------------------------------------------------------- training distribution
@dataclass(frozen=True)
class TrainingDistribution:
    """What a learned controller was trained on: the gusts and the flight conditions.

    Parameters
    ----------
    gusts : GustDistribution
        The training draws (families and parameter ranges).
    machs : tuple of float
        Training Mach numbers (each a block of sub-envs) [-].
    altitude : float
        Training altitude [m].
    chord : float
        Training chord [m].
    actuator : str
        Training actuator.
    structure : bool
        Trained on the elastic section.
    """

    gusts: GustDistribution
    machs: tuple[float, ...]
    altitude: float
    chord: float
    actuator: str = "flap"
    structure: bool = False

    @classmethod
    def from_env_config(cls, env_config: Mapping[str, Any]) -> TrainingDistribution:
        """From the ``env_config`` mapping of an agent's run file (``config.yaml``).

        Parameters
        ----------
        env_config : mapping
            GustEnvConfig fields, ``mach`` a number or a list, ``gusts`` GustDistribution
            fields.

        Returns
        -------
        TrainingDistribution
            The distribution.
        """
        gusts = dict(env_config.get("gusts") or {})
        gusts = {k: tuple(v) if isinstance(v, list) else v for k, v in gusts.items()}
        mach = env_config.get("mach", 0.5)
        machs = tuple(float(m) for m in (mach if isinstance(mach, (list, tuple)) else [mach]))
        return cls(
            gusts=GustDistribution(**gusts),
            machs=machs,
            altitude=float(env_config.get("altitude", 0.0)),
            chord=float(env_config.get("chord", 1.0)),
            actuator=str(env_config.get("actuator", "flap")),
            structure=env_config.get("structure") is not None,
        )


#: the reference agents' training distribution (configs/env/cs25.yaml; checked by a test)
REFERENCE_TRAINING = TrainingDistribution(
    gusts=GustDistribution(
        families=("1cos", "sharp", "vonkarman"),
        random_sign=True,
        gradient=(9.0, 107.0),
        cs25_fraction=(0.5, 1.0),
        flight_profile_alleviation=1.0,
        sharp_amplitude=(2.0, 15.0),
        turbulence_fraction=(0.1, 0.3),
    ),
    machs=(0.3, 0.5, 0.7),
    altitude=5000.0,
    chord=2.0,
)


def _inside(value: float, interval: tuple[float, float], tol: float = 1e-9) -> bool:
    return interval[0] - tol <= value <= interval[1] + tol


def in_training_distribution(
    config: GustEnvConfig, gust: Any, training: TrainingDistribution = REFERENCE_TRAINING
) -> tuple[bool, str]:
    """Whether a flight condition and gust lie inside a training distribution.

    Inside means: the same section (clamped or elastic), actuator, chord and altitude; a
    training Mach number; the gust's family among the trained ones and its parameters inside
    the drawn ranges (amplitudes by magnitude when signs are drawn at random); a turbulence
    record from the training seed pool (``turbulence_seed_pool``) or the fixed training seed.

    Parameters
    ----------
    config : GustEnvConfig
        The flown configuration.
    gust : GustField
        The gust.
    training : TrainingDistribution, optional
        The distribution (default :data:`REFERENCE_TRAINING`).

    Returns
    -------
    inside : bool
        True if every condition holds.
    note : str
        "" when inside, else the first condition that fails.
    """
    from gustenv.gusts import (
        ConvectedVortex,
        DrydenTurbulence,
        OneMinusCosineGust,
        SharpEdgedGust,
        SinusoidalGust,
        VonKarmanTurbulence,
        cs25_design_gust_velocity,
        cs25_turbulence_intensity,
    )

    dist = training.gusts
    if (config.structure is not None) != training.structure:
        what = "elastic section" if training.structure else "clamped airfoil"
        return False, f"trained on the {what} only"
    if config.actuator != training.actuator:
        return False, f"actuator {config.actuator!r}, trained with {training.actuator!r}"
    if not math.isclose(config.chord, training.chord) or not math.isclose(
        config.altitude, training.altitude
    ):
        return False, "chord or altitude differ from training"
    if not any(math.isclose(config.mach, m, abs_tol=1e-9) for m in training.machs):
        machs = ", ".join(f"{m:g}" for m in training.machs)
        return False, f"M = {config.mach:g} not a training Mach number ({machs})"
    sign_ok = dist.random_sign

    def amp(value: float) -> float | None:
        return abs(value) if sign_ok else (value if value >= 0 else None)

    if isinstance(gust, OneMinusCosineGust):
        family = "1cos"
    elif isinstance(gust, SharpEdgedGust):
        family = "sharp" if gust.amplitude != 0 else "calm"
    elif isinstance(gust, VonKarmanTurbulence):
        family = "vonkarman"
    elif isinstance(gust, DrydenTurbulence):
        family = "dryden"
    elif isinstance(gust, ConvectedVortex):
        family = "vortex"
    elif isinstance(gust, SinusoidalGust):
        family = "sine"
    else:
        return False, f"gust {type(gust).__name__} is not a training family"
    if family not in dist.families:
        return False, f"family {family!r} not trained ({', '.join(dist.families)})"
    if family == "1cos":
        if not _inside(gust.gradient, dist.gradient):
            return False, f"H = {gust.gradient:g} m outside {dist.gradient}"
        f_g = dist.flight_profile_alleviation
        u_ds = float(cs25_design_gust_velocity(gust.gradient, config.altitude, f_g))
        a = amp(gust.amplitude / u_ds)
        if a is None or not _inside(a, dist.cs25_fraction):
            return False, f"amplitude {gust.amplitude / u_ds:.3g} U_ds outside {dist.cs25_fraction}"
    elif family == "sharp":
        a = amp(gust.amplitude)
        if a is None or not _inside(a, dist.sharp_amplitude):
            return False, f"step {gust.amplitude:g} m/s outside {dist.sharp_amplitude}"
    elif family in ("vonkarman", "dryden"):
        u_sigma = float(cs25_turbulence_intensity(config.altitude, dist.flight_profile_alleviation))
        fraction = gust.intensity / u_sigma
        if not _inside(fraction, dist.turbulence_fraction):
            return False, f"sigma_w {fraction:.3g} U_sigma outside {dist.turbulence_fraction}"
        seed = gust.seed
        if dist.turbulence_seed is not None:
            if seed != dist.turbulence_seed:
                return False, f"record seed {seed} is not the training seed {dist.turbulence_seed}"
        elif dist.turbulence_seed_pool is not None:
            pool = dist.turbulence_seed_pool
            if seed is None or not 0 <= seed < pool:
                return False, f"record seed {seed} outside the training pool [0, {pool})"
    elif family == "vortex":
        if not _inside(abs(gust.circulation) / (4 * math.pi * math.hypot(
                gust.miss_distance, gust.core_radius)), dist.vortex_peak_upwash):  # fmt: skip
            return False, "vortex peak upwash outside the training range"
        if not _inside(abs(gust.miss_distance) / config.chord, dist.vortex_miss_distance):
            return False, "vortex miss distance outside the training range"
    return True, ""


# ---------------------------------------------------------------------- perturbed cases
@dataclass(frozen=True)
class RobustnessCase(BenchmarkCase):
    """A benchmark case flown under a perturbation.

    ``config`` is the flown configuration; controllers given as factories are built from
    ``design`` and every controller is wrapped by the perturbation (:meth:`build_controller`,
    called by :func:`~gustenv.benchmark.runner.run_case`).

    Parameters
    ----------
    base_case : str
        Name of the unperturbed case.
    perturbation : Perturbation
        The perturbation.
    design : GustEnvConfig or None
        Configuration the factories are called with.
    in_distribution : bool
        The gust and flight condition lie inside the training distribution of the agents.
    distribution_note : str
        Why not ("" if inside).
    noise_seed : int
        Seed of the perturbation's random errors on this case (:func:`case_seed`).
    """

    base_case: str = ""
    perturbation: Perturbation = field(default_factory=Nominal)
    design: GustEnvConfig | None = None
    in_distribution: bool = False
    distribution_note: str = ""
    noise_seed: int = 0

    def build_controller(self, entry: Any) -> Any:
        """The controller of a benchmark entry (controller or factory) as this case flies it.

        Parameters
        ----------
        entry : object
            A controller (``predict``) or a factory ``factory(config) -> controller``.

        Returns
        -------
        object
            The (wrapped) controller.
        """
        from gustenv.benchmark.runner import _is_factory

        design = self.design if self.design is not None else self.config
        controller = entry(design) if _is_factory(entry) else entry
        if not callable(getattr(controller, "predict", None)):
            return controller  # reported by the runner as "not a controller"
        return self.perturbation.wrap(controller, design, self.config, self.noise_seed)


def case_seed(base_case: str, perturbation: str, seed: int = 0) -> int:
    """The seed of a perturbation's errors on a case: CRC-32 of its names and the suite seed.

    Parameters
    ----------
    base_case, perturbation : str
        Names.
    seed : int, optional
        Seed of the suite, >= 0.

    Returns
    -------
    int
        In [0, 2^32).
    """
    return zlib.crc32(f"{base_case}|{perturbation}|{int(seed)}".encode())


def perturb_case(
    case: BenchmarkCase,
    perturbation: Perturbation,
    seed: int = 0,
    training: TrainingDistribution = REFERENCE_TRAINING,
) -> RobustnessCase:
    """A case flown under a perturbation.

    Parameters
    ----------
    case : BenchmarkCase
        The nominal case.
    perturbation : Perturbation
        The perturbation.
    seed : int, optional
        Suite seed of the random errors, >= 0.
    training : TrainingDistribution, optional
        For the ``in_distribution`` label.

    Returns
    -------
    RobustnessCase
        Named ``"<case> | <perturbation>"``.
    """
    if int(seed) < 0:
        raise ValueError(f"seed must be >= 0, got {seed}")
    flown = perturbation.flown_config(case.config, case.steps)
    design = perturbation.design_config(case.config, flown)
    inside, note = in_training_distribution(flown, case.gust, training)
    fields = {k: getattr(case, k) for k in BenchmarkCase.__dataclass_fields__}
    fields.update(name=f"{case.name} | {perturbation.name}", config=flown)
    return RobustnessCase(
        **fields,
        base_case=case.name,
        perturbation=perturbation,
        design=design,
        in_distribution=inside,
        distribution_note=note,
        noise_seed=case_seed(case.name, perturbation.name, seed),
    )


def perturb_cases(
    cases: Sequence[BenchmarkCase],
    perturbations: Sequence[Perturbation] | str,
    seed: int = 0,
    training: TrainingDistribution = REFERENCE_TRAINING,
) -> list[RobustnessCase]:
    """Every case under every perturbation, the nominal one first (added if missing).

    Parameters
    ----------
    cases : sequence of BenchmarkCase
        Nominal cases (of any suite).
    perturbations : sequence of Perturbation or str
        Perturbations, or a comma-separated list of names.
    seed : int, optional
        Suite seed of the random errors.
    training : TrainingDistribution, optional
        For the labels.

    Returns
    -------
    list of RobustnessCase
        Case-major order.
    """
    if isinstance(perturbations, str):
        perturbations = parse_perturbations(perturbations)
    perts = [p for p in perturbations if not isinstance(p, Nominal)]
    perts = [Nominal(), *perts]
    return [perturb_case(c, p, seed, training) for c in cases for p in perts]


# ---------------------------------------------------------------------- the suite
#: nominal Mach number of the clamped base cases [-]
CLAMPED_NOMINAL_MACH = 0.5
#: nominal Mach number of the elastic base cases (the reference section flutters at 0.6) [-]
ELASTIC_NOMINAL_MACH = 0.4
#: perturbations of every clamped base case
CLAMPED_GRID = (
    "nominal",
    "mach-0.4-fixed",
    "mach-0.4-rescheduled",
    "mach-0.6-fixed",
    "mach-0.6-rescheduled",
    "mach-0.8-fixed",
    "mach-0.8-rescheduled",
    "sensor-noise",
    "lidar",
    "delay-1",
    "delay-2",
    "rate-limit-0.7",
    "fine-lattice",
)
#: perturbations of every elastic base case (off-design Mach below the open-loop flutter, 0.6)
ELASTIC_GRID = (
    "nominal",
    "mach-0.3-fixed",
    "mach-0.3-rescheduled",
    "mach-0.5-fixed",
    "mach-0.5-rescheduled",
    "sensor-noise",
    "lidar",
    "delay-1",
    "delay-2",
    "rate-limit-0.7",
)
#: base cases also flown at full fidelity (the expensive mismatch cases)
FULL_FIDELITY_CASES = ("1cos H=35m 1Uds", "1cos H=50m 1.3Uds", "vortex z=0.5c 10m/s",
                       "elastic 1cos H=35m 1Uds")  # fmt: skip
#: turbulence episode of the base cases [control steps] (the agents' training episode)
TURBULENCE_STEPS = 400


def robustness_base_cases(
    config_overrides: Mapping[str, Any] | None = None,
) -> list[BenchmarkCase]:
    """The unperturbed cases of the robustness suite.

    Clamped airfoil at M = :data:`CLAMPED_NOMINAL_MACH` (the benchmark chord and altitude,
    flap): a CS-25 1-cos gust H = 35 m at U_ds (inside the agents' training distribution), H =
    50 m at 1.3 U_ds (outside: amplitude), von Karman turbulence at 0.2 U_sigma on the training
    record of seed 7 (inside) and at 0.4 U_sigma on a record of seed 401 (outside: intensity and
    seed), a convected vortex 0.5 chords above the chord line, peak upwash 10 m/s (outside: not
    a trained family). Elastic reference section at M = :data:`ELASTIC_NOMINAL_MACH`: the 1-cos
    gust H = 35 m at U_ds (outside: the agents were trained on the clamped airfoil).

    Parameters
    ----------
    config_overrides : mapping or None, optional
        GustEnvConfig fields for every case (not the per-case ``mach``, episode fields).

    Returns
    -------
    list of BenchmarkCase
        Six cases.
    """
    from gustenv.benchmark.suites import _base_config, _elastic_base
    from gustenv.envs.presets import aeroelastic_config
    from gustenv.envs.scenarios import Scenario
    from gustenv.gusts import ConvectedVortex, OneMinusCosineGust, cs25_design_gust_velocity

    overrides = dict(config_overrides or {})
    clamped = replace(_base_config(overrides), mach=CLAMPED_NOMINAL_MACH)
    elastic_overrides = {k: v for k, v in overrides.items() if k not in ("actuator",)}
    elastic = replace(_elastic_base(aeroelastic_config, elastic_overrides),
                      mach=ELASTIC_NOMINAL_MACH)  # fmt: skip

    def one_cos(cfg, gradient, fraction, label):
        u_ds = float(cs25_design_gust_velocity(gradient, cfg.altitude, BENCHMARK_FG))
        gust = OneMinusCosineGust(gradient, fraction * u_ds, onset=cfg.gust_onset)
        duration = episode_duration(cfg, cfg.gust_onset + 2.0 * gradient)
        return BenchmarkCase(
            name=label,
            config=replace(cfg, episode_duration=duration),
            gust=gust,
            family="1cos",
            gradient=gradient,
            amplitude=gust.amplitude,
        )

    def turbulence(cfg, fraction, seed, label):
        # built as the env's scenarios build their records (so seed 7 is a training record)
        gust = Scenario("vonkarman", cs25_fraction=fraction, seed=seed).build(cfg)
        return BenchmarkCase(
            name=label,
            config=replace(cfg, episode_steps=TURBULENCE_STEPS),
            gust=gust,
            family="vonkarman",
            amplitude=gust.intensity,
            seed=seed,
        )

    c = clamped.chord
    miss, core, peak = 0.5 * c, 0.1 * c, 10.0
    r = math.hypot(miss, core)
    onset = clamped.gust_onset + 8.0 * r
    vortex = BenchmarkCase(
        name="vortex z=0.5c 10m/s",
        config=replace(clamped, episode_duration=episode_duration(clamped, onset + c + 8.0 * r)),
        gust=ConvectedVortex(4 * math.pi * r * peak, miss, onset=onset, core_radius=core),
        family="vortex",
        amplitude=peak,
        miss_distance=0.5,
    )
    return [
        one_cos(clamped, 35.0, 1.0, "1cos H=35m 1Uds"),
        one_cos(clamped, 50.0, 1.3, "1cos H=50m 1.3Uds"),
        turbulence(clamped, 0.2, 7, "von Karman 0.2Usigma seed 7"),
        turbulence(clamped, 0.4, 401, "von Karman 0.4Usigma seed 401"),
        vortex,
        one_cos(elastic, 35.0, 1.0, "elastic 1cos H=35m 1Uds"),
    ]


def robustness_suite(
    config_overrides: Mapping[str, Any] | None = None,
    seed: int = 0,
    perturbations: Sequence[str] | None = None,
    base_cases: Sequence[str] | None = None,
) -> list[RobustnessCase]:
    """The ``robustness`` suite: base cases x perturbations.

    Every clamped base case under :data:`CLAMPED_GRID`, the elastic one under
    :data:`ELASTIC_GRID`, and the cases of :data:`FULL_FIDELITY_CASES` also at full fidelity.

    Parameters
    ----------
    config_overrides : mapping or None, optional
        GustEnvConfig fields of every base case.
    seed : int, optional
        Suite seed of the random errors, >= 0.
    perturbations : sequence of str or None, optional
        Keep only these perturbation names (the nominal is always kept); None: all.
    base_cases : sequence of str or None, optional
        Keep only these base cases (names of :func:`robustness_base_cases`); None: all.

    Returns
    -------
    list of RobustnessCase
        Case-major order, the nominal first for each base case.
    """
    bases = robustness_base_cases(config_overrides)
    known = [b.name for b in bases]
    if base_cases is not None:
        unknown = sorted(set(base_cases) - set(known))
        if unknown:
            raise ValueError(f"unknown base case(s) {unknown}; choose from {known}")
        bases = [b for b in bases if b.name in set(base_cases)]
    keep = None
    if perturbations is not None:
        keep = {parse_perturbation(p).name for p in perturbations} | {"nominal"}
    out = []
    for base in bases:
        names = list(ELASTIC_GRID if base.config.structure is not None else CLAMPED_GRID)
        if base.name in FULL_FIDELITY_CASES and base.config.fidelity != "full":
            names.append("full-fidelity")
        for name in names:
            if keep is None or name in keep:
                out.append(perturb_case(base, parse_perturbation(name), seed))
    return out


# ---------------------------------------------------------------------- stability
def _tail(steps: int) -> int:
    """Length of the tail of a record: its last quarter, at least 10 steps [steps]."""
    return min(steps, max(10, steps // 4))


def diverged(row: Any, reference: Any) -> bool:
    """Whether a run diverged or did not return: its load did not decay with the open loop's.

    Flagged if a load of the run is not finite, or if over the tail (the last quarter of the
    episode, at least 10 steps) the primary load (ΔC_l; the bending coefficient on the elastic
    section) has an RMS above twice the larger of the uncontrolled run's tail RMS and 5 % of
    the uncontrolled peak. The discrete-gust episodes of the suites outlast the gust by 30
    chords, in which the open-loop loads decay to a few % of their peak; in turbulence they
    stay at the turbulence level. A closed loop that grows, oscillates in its load, or stays
    stuck at an actuator limit with a load the open loop no longer has is flagged.

    Parameters
    ----------
    row : BenchmarkResult
        The controlled run (with its history).
    reference : BenchmarkResult
        The uncontrolled run of the same case (with its history).

    Returns
    -------
    bool
        True if flagged; False without histories.
    """
    h = row.history
    ref = reference.history if reference is not None else None
    if h is None or ref is None or h.steps == 0 or ref.steps == 0:
        return False

    def load(history) -> np.ndarray:
        if history.bending.size == history.steps and history.bending.size:
            return np.asarray(history.bending, dtype=np.float64)
        return np.asarray(history.cl, dtype=np.float64)

    y, y0 = load(h), load(ref)
    if not np.all(np.isfinite(y)):
        return True
    tail = float(np.sqrt(np.mean(y[-_tail(h.steps) :] ** 2)))
    tail0 = float(np.sqrt(np.mean(y0[-_tail(ref.steps) :] ** 2)))
    peak0 = float(np.max(np.abs(y0)))
    return tail > 2.0 * max(tail0, 0.05 * peak0)


def actuator_cycling(row: Any, rate_limits: np.ndarray, stationary: bool = False) -> bool:
    """Whether an actuator is still cycling near its rate limit at the end of a run.

    Flagged if over the tail (the last quarter, at least 10 steps) an actuator's rate has an
    RMS above half its rate limit and changes sign at least 4 times (two cycles: not the single
    slew of a surface returning, or holding against a step, at its rate limit), and, for a
    stationary input (turbulence, where a busy actuator is expected), that RMS is also 1.5
    times the one before the tail (a growing oscillation). This catches limit cycles (e.g. the
    PID's with a sample of delay) and sensor noise amplified to the rate limit alike; the time
    history tells them apart (``results.csv``, the case files).

    Parameters
    ----------
    row : BenchmarkResult
        The run (with its history).
    rate_limits : numpy.ndarray
        Rate limit of each surface of the flown env, ``(n_act,)`` [rad/s].
    stationary : bool, optional
        The gust is stationary (turbulence).

    Returns
    -------
    bool
        True if flagged; False without a history.
    """
    h = row.history
    if h is None or h.steps == 0:
        return False
    rates = np.asarray(h.rates, dtype=np.float64)
    n = _tail(h.steps)
    for rate, limit in zip(rates, np.asarray(rate_limits, dtype=np.float64), strict=True):
        end = rate[-n:]
        rms = float(np.sqrt(np.mean(end**2)))
        signs = np.sign(end[np.abs(end) > 1e-9 * limit])
        changes = int(np.sum(signs[1:] != signs[:-1]))
        if rms > 0.5 * limit and changes >= 4:
            head = rate[:-n]
            before = float(np.sqrt(np.mean(head**2))) if head.size else 0.0
            if not stationary or rms > 1.5 * before:
                return True
    return False


def _flown_rate_limits(config: GustEnvConfig) -> np.ndarray:
    """Rate limit of each surface of a configuration, ``(n_act,)`` [rad/s]."""
    return np.radians(
        [
            config.pitch_rate_limit_deg if s == "pitch" else config.flap_rate_limit_deg
            for s in config.surfaces
        ]
    )


# ---------------------------------------------------------------------- results
#: columns appended to results.csv for perturbed cases
ROBUSTNESS_COLUMNS = (
    "base_case",
    "perturbation",
    "perturbation_description",
    "design_mach",
    "flown_fidelity",
    "flown_n_panels",
    "flown_flap_rate_limit_deg_s",
    "noise_seed",
    "in_distribution",
    "distribution_note",
    "diverged",
    "actuator_cycling",
    "stable",
)


def robustness_columns(
    cases: Sequence[BenchmarkCase], results: Sequence[Any]
) -> dict[tuple[str, str], dict[str, Any]]:
    """The values of :data:`ROBUSTNESS_COLUMNS` per (case, controller).

    ``stable`` is: the run did not fail, did not end by a termination, did not diverge
    (:func:`diverged`) and its actuator is not cycling at the end (:func:`actuator_cycling`).

    Parameters
    ----------
    cases : sequence of BenchmarkCase
        The cases (RobustnessCase or plain: plain ones count as nominal).
    results : sequence of BenchmarkResult
        The rows.

    Returns
    -------
    dict
        ``(case, controller) -> {column: value}``.
    """
    from gustenv.benchmark.runner import REFERENCE

    by_name = {c.name: c for c in cases}
    refs = {r.case: r for r in results if r.controller == REFERENCE}
    out = {}
    for row in results:
        case = by_name.get(row.case)
        if case is None:
            continue
        pert = getattr(case, "perturbation", Nominal())
        design = getattr(case, "design", None) or case.config
        controlled = row.controller != REFERENCE
        div = controlled and diverged(row, refs.get(row.case))
        cyc = controlled and actuator_cycling(
            row,
            _flown_rate_limits(case.config),
            stationary=case.family in ("vonkarman", "dryden"),
        )
        inside = getattr(case, "in_distribution", None)
        note = getattr(case, "distribution_note", "")
        if inside is None:
            inside, note = in_training_distribution(case.config, case.gust)
        out[(row.case, row.controller)] = {
            "base_case": getattr(case, "base_case", "") or case.name,
            "perturbation": pert.name,
            "perturbation_description": pert.describe(),
            "design_mach": design.mach,
            "flown_fidelity": case.config.fidelity,
            "flown_n_panels": case.config.n_panels,
            "flown_flap_rate_limit_deg_s": case.config.flap_rate_limit_deg,
            "noise_seed": getattr(case, "noise_seed", 0),
            "in_distribution": bool(inside),
            "distribution_note": note,
            "diverged": bool(div),
            "actuator_cycling": bool(cyc),
            "stable": not (row.failed or row.terminated or div or cyc),
        }
    return out


def write_robustness_csv(
    results: Sequence[Any], cases: Sequence[BenchmarkCase], path: str | Path
) -> Path:
    """``results.csv`` with :data:`ROBUSTNESS_COLUMNS` after the usual columns.

    Parameters
    ----------
    results : sequence of BenchmarkResult
        The rows.
    cases : sequence of BenchmarkCase
        Their cases.
    path : str or Path
        Output file (written atomically).

    Returns
    -------
    Path
        The file.
    """
    from gustenv.benchmark.report import CSV_COLUMNS, _cell
    from gustenv.benchmark.store import atomic_write

    extra = robustness_columns(cases, results)

    def write(handle) -> None:
        writer = csv.writer(handle)
        writer.writerow((*CSV_COLUMNS, *ROBUSTNESS_COLUMNS))
        for row in results:
            more = extra.get((row.case, row.controller), {})
            writer.writerow(
                [_cell(getattr(row, name)) for name in CSV_COLUMNS]
                + [_cell(more.get(name)) for name in ROBUSTNESS_COLUMNS]
            )

    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    return atomic_write(path, write)


def _mean(values) -> float:
    finite = [v for v in values if math.isfinite(v)]
    return float(np.mean(finite)) if finite else math.nan


def robustness_rows(cases: Sequence[BenchmarkCase], results: Sequence[Any]) -> list[dict[str, Any]]:
    """Per section, controller and perturbation: mean cost and peak-load reduction beside the
    nominal ones on the same base cases, and whether every episode stayed stable.

    The peak load is ΔC_l on the clamped airfoil and the bending coefficient on the elastic
    section. Means are over the base cases flown under the perturbation, over runs that did not
    fail; "nominal" means are over the same base cases without a perturbation.

    Parameters
    ----------
    cases : sequence of BenchmarkCase
        The cases.
    results : sequence of BenchmarkResult
        The rows.

    Returns
    -------
    list of dict
        Keys ``section`` ("clamped" / "elastic"), ``controller``, ``perturbation``, ``cases``,
        ``in_distribution`` (cases inside / total), ``cost``, ``cost_nominal``,
        ``cost_reduction``, ``peak_reduction``, ``peak_reduction_nominal``, ``failed``,
        ``unstable`` (runs failed, terminated, diverged or cycling), ``diverged``, ``cycling``
        (runs flagged by :func:`diverged`, :func:`actuator_cycling`), ``stable`` (bool: none
        unstable).
    """
    from gustenv.benchmark.runner import REFERENCE

    extra = robustness_columns(cases, results)
    by_name = {c.name: c for c in cases}
    rows: dict[tuple[str, str, str], list] = {}
    nominal: dict[tuple[str, str], Any] = {}
    order: list[tuple[str, str, str]] = []
    for r in results:
        case = by_name.get(r.case)
        if case is None or r.controller == REFERENCE:
            continue
        info = extra[(r.case, r.controller)]
        section = "elastic" if case.config.structure is not None else "clamped"
        key = (section, r.controller, info["perturbation"])
        if key not in rows:
            rows[key] = []
            order.append(key)
        rows[key].append((r, info))
        if info["perturbation"] == "nominal":
            nominal[(info["base_case"], r.controller)] = r

    def peak(r, section):
        return r.peak_reduction_bending if section == "elastic" else r.peak_reduction_cl

    out = []
    order.sort(key=lambda k: (k[0] != "clamped", k[1]))  # stable: perturbations in grid order
    for key in order:
        section, controller, pert = key
        entries = rows[key]
        ok = [(r, i) for r, i in entries if not r.failed]
        noms = [nominal.get((i["base_case"], controller)) for _, i in entries]
        noms = [n for n in noms if n is not None and not n.failed]
        out.append(
            {
                "section": section,
                "controller": controller,
                "perturbation": pert,
                "cases": len(entries),
                "in_distribution": sum(1 for _, i in entries if i["in_distribution"]),
                "cost": _mean([r.cost for r, _ in ok]),
                "cost_nominal": _mean([n.cost for n in noms]),
                "cost_reduction": _mean([r.cost_reduction for r, _ in ok]),
                "peak_reduction": _mean([peak(r, section) for r, _ in ok]),
                "peak_reduction_nominal": _mean([peak(n, section) for n in noms]),
                "failed": len(entries) - len(ok),
                "unstable": sum(1 for _, i in entries if not i["stable"]),
                "diverged": sum(1 for _, i in entries if i["diverged"]),
                "cycling": sum(1 for _, i in entries if i["actuator_cycling"]),
                "terminated": sum(1 for r, _ in entries if r.terminated),
                "stable": all(i["stable"] for _, i in entries),
            }
        )
    return out


def _pct(value: float) -> str:
    return "n/a" if not math.isfinite(value) else f"{100.0 * value:.1f}"


def _num(value: float) -> str:
    return "n/a" if not math.isfinite(value) else f"{value:.4g}"


def format_robustness_table(cases: Sequence[BenchmarkCase], results: Sequence[Any]) -> str:
    """The robustness section of ``summary.md`` (Markdown).

    Parameters
    ----------
    cases : sequence of BenchmarkCase
        The cases.
    results : sequence of BenchmarkResult
        The rows.

    Returns
    -------
    str
        A heading per section and controller, a table of the perturbations.
    """
    rows = robustness_rows(cases, results)
    parts = [
        "## Robustness",
        "",
        "Per controller and perturbation, means over the base cases flown under it: the cost J "
        "and the peak-load reduction (ΔC_l on the clamped airfoil, the bending coefficient on the "
        "elastic section), each beside its value without perturbation on the same base cases; "
        "*in dist.* counts the cases whose gust and flight condition lie inside the agents' "
        "training distribution; *stable* is yes when every episode ran to its end without "
        "failing or terminating, without diverging (a load left in the last quarter of the "
        "episode beyond twice the open loop's) and without its actuator cycling near its rate "
        "limit there (a limit cycle, or noise amplified to the rate limit), else the number of "
        "unstable runs and why (columns `diverged`, `actuator_cycling` of results.csv).",
    ]
    header = [
        "perturbation",
        "cases",
        "in dist.",
        "J [-]",
        "J nominal [-]",
        "cost red. [%]",
        "peak red. [%]",
        "peak red. nominal [%]",
        "stable",
    ]
    for section in ("clamped", "elastic"):
        for controller in dict.fromkeys(r["controller"] for r in rows if r["section"] == section):
            sub = [r for r in rows if r["section"] == section and r["controller"] == controller]
            load = "ΔC_l" if section == "clamped" else "bending"
            parts += ["", f"### {controller}, {section} (peak {load})", ""]
            lines = ["| " + " | ".join(header) + " |", "|:---|" + "---:|" * (len(header) - 1)]
            for r in sub:
                stable = "yes"
                if not r["stable"]:
                    why = [f"{r['diverged']} diverged", f"{r['cycling']} cycling"]
                    if r["terminated"]:
                        why.append(f"{r['terminated']} terminated")
                    if r["failed"]:
                        why.append(f"{r['failed']} failed")
                    stable = f"no ({r['unstable']}/{r['cases']}: {', '.join(why)})"
                lines.append(
                    "| "
                    + " | ".join(
                        [
                            r["perturbation"],
                            str(r["cases"]),
                            f"{r['in_distribution']}/{r['cases']}",
                            _num(r["cost"]),
                            _num(r["cost_nominal"]),
                            _pct(r["cost_reduction"]),
                            _pct(r["peak_reduction"]),
                            _pct(r["peak_reduction_nominal"]),
                            stable,
                        ]
                    )
                    + " |"
                )
            parts.append("\n".join(lines))
    return "\n".join(parts) + "\n"


def write_robustness_report(
    cases: Sequence[BenchmarkCase], results: Sequence[Any], paths: Mapping[str, Path]
) -> None:
    """Add the robustness parts to a report written by :func:`~gustenv.benchmark.write_report`.

    Rewrites ``results.csv`` with :data:`ROBUSTNESS_COLUMNS` (:func:`write_robustness_csv`)
    and appends :func:`format_robustness_table` to ``summary.md``.

    Parameters
    ----------
    cases : sequence of BenchmarkCase
        The cases.
    results : sequence of BenchmarkResult
        The rows.
    paths : mapping
        ``"results"`` and ``"summary"`` files of the report.
    """
    write_robustness_csv(results, cases, paths["results"])
    with Path(paths["summary"]).open("a", encoding="utf-8") as handle:
        handle.write("\n" + format_robustness_table(cases, results))


def cli_cases(
    suite: str,
    cases: Sequence[BenchmarkCase],
    perturbations: str | None,
    seed: int,
    fidelity: str | None = None,
) -> list[RobustnessCase]:
    """The cases of ``gustenv benchmark --suite SUITE [--robustness LIST] [--robustness-seed N]``.

    Parameters
    ----------
    suite : str
        Suite name.
    cases : sequence of BenchmarkCase
        Its cases (as :func:`~gustenv.benchmark.suites.make_suite` built them).
    perturbations : str or None
        Comma-separated names: on "robustness" the subset of its grid to run (the nominal
        always), on any other suite the perturbations applied to every case (besides the
        nominal); None: the whole grid (only for "robustness").
    seed : int
        Seed of the random errors, >= 0.
    fidelity : str or None, optional
        The ``--fidelity`` of the command.

    Returns
    -------
    list of RobustnessCase
        The cases to run.

    Raises
    ------
    ValueError
        For a negative seed, an unknown perturbation, or one not in the robustness grid.
    """
    if isinstance(seed, bool) or not isinstance(seed, (int, np.integer)) or seed < 0:
        raise ValueError(f"the seed (--robustness-seed) must be an integer >= 0, got {seed!r}")
    if suite != "robustness":
        if perturbations is None:
            raise ValueError("no perturbations given")
        return perturb_cases(cases, perturbations, seed)
    if perturbations is None and seed == 0:
        return list(cases)
    names = None
    if perturbations is not None:
        names = [p.name for p in parse_perturbations(perturbations)]
        grid = set(CLAMPED_GRID) | set(ELASTIC_GRID) | {"full-fidelity"}
        outside = [n for n in names if n not in grid]
        if outside:
            raise ValueError(
                f"{outside} not in the robustness grid ({', '.join(sorted(grid))}); fly other "
                "perturbations with --robustness on another suite"
            )
    overrides = {"fidelity": fidelity} if fidelity is not None else None
    return robustness_suite(overrides, seed=seed, perturbations=names)
