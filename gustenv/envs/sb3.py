"""Stable-Baselines3 adapter: a ``stable_baselines3.common.vec_env.VecEnv`` over the native
batched vector env (SB3 does not accept Gymnasium vector envs).

SB3 resets a sub-environment in the same step as it ends and returns the final
observation in ``infos[i]["terminal_observation"]``, with
``infos[i]["TimeLimit.truncated"]`` telling a time-limit truncation from a termination.
The adapter does exactly that on top of the native env (it resets ended
sub-environments at once through the ``reset_mask`` option, so the native next-step
autoreset never fires). ``VecNormalize`` and ``VecMonitor`` wrap it like any VecEnv.

Example
-------
>>> from stable_baselines3 import PPO
>>> from stable_baselines3.common.vec_env import VecNormalize
>>> venv = VecNormalize(GustAlleviationSB3VecEnv(num_envs=64))
>>> PPO("MlpPolicy", venv).learn(10_000)                       # doctest: +SKIP
"""

from __future__ import annotations

from typing import Any

import numpy as np
from stable_baselines3.common.vec_env.base_vec_env import VecEnv

from gustenv.envs.vector import GustAlleviationVectorEnv

__all__ = ["GustAlleviationSB3VecEnv"]

#: per-env info entries copied into SB3's list of info dicts
_INFO_KEYS = ("cl", "cm", "ch", "gust_le_mps", "time_s")


class GustAlleviationSB3VecEnv(VecEnv):
    """SB3 ``VecEnv`` of ``num_envs`` airfoils on the reduced-order model.

    Parameters
    ----------
    num_envs : int, optional
        Number of sub-environments [-].
    config : GustEnvConfig, optional
        Configuration; keyword overrides as for the single env.
    vector_env : GustAlleviationVectorEnv, optional
        An existing native vector env to adapt (then ``num_envs``/``config`` are ignored).
    """

    def __init__(self, num_envs: int = 1, config=None, vector_env=None, **overrides: Any):
        self.venv = (
            vector_env
            if vector_env is not None
            else GustAlleviationVectorEnv(num_envs, config, **overrides)
        )
        super().__init__(
            self.venv.num_envs, self.venv.single_observation_space, self.venv.single_action_space
        )
        self._actions: np.ndarray | None = None
        self._started = False

    @property
    def config(self):
        """The shared :class:`~gustenv.envs.GustEnvConfig`."""
        return self.venv.config

    # ------------------------------------------------------------------ VecEnv API
    def reset(self) -> np.ndarray:
        """Reset every sub-environment (seeds / options from ``seed`` / ``set_options``)."""
        seeds = None if all(s is None for s in self._seeds) else list(self._seeds)
        options = self._options[0] if self._options and self._options[0] else None
        obs, _ = self.venv.reset(seed=seeds, options=options)
        self._reset_seeds()
        self._reset_options()
        self._started = True
        return obs

    def step_async(self, actions: np.ndarray) -> None:
        """Store the actions of the next :meth:`step_wait`."""
        self._actions = np.asarray(actions, dtype=np.float64).reshape(self.num_envs, -1)

    def step_wait(self):
        """Step, reset the sub-environments that ended, and return SB3's tuple."""
        if not self._started:
            raise RuntimeError("call reset() before step()")
        obs, rewards, terminated, truncated, info = self.venv.step(self._actions)
        dones = terminated | truncated
        infos: list[dict[str, Any]] = [
            {k: info[k][i] for k in _INFO_KEYS} for i in range(self.num_envs)
        ]
        if np.any(dones):
            for i in np.flatnonzero(dones):
                infos[i]["terminal_observation"] = obs[i].copy()
                infos[i]["TimeLimit.truncated"] = bool(truncated[i] and not terminated[i])
            new_obs, _ = self.venv.reset(options={"reset_mask": dones})
            obs = np.where(dones[:, None], new_obs, obs)
        return obs, rewards.astype(np.float32), dones, infos

    def close(self) -> None:
        """Close the native env."""
        self.venv.close()

    def get_attr(self, attr_name: str, indices=None) -> list[Any]:
        """An attribute of the (shared) env, once per selected sub-environment."""
        value = getattr(self.venv, attr_name)
        return [value for _ in self._get_indices(indices)]

    def set_attr(self, attr_name: str, value: Any, indices=None) -> None:
        """Set an attribute on the native env (shared by all sub-environments)."""
        setattr(self.venv, attr_name, value)

    def env_method(self, method_name: str, *method_args, indices=None, **method_kwargs):
        """Call a method of the native env once per selected sub-environment."""
        method = getattr(self.venv, method_name)
        return [method(*method_args, **method_kwargs) for _ in self._get_indices(indices)]

    def env_is_wrapped(self, wrapper_class, indices=None) -> list[bool]:
        """No Gymnasium wrappers inside: all False."""
        return [False for _ in self._get_indices(indices)]

    def get_images(self):
        """No rendering in the batched env."""
        return [None for _ in range(self.num_envs)]
