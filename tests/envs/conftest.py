"""Shared helpers of the environment tests: registration and a small, fast configuration."""

import pytest

from gustenv.envs import GustEnvConfig, register_envs


@pytest.fixture(scope="session", autouse=True)
def _registered():
    register_envs()


@pytest.fixture
def small_config():
    """Coarse lattice and short episodes: API tests do not need accuracy."""
    return GustEnvConfig(n_panels=16, dt=0.0625, control_period=2, episode_steps=40)
