"""Rendering: rgb_array images, human mode on a headless machine."""

import warnings

import numpy as np
import pytest

from gustenv.envs import GustAlleviationEnv, GustEnvConfig

CFG = GustEnvConfig(n_panels=16, dt=0.0625, episode_steps=20, report_uncontrolled=True)


def test_rgb_array_is_an_hxwx3_uint8_image():
    env = GustAlleviationEnv(CFG, render_mode="rgb_array", actuator="flap+pitch")
    env.reset(seed=0)
    first = env.render()
    for _ in range(5):
        env.step(np.array([0.5, -0.5], dtype=np.float32))
    image = env.render()
    assert image.ndim == 3 and image.shape[2] == 3 and image.dtype == np.uint8
    assert image.shape == first.shape and image.shape[0] > 100 and image.shape[1] > 100
    assert not np.array_equal(image, first)  # the state changed
    assert image.std() > 0  # not a blank canvas
    env.close()


def test_human_mode_does_not_crash_headless():
    env = GustAlleviationEnv(CFG, render_mode="human")
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        env.reset(seed=0)
        for _ in range(3):
            env.step(np.zeros(1, dtype=np.float32))
        assert env.render() is None
        env.close()
        env.close()
    assert not caught, [str(w.message) for w in caught]


def test_render_without_mode_warns_and_returns_none():
    env = GustAlleviationEnv(CFG)
    env.reset(seed=0)
    with pytest.warns(UserWarning, match="render_mode=None"):
        assert env.render() is None


def test_bad_render_mode():
    with pytest.raises(ValueError, match="render_mode"):
        GustAlleviationEnv(CFG, render_mode="ansi")
