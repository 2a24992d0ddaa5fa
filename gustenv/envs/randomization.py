"""Domain randomisation: a new flight condition, sensor noise, delay and actuator per episode.

A policy trained on one Mach number with perfect sensors meets, in the robustness protocol
(:mod:`gustenv.benchmark.robustness`), other Mach numbers, noisy sensors, compute delays and a
degraded actuator. :class:`DomainRandomization` states how these are drawn per episode for
training, and :class:`DomainRandomizedEnv` is the env that draws them::

    import gymnasium as gym
    from gustenv.envs import DomainRandomization

    env = gym.make(
        "gustenv/GustAlleviation-v0",
        randomization=DomainRandomization(mach=(0.3, 0.8), sensor_noise=(0.0, 2.0),
                                          delay_steps=(0, 2), rate_factor=(0.6, 1.0)),
        air_data=True,
    )

At every ``reset`` the env draws, from its ``np_random`` (reproducible under
``reset(seed=...)``):

* the **Mach number**, uniform on the grid ``low, low + mach_resolution, ..., high`` (the ROM
  is identified once per grid point and cached on disk, so the grid is what makes a range
  affordable; the default resolution of 0.01 is finer than the ROM's own accuracy in Mach).
  The altitude, the chord and the control step in chords are kept: the airspeed, the dynamic
  pressure and the control step in seconds follow the Mach number, and the episode keeps its
  number of control steps;
* a **sensor-noise factor** ``s``: white Gaussian noise of ``s`` times the standard deviations
  of :data:`~gustenv.envs.observation.SENSOR_NOISE` on every measured channel (in physical
  units, divided by the observation scales; the preview and the air data get none);
* a **compute delay** of ``k`` control steps (an integer): each action reaches the actuator
  ``k`` steps after the policy chose it (zeros before the first);
* an **actuator degradation** factor ``f``: every rate limit times ``f``. The rate entries of
  the observation stay in units of the nominal rate limit (a rate sensor does not know that
  the actuator has degraded), exactly as in the robustness protocol's ``rate-limit-F``.

The drawn values are in ``info["domain"]`` at every step. Everything else (the gust
distribution, the reward, the observation layout) is the base configuration's: the spaces are
those of the base env, the same at every Mach number. Nothing of a test set is in the
training distribution unless its scenario set is chosen (``scenario_set`` stays the
configuration's, "train" by default).

The native vector env does not randomise (its sub-environments share one ROM); train with
``n`` of these envs side by side (SB3's ``DummyVecEnv``, Gymnasium's ``SyncVectorEnv``), which
``agents/train.py`` does when the env file has a ``randomization:`` block.
"""

from __future__ import annotations

import math
from collections import OrderedDict
from dataclasses import dataclass, replace
from typing import Any

import gymnasium as gym
import numpy as np

from gustenv.envs.config import GustEnvConfig
from gustenv.envs.observation import ObservationChannels, sensor_noise_std

__all__ = ["DomainRandomization", "DomainRandomizedEnv", "make_env"]

#: inner envs (one per drawn flight condition and actuator) kept for reuse: ROM envs are small;
#: a full-fidelity env holds its solver's history (up to MAX_EPISODE_MEMORY), so keep two
_CACHE_SIZE = {"rom": 16, "full": 2}


def _pair(name: str, value: Any, low: float, high: float, unit: str) -> tuple[float, float]:
    requirement = f"a pair (low, high) with {low:g} <= low <= high <= {high:g} [{unit}]"
    try:
        lo, hi = (float(v) for v in value)
    except (TypeError, ValueError):
        raise ValueError(f"{name} must be {requirement}, got {value!r}") from None
    if not (math.isfinite(lo) and math.isfinite(hi) and low <= lo <= hi <= high):
        raise ValueError(f"{name} must be {requirement}, got {value!r}")
    return lo, hi


