"""gustenv: compressible unsteady thin-airfoil aerodynamics and gust load alleviation.

The physics core (:mod:`gustenv.solver`, :mod:`gustenv.reference`, :mod:`gustenv.gusts`,
:mod:`gustenv.kinematics`, :mod:`gustenv.rom`) needs numpy and scipy only. Importing
``gustenv`` registers the Gymnasium environments ``gustenv/GustAlleviation-v0``,
``gustenv/AeroelasticGustAlleviation-v0`` and ``gustenv/FlutterSuppression-v0`` when
gymnasium is installed (only its light registration module is imported here).
"""

__version__ = "0.1.0"

ENV_ID = "gustenv/GustAlleviation-v0"

#: the registered ids with their entry points and native vector entry points
ENV_ENTRY_POINTS = {
    ENV_ID: (
        "gustenv.envs.randomization:make_env",
        "gustenv.envs.vector:GustAlleviationVectorEnv",
    ),
    "gustenv/AeroelasticGustAlleviation-v0": (
        "gustenv.envs.presets:make_aeroelastic_env",
        "gustenv.envs.presets:make_aeroelastic_vector_env",
    ),
    "gustenv/FlutterSuppression-v0": (
        "gustenv.envs.presets:make_flutter_env",
        "gustenv.envs.presets:make_flutter_vector_env",
    ),
}


def _register_gymnasium_envs() -> None:
    """Register gustenv's Gymnasium envs if gymnasium is installed (idempotent)."""
    try:
        from gymnasium.envs.registration import register, registry
    except ImportError:  # without gymnasium the physics core still works
        return
    for env_id, (entry, vector_entry) in ENV_ENTRY_POINTS.items():
        if env_id not in registry:
            register(
                id=env_id,
                entry_point=entry,
                vector_entry_point=vector_entry,
                nondeterministic=False,
            )


_register_gymnasium_envs()
