"""Steps per second of GustAlleviationEnv with fidelity="full" (the compressible UVLM).

Run ``python benchmarks/env_full.py [--steps N] [--actuator flap]``. Prints, per actuator layout,
control steps per second of a random-action episode (and the solver steps per second, which are
``control_period`` times more), with the default configuration (40 panels, dt = 0.025 chords,
4 solver steps per action).
"""

from __future__ import annotations

import argparse
import time

from gustenv.envs import ACTUATORS, GustAlleviationEnv, GustEnvConfig


def measure(actuator: str, steps: int, seed: int = 0) -> tuple[float, float]:
    """Control steps per second [1/s] and the wall time [s] of ``steps`` random-action steps."""
    env = GustAlleviationEnv(GustEnvConfig(actuator=actuator, fidelity="full", episode_steps=steps))
    env.reset(seed=seed)
    env.action_space.seed(seed)
    actions = [env.action_space.sample() for _ in range(steps)]
    start = time.perf_counter()
    for action in actions:
        env.step(action)
    wall = time.perf_counter() - start
    env.close()
    return steps / wall, wall


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--steps", type=int, default=2000, help="control steps per run")
    parser.add_argument("--actuator", choices=list(ACTUATORS), nargs="+", default=list(ACTUATORS))
    args = parser.parse_args(argv)
    period = GustEnvConfig().control_period
    print(
        f"fidelity=full, n_panels=40, dt=0.025 chords, control_period={period}, "
        f"{args.steps} control steps"
    )
    for actuator in args.actuator:
        rate, wall = measure(actuator, args.steps)
        print(
            f"{actuator:>11s}: {rate:8.0f} control steps/s ({rate * period:8.0f} solver steps/s, "
            f"{wall:.2f} s)"
        )
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
