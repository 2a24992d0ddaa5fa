"""The elastic section in the env (issue 11): the two registered ids, ROM against full fidelity
through the env, the physical quantities in ``info``, the vector env, the open-loop flutter of
the flutter-suppression env, and the configuration's checks.
"""

import math

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

import gustenv  # noqa: F401  (registers the ids)
from gustenv.aeroelastic import TypicalSection
from gustenv.aeroelastic.flutter import flutter
from gustenv.atmosphere import density, speed_of_sound
from gustenv.envs import GustAlleviationEnv, GustDistribution, GustEnvConfig
from gustenv.envs.presets import (
    REFERENCE_ALTITUDE,
    REFERENCE_PITCH_FREQUENCY,
    aeroelastic_config,
    flutter_suppression_config,
    reference_section,
)
from gustenv.envs.vector import GustAlleviationVectorEnv
from gustenv.gusts import OneMinusCosineGust

IDS = ("gustenv/AeroelasticGustAlleviation-v0", "gustenv/FlutterSuppression-v0")
KEYS = ("plunge", "pitch", "bending_coefficient", "torsion_coefficient", "cl")


def _episode(env, actions, gust=None):
    options = None if gust is None else {"gust": gust}
    _, info = env.reset(seed=4, options=options)
    rows = []
    for a in actions:
        _, reward, terminated, truncated, info = env.step(a)
        rows.append([info[k] for k in KEYS] + [reward])
        if terminated or truncated:
            break
    return np.array(rows)


@pytest.mark.parametrize("env_id", IDS)
def test_registered_ids_pass_the_gymnasium_checker(env_id):
    env = gym.make(env_id)
    check_env(env.unwrapped, skip_render_check=True)
    obs, info = env.reset(seed=0)
    names = env.unwrapped.observation_names
    assert len(names) == obs.size
    assert names[-4:] == ["accel_0.1c", "accel_0.9c", "plunge", "pitch"]
    for key in ("plunge", "pitch", "bending_per_span", "torsion_per_span", "acceleration_up"):
        assert key in info


@pytest.mark.parametrize("mach", [0.55, 1.6])
def test_rom_against_full_fidelity_on_a_gust_with_random_flap(mach):
    """Coupled ROM and coupled marching through the env: within 1 % of the peak (issue 11)."""
    cfg = aeroelastic_config(mach=mach, episode_steps=300)
    rng = np.random.default_rng(3)
    actions = rng.uniform(-0.3, 0.3, size=(300, 1))
    gust = OneMinusCosineGust.cs25(gradient=15.0, altitude=REFERENCE_ALTITUDE, onset=1.0)
    rom = _episode(GustAlleviationEnv(cfg, fidelity="rom"), actions, gust)
    full = _episode(GustAlleviationEnv(cfg, fidelity="full"), actions, gust)
    assert rom.shape == full.shape
    peak = np.abs(full).max(axis=0)
    rel = np.abs(rom - full).max(axis=0) / peak
    assert np.all(peak[:2] > 0)
    assert np.all(rel < 0.01), dict(zip(KEYS + ("reward",), rel, strict=True))


def test_info_quantities_are_the_spring_loads_and_the_accelerometers():
    """Independent of the env's code: the spring constants from the section's data, and the
    accelerations against second differences of the reported motion."""
    cfg = aeroelastic_config(mach=0.5, episode_steps=400)
    env = GustAlleviationEnv(cfg)
    gust = OneMinusCosineGust.cs25(gradient=30.0, altitude=REFERENCE_ALTITUDE, onset=1.0)
    env.reset(options={"gust": gust})
    rows = []
    for _ in range(400):
        _, _, _, _, info = env.step(np.zeros(1))
        rows.append(info)
    mass = 150.0  # [kg/m], the reference section at chord 2 m
    omega_a = 2.0 * math.pi * REFERENCE_PITCH_FREQUENCY
    k_h = mass * (0.4 * omega_a) ** 2
    k_a = mass * (0.5 * 1.0 * omega_a) ** 2  # r_alpha b = 0.5 m
    q = 0.5 * float(density(5000.0)) * (0.5 * float(speed_of_sound(5000.0))) ** 2
    h = np.array([r["plunge"] for r in rows])
    alpha = np.array([r["pitch"] for r in rows])
    assert np.abs(h).max() > 1e-3 and np.abs(alpha).max() > 1e-4
    for r in rows[::50]:
        assert r["bending_per_span"] == pytest.approx(k_h * r["plunge"], rel=1e-9, abs=1e-12)
        assert r["torsion_per_span"] == pytest.approx(k_a * r["pitch"], rel=1e-9, abs=1e-12)
        assert r["bending_coefficient"] == pytest.approx(k_h * r["plunge"] / (q * 2.0), rel=1e-9)
    # accelerometers: up positive, -(h'' + (x - x_ea) alpha''), x_ea = 0.8 m; compared with the
    # central second difference of the reported h and alpha over the control period
    t = cfg.control_dt
    h_dd = (h[2:] - 2 * h[1:-1] + h[:-2]) / t**2
    a_dd = (alpha[2:] - 2 * alpha[1:-1] + alpha[:-2]) / t**2
    acc = np.array([r["acceleration_up"] for r in rows])[1:-1]
    for j, x in enumerate((0.2, 1.8)):
        expected = -(h_dd + (x - 0.8) * a_dd)
        err = np.abs(acc[:, j] - expected).max() / np.abs(expected).max()
        assert err < 0.02, (x, err)


