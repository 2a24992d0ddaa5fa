"""Air data in the observation and per-episode domain randomisation (gustenv.envs.randomization)."""

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils import seeding
from gymnasium.utils.env_checker import check_env

import gustenv  # noqa: F401  (registers the ids)
from gustenv.envs import DomainRandomization, DomainRandomizedEnv, GustAlleviationEnv
from gustenv.envs.config import GustEnvConfig
from gustenv.envs.observation import SENSOR_NOISE
from gustenv.envs.presets import aeroelastic_config
from gustenv.envs.vector import GustAlleviationVectorEnv

#: ISA static pressure at 5000 m [Pa] (U.S. Standard Atmosphere 1976, table value)
P_5000 = 54019.9


# ---------------------------------------------------------------------- air data
@pytest.mark.parametrize("mach", [0.3, 0.62])
def test_air_data_is_the_mach_number_and_the_dynamic_pressure(mach):
    env = GustAlleviationEnv(mach=mach, altitude=5000.0, air_data=True, episode_steps=5)
    obs, _ = env.reset(seed=0)
    assert env.observation_names[-2:] == ["mach", "dynamic_pressure"]
    # q = rho U^2 / 2 = (gamma / 2) p M^2 for a perfect gas, gamma = 1.4
    q = 0.7 * P_5000 * mach**2
    assert obs[-2] == pytest.approx(mach, rel=1e-6)
    assert obs[-1] == pytest.approx(q / 1e4, rel=1e-4)
    obs2, *_ = env.step(env.action_space.sample())
    assert obs2[-2:].tolist() == obs[-2:].tolist()  # constant over the episode


@pytest.mark.parametrize(
    "config",
    [
        GustEnvConfig(mach=0.5, episode_steps=30, n_taps=2),
        aeroelastic_config(episode_steps=30),
    ],
    ids=["clamped", "elastic"],
)
def test_air_data_appends_two_entries_and_changes_nothing_else(config):
    from dataclasses import replace

    plain = GustAlleviationEnv(config)
    with_air = GustAlleviationEnv(replace(config, air_data=True))
    vec = GustAlleviationVectorEnv(1, replace(config, air_data=True))
    assert with_air.observation_space.shape[0] == plain.observation_space.shape[0] + 2
    a, _ = plain.reset(seed=3)
    b, _ = with_air.reset(seed=3)
    v, _ = vec.reset(seed=3)
    np.testing.assert_array_equal(b[:-2], a)
    np.testing.assert_array_equal(v[0], b)
    rng = np.random.default_rng(0)
    for _ in range(29):
        act = rng.uniform(-1, 1, plain.action_space.shape).astype(np.float32)
        a, ra, *_ = plain.step(act)
        b, rb, *_ = with_air.step(act)
        v, rv, *_ = vec.step(act[None])
        np.testing.assert_array_equal(b[:-2], a)
        np.testing.assert_array_equal(v[0], b)
        assert ra == rb == rv[0]


def test_air_data_full_fidelity_matches_the_rom_entries():
    rom = GustAlleviationEnv(mach=0.4, air_data=True, episode_steps=3)
    full = GustAlleviationEnv(mach=0.4, air_data=True, episode_steps=3, fidelity="full")
    assert rom.reset(seed=0)[0][-2:].tolist() == full.reset(seed=0)[0][-2:].tolist()


# ---------------------------------------------------------------------- randomisation
def test_default_randomization_is_the_plain_env():
    config = GustEnvConfig(mach=0.5, episode_steps=40)
    env = DomainRandomizedEnv(config)
    obs, info = env.reset(seed=11)
    # the env draws nothing but the inner env's seed
    inner_seed = int(seeding.np_random(11)[0].integers(2**31 - 1))
    plain = GustAlleviationEnv(config)
    ref, _ = plain.reset(seed=inner_seed)
    np.testing.assert_array_equal(obs, ref)
    assert info["domain"] == {
        "mach": 0.5,
        "sensor_noise": 0.0,
        "delay_steps": 0,
        "rate_factor": 1.0,
    }
    rng = np.random.default_rng(1)
    for _ in range(39):
        act = rng.uniform(-1, 1, 1).astype(np.float32)
        o, r, *_ = env.step(act)
        o2, r2, *_ = plain.step(act)
        np.testing.assert_array_equal(o, o2)
        assert r == r2


def test_mach_grid_covers_the_range_and_draws_are_reproducible():
    r = DomainRandomization(mach=(0.3, 0.8), mach_resolution=0.1)
    np.testing.assert_allclose(r.mach_grid(0.5), [0.3, 0.4, 0.5, 0.6, 0.7, 0.8])
    assert DomainRandomization(mach=(0.3, 0.35), mach_resolution=0.02).mach_grid(0.5).tolist() == [
        0.3,
        0.32,
        0.34,
        0.35,
    ]
    env = DomainRandomizedEnv(GustEnvConfig(episode_steps=5, air_data=True), r)
    seen = set()
    for seed in range(40):
        obs, info = env.reset(seed=seed)
        m = info["domain"]["mach"]
        seen.add(m)
        assert obs[-2] == pytest.approx(m)
        assert env.inner.config.mach == m
        assert env.inner.config.max_episode_steps == 5
    assert seen == {0.3, 0.4, 0.5, 0.6, 0.7, 0.8}
    a = [env.reset(seed=7)[0] for _ in range(2)]
    np.testing.assert_array_equal(a[0], a[1])


