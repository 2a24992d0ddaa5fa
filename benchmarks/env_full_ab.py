"""The full-fidelity env's step cost of two source trees side by side (before/after a change).

Run ``python benchmarks/env_full_ab.py BEFORE_TREE [AFTER_TREE] [--elastic] [--gust 1cos]
[--steps N] [--rounds R]``, with a tree a checkout of gustenv (for instance a ``git worktree``
of the commit before the change; the after tree defaults to this script's own). One worker
process per tree imports gustenv from it (``PYTHONPATH``); the workers then fly, in alternation,
``R`` episodes each of ``N`` random-action control steps from a fresh env (the env of
``benchmarks/env_full.py``: the default lattice, ``control_period`` solver steps per action, the
reference elastic section with ``--elastic``), timed by the worker's CPU time
(``time.thread_time``: the env's own cost on a busy machine). Each tree's best episode gives
its control steps per second; printed are both and their ratio, ``speedup X`` (after over
before), and the largest relative difference of the two trees' rewards, observations and
``info`` numbers over the last episode (0 when the trajectories are bit for bit the same).
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
from pathlib import Path

_WORKER = r"""
import json, sys, time
import numpy as np
import gustenv
from gustenv.envs import GustAlleviationEnv, GustDistribution, GustEnvConfig
from gustenv.envs.presets import aeroelastic_config

def episode(actuator, steps, gust, elastic, seed=0):
    kw = {"actuator": actuator, "fidelity": "full", "episode_steps": steps}
    if gust is not None:
        kw["gusts"] = GustDistribution(families=(gust,))
    env = GustAlleviationEnv(aeroelastic_config(**kw) if elastic else GustEnvConfig(**kw))
    env.reset(seed=seed)
    env.action_space.seed(seed)
    actions = [env.action_space.sample() for _ in range(steps)]
    record = []
    cpu = time.thread_time()
    for action in actions:
        obs, reward, _, _, info = env.step(action)
        record.append((obs, reward, info))
    cpu = time.thread_time() - cpu
    numbers = []
    for obs, reward, info in record:
        numbers += np.asarray(obs, dtype=np.float64).tolist() + [reward]
        for key in sorted(info):
            value = info[key]
            if isinstance(value, dict):
                numbers += [float(value[k]) for k in sorted(value)]
            elif isinstance(value, (float, int, np.ndarray)) and not isinstance(value, bool):
                numbers += np.asarray(value, dtype=np.float64).ravel().tolist()
    return cpu, numbers

for line in sys.stdin:
    args = json.loads(line)
    cpu, numbers = episode(**args)
    answer = {"cpu": cpu, "numbers": numbers, "package": gustenv.__file__}
    sys.stdout.write(json.dumps(answer) + "\n")
    sys.stdout.flush()
"""


def _start(tree: Path) -> subprocess.Popen:
    env = dict(os.environ, PYTHONPATH=str(tree))
    return subprocess.Popen(
        [sys.executable, "-c", _WORKER],
        stdin=subprocess.PIPE,
        stdout=subprocess.PIPE,
        text=True,
        env=env,
        cwd=str(tree),
    )


def _ask(worker: subprocess.Popen, request: dict) -> dict:
    worker.stdin.write(json.dumps(request) + "\n")
    worker.stdin.flush()
    line = worker.stdout.readline()
    if not line:
        raise RuntimeError("a worker ended without an answer (see its error above)")
    return json.loads(line)


def max_relative_difference(a: list[float], b: list[float]) -> float:
    """Largest ``|a - b| / max(|a|, |b|)`` over the entries (0 where both are 0) [-]."""
    if len(a) != len(b):
        return float("inf")
    worst = 0.0
    for x, y in zip(a, b, strict=True):
        if x != y:
            scale = max(abs(x), abs(y))
            worst = max(worst, abs(x - y) / scale if scale > 0.0 else 0.0)
    return worst


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("before", type=Path, help="the source tree before the change")
    parser.add_argument(
        "after", type=Path, nargs="?", default=Path(__file__).resolve().parents[1],
        help="the source tree after the change (default: this script's)",
    )  # fmt: skip
    parser.add_argument("--steps", type=int, default=1000, help="control steps per episode")
    parser.add_argument("--rounds", type=int, default=5, help="episodes per tree")
    parser.add_argument("--actuator", default="flap")
    parser.add_argument("--gust", default="1cos", help="gust family (default 1cos)")
    parser.add_argument("--elastic", action="store_true", help="the elastic section")
    args = parser.parse_args(argv)
    if args.steps < 1 or args.rounds < 1:
        parser.error("--steps and --rounds must be >= 1")
    request = {
        "actuator": args.actuator,
        "steps": args.steps,
        "gust": args.gust,
        "elastic": args.elastic,
    }
    workers = {"before": _start(args.before), "after": _start(args.after)}
    best = {"before": float("inf"), "after": float("inf")}
    last, package = {}, {}
    try:
        for _ in range(args.rounds):
            for name, worker in workers.items():
                answer = _ask(worker, request)
                best[name] = min(best[name], answer["cpu"])
                last[name] = answer["numbers"]
                package[name] = Path(answer["package"]).parent
    finally:
        for worker in workers.values():
            worker.stdin.close()
            worker.wait()
    label = f"{args.actuator}, {args.gust}{', elastic section' if args.elastic else ''}"
    print(f"{label}: {args.steps} control steps per episode, best of {args.rounds} episodes")
    for name in ("before", "after"):
        rate = args.steps / best[name]
        print(f"{name:>6s} (gustenv from {package[name]}): {rate:8.0f} control steps/s of CPU time")
    print(f"speedup {best['before'] / best['after']:.2f}")
    print(f"max_relative_difference {max_relative_difference(last['before'], last['after']):.3g}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
