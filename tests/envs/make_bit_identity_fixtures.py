"""Record the single env's trajectories as compact digests (the bit-identity fixture).

Run ``python tests/envs/make_bit_identity_fixtures.py`` to (re)write
``tests/envs/data/bit_identity.json``. The file was generated once, with the code *before* the
single env's step was optimised; ``tests/envs/test_bit_identity.py`` replays every case and
compares. Regenerate it only for a deliberate change of the env's numbers, and say so in the
commit message.

Each case makes an env with ``gymnasium.make`` (the registered ids, so the wrappers a user gets
are included), runs a few episodes (resets with and without seeds, reset options) with a fixed
action sequence (uniform, saturating beyond [-1, 1], exactly at the limits, bang-bang, python
lists) and records, per step, the observation (float32), the reward, the two flags and every
info entry (``reward_terms`` per term). Per recorded quantity ("piece") the fixture keeps the
SHA-256 digest of its values' bytes in step order (float64 for floats, int64 for integers,
UTF-8 for strings), plus a few raw values (the sum of the rewards, the last observation) that
make a failure readable.
"""

from __future__ import annotations

import argparse
import base64
import hashlib
import json
import sys
from pathlib import Path
from typing import Any

import numpy as np

FIXTURE = Path(__file__).resolve().parent / "data" / "bit_identity.json"

#: the coarse lattice of the full-fidelity cases (cheap; accuracy is not the point here)
FULL_SMALL = {"n_panels": 16, "dt": 0.0625, "control_period": 2}

ENV_ID = "gustenv/GustAlleviation-v0"
ELASTIC_ID = "gustenv/AeroelasticGustAlleviation-v0"
FLUTTER_ID = "gustenv/FlutterSuppression-v0"


def _fam(*families: str) -> dict[str, Any]:
    from gustenv.envs import GustDistribution

    return {"gusts": GustDistribution(families=families)}


