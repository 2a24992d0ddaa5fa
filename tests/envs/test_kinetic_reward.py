"""The reward's kinetic-energy term of the elastic section (``reward_kinetic``; issue 11: the
flutter-suppression reward prices the structural energy).

The references are written out here from the section's parameters (mass ratio, frequencies,
radius of gyration) and the ISA atmosphere, not taken from :class:`StructureView`.
"""

import math
from dataclasses import replace

import gymnasium as gym
import numpy as np
import pytest

import gustenv  # noqa: F401  (registers the ids)
from gustenv.atmosphere import density
from gustenv.benchmark.metrics import quadratic_cost
from gustenv.benchmark.runner import run_episode
from gustenv.benchmark.suites import make_suite
from gustenv.control import make_controller
from gustenv.control.oracle import EpisodeQP, actuator_boundaries
from gustenv.control.plant import Plant
from gustenv.envs import GustAlleviationEnv, GustEnvConfig
from gustenv.envs.presets import aeroelastic_config, flutter_suppression_config
from gustenv.envs.structure import StructureView

FLUTTER_ID = "gustenv/FlutterSuppression-v0"


def _by_hand(cfg):
    """Mass, inertia, stiffnesses and frequencies of the section, and q c, from its parameters."""
    sec = cfg.section
    b = sec.semichord
    rho = float(density(cfg.altitude))
    mass = sec.mass_ratio * math.pi * rho * b * b  # m = mu pi rho b^2 [kg/m]
    inertia = mass * (sec.radius_of_gyration * b) ** 2  # I_alpha = m (r_alpha b)^2 [kg m]
    omega_a = 2.0 * math.pi * sec.pitch_frequency
    omega_h = sec.frequency_ratio * omega_a
    airspeed = cfg.flight.airspeed
    q = 0.5 * rho * airspeed**2
    return {
        "b": b,
        "m": mass,
        "I": inertia,
        "wh": omega_h,
        "wa": omega_a,
        "Kh": mass * omega_h**2,
        "Ka": inertia * omega_a**2,
        "qc": q * cfg.chord,
        "qc2": q * cfg.chord**2,
        "U/c": airspeed / cfg.chord,
    }


def test_the_flutter_preset_prices_the_kinetic_energy_and_the_clamped_env_refuses_it():
    assert flutter_suppression_config().reward_kinetic == 1.0
    assert aeroelastic_config().reward_kinetic == 0.0  # the GLA env prices loads only
    with pytest.raises(ValueError, match="reward_kinetic"):
        GustEnvConfig(reward_kinetic=1.0)  # no structure
    with pytest.raises(ValueError, match="reward_kinetic"):
        flutter_suppression_config(reward_kinetic=-0.1)


def test_spring_and_kinetic_loads_price_the_energy_of_each_degree_of_freedom():
    cfg = flutter_suppression_config()
    view = StructureView(cfg)
    p = _by_hand(cfg)
    rng = np.random.default_rng(5)
    h, h_dot = rng.normal(0.0, 0.05, 50), rng.normal(0.0, 0.5, 50)  # [m], [m/s]
    a, a_dot = rng.normal(0.0, 0.02, 50), rng.normal(0.0, 0.3, 50)  # [rad], [rad/s]
    # the solver's units: xi = h / b, primes per chord travelled (d/ds = (c / U) d/dt)
    state = np.stack([h / p["b"], a, h_dot / p["b"] / p["U/c"], a_dot / p["U/c"]], axis=1)
    quantities = view.quantities(state, np.zeros((50, 2)))
    plunge, pitch = view.kinetic_loads(quantities)
    np.testing.assert_allclose(plunge, p["m"] * p["wh"] * h_dot / p["qc"], rtol=1e-12)
    np.testing.assert_allclose(pitch, p["I"] * p["wa"] * a_dot / p["qc2"], rtol=1e-12)
    # squared spring load + squared kinetic load = 2 m omega^2 E / (q c)^2 for each DOF
    e_h = 0.5 * p["Kh"] * h**2 + 0.5 * p["m"] * h_dot**2
    e_a = 0.5 * p["Ka"] * a**2 + 0.5 * p["I"] * a_dot**2
    bending, torsion = quantities["bending_coefficient"], quantities["torsion_coefficient"]
    np.testing.assert_allclose(
        bending**2 + plunge**2, 2 * p["m"] * p["wh"] ** 2 * e_h / p["qc"] ** 2, rtol=1e-12
    )
    np.testing.assert_allclose(
        torsion**2 + pitch**2, 2 * p["I"] * p["wa"] ** 2 * e_a / p["qc2"] ** 2, rtol=1e-12
    )


def _expected_kinetic(cfg, info):
    p = _by_hand(cfg)
    plunge = p["m"] * p["wh"] * np.asarray(info["plunge_rate"]) / p["qc"] / 1.0  # CL_SCALE
    pitch = p["I"] * p["wa"] * np.asarray(info["pitch_rate"]) / p["qc2"] / 0.25  # CM_SCALE
    return -cfg.reward_kinetic * (plunge**2 + pitch**2)


