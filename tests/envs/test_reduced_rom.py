"""The elastic section's coupled ROM, reduced by balanced truncation (``reduction_tolerance``,
issue 11: the elastic vector env keeps the rigid one's speed).

The reference is the unreduced coupled ROM (``reduction_tolerance=None``, the model that the
bit-identity fixtures recorded), flown through the same env on the same seeds and commands.
"""

import numpy as np
import pytest

from gustenv.envs import GustEnvConfig
from gustenv.envs.presets import (
    aeroelastic_config,
    flutter_suppression_config,
    make_aeroelastic_vector_env,
    make_flutter_vector_env,
)
from gustenv.envs.rom_core import plant_model

PRESETS = {"aeroelastic": (aeroelastic_config, make_aeroelastic_vector_env),
           "flutter": (flutter_suppression_config, make_flutter_vector_env)}  # fmt: skip


@pytest.mark.parametrize("preset", sorted(PRESETS))
def test_the_reduced_model_has_fewer_states_and_the_same_unstable_eigenvalues(preset):
    config = PRESETS[preset][0]()
    full = plant_model(GustEnvConfig.resolve(config, {"reduction_tolerance": None}))
    reduced = plant_model(config)
    assert full.reduction is None and reduced.reduction is not None
    n_full, n_red = full.system.A.shape[0], reduced.system.A.shape[0]
    assert n_red == reduced.reduction.reduced_order <= 0.7 * n_full
    assert reduced.reduction.error_bound <= config.reduction_tolerance
    np.testing.assert_array_equal(reduced.system.D, full.system.D)
    lam_f, lam_r = np.linalg.eigvals(full.system.A), np.linalg.eigvals(reduced.system.A)
    out_f = np.sort_complex(lam_f[np.abs(lam_f) > 1.0])
    out_r = np.sort_complex(lam_r[np.abs(lam_r) > 1.0])
    assert out_f.size == (2 if preset == "flutter" else 0)
    np.testing.assert_allclose(out_r, out_f, rtol=1e-9)


def _trajectory(maker, tolerance, steps=600, n=6):
    env = maker(n, reduction_tolerance=tolerance)
    env.reset(seed=11)
    rng = np.random.default_rng(2)
    rows = []
    for _ in range(steps):
        obs, reward, terminated, truncated, info = env.step(
            rng.uniform(-0.4, 0.4, (n, 1)).astype(np.float32)
        )
        rows.append(
            {
                "obs": obs.astype(np.float64),
                "reward": reward,
                "ended": terminated | truncated,
                **{k: np.asarray(info[k], float) for k in
                   ("cl", "cm", "plunge", "pitch", "plunge_rate", "pitch_rate",
                    "bending_coefficient", "torsion_coefficient", "acceleration_up")},
            }
        )  # fmt: skip
    env.close()
    return rows


@pytest.mark.parametrize("preset", sorted(PRESETS))
def test_the_env_on_the_reduced_model_flies_the_unreduced_ones_trajectories(preset):
    maker = PRESETS[preset][1]
    full, reduced = _trajectory(maker, None), _trajectory(maker, 1e-4)
    for key in full[0]:
        ref = np.array([r[key] for r in full])
        got = np.array([r[key] for r in reduced])
        if key == "ended":
            np.testing.assert_array_equal(got, ref)
            continue
        scale = np.abs(ref).max()
        assert scale > 0.0, key
        # measured: 3.5e-6 of the peak at most (the bound is 1e-4 in H2 units per output)
        assert np.abs(got - ref).max() <= 1e-4 * scale, key


@pytest.mark.parametrize("value", [0.0, -1e-4, 0.02, float("nan"), "1e-4"])
def test_a_bad_reduction_tolerance_is_refused(value):
    with pytest.raises(ValueError, match="reduction_tolerance"):
        aeroelastic_config(reduction_tolerance=value)


def test_the_classical_designs_use_the_unreduced_model_and_the_oracle_the_envs():
    # the designs regularise in the model's coordinates: they are made on the unreduced model
    # (the same designs as before the reduction); the oracle's QP is posed on the env's model
    from gustenv.control.oracle import EpisodeQP
    from gustenv.control.plant import Plant
    from gustenv.gusts import OneMinusCosineGust

    config = aeroelastic_config(episode_steps=20)
    full = plant_model(GustEnvConfig.resolve(config, {"reduction_tolerance": None}))
    plant = Plant(config)
    assert plant.model.reduction is None and plant.nx == full.system.A.shape[0]
    gust = OneMinusCosineGust(gradient=20.0, amplitude=5.0, onset=10.0)
    qp = EpisodeQP(config, gust)
    assert qp.A.shape[0] == plant_model(config).reduction.reduced_order < plant.nx
