"""Training throughput of the reference agents: env steps per second during SB3 training.

``python benchmarks/train_throughput.py [--ppo-steps N] [--sac-steps N]`` trains PPO and SAC
with the shipped configs (``configs/{ppo,sac}.yaml``, ``configs/env/cs25.yaml``) one after the
other in this process, without evaluation or periodic checkpoints, and prints the env steps per
second of each (the steps summed over the sub-environments, divided by the wall time of
``learn``), and their ratio measured side by side. SAC's learning starts are reduced so that
the measurement covers gradient updates.
"""

from __future__ import annotations

import argparse
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "agents"))

import train  # noqa: E402  (agents/train.py)


def measure(algo: str, steps: int, out: Path, extra: dict | None = None) -> float:
    """Env steps per second of ``agents/train.py`` for ``algo`` over ``steps`` env steps."""
    import yaml

    data = yaml.safe_load((ROOT / "configs" / f"{algo}.yaml").read_text())
    data[train.ENV_ID].update(extra or {})
    config = out / f"{algo}.yaml"
    config.write_text(yaml.safe_dump(data))
    argv = [
        "--algo", algo, "--config", str(config),
        "--env-config", str(ROOT / "configs" / "env" / "cs25.yaml"),
        "--timesteps", str(steps), "--seed", "0", "--out", str(out / algo),
        "--eval-freq", "0", "--checkpoint-freq", "0", "--no-progress",
    ]  # fmt: skip
    start = time.perf_counter()
    if train.main(argv) != 0:
        raise RuntimeError(f"training {algo} failed")
    return steps / (time.perf_counter() - start)


def main(argv: list[str] | None = None) -> int:
    """Command-line entry point."""
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--ppo-steps", type=int, default=131072, help="PPO env steps")
    p.add_argument("--sac-steps", type=int, default=8000, help="SAC env steps")
    args = p.parse_args(argv)
    with tempfile.TemporaryDirectory() as tmp:
        out = Path(tmp)
        ppo = measure("ppo", args.ppo_steps, out)
        sac = measure("sac", args.sac_steps, out, {"learning_starts": 1000})
    print(f"ppo_env_steps_per_s {ppo:.0f}")
    print(f"sac_env_steps_per_s {sac:.0f}")
    print(f"ratio ppo/sac {ppo / sac:.1f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