@pytest.mark.parametrize("fidelity", ["rom", "full"])
def test_the_kinetic_term_is_in_the_reward_of_both_fidelities(fidelity):
    env = gym.make(
        FLUTTER_ID, fidelity=fidelity, episode_duration=None, episode_steps=40, reward_kinetic=2.0
    )
    cfg = env.unwrapped.config
    _, info = env.reset(seed=3)
    keys = list(info["reward_terms"])  # the reset's terms: the same keys as every step's
    assert "kinetic" in keys
    rng = np.random.default_rng(1)
    seen = 0.0
    for _ in range(40):
        _, reward, terminated, truncated, info = env.step(rng.uniform(-1, 1, 1).astype(np.float32))
        terms = info["reward_terms"]
        assert list(terms) == keys
        assert terms["kinetic"] == pytest.approx(_expected_kinetic(cfg, info), rel=1e-12, abs=0)
        assert reward == pytest.approx(sum(terms.values()), rel=1e-12, abs=1e-15)
        seen = min(seen, terms["kinetic"])
        if terminated or truncated:
            break
    env.close()
    assert seen < 0.0  # the section moved: the term priced it
    # without the weight there is no such term
    env = gym.make(
        FLUTTER_ID, fidelity=fidelity, episode_duration=None, episode_steps=5, reward_kinetic=0.0
    )
    env.reset(seed=3)
    assert "kinetic" not in env.step(np.zeros(1, np.float32))[4]["reward_terms"]
    env.close()


def test_the_vector_env_of_one_is_the_single_env_with_the_kinetic_term():
    short = {"episode_duration": None, "episode_steps": 150}
    cfg = flutter_suppression_config(**short)
    single = GustAlleviationEnv(cfg)
    vector = gym.make_vec(FLUTTER_ID, num_envs=1, vectorization_mode="vector_entry_point", **short)
    _, i1 = single.reset(seed=9)
    _, i2 = vector.reset(seed=9)
    assert "kinetic" in i1["reward_terms"] and "kinetic" in i2["reward_terms"]
    rng = np.random.default_rng(0)
    for _ in range(100):
        a = rng.uniform(-1, 1, size=1).astype(np.float32)
        _, r1, t1, u1, i1 = single.step(a)
        _, r2, t2, u2, i2 = vector.step(a[None, :])
        assert r1 == r2[0]
        assert i1["reward_terms"]["kinetic"] == i2["reward_terms"]["kinetic"][0]
        assert i1["reward_terms"]["kinetic"] == pytest.approx(_expected_kinetic(cfg, i1), rel=1e-12)
        if t1 or u1:
            break
    vector.close()


def test_the_plants_kinetic_rows_are_the_envs_kinetic_loads():
    # the design model's kinetic rows (MPC cost) against StructureView on the model's outputs
    cfg = flutter_suppression_config()
    plant = Plant(cfg)
    view = StructureView(cfg)
    a, b, c, d = plant.model.matrices
    outputs = tuple(plant.model.outputs)
    state_rows = [outputs.index(n) for n in ("xi", "alpha", "xi_rate", "alpha_rate")]
    acc_rows = [outputs.index("xi_acc"), outputs.index("alpha_acc")]
    x = np.random.default_rng(2).standard_normal((5, plant.nx))
    y = x @ c.T
    loads = np.stack(view.kinetic_loads(view.quantities(y[:, state_rows], y[:, acc_rows])), 1)
    np.testing.assert_allclose(x @ plant.C_kinetic.T, loads, rtol=1e-10, atol=1e-14)
    aero = Plant(aeroelastic_config())
    assert aero.C_kinetic.shape == (2, aero.nx)
    assert Plant(GustEnvConfig()).C_kinetic.shape[0] == 0  # clamped: no rows


def test_the_mpc_and_the_oracle_use_the_kinetic_term():
    # the oracle's QP with the kinetic rows is the env's J at flown trajectories (and bounds
    # them); the MPC is designed on J's weights, the kinetic term included
    case = make_suite("aeroelastic-cs25")[12]  # M = 0.5, H = 9 m
    cfg = replace(case.config, episode_steps=60, episode_duration=None, reward_kinetic=1.0)
    case = replace(case, config=cfg)
    qp = EpisodeQP(cfg, case.gust)
    assert qp.cost_names == ("bending", "torsion", "kinetic_plunge", "kinetic_pitch")
    result = qp.solve()
    mpc = make_controller("mpc", cfg)
    assert mpc.design["weights"]["kinetic_plunge"] == 1.0
    assert mpc.design["weights"]["kinetic_pitch"] == pytest.approx(1.0 / 0.25**2)
    env = gym.make(gustenv.ENV_ID, config=cfg, disable_env_checker=True)
    try:
        history, error = run_episode(env, mpc, case)
    finally:
        env.close()
    assert error is None
    j_env = quadratic_cost(history.reward_terms)
    assert "kinetic" in history.reward_terms
    boundaries = actuator_boundaries(cfg, history.actions.T)
    assert qp.cost_of(boundaries) == pytest.approx(j_env, rel=1e-10)
    assert j_env >= result.cost - result.tolerance
