"""Gymnasium environment for gust load alleviation on a thin airfoil.

* :class:`GustAlleviationEnv` - the env, registered as ``"gustenv/GustAlleviation-v0"`` by
  :func:`register_envs`;
* :class:`GustEnvConfig`, :class:`GustDistribution` - its frozen, validated settings;
* :class:`DomainRandomization`, :class:`DomainRandomizedEnv` - flight condition, sensor noise,
  delay and actuator drawn per episode (``gymnasium.make(..., randomization=...)``);
* :mod:`~gustenv.envs.scenarios` - random ("train") and fixed ("validation", "test") gusts;
* :mod:`~gustenv.envs.render` - matplotlib rendering (imported lazily);
* :mod:`~gustenv.envs.simulate` - open-loop runs to CSV / PNG and the ``gustenv simulate``
  sub-command.

Example
-------
>>> import gymnasium as gym
>>> from gustenv.envs import register_envs
>>> register_envs()
>>> env = gym.make("gustenv/GustAlleviation-v0", actuator="flap")
>>> obs, info = env.reset(seed=0)
"""

from gustenv.envs.config import (
    ACTUATORS,
    FIDELITIES,
    GUST_FAMILIES,
    SCENARIO_SETS,
    GustDistribution,
    GustEnvConfig,
)
from gustenv.envs.scenarios import TEST_SCENARIOS, VALIDATION_SCENARIOS, Scenario, scenario_list

__all__ = [
    "ENV_ID",
    "register_envs",
    "GustAlleviationEnv",
    "GustEnvConfig",
    "GustDistribution",
    "Scenario",
    "VALIDATION_SCENARIOS",
    "TEST_SCENARIOS",
    "scenario_list",
    "AeroModel",
    "FullAeroModel",
    "make_aero_model",
    "DomainRandomization",
    "DomainRandomizedEnv",
    "ACTUATORS",
    "FIDELITIES",
    "GUST_FAMILIES",
    "SCENARIO_SETS",
]

#: the Gymnasium id of :class:`GustAlleviationEnv`
ENV_ID = "gustenv/GustAlleviation-v0"


def register_envs() -> None:
    """Register the gustenv environments with Gymnasium (idempotent).

    After the call ``gymnasium.make("gustenv/GustAlleviation-v0", **kwargs)`` builds a
    :class:`GustAlleviationEnv`; ``kwargs`` are ``config=GustEnvConfig(...)``, ``render_mode``
    and single :class:`GustEnvConfig` field overrides (and ``randomization=`` a
    :class:`DomainRandomization`, which makes it a :class:`DomainRandomizedEnv`).
    ``"gustenv/AeroelasticGustAlleviation-v0"`` and ``"gustenv/FlutterSuppression-v0"`` build
    the same env on the elastic section (:mod:`gustenv.envs.presets`), their fields
    overridable the same way; all three have a native vector env (``gymnasium.make_vec(id, num_envs,
    vectorization_mode="vector_entry_point")``). No ``max_episode_steps`` is registered:
    the env truncates itself at its configured episode length.
    """
    import gymnasium  # noqa: F401  (an ImportError without it)

    from gustenv import _register_gymnasium_envs

    _register_gymnasium_envs()


#: names whose modules import Gymnasium: loaded on first use (PEP 562), so that the
#: Gymnasium-free modules of this package (config, reward, scenarios, the ROM core) can be
#: imported by the controller design and the benchmark without it
_LAZY = {
    "AeroModel": "gustenv.envs.gust_alleviation",
    "FullAeroModel": "gustenv.envs.gust_alleviation",
    "GustAlleviationEnv": "gustenv.envs.gust_alleviation",
    "make_aero_model": "gustenv.envs.gust_alleviation",
    "DomainRandomization": "gustenv.envs.randomization",
    "DomainRandomizedEnv": "gustenv.envs.randomization",
}


def __getattr__(name: str):
    if name in _LAZY:
        import importlib

        return getattr(importlib.import_module(_LAZY[name]), name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


# gustenv/__init__.py registers the ids when Gymnasium is installed; calling it again here
# keeps ``import gustenv.envs`` registering them too (idempotent)
try:
    register_envs()
except ImportError:  # pragma: no cover - the env modules need Gymnasium, the rest does not
    pass