def test_vector_env_of_one_is_the_single_env():
    cfg = aeroelastic_config(episode_steps=120)
    single = GustAlleviationEnv(cfg)
    vector = gym.make_vec(
        IDS[0], num_envs=1, vectorization_mode="vector_entry_point", episode_steps=120
    )
    assert isinstance(vector.unwrapped, GustAlleviationVectorEnv)
    o1, _ = single.reset(seed=9)
    o2, _ = vector.reset(seed=9)
    np.testing.assert_array_equal(o1, o2[0])
    rng = np.random.default_rng(0)
    for _ in range(60):
        a = rng.uniform(-1, 1, size=1).astype(np.float32)
        o1, r1, *_, i1 = single.step(a)
        o2, r2, *_, i2 = vector.step(a[None, :])
        np.testing.assert_array_equal(o1, o2[0])
        assert r1 == r2[0]
        assert i1["pitch"] == i2["pitch"][0]


def test_flutter_env_is_beyond_the_flutter_speed_and_diverges_open_loop():
    cfg = flutter_suppression_config()
    # its speed index against the flutter point of the section at this Mach number, computed
    # by the flutter solver (a matched point at M = 0.6 means V_F(0.6) = V(0.6))
    sec = cfg.section
    point = flutter(sec, 0.6, n_panels=cfg.n_panels, dt=cfg.dt)
    omega_a = 2 * math.pi * REFERENCE_PITCH_FREQUENCY
    v_06 = 0.6 * float(speed_of_sound(5000.0)) / (sec.semichord * omega_a)
    assert point.speed_index == pytest.approx(v_06, rel=0.01)
    assert cfg.speed_index == pytest.approx(1.1 * v_06, rel=1e-6)
    env = GustAlleviationEnv(cfg)
    env.reset(seed=1)
    for _ in range(cfg.max_episode_steps):
        _, _, terminated, truncated, info = env.step(np.zeros(1))
        if terminated or truncated:
            break
    assert terminated and not truncated  # the open loop reaches |alpha| > 5 deg or |h| > 0.3 m
    assert abs(info["pitch"]) > math.radians(5.0) or abs(info["plunge"]) > 0.3
    # the same section below flutter (M = 0.5) in the same turbulence stays bounded
    calm = GustAlleviationEnv(flutter_suppression_config(mach=0.5))
    calm.reset(seed=1)
    for _ in range(calm.config.max_episode_steps):
        _, _, terminated, truncated, info = calm.step(np.zeros(1))
        if terminated or truncated:
            break
    assert truncated and not terminated


def test_reward_has_the_structural_terms_only_with_a_structure():
    env = GustAlleviationEnv(aeroelastic_config(episode_steps=50))
    env.reset(options={"gust": OneMinusCosineGust(gradient=10.0, amplitude=5.0, onset=0.5)})
    for _ in range(50):
        _, reward, _, _, info = env.step(np.zeros(1))
    terms = info["reward_terms"]
    assert terms["bending"] < 0 and terms["torsion"] < 0 and terms["cl"] == 0.0
    assert reward == pytest.approx(sum(terms.values()))
    clamped = GustAlleviationEnv(GustEnvConfig(episode_steps=5))
    clamped.reset(seed=0)
    _, _, _, _, info = clamped.step(np.zeros(1))
    assert "bending" not in info["reward_terms"] and "plunge" not in info


