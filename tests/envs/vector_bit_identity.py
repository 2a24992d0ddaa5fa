"""Digests of native vector-env trajectories, the reference of ``test_vector_bit_identity.py``.

Each case (rigid airfoil with each actuator, the elastic section with each of its actuators;
``N`` = 1, 7 and 64 sub-environments) resets with a seed, steps through a fixed sequence of
random commands across several episode ends (next-step autoreset, terminations by a low
``cl_limit``), resets some sub-environments by ``reset_mask`` twice along the way, and hashes
every array returned (observations, rewards, flags and every ``info`` entry, the masks and the
reward terms included) in order. The SHA-256 digest of the raw bytes changes if any number
changes in its last bit.

Run ``python tests/envs/vector_bit_identity.py`` to (re)write
``tests/envs/data/vector_bit_identity.json``; only do so for an intended change of the
trajectories (and say why in the commit).
"""

from __future__ import annotations

import hashlib
import json
import sys
from pathlib import Path

import numpy as np

FIXTURE = Path(__file__).resolve().parent / "data" / "vector_bit_identity.json"
SIZES = (1, 7, 64)
#: (name, preset, config overrides)
CASES = (
    ("rigid-flap", "rigid", {"actuator": "flap"}),
    ("rigid-camber", "rigid", {"actuator": "camber", "observation_noise": 0.02}),
    ("rigid-pitch", "rigid", {"actuator": "pitch", "n_panels": 20, "n_taps": 3}),
    ("rigid-flap+pitch", "rigid", {"actuator": "flap+pitch", "scenario_set": "validation"}),
    # the unreduced coupled ROM of the recording (reduction_tolerance: tests/envs/test_reduced_rom.py)
    ("elastic-flap", "elastic", {"actuator": "flap", "observation_noise": 0.02,
                                 "reduction_tolerance": None}),
    ("elastic-camber", "elastic", {"actuator": "camber", "reduction_tolerance": None}),
)
EPISODE_STEPS = 9
N_STEPS = 40
#: steps after which the masked reset happens (mask: every third sub-env, then the others' half)
MASKED_RESETS = (13, 27)


def make_env(preset: str, num_envs: int, overrides: dict):
    """The native vector env of a case."""
    from gustenv.envs.presets import make_aeroelastic_vector_env
    from gustenv.envs.vector import GustAlleviationVectorEnv

    kwargs = {"episode_steps": EPISODE_STEPS, "cl_limit": 0.03, **overrides}
    if preset == "rigid":
        return GustAlleviationVectorEnv(num_envs, **kwargs)
    return make_aeroelastic_vector_env(num_envs, **kwargs)


def _feed(h, value) -> None:
    """Hash ``value`` (arrays, dicts of them, scalars) with its keys, dtypes and shapes."""
    if isinstance(value, dict):
        for key in sorted(value):
            h.update(f"<{key}>".encode())
            _feed(h, value[key])
        return
    if isinstance(value, (tuple, list)):
        h.update(f"[{len(value)}]".encode())
        for item in value:
            _feed(h, item)
        return
    arr = np.asarray(value)
    h.update(f"{arr.dtype.str}{arr.shape}".encode())
    if arr.dtype == object:
        h.update("\x1f".join(map(str, arr.ravel())).encode())
    else:
        h.update(np.ascontiguousarray(arr).tobytes())


def trajectory_digest(preset: str, num_envs: int, overrides: dict, seed: int = 3) -> str:
    """SHA-256 of one case's trajectory (see the module docstring)."""
    env = make_env(preset, num_envs, overrides)
    rng = np.random.default_rng(seed)
    n_act = env.single_action_space.shape[0]
    # slightly beyond [-1, 1]: the clipping counters are exercised too
    actions = rng.uniform(-1.1, 1.1, (N_STEPS, num_envs, n_act)).astype(np.float32)
    h = hashlib.sha256()
    _feed(h, {"reset": env.reset(seed=seed)})
    rows = np.arange(num_envs)
    for k, a in enumerate(actions):
        obs, reward, terminated, truncated, info = env.step(a)
        _feed(h, {"obs": obs, "reward": reward, "term": terminated, "trunc": truncated})
        _feed(h, info)
        if k in MASKED_RESETS:
            mask = rows % 3 == 0 if k == MASKED_RESETS[0] else rows % 2 == 1
            _feed(h, {"masked": env.reset(options={"reset_mask": mask})})
    env.close()
    return h.hexdigest()


def all_digests() -> dict[str, str]:
    """Every case's digest, keyed ``"<case> N=<n>"``."""
    return {
        f"{name} N={n}": trajectory_digest(preset, n, overrides)
        for name, preset, overrides in CASES
        for n in SIZES
    }


def main() -> int:
    digests = all_digests()
    FIXTURE.parent.mkdir(parents=True, exist_ok=True)
    payload = {
        "about": "SHA-256 of native vector-env trajectories; written by "
        "tests/envs/vector_bit_identity.py (see its docstring)",
        "numpy": np.__version__,
        "digests": digests,
    }
    FIXTURE.write_text(json.dumps(payload, indent=1) + "\n")
    print(f"wrote {len(digests)} digests to {FIXTURE}", file=sys.stderr)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