@dataclass(frozen=True)
class DomainRandomization:
    """What :class:`DomainRandomizedEnv` draws per episode (uniformly, from ``np_random``).

    Parameters
    ----------
    mach : (float, float) or None, optional
        Range of the Mach number, within (0, 0.99] (subsonic) or [1.01, 5] (supersonic), not
        across M = 1; None keeps the configuration's [-].
    mach_resolution : float, optional
        Spacing of the Mach grid the draws are taken from, in [0.001, 0.5] [-]; the range's
        ends are grid points.
    sensor_noise : (float, float), optional
        Range of the factor on :data:`~gustenv.envs.observation.SENSOR_NOISE`, in [0, 100]
        [-]; (0, 0) adds no noise.
    delay_steps : (int, int), optional
        Range of the compute delay, integers in [0, 50] [control steps].
    rate_factor : (float, float), optional
        Range of the factor on every actuator's rate limit, in (0, 1] [-]; (1, 1) keeps the
        actuator.
    """

    mach: tuple[float, float] | None = None
    mach_resolution: float = 0.01
    sensor_noise: tuple[float, float] = (0.0, 0.0)
    delay_steps: tuple[int, int] = (0, 0)
    rate_factor: tuple[float, float] = (1.0, 1.0)

    def __post_init__(self) -> None:
        s = object.__setattr__
        res = self.mach_resolution
        if isinstance(res, bool) or not isinstance(res, (int, float, np.integer, np.floating)):
            raise ValueError(f"mach_resolution must be a number in [0.001, 0.5], got {res!r}")
        if not (math.isfinite(res) and 0.001 <= res <= 0.5):
            raise ValueError(f"mach_resolution must be in [0.001, 0.5] [-], got {res!r}")
        s(self, "mach_resolution", float(res))
        if self.mach is not None:
            lo, hi = _pair("mach", self.mach, 0.0, 5.0, "-")
            subsonic = 0.0 < lo and hi <= 0.99
            supersonic = lo >= 1.01
            if not (subsonic or supersonic):
                raise ValueError(
                    "mach must be a range within (0, 0.99] or within [1.01, 5] (the linear "
                    f"theory has no transonic regime to cross), got {self.mach!r}"
                )
            s(self, "mach", (lo, hi))
        s(self, "sensor_noise", _pair("sensor_noise", self.sensor_noise, 0.0, 100.0, "-"))
        lo, hi = _pair("delay_steps", self.delay_steps, 0.0, 50.0, "control steps")
        if lo != int(lo) or hi != int(hi):
            raise ValueError(
                f"delay_steps must be two integers in [0, 50], got {self.delay_steps!r}"
            )
        s(self, "delay_steps", (int(lo), int(hi)))
        lo, hi = _pair("rate_factor", self.rate_factor, 0.0, 1.0, "-")
        if lo <= 0.0:
            raise ValueError(f"rate_factor must be in (0, 1] [-], got {self.rate_factor!r}")
        s(self, "rate_factor", (lo, hi))

    @classmethod
    def from_dict(cls, data: dict[str, Any]) -> DomainRandomization:
        """From a mapping of its fields (e.g. the ``randomization:`` block of an env YAML).

        Raises
        ------
        ValueError
            For an unknown field (named) or a bad value.
        """
        if not isinstance(data, dict):
            raise ValueError(f"randomization must be a mapping of fields, got {data!r}")
        known = ("mach", "mach_resolution", "sensor_noise", "delay_steps", "rate_factor")
        unknown = sorted(set(data) - set(known))
        if unknown:
            raise ValueError(f"unknown randomization field(s) {unknown}; the fields are {known}")
        return cls(**{k: tuple(v) if isinstance(v, list) else v for k, v in data.items()})

    def to_dict(self) -> dict[str, Any]:
        """The fields as plain data (lists for pairs), the inverse of :meth:`from_dict`."""
        return {
            "mach": None if self.mach is None else list(self.mach),
            "mach_resolution": self.mach_resolution,
            "sensor_noise": list(self.sensor_noise),
            "delay_steps": list(self.delay_steps),
            "rate_factor": list(self.rate_factor),
        }

    def mach_grid(self, nominal: float) -> np.ndarray:
        """The Mach numbers drawn from, ``(G,)`` [-]: the grid over ``mach``, or ``[nominal]``."""
        if self.mach is None:
            return np.array([float(nominal)])
        lo, hi = self.mach
        count = int(math.floor((hi - lo) / self.mach_resolution + 1e-9)) + 1
        grid = lo + self.mach_resolution * np.arange(count)
        if hi - grid[-1] > 1e-9:
            grid = np.append(grid, hi)
        return np.round(grid, 6)

    def check(self, config: GustEnvConfig) -> None:
        """Refuse a range that the configuration cannot fly (before any work).

        Raises
        ------
        ValueError
            If the configuration flies at ``mach = 0`` (a fixed airspeed) while the Mach number
            is drawn, or a grid point makes an invalid configuration (named).
        """
        if self.mach is None:
            return
        if config.mach == 0.0:
            raise ValueError(
                "randomization.mach needs a compressible configuration (mach > 0): at mach = 0 "
                "the airspeed is given instead"
            )
        for m in (self.mach[0], self.mach[1]):
            try:
                replace(config, mach=float(m), episode_duration=None, episode_steps=1)
            except ValueError as exc:
                raise ValueError(f"randomization.mach: at M = {m:g}: {exc}") from None