def test_structure_settings_are_checked():
    sec = reference_section()
    with pytest.raises(ValueError, match="actuator"):
        GustEnvConfig(structure=sec, chord=2.0, actuator="pitch")
    with pytest.raises(ValueError, match="semichord"):
        GustEnvConfig(structure=sec, chord=3.0)
    with pytest.raises(ValueError, match="max_plunge"):
        GustEnvConfig(max_plunge=0.1)
    with pytest.raises(ValueError, match="max_pitch_deg"):
        aeroelastic_config(max_pitch_deg=-1.0)
    with pytest.raises(ValueError, match="accelerometers"):
        aeroelastic_config(accelerometers=(0.5, 1.5))
    with pytest.raises(ValueError, match="dimensional"):
        GustEnvConfig(structure=TypicalSection(20.0, -0.2, 0.2, 0.5, 0.4), chord=2.0)
    with pytest.raises(TypeError):
        aeroelastic_config(no_such_field=1)
    # a chord override scales the reference section (same mass ratio)
    big = aeroelastic_config(chord=4.0)
    assert big.section.semichord == 2.0
    assert big.section.mass_ratio == pytest.approx(aeroelastic_config().section.mass_ratio)
    calm = GustDistribution(families=("calm",))
    assert flutter_suppression_config(gusts=calm).gusts == calm


def test_reset_info_has_the_same_reward_terms_as_a_step():
    env = GustAlleviationEnv(aeroelastic_config(episode_steps=5))
    _, info0 = env.reset(seed=0)
    _, _, _, _, info1 = env.step(np.zeros(1))
    assert set(info0["reward_terms"]) == set(info1["reward_terms"])
    vec = GustAlleviationVectorEnv(2, aeroelastic_config(episode_steps=5))
    _, vinfo0 = vec.reset(seed=0)
    _, _, _, _, vinfo1 = vec.step(np.zeros((2, 1)))
    assert set(vinfo0["reward_terms"]) == set(vinfo1["reward_terms"])


def test_sb3_adapter_flies_the_elastic_section_and_reports_its_loads():
    from gustenv.envs.presets import aeroelastic_config
    from gustenv.envs.sb3 import GustAlleviationSB3VecEnv
    from gustenv.envs.vector import GustAlleviationVectorEnv

    cfg = aeroelastic_config()
    sb3 = GustAlleviationSB3VecEnv(num_envs=3, config=cfg)
    sb3.seed(7)
    obs = sb3.reset()
    native = GustAlleviationVectorEnv(3, config=cfg)
    obs_n, _ = native.reset(seed=7)
    np.testing.assert_array_equal(obs, obs_n)
    actions = np.full((3, 1), 0.3)
    for _ in range(5):
        obs, reward, _, infos = sb3.step(actions)
        obs_n, reward_n, _, _, info_n = native.step(actions)
    np.testing.assert_array_equal(obs, obs_n)
    np.testing.assert_allclose(reward, reward_n, rtol=1e-6)  # SB3 rewards are float32
    for i in range(3):
        assert infos[i]["bending_coefficient"] == info_n["bending_coefficient"][i]
        assert infos[i]["plunge"] == info_n["plunge"][i]


def test_structure_scalars_are_the_batched_quantities_bit_for_bit():
    # the single envs' python-float view of one section against StructureView's arrays
    from gustenv.envs.structure import StructureView

    view = StructureView(aeroelastic_config(max_plunge=0.01, max_pitch_deg=0.5))
    rng = np.random.default_rng(5)
    for scale in (1e-6, 1e-3, 1.0):
        state, acc = rng.standard_normal(4) * scale, rng.standard_normal(2) * scale
        batched = view.quantities(state[None, :], acc[None, :])
        scalars = view.scalars(state.tolist(), acc.tolist())
        assert list(scalars) == list(batched)
        for key, value in batched.items():
            np.testing.assert_array_equal(np.asarray(scalars[key]), value[0])
        np.testing.assert_array_equal(
            view.observation_scalars(scalars), view.observation(batched)[0]
        )
        assert view.exceeded_scalars(scalars) == bool(view.exceeded(batched)[0])