def cases() -> list[dict[str, Any]]:
    """The recorded cases: env id, config overrides, episodes ``(reset kwargs, actions, steps)``.

    ``actions`` names a sequence of :func:`actions`; the steps of an episode stop early when it
    ends (terminated or truncated).
    """
    out: list[dict[str, Any]] = []
    families = ("sharp", "1cos", "sine", "vonkarman", "dryden", "vortex", "calm")
    actuators = ("flap", "camber", "pitch", "flap+pitch")
    kinds = ("uniform", "saturating", "bang", "limits", "list")
    # ROM fidelity (the default): every actuator with every gust family, noise on and off
    for i, actuator in enumerate(actuators):
        for j, family in enumerate(families):
            noise = 0.05 if (i + j) % 2 else 0.0
            out.append(
                {
                    "name": f"rom-{actuator}-{family}-noise{noise:g}",
                    "id": ENV_ID,
                    "kwargs": {
                        "actuator": actuator,
                        "episode_steps": 60,
                        "observation_noise": noise,
                        **_fam(family),
                    },
                    "episodes": [
                        ({"seed": 10 * i + j}, kinds[(i + j) % len(kinds)], 60),
                        ({}, kinds[(i + j + 1) % len(kinds)], 25),
                        ({"seed": 100 + j}, kinds[(i + j + 2) % len(kinds)], 25),
                    ],
                }
            )
    # the default config (all families, default episode) over a whole episode and into the next
    out.append(
        {
            "name": "rom-default",
            "id": ENV_ID,
            "kwargs": {},
            "episodes": [({"seed": 7}, "uniform", 10**6), ({}, "saturating", 40)],
        }
    )
    # taps, the uncontrolled twin, a lift limit that terminates, fixed scenarios, custom gust
    out.append(
        {
            "name": "rom-taps-uncontrolled-cllimit",
            "id": ENV_ID,
            "kwargs": {
                "actuator": "flap+pitch",
                "n_taps": 5,
                "report_uncontrolled": True,
                "cl_limit": 0.3,
                "observation_noise": 0.1,
                "episode_steps": 120,
                **_fam("sharp", "1cos"),
            },
            "episodes": [
                ({"seed": 3}, "bang", 120),
                ({"seed": 4}, "uniform", 120),
                ({}, "saturating", 120),
            ],
        }
    )
    out.append(
        {
            "name": "rom-validation-set",
            "id": ENV_ID,
            "kwargs": {"actuator": "camber", "scenario_set": "validation", "episode_steps": 40},
            "episodes": [
                ({"seed": 0}, "uniform", 40),
                ({}, "saturating", 40),
                ({"options": {"scenario_index": 3}}, "bang", 40),
            ],
        }
    )
    out.append(
        {
            "name": "rom-custom-gust",
            "id": ENV_ID,
            "kwargs": {"actuator": "pitch", "episode_steps": 50},
            "episodes": [({"seed": 5, "options": {"gust": "1cos"}}, "saturating", 50)],
        }
    )
    # the elastic section on the ROM (gust alleviation below flutter, flutter suppression)
    for actuator in ("flap", "camber"):
        for noise in (0.0, 0.05):
            out.append(
                {
                    "name": f"rom-elastic-{actuator}-noise{noise:g}",
                    # the camber section's ROM is identified for this test only (about 10 s)
                    "slow": actuator == "camber",
                    "id": ELASTIC_ID,
                    # the unreduced coupled ROM of the recording (reduction_tolerance, on by
                    # default since, is checked against it in tests/envs/test_reduced_rom.py)
                    "kwargs": {
                        "actuator": actuator,
                        "observation_noise": noise,
                        "episode_steps": 80,
                        "reduction_tolerance": None,
                    },
                    "episodes": [
                        ({"seed": 21}, "uniform", 80),
                        ({}, "saturating", 30),
                        ({"seed": 22}, "bang", 30),
                    ],
                }
            )
    out.append(
        {
            "name": "rom-flutter-limits",
            "id": FLUTTER_ID,
            # recorded before the preset priced the kinetic energy (reward_kinetic = 1 since)
            # and before the coupled ROM was reduced (reduction_tolerance): the stepping is
            # what this case checks, with the reward and the model of its recording
            "kwargs": {
                "max_plunge": 0.002,
                "max_pitch_deg": 0.2,
                "n_taps": 2,
                "reward_kinetic": 0.0,
                "reduction_tolerance": None,
            },
            "episodes": [({"seed": 1}, "limits", 2000), ({}, "bang", 300)],
        }
    )
    # full fidelity on a coarse lattice: every actuator, noise on and off, the elastic section
    for i, actuator in enumerate(actuators):
        noise = 0.05 if i % 2 else 0.0
        out.append(
            {
                "name": f"full-{actuator}-noise{noise:g}",
                "id": ENV_ID,
                "kwargs": {
                    "fidelity": "full",
                    "actuator": actuator,
                    "episode_steps": 40,
                    "observation_noise": noise,
                    "n_taps": 3 * (i % 2),
                    **FULL_SMALL,
                    **_fam(families[i], families[i + 3]),
                },
                "episodes": [
                    ({"seed": 30 + i}, kinds[i], 40),
                    ({}, kinds[i + 1], 15),
                ],
            }
        )
    out.append(
        {
            "name": "full-uncontrolled-cllimit",
            "id": ENV_ID,
            "kwargs": {
                "fidelity": "full",
                "actuator": "flap",
                "report_uncontrolled": True,
                "cl_limit": 0.25,
                "episode_steps": 60,
                **FULL_SMALL,
                **_fam("sharp"),
            },
            "episodes": [({"seed": 2}, "bang", 60), ({"seed": 9}, "uniform", 60)],
        }
    )
    out.append(
        {
            # no lift limit: only the last solver step's loads of a control step are read
            "name": "full-uncontrolled",
            "id": ENV_ID,
            "kwargs": {
                "fidelity": "full",
                "actuator": "flap+pitch",
                "report_uncontrolled": True,
                "episode_steps": 40,
                **FULL_SMALL,
                **_fam("vortex", "sine"),
            },
            "episodes": [({"seed": 12}, "saturating", 40), ({}, "uniform", 20)],
        }
    )
    out.append(
        {
            "name": "full-default-lattice",
            "id": ENV_ID,
            "kwargs": {"fidelity": "full", "actuator": "flap+pitch", "episode_steps": 12},
            "episodes": [({"seed": 8}, "saturating", 12)],
        }
    )
    for actuator in ("flap", "camber"):
        out.append(
            {
                "name": f"full-elastic-{actuator}",
                "id": ELASTIC_ID,
                "kwargs": {
                    "fidelity": "full",
                    "actuator": actuator,
                    "episode_steps": 30,
                    "observation_noise": 0.05 if actuator == "camber" else 0.0,
                    **_fam("1cos", "vonkarman"),
                },
                "episodes": [({"seed": 40}, "uniform", 30), ({}, "saturating", 10)],
            }
        )
    return out