def test_delay_applies_each_action_k_steps_late():
    r = DomainRandomization(delay_steps=(2, 2))
    env = DomainRandomizedEnv(GustEnvConfig(episode_steps=20, flap_time_constant=0.0), r)
    _, info = env.reset(seed=0)
    assert info["domain"]["delay_steps"] == 2
    actions = [np.array([0.1 * (k + 1)], dtype=np.float32) for k in range(8)]
    commands = []
    for act in actions:
        *_, info = env.step(act)
        commands.append(float(info["actuator_command"][0]))
    limit = np.radians(15.0)
    expected = [0.0, 0.0] + [float(a[0]) * limit for a in actions[:-2]]
    np.testing.assert_allclose(commands, expected, rtol=1e-6, atol=1e-12)


def test_rate_degradation_scales_the_rate_limit_and_reports_nominal_units():
    r = DomainRandomization(rate_factor=(0.5, 0.5))
    config = GustEnvConfig(episode_steps=20, flap_rate_limit_deg=40.0)
    env = DomainRandomizedEnv(config, r)
    env.reset(seed=0)
    assert env.inner.config.flap_rate_limit_deg == pytest.approx(20.0)
    obs, _, _, _, info = env.step(np.array([1.0], dtype=np.float32))
    rate = float(info["actuator_rate"][0])
    # the flown actuator moves at most 20 deg/s; the observation divides by the nominal 40
    assert abs(rate) <= np.radians(20.0) * (1 + 1e-9)
    assert obs[3] == pytest.approx(rate / np.radians(40.0), rel=1e-5)


def test_sensor_noise_has_the_standard_deviation_asked():
    r = DomainRandomization(sensor_noise=(2.0, 2.0))
    env = DomainRandomizedEnv(GustEnvConfig(episode_steps=2000, gusts=_calm()), r)
    env.reset(seed=0)
    errors = []
    for _ in range(2000):
        obs, *_, info = env.step(np.zeros(1, dtype=np.float32))
        errors.append(float(obs[0]) - info["cl"])  # CL_SCALE is 1
    std = np.std(errors)
    # 2000 samples: the sample std is within 5 % of the true one (4.5 sigma)
    assert std == pytest.approx(2.0 * SENSOR_NOISE["cl"], rel=0.05)


def _calm():
    from gustenv.envs.config import GustDistribution

    return GustDistribution(families=("calm",))


def test_randomized_env_passes_the_gymnasium_checker_and_gym_make():
    r = DomainRandomization(
        mach=(0.3, 0.5), mach_resolution=0.1, sensor_noise=(0, 1), delay_steps=(0, 1)
    )
    env = gym.make("gustenv/GustAlleviation-v0", randomization=r, episode_steps=10)
    assert isinstance(env.unwrapped, DomainRandomizedEnv)
    check_env(env.unwrapped, skip_render_check=True)
    flutter = gym.make("gustenv/FlutterSuppression-v0", randomization={"delay_steps": [1, 1]})
    assert flutter.reset(seed=0)[1]["domain"]["delay_steps"] == 1
    assert isinstance(gym.make("gustenv/GustAlleviation-v0").unwrapped, GustAlleviationEnv)


@pytest.mark.parametrize(
    "kwargs, match",
    [
        ({"mach": (0.8, 1.2)}, "transonic"),
        ({"mach": (0.5, 0.4)}, "mach must be"),
        ({"mach_resolution": 0.0}, "mach_resolution"),
        ({"sensor_noise": (-1, 1)}, "sensor_noise"),
        ({"delay_steps": (0, 1.5)}, "delay_steps"),
        ({"delay_steps": (0, 60)}, "delay_steps"),
        ({"rate_factor": (0.0, 1.0)}, "rate_factor"),
        ({"rate_factor": (0.5, 1.2)}, "rate_factor"),
    ],
)
def test_bad_randomization_is_refused_with_the_parameter_named(kwargs, match):
    with pytest.raises(ValueError, match=match):
        DomainRandomization(**kwargs)


def test_bad_randomization_inputs_elsewhere():
    with pytest.raises(ValueError, match="unknown randomization field"):
        DomainRandomization.from_dict({"mach_range": [0.3, 0.5]})
    with pytest.raises(ValueError, match="mach > 0"):
        DomainRandomizedEnv(
            GustEnvConfig(mach=0.0, airspeed=50.0), DomainRandomization(mach=(0.3, 0.5))
        )
    with pytest.raises(ValueError, match="native vector env"):
        GustAlleviationVectorEnv(2, randomization=DomainRandomization())
    with pytest.raises(ValueError, match="randomization must be"):
        DomainRandomizedEnv(GustEnvConfig(), randomization={"delay_steps": (1, 1)})
