"""gustenv: compressible unsteady thin-airfoil aerodynamics and gust load alleviation.

The physics core (:mod:`gustenv.solver`, :mod:`gustenv.reference`, :mod:`gustenv.gusts`,
:mod:`gustenv.kinematics`, :mod:`gustenv.rom`) needs numpy and scipy only. Importing
``gustenv`` registers the Gymnasium environment ``gustenv/GustAlleviation-v0`` when
gymnasium is installed (only its light registration module is imported here).
"""

__version__ = "0.1.0"

ENV_ID = "gustenv/GustAlleviation-v0"


def _register_gymnasium_envs() -> None:
    """Register gustenv's Gymnasium envs if gymnasium is installed (idempotent)."""
    try:
        from gymnasium.envs.registration import register, registry
    except ImportError:  # without gymnasium the physics core still works
        return
    if ENV_ID not in registry:
        register(
            id=ENV_ID,
            entry_point="gustenv.envs.gust_alleviation:GustAlleviationEnv",
            vector_entry_point="gustenv.envs.vector:GustAlleviationVectorEnv",
            nondeterministic=False,
        )


_register_gymnasium_envs()