def actions(kind: str, n_act: int, steps: int, seed: int) -> list[Any]:
    """A fixed action sequence of ``kind`` (``steps`` actions of ``n_act`` entries)."""
    rng = np.random.default_rng(seed)
    if kind == "uniform":  # what an agent's policy gives: float32 in the box
        return list(rng.uniform(-1.0, 1.0, (steps, n_act)).astype(np.float32))
    if kind == "saturating":  # well beyond the box (clipped), float64
        return list(rng.uniform(-3.0, 3.0, (steps, n_act)))
    if kind == "bang":  # bang-bang beyond the limits, switching every few steps
        sign = np.repeat(rng.choice([-1.0, 1.0], (steps // 3 + 1, n_act)), 3, axis=0)[:steps]
        return list(1.5 * sign)
    if kind == "limits":  # exactly at the limits, and 0, float32
        values = np.array([-1.0, 0.0, 1.0], dtype=np.float32)
        return list(values[rng.integers(0, 3, (steps, n_act))])
    if kind == "list":  # python lists of floats (and an int now and then)
        seq = rng.uniform(-1.2, 1.2, (steps, n_act)).tolist()
        for k in range(0, steps, 7):
            seq[k][0] = int(np.sign(seq[k][0]))
        return seq
    raise ValueError(kind)


class Recorder:
    """Per-piece SHA-256 digests of a trajectory, fed step by step."""

    def __init__(self) -> None:
        self._hash: dict[str, Any] = {}
        self.raw: dict[str, Any] = {}

    def _feed(self, piece: str, data: bytes) -> None:
        if piece not in self._hash:
            self._hash[piece] = hashlib.sha256()
        self._hash[piece].update(data)

    def value(self, piece: str, value: Any) -> None:
        """Feed one value (a float, int, bool, str, array or dict of those)."""
        if isinstance(value, dict):
            self._feed(piece + "/keys", ",".join(sorted(value)).encode())
            for key in sorted(value):
                self.value(f"{piece}/{key}", value[key])
        elif isinstance(value, str):
            self._feed(piece, value.encode() + b"\0")
        elif isinstance(value, (bool, np.bool_)):
            self._feed(piece, b"\1" if value else b"\0")
        elif isinstance(value, (int, np.integer)):
            self._feed(piece, np.int64(value).tobytes())
        elif isinstance(value, (float, np.floating)):
            self._feed(piece, np.float64(value).tobytes())
        elif isinstance(value, np.ndarray):
            if value.dtype == np.float32:  # the observation: its own bytes
                self._feed(piece, value.tobytes() + str(value.shape).encode())
            elif value.dtype.kind in "iub":
                self._feed(piece, value.astype(np.int64).tobytes() + str(value.shape).encode())
            else:
                self._feed(piece, value.astype(np.float64).tobytes() + str(value.shape).encode())
        else:
            raise TypeError(f"{piece}: cannot record {type(value).__name__}")

    def digests(self) -> dict[str, str]:
        # 64 bits of each digest: ample to detect a change, and a compact fixture
        return {piece: h.hexdigest()[:16] for piece, h in sorted(self._hash.items())}


def _reset_kwargs(spec: dict[str, Any], config) -> dict[str, Any]:
    kwargs = dict(spec)
    options = kwargs.get("options")
    if options and options.get("gust") == "1cos":
        from gustenv.gusts import OneMinusCosineGust

        kwargs["options"] = {
            "gust": OneMinusCosineGust(gradient=8.0, amplitude=6.0, onset=3.0 * config.chord)
        }
    return kwargs


def run_case(case: dict[str, Any]) -> dict[str, Any]:
    """Replay one case with today's code; its digests and raw values."""
    import gymnasium as gym

    import gustenv  # noqa: F401  (registers the ids)

    kwargs = dict(case["kwargs"])
    env = gym.make(case["id"], **kwargs)
    config = env.unwrapped.config
    n_act = env.action_space.shape[0]
    rec = Recorder()
    rewards: list[float] = []
    last_obs = None
    steps_done = []
    for e, (reset_kwargs, kind, steps) in enumerate(case["episodes"]):
        obs, info = env.reset(**_reset_kwargs(reset_kwargs, config))
        rec.value("reset/obs", obs)
        rec.value("reset/info", info)
        seq = actions(kind, n_act, min(steps, config.max_episode_steps), seed=1000 + e)
        k = 0
        for k, a in enumerate(seq, start=1):
            obs, reward, terminated, truncated, info = env.step(a)
            rec.value("obs", obs)
            rec.value("reward", reward)
            rec.value("terminated", terminated)
            rec.value("truncated", truncated)
            rec.value("info", info)
            rewards.append(reward)
            last_obs = obs
            if terminated or truncated:
                rec.value("end", f"{e}:{k}:{'terminated' if terminated else 'truncated'}")
                break
        steps_done.append(k)
    env.close()
    return {
        "digests": rec.digests(),
        "model": model_digest(config),
        "raw": {
            "steps": steps_done,
            # float64 bytes, base64: the round-off comparison where digests do not apply
            "rewards": base64.b64encode(np.asarray(rewards, np.float64).tobytes()).decode(),
            "last_obs": [float(v) for v in last_obs],
        },
    }


def model_digest(config) -> str | None:
    """SHA-256 of the state-space matrices that the ROM fidelity steps (None for "full").

    A ROM identified on another CPU or BLAS may differ from the cached one in its last bits,
    and then so does every trajectory: the test compares digests only where this matches.
    """
    if config.fidelity != "rom":
        return None
    from gustenv.envs.rom_core import plant_model

    h = hashlib.sha256()
    for m in plant_model(config).matrices:
        h.update(np.ascontiguousarray(m, dtype=np.float64).tobytes())
    return h.hexdigest()


def platform_fingerprint() -> str:
    """numpy's version, its BLAS and the CPU: where float digests are comparable."""
    import platform

    blas = ""
    try:
        info = np.show_config(mode="dicts")["Build Dependencies"]["blas"]
        blas = f"{info.get('name')} {info.get('version')}"
    except Exception:  # older numpy: no dict mode
        pass
    cpu = platform.processor() or platform.machine()
    try:
        with open("/proc/cpuinfo") as f:
            cpu = next(line.split(":", 1)[1].strip() for line in f if line.startswith("model name"))
    except (OSError, StopIteration):
        pass
    return f"numpy {np.__version__} | {blas} | {cpu}"


def decode_rewards(text: str) -> np.ndarray:
    """The rewards of a fixture's ``raw["rewards"]``, float64."""
    return np.frombuffer(base64.b64decode(text), dtype=np.float64)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--output", type=Path, default=FIXTURE, help="fixture file to write")
    parser.add_argument("--force", action="store_true", help="overwrite an existing fixture")
    parser.add_argument("--only", nargs="*", default=None, help="case names (default: all)")
    args = parser.parse_args(argv)
    if args.output.exists() and not args.force:
        print(f"{args.output} exists; pass --force to overwrite it", file=sys.stderr)
        return 2
    records = {"platform": platform_fingerprint(), "cases": {}}
    for case in cases():
        if args.only and case["name"] not in args.only:
            continue
        records["cases"][case["name"]] = result = run_case(case)
        print(case["name"], result["raw"]["steps"], flush=True)
    args.output.parent.mkdir(parents=True, exist_ok=True)
    args.output.write_text(json.dumps(records, indent=0, sort_keys=True) + "\n")
    return 0


if __name__ == "__main__":
    # run as a script from the repository root: import this checkout's gustenv
    sys.path.insert(0, str(Path(__file__).resolve().parents[2]))
    raise SystemExit(main())
