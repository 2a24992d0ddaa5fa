"""Natively batched vector env: ``N`` airfoils on the reduced-order model in one numpy
operation per step, in the layout of Gymnasium's ``CartPoleVectorEnv``.

``gymnasium.make_vec("gustenv/GustAlleviation-v0", num_envs=N,
vectorization_mode="vector_entry_point")`` builds it. Each sub-environment has its own
random generator (seeded ``seed + i``, as :class:`gymnasium.vector.SyncVectorEnv` seeds
its copies) and draws its own gust scenarios; with ``N = 1`` it reproduces
:class:`~gustenv.envs.GustAlleviationEnv` (``fidelity="rom"``) bit for bit for the same
seed. Autoreset is next-step (``metadata["autoreset_mode"]``): the step after an
episode ends resets that sub-environment and returns its first observation with reward
0. ``info`` is a dict of arrays (with Gymnasium's ``_key`` masks).

Episode end. Sub-environments end independently (truncation at ``max_episode_steps``,
termination by ``cl_limit``): on the next ``step()`` exactly those that ended are reset,
their action is ignored, their reward is 0 and ``terminated`` = ``truncated`` = False,
while the others are stepped as usual. Stepping after an end is therefore always this
autoreset and never an error here, unlike the single env, which raises ``RuntimeError``
until ``reset()``. ``reset(options={"reset_mask": mask})`` resets the masked
sub-environments at once and cancels their pending autoreset (the SB3 adapter does this);
the unmasked ones that ended are still autoreset on the next step. Below the env, the ROM
core refuses (``RuntimeError`` naming ``reset()``) to advance an airfoil past the end of its
episode unless the caller marks it as being autoreset.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from gymnasium import spaces
from gymnasium.utils import seeding
from gymnasium.vector import AutoresetMode, VectorEnv
from gymnasium.vector.utils import batch_space

from gustenv.envs._checks import real_action, reset_options
from gustenv.envs.config import GustEnvConfig
from gustenv.envs.rom_core import RomCore
from gustenv.envs.scenarios import draw_scenario, scenario_list
from gustenv.gusts import GustField

__all__ = ["GustAlleviationVectorEnv"]


class GustAlleviationVectorEnv(VectorEnv):
    """``num_envs`` gust-load-alleviation airfoils stepped together on the ROM.

    Parameters
    ----------
    num_envs : int, optional
        Number of sub-environments, ``>= 1`` [-].
    config : GustEnvConfig, optional
        Shared configuration (``fidelity`` must be ``"rom"``); keyword overrides as for
        :class:`~gustenv.envs.GustAlleviationEnv`.
    render_mode : None, optional
        Not supported (render a single env instead).

    Notes
    -----
    Spaces, observations, rewards and ``info`` entries are those of the single env
    (see :class:`~gustenv.envs.GustAlleviationEnv`), batched on the first axis.
    """

    metadata = {"autoreset_mode": AutoresetMode.NEXT_STEP, "render_modes": []}

    def __init__(
        self,
        num_envs: int = 1,
        config: GustEnvConfig | None = None,
        render_mode: str | None = None,
        **overrides: Any,
    ):
        if isinstance(num_envs, bool) or not isinstance(num_envs, (int, np.integer)):
            raise TypeError(f"num_envs must be an integer, got {type(num_envs).__name__}")
        if num_envs < 1:
            raise ValueError(f"num_envs must be >= 1, got {num_envs}")
        if render_mode is not None:
            raise ValueError("the vector env does not render; use GustAlleviationEnv")
        if overrides.get("randomization") is not None:
            raise ValueError(
                "randomization is not supported by the native vector env (its sub-environments "
                "share one reduced-order model); use gymnasium.make_vec(..., "
                "vectorization_mode='sync') or SB3's DummyVecEnv of DomainRandomizedEnv"
            )
        overrides.pop("randomization", None)
        config = GustEnvConfig.resolve(config, overrides)
        if config.fidelity != "rom":
            raise ValueError(
                f"the native vector env runs the reduced-order model: fidelity must be 'rom', "
                f"got {config.fidelity!r} (use gymnasium.make_vec with vectorization_mode='sync' "
                "for the full solver)"
            )
        self.config = config
        self.num_envs = int(num_envs)
        self.render_mode = None
        self.core = RomCore(config, self.num_envs)
        n_act = len(config.surfaces)
        high = self.core.obs_high.astype(np.float32)
        self.single_observation_space = spaces.Box(-high, high, dtype=np.float32)
        self.single_action_space = spaces.Box(-1.0, 1.0, shape=(n_act,), dtype=np.float32)
        self.observation_space = batch_space(self.single_observation_space, self.num_envs)
        self.action_space = batch_space(self.single_action_space, self.num_envs)
        self._rngs = [seeding.np_random(None)[0] for _ in range(self.num_envs)]
        self._cursor = np.zeros(self.num_envs, dtype=np.int64)
        self._autoreset = np.zeros(self.num_envs, dtype=bool)
        self._started = False
        self._obs: np.ndarray | None = None

    # ------------------------------------------------------------------ helpers
    def _new_episode(self, i: int, options: dict) -> None:
        cfg = self.config
        gust = options.get("gust")
        if gust is not None:
            if isinstance(gust, (list, tuple)):
                gust = gust[i]
            if not isinstance(gust, GustField):
                raise ValueError(
                    f"options['gust'] must be a GustField (or one per env), got "
                    f"{type(gust).__name__}"
                )
            self.core.reset_env(i, gust, f"custom {type(gust).__name__}")
            return
        if cfg.scenario_set == "train":
            if options.get("scenario_index") is not None:
                raise ValueError(
                    "options['scenario_index'] needs scenario_set 'validation' or 'test'"
                )
            scenario = draw_scenario(cfg, self._rngs[i])
        else:
            scenarios = scenario_list(cfg.scenario_set)
            index = options.get("scenario_index")
            if index is None:
                index = int(self._cursor[i])
            elif np.ndim(index):
                index = int(np.asarray(index)[i])
            if not 0 <= int(index) < len(scenarios):
                raise ValueError(
                    f"options['scenario_index'] must be in [0, {len(scenarios) - 1}], got {index}"
                )
            index = int(index)
            self._cursor[i] = (index + 1) % len(scenarios)
            scenario = scenarios[index]
        self.core.reset_env(i, scenario.build(cfg), scenario.name)

    def _infos(self, terms: dict[str, np.ndarray]) -> dict[str, Any]:
        info: dict[str, Any] = {}
        ones = np.ones(self.num_envs, dtype=bool)
        for key, value in self.core.info_arrays().items():
            info[key] = value
            info["_" + key] = ones
        info["reward_terms"] = {k: np.asarray(v, dtype=np.float64) for k, v in terms.items()}
        info["reward_terms"].update({"_" + k: ones for k in terms})
        info["_reward_terms"] = ones
        info["scenario"] = self.core.scenario_array.copy()
        info["_scenario"] = ones
        return info

    # ------------------------------------------------------------------ gym API
    def reset(
        self, *, seed: int | list[int | None] | None = None, options: dict[str, Any] | None = None
    ) -> tuple[np.ndarray, dict[str, Any]]:
        """Reset all (or, with ``options={"reset_mask": mask}``, some) sub-environments.

        Parameters
        ----------
        seed : int or list of int, optional
            ``seed + i`` seeds sub-environment ``i`` (or one seed per sub-environment).
        options : dict, optional
            ``"reset_mask"`` (bool array ``(N,)``), ``"gust"`` (a GustField, or one per
            sub-environment), ``"scenario_index"`` (int or ``(N,)`` ints, fixed sets).

        Returns
        -------
        observations : numpy.ndarray
            ``(N, n_obs)`` float32.
        infos : dict
            Arrays ``(N,)`` as for :meth:`step`.

        Raises
        ------
        ValueError
            If ``options`` is not a dict (or None) with the keys above, or a value is invalid.
        """
        options = reset_options(options, ("reset_mask", "gust", "scenario_index"))
        mask = np.asarray(options.get("reset_mask", np.ones(self.num_envs, bool)), dtype=bool)
        if mask.shape != (self.num_envs,):
            raise ValueError(f"reset_mask must have shape ({self.num_envs},), got {mask.shape}")
        if seed is not None:
            seeds = (
                [seed + i for i in range(self.num_envs)]
                if isinstance(seed, (int, np.integer))
                else list(seed)
            )
            if len(seeds) != self.num_envs:
                raise ValueError(f"need {self.num_envs} seeds, got {len(seeds)}")
            for i in np.flatnonzero(mask):
                if seeds[i] is not None:
                    self._rngs[i] = seeding.np_random(int(seeds[i]))[0]
                    self._cursor[i] = 0
        for i in np.flatnonzero(mask):
            self._new_episode(int(i), options)
        self._autoreset[mask] = False
        self._started = True
        names = ["cl", "cm", "effort", "rate"]
        if self.core.structure is not None:
            names += ["bending", "torsion"]
            if self.config.reward_kinetic > 0.0:
                names.append("kinetic")
        zero = {k: np.zeros(self.num_envs) for k in names + ["termination"]}
        obs = self.core.observations(self._rngs, rows=mask)
        if self._obs is not None:
            obs[~mask] = self._obs[~mask]  # the others keep their last observation
        self._obs = obs.copy()
        return obs, self._infos(zero)

    def step(self, actions):
        """Step every sub-environment (those that ended last step are reset instead).

        Parameters
        ----------
        actions : array_like
            ``(N, n_act)`` commands in [-1, 1] (clipped): a float or integer array or nested
            sequences of real numbers.

        Returns
        -------
        observations, rewards, terminations, truncations, infos
            Arrays with ``N`` rows; ``infos`` a dict of arrays.

        Raises
        ------
        ValueError
            If ``actions`` is not real-valued (bool, complex, str), has another shape, or
            holds NaN or inf (the message names the sub-environments).
        RuntimeError
            Before the first :meth:`reset`.
        """
        if not self._started:
            raise RuntimeError("call reset() before step()")
        n_act = self.single_action_space.shape[0]
        a = real_action(actions, "actions", f"({self.num_envs}, {n_act})")
        if a.shape != (self.num_envs, n_act):
            raise ValueError(f"actions must have shape ({self.num_envs}, {n_act}), got {a.shape}")
        if not np.all(np.isfinite(a)):
            bad = np.flatnonzero(~np.all(np.isfinite(a), axis=1))
            raise ValueError(f"actions must be finite (in [-1, 1]); NaN/inf in envs {bad.tolist()}")
        restart = self._autoreset
        self.core.step(a, autoreset=restart)
        terminated, truncated = self.core.end_flags()
        terms = self.core.reward_terms(terminated)
        if np.any(restart):
            for i in np.flatnonzero(restart):
                self._new_episode(int(i), {})
            terminated = terminated & ~restart
            truncated = truncated & ~restart
            for value in terms.values():
                value[restart] = 0.0
        rewards = np.zeros(self.num_envs)
        for value in terms.values():
            rewards = rewards + value
        self._autoreset = terminated | truncated
        obs = self.core.observations(self._rngs)
        self._obs = obs.copy()
        return obs, rewards, terminated, truncated, self._infos(terms)

    def close_extras(self, **kwargs: Any) -> None:
        """Nothing to release (no sub-processes, no windows)."""