class DomainRandomizedEnv(gym.Env):
    """The gust-alleviation env with the flight condition, sensors and actuator drawn per episode.

    See the module docstring for what is drawn and how. The observation and action spaces are
    those of ``config``'s env; ``info`` is the inner env's, with ``info["domain"]``: the drawn
    ``mach`` [-], ``sensor_noise`` factor [-], ``delay_steps`` [control steps] and
    ``rate_factor`` [-].

    Parameters
    ----------
    config : GustEnvConfig or None, optional
        The base configuration (any fidelity, clamped or elastic).
    randomization : DomainRandomization, optional
        What is drawn; the default draws nothing (the env then equals ``config``'s env).
    render_mode : str or None, optional
        As for :class:`~gustenv.envs.GustAlleviationEnv`.
    **overrides
        GustEnvConfig fields replacing those of ``config``.
    """

    metadata = {"render_modes": ["human", "rgb_array"], "render_fps": 30}

    def __init__(
        self,
        config: GustEnvConfig | None = None,
        randomization: DomainRandomization | None = None,
        render_mode: str | None = None,
        **overrides: Any,
    ):
        from gustenv.envs.gust_alleviation import GustAlleviationEnv

        config = GustEnvConfig.resolve(config, overrides)
        if randomization is None:
            randomization = DomainRandomization()
        if not isinstance(randomization, DomainRandomization):
            raise ValueError(
                f"randomization must be a DomainRandomization, got {type(randomization).__name__}"
            )
        randomization.check(config)
        self.config = config
        self.randomization = randomization
        self.render_mode = render_mode
        self._steps = config.max_episode_steps
        self._grid = randomization.mach_grid(config.mach)
        self._inner_class = GustAlleviationEnv
        self._envs: OrderedDict[tuple, Any] = OrderedDict()
        self._env = self._inner(float(self._grid[0]), 1.0)
        self.observation_space = self._env.observation_space
        self.action_space = self._env.action_space
        self.observation_names = list(self._env.observation_names)
        self.surfaces = self._env.surfaces
        self._channels = ObservationChannels.from_config(self._env.config)
        self._unit_noise = sensor_noise_std(self._channels)
        self._high = self.observation_space.high.astype(np.float64)
        self._domain: dict[str, Any] = {}
        self._queue: list[np.ndarray] = []
        self._noise = np.zeros(self._channels.n_obs)
        self._rate_scale = 1.0
        self._cursor = 0

    # ------------------------------------------------------------------ inner envs
    def _inner(self, mach: float, rate_factor: float):
        key = (round(mach, 6), round(rate_factor, 6))
        env = self._envs.get(key)
        if env is not None:
            self._envs.move_to_end(key)
            return env
        cfg = self.config
        flown = replace(
            cfg,
            mach=key[0],
            episode_duration=None,
            episode_steps=self._steps,
            flap_rate_limit_deg=cfg.flap_rate_limit_deg * key[1],
            pitch_rate_limit_deg=cfg.pitch_rate_limit_deg * key[1],
        )
        env = self._inner_class(flown, render_mode=self.render_mode)
        self._envs[key] = env
        while len(self._envs) > _CACHE_SIZE[cfg.fidelity]:
            _, old = self._envs.popitem(last=False)
            old.close()
        return env

    @property
    def inner(self):
        """The env of the current episode (a :class:`~gustenv.envs.GustAlleviationEnv`)."""
        return self._env

    # ------------------------------------------------------------------ gym API
    def reset(
        self, *, seed: int | None = None, options: dict[str, Any] | None = None
    ) -> tuple[np.ndarray, dict[str, Any]]:
        """Draw this episode's domain, then start the episode in it.

        Parameters
        ----------
        seed : int or None, optional
            Seed of ``np_random`` (the domain draws and, through a seed drawn from it, the
            episode's gust and noise).
        options : dict or None, optional
            Passed to the inner env's ``reset`` (``"gust"``, ``"scenario_index"``). With a fixed
            scenario set and no ``scenario_index``, this env cycles through the set itself.

        Returns
        -------
        observation : numpy.ndarray
            float32, shape of ``observation_space``.
        info : dict
            The inner env's, plus ``"domain"``.
        """
        super().reset(seed=seed)
        if seed is not None:
            self._cursor = 0
        rng = self.np_random
        r = self.randomization
        mach = (
            float(self._grid[rng.integers(self._grid.size)])
            if self._grid.size > 1
            else float(self._grid[0])
        )
        noise = float(rng.uniform(*r.sensor_noise)) if r.sensor_noise[1] > 0.0 else 0.0
        lo, hi = r.delay_steps
        delay = int(rng.integers(lo, hi + 1)) if hi > lo else lo
        f_lo, f_hi = r.rate_factor
        rate = float(np.round(rng.uniform(f_lo, f_hi), 6)) if f_hi > f_lo else f_lo
        self._env = self._inner(mach, rate)
        self._domain = {
            "mach": mach,
            "sensor_noise": noise,
            "delay_steps": delay,
            "rate_factor": rate,
        }
        self._noise = noise * self._unit_noise
        self._rate_scale = rate
        n_act = self.action_space.shape[0]
        self._queue = [np.zeros(n_act, dtype=np.float32) for _ in range(delay)]
        options = dict(options or {})
        if self.config.scenario_set != "train" and "gust" not in options:
            if "scenario_index" not in options:
                options["scenario_index"] = self._cursor
            self._cursor = int(options["scenario_index"]) + 1
        inner_seed = int(rng.integers(2**31 - 1))
        obs, info = self._env.reset(seed=inner_seed, options=options or None)
        return self._observe(obs), self._info(info)

    def step(self, action: np.ndarray) -> tuple[np.ndarray, float, bool, bool, dict[str, Any]]:
        """Queue ``action`` and apply the one chosen ``delay_steps`` steps ago.

        Parameters
        ----------
        action : numpy.ndarray
            As for :class:`~gustenv.envs.GustAlleviationEnv` (in [-1, 1], one per surface).

        Returns
        -------
        observation, reward, terminated, truncated, info
            As for the inner env; the observation carries the episode's sensor noise and
            reports the rates in units of the nominal rate limit.
        """
        if self._queue:
            self._queue.append(np.array(action, dtype=np.float32, copy=True).reshape(-1))
            action = self._queue.pop(0)
        obs, reward, terminated, truncated, info = self._env.step(action)
        return self._observe(obs), reward, terminated, truncated, self._info(info)

    def _observe(self, obs: np.ndarray) -> np.ndarray:
        if self._rate_scale == 1.0 and not self._noise.any():
            return obs
        out = obs.astype(np.float64)
        if self._rate_scale != 1.0:
            out[self._channels.rates] *= self._rate_scale
        if self._noise.any():
            out = out + self._noise * self.np_random.standard_normal(out.size)
        return np.clip(out, -self._high, self._high).astype(np.float32)

    def _info(self, info: dict[str, Any]) -> dict[str, Any]:
        info["domain"] = dict(self._domain)
        return info

    def render(self):
        """Render the current episode's env (its ``render_mode``)."""
        return self._env.render()

    def close(self) -> None:
        """Close every inner env."""
        for env in self._envs.values():
            env.close()
        self._envs.clear()


def make_env(
    config: GustEnvConfig | None = None,
    render_mode: str | None = None,
    randomization: DomainRandomization | dict | None = None,
    **overrides: Any,
):
    """Entry point of ``"gustenv/GustAlleviation-v0"``: the env, domain-randomised on request.

    Parameters
    ----------
    config : GustEnvConfig or None, optional
        The configuration (default: all defaults).
    render_mode : str or None, optional
        As for :class:`~gustenv.envs.GustAlleviationEnv`.
    randomization : DomainRandomization, dict or None, optional
        None: a :class:`~gustenv.envs.GustAlleviationEnv`; otherwise a
        :class:`DomainRandomizedEnv` drawing as it says (a dict is read by
        :meth:`DomainRandomization.from_dict`).
    **overrides
        GustEnvConfig fields.

    Returns
    -------
    GustAlleviationEnv or DomainRandomizedEnv
    """
    from gustenv.envs.gust_alleviation import GustAlleviationEnv

    if randomization is None:
        return GustAlleviationEnv(config, render_mode, **overrides)
    if isinstance(randomization, dict):
        randomization = DomainRandomization.from_dict(randomization)
    return DomainRandomizedEnv(config, randomization, render_mode, **overrides)
