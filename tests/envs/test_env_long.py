"""A long random-action episode stays finite: 10 000 control steps = 40 000 solver steps.

About 7 s on the development machine (under the 20 s that would make it ``slow``).
"""

import numpy as np

from gustenv.envs import GustAlleviationEnv, GustEnvConfig


def test_random_actions_10000_control_steps_stay_finite():
    cfg = GustEnvConfig(episode_steps=10_000, actuator="flap+pitch", scenario_set="validation")
    env = GustAlleviationEnv(cfg)
    env.reset(seed=0, options={"scenario_index": 7})  # von Karman: never ends
    env.action_space.seed(0)
    truncated = False
    n = 0
    while not truncated:
        obs, reward, terminated, truncated, info = env.step(env.action_space.sample())
        n += 1
        assert not terminated
        assert np.all(np.isfinite(obs)) and np.isfinite(reward)
        assert abs(info["cl"]) < 10.0
    assert n == 10_000
