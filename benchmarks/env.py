"""Env throughput (Pendulum-v1, single, Sync/AsyncVectorEnv, native vector env) and ROM accuracy.

Usage: ``python benchmarks/env.py [--steps K] [--quick] [--part all|throughput|accuracy]``.

Part 1 times random-action env steps per second, side by side in one process:
``Pendulum-v1`` (the reference of a cheap Gymnasium env), the ``gymnasium.make`` single env
(``fidelity="rom"``), gymnasium's ``SyncVectorEnv`` and ``AsyncVectorEnv`` of 16 single envs,
the native :class:`~gustenv.envs.vector.GustAlleviationVectorEnv` with 64, 1024 and 4096
sub-environments, and the single env with ``fidelity="full"`` (rigid and elastic) for
reference. The single env is timed for every actuator and for the elastic section. Every
env is warmed up (one reset and a few steps) before ``K`` timed control steps (each step
of a vector env advances all of its sub-environments; no episode ends inside the timed
window). The reset of all sub-environments is timed separately (the
gust of every episode is built and tabulated there) and folded into an "incl. resets"
rate, amortised over one default episode.

For the native vector envs (and the elastic one, ``AeroelasticGustAlleviation-v0`` at 4096)
it also times the bare state-space update of the same ROM on arrays of the same shapes (the
two batched matrix products of a step, on preallocated arrays) and prints ``overhead_vs_gemm``:
the env step time over that floor, and ``gemm_bound_steps_per_s``: the steps/s of the floor
alone (no env can step faster on this machine).

Part 2 is the accuracy of the reduced-order model of the default env configuration,
end to end through the env (:func:`gustenv.envs.accuracy.rom_vs_full`): for every actuator,
400 control steps of uniformly random commands in calm air, and random flap and pitch
commands through a sharp-edged gust, a 1-cos gust (H = 9 m) and a von Karman record, at
M = 0 to 2 (a chord of 2 m at 5000 m; M = 0 flies at 50 m/s). It prints the largest ROM-minus-full
difference of cl, cm and ch relative to the full model's peak, and in absolute terms.

It also prints ``single_vs_pendulum X``: the single env's step time (default configuration:
ROM, flap) over ``Pendulum-v1``'s, in the same run, and ``single_vs_pendulum_<variant> X`` for
the other actuators (``rom_camber``, ``rom_pitch``, ``rom_flap+pitch``), the elastic section
(``rom_elastic``, ``AeroelasticGustAlleviation-v0``) and the full fidelity (``full``,
``full_elastic``). For these ratios each single env is timed in 10 chunks, each right after
a chunk of ``Pendulum-v1`` steps (at least 200), and the best chunk of each gives the ratio:
both come from the same seconds. The ratios are of CPU time per step (``time.thread_time``:
the envs' own cost, without the time slices that a busy machine gives other processes);
the wall-time ratio follows in parentheses (and ``single_vs_pendulum_wall`` for the default
env). The elastic env is timed twice at 4096: on its coupled ROM reduced by balanced truncation
(the default, ``reduction_tolerance``) and on the unreduced one; ``elastic_states`` gives the two
state counts and ``elastic_reduced_vs_unreduced`` the ratio of their steps/s. The last lines
printed are ``vector_steps_per_s_elastic <N>`` and ``vector_steps_per_s <N>`` (native envs,
4096 sub-environments).
"""

from __future__ import annotations

import argparse
import math
import os
import time
from dataclasses import replace

import gymnasium as gym
import numpy as np

import gustenv  # noqa: F401  (registers the id)
from gustenv.envs import GustDistribution, GustEnvConfig
from gustenv.envs.accuracy import random_actions, rom_vs_full
from gustenv.envs.presets import AEROELASTIC_ENV_ID, make_aeroelastic_vector_env
from gustenv.envs.rom_core import rom_spec
from gustenv.envs.vector import GustAlleviationVectorEnv
from gustenv.gusts import OneMinusCosineGust, SharpEdgedGust, VonKarmanTurbulence
from gustenv.rom import load
from gustenv.rom.cache import cache_path

ENV_ID = "gustenv/GustAlleviation-v0"
WARMUP_STEPS = 5
#: the timed steps are split into this many chunks; the fastest chunk is reported
CHUNKS = 3
#: chunks of a single env timed in alternation with Pendulum-v1 (its ratio lines)
RATIO_CHUNKS = 10
#: fewest Pendulum-v1 steps in one of those chunks
REFERENCE_CHUNK = 200


# ---------------------------------------------------------------------- throughput
def _actions(space, steps: int, seed: int) -> np.ndarray:
    rng = np.random.default_rng(seed)
    return rng.uniform(space.low, space.high, (steps,) + space.shape).astype(space.dtype)


def _best_rate(step, actions, chunks: int) -> float:
    """Calls of ``step`` per second over ``actions``, the best of ``chunks`` equal chunks
    (a busy machine slows some chunks down; the best one is the env's own speed)."""
    best = 0.0
    for part in np.array_split(np.arange(len(actions)), max(1, min(chunks, len(actions)))):
        t0 = time.perf_counter()
        for j in part:
            step(actions[j])
        best = max(best, part.size / (time.perf_counter() - t0))
    return best


def time_single(steps: int, fidelity: str, seed: int = 0, env_id: str = ENV_ID, **kw) -> dict:
    """Steps per second of one ``gymnasium.make`` env (resets when an episode ends), and of
    ``Pendulum-v1`` timed in alternation with it (``"pendulum_rate"``, see :func:`_time_env`)."""
    env = gym.make(env_id, fidelity=fidelity, **kw)
    return _time_env(env, steps, seed, env.unwrapped.max_episode_steps, gym.make("Pendulum-v1"))


def _stepper(env, steps: int, seed: int):
    """Reset and warm up ``env``; its step function (resetting at episode ends), actions."""
    env.reset(seed=seed)
    for a in _actions(env.action_space, WARMUP_STEPS, seed + 1):
        env.step(a)
    actions = _actions(env.action_space, steps, seed)
    env.reset(seed=seed)

    def step(a):
        _, _, terminated, truncated, _ = env.step(a)
        if terminated or truncated:
            env.reset()

    return step, actions


def _time_env(env, steps: int, seed: int, episode: int, reference=None) -> dict:
    """Steps per second of ``env``: the best of :data:`CHUNKS` chunks of ``steps`` steps.

    With a ``reference`` env (Pendulum-v1), the steps are cut into :data:`RATIO_CHUNKS` chunks
    instead, each timed right after a chunk of the reference (at least
    :data:`REFERENCE_CHUNK` of its steps): both best rates then come from the same minutes of
    a busy machine, and their ratio (``single_vs_pendulum``) is what the two envs cost.
    """
    t0 = time.perf_counter()
    env.reset(seed=seed)
    t_reset = time.perf_counter() - t0
    step, actions = _stepper(env, steps, seed)
    if reference is None:
        rate = _best_rate(step, actions, CHUNKS)
        env.close()
        return {"envs": 1, "rate": rate, "reset": t_reset, "episode": episode}
    chunks = max(1, min(RATIO_CHUNKS, steps))
    per_chunk = -(-steps // chunks)
    ref_step, ref_actions = _stepper(reference, max(per_chunk, REFERENCE_CHUNK) * chunks, seed)
    ref_parts = np.array_split(ref_actions, chunks)
    rate = ref_rate = cpu_rate = ref_cpu_rate = 0.0
    for k, part in enumerate(np.array_split(actions, chunks)):
        wall, cpu = _chunk_rates(ref_step, ref_parts[k])
        ref_rate, ref_cpu_rate = max(ref_rate, wall), max(ref_cpu_rate, cpu)
        wall, cpu = _chunk_rates(step, part)
        rate, cpu_rate = max(rate, wall), max(cpu_rate, cpu)
    env.close()
    reference.close()
    return {
        "envs": 1,
        "rate": rate,
        "reset": t_reset,
        "episode": episode,
        "pendulum_rate": ref_rate,
        "cpu_rate": cpu_rate,
        "pendulum_cpu_rate": ref_cpu_rate,
    }


def _chunk_rates(step, actions) -> tuple[float, float]:
    """Calls of ``step`` per second of wall time and of this thread's CPU time."""
    w0, c0 = time.perf_counter(), time.thread_time()
    for a in actions:
        step(a)
    wall, cpu = time.perf_counter() - w0, time.thread_time() - c0
    n = len(actions)
    return n / wall, (n / cpu if cpu > 0.0 else math.inf)


def time_vector(env, steps: int, seed: int = 0) -> dict:
    """Env steps (summed over the sub-environments) per second of a vector env."""
    t0 = time.perf_counter()
    env.reset(seed=seed)
    t_reset = time.perf_counter() - t0
    for a in _actions(env.action_space, WARMUP_STEPS, seed + 1):
        env.step(a)
    actions = _actions(env.action_space, steps, seed)
    n = env.num_envs
    rate = n * _best_rate(env.step, actions, CHUNKS)
    env.close()
    episode = GustEnvConfig().max_episode_steps
    return {"envs": n, "rate": rate, "reset": t_reset, "episode": episode}


def time_gemm(core, steps: int, seed: int = 0) -> float:
    """Seconds per call of the bare state-space update of a vector env's ROM: the batched
    matrix products ``y = x C^T + u D^T`` and ``x' = [x, u] [A^T; B^T]`` of every step, on
    preallocated arrays of the env's shapes and layout (two ``[x, u]`` buffers, the product
    written into the other one: no concatenation, no other work), the floor of what an env
    step can cost."""
    rng = np.random.default_rng(seed)
    nx = core.x.shape[1]
    xu = rng.standard_normal((core.num_envs, nx + core._n_inputs)) * 1e-3
    other = xu.copy()
    ct, dt, abt = core._ct, core._dt, core._abt
    best = math.inf
    for _ in range(CHUNKS):
        t0 = time.perf_counter()
        for _ in range(steps):
            y = xu[:, :nx] @ ct
            y += xu[:, nx:] @ dt
            np.matmul(xu, abt, out=other[:, :nx])
            xu, other = other, xu
        best = min(best, (time.perf_counter() - t0) / steps)
    del y
    return best


def _vector_with_gemm(env, steps: int) -> dict:
    core = env.core
    row = time_vector(env, steps)
    row["gemm_s"] = time_gemm(core, steps)
    row["states"] = core.x.shape[1]
    return row


def time_pendulum(steps: int, seed: int = 0) -> dict:
    """Steps per second of ``Pendulum-v1`` (the reference of a cheap Gymnasium env)."""
    env = gym.make("Pendulum-v1")
    return _time_env(env, steps, seed, env.spec.max_episode_steps)


#: the single envs timed besides the default one: (row name, ratio line suffix, fidelity,
#: env id, overrides); the elastic rows fly the reference section (its flap)
SINGLE_VARIANTS = (
    ("gym.make single (rom, camber)", "rom_camber", "rom", ENV_ID, {"actuator": "camber"}),
    ("gym.make single (rom, pitch)", "rom_pitch", "rom", ENV_ID, {"actuator": "pitch"}),
    ("gym.make single (rom, flap+pitch)", "rom_flap+pitch", "rom", ENV_ID,
     {"actuator": "flap+pitch"}),
    ("gym.make single (rom, elastic)", "rom_elastic", "rom", AEROELASTIC_ENV_ID, {}),
)  # fmt: skip
#: the full-fidelity single envs: (row name, ratio line suffix, env id)
SINGLE_FULL = (
    ("gym.make single (full)", "full", ENV_ID),
    ("gym.make single (full, elastic)", "full_elastic", AEROELASTIC_ENV_ID),
)


def throughput(steps: int) -> list[tuple[str, dict]]:
    rows = [("Pendulum-v1 single", time_pendulum(max(steps, 1000)))]
    rows.append(("gym.make single (rom)", time_single(steps, "rom")))
    for name, _, fidelity, env_id, kw in SINGLE_VARIANTS:
        rows.append((name, time_single(steps, fidelity, env_id=env_id, **kw)))
    sync = gym.vector.SyncVectorEnv([lambda: gym.make(ENV_ID) for _ in range(16)])
    rows.append(("SyncVectorEnv 16 x single (rom)", time_vector(sync, steps)))
    async_env = gym.vector.AsyncVectorEnv([lambda: gym.make(ENV_ID) for _ in range(16)])
    rows.append(("AsyncVectorEnv 16 x single (rom)", time_vector(async_env, steps)))
    for n in (64, 1024, 4096):
        env = GustAlleviationVectorEnv(n)
        rows.append(("native vector env (rom)", _vector_with_gemm(env, steps)))
    elastic = make_aeroelastic_vector_env(4096)
    rows.append(("native vector env, elastic (rom)", _vector_with_gemm(elastic, steps)))
    # the same env on the unreduced coupled ROM (reduction_tolerance=None), for the ratio
    unreduced = make_aeroelastic_vector_env(4096, reduction_tolerance=None)
    rows.append(("  ... unreduced coupled ROM", _vector_with_gemm(unreduced, steps)))
    for name, _, env_id in SINGLE_FULL:
        rows.append((name, time_single(max(20, steps // 4), "full", env_id=env_id)))
    return rows


def print_throughput(rows, steps: int) -> None:
    cfg = GustEnvConfig()
    print(
        f"default config: M = {cfg.mach}, {cfg.n_panels} panels, dt = {cfg.dt} chords, "
        f"control_period = {cfg.control_period}, episode = {cfg.max_episode_steps} control steps; "
        f"{steps} timed control steps per env (full: {max(20, steps // 4)}), best of "
        f"{CHUNKS} chunks; {os.cpu_count()} CPUs, "
        f"OPENBLAS_NUM_THREADS={os.environ.get('OPENBLAS_NUM_THREADS', 'unset')}"
    )
    header = (
        f"{'env':<34s}{'envs':>6s}{'env steps/s':>14s}{'us/env step':>13s}"
        f"{'reset all [s]':>15s}{'incl. resets':>14s}{'overhead_vs_gemm':>18s}"
    )
    print(header)
    print("-" * len(header))
    for name, r in rows:
        n, rate, episode = r["envs"], r["rate"], r["episode"]
        # one reset of every sub-environment per episode of `episode` steps
        amortised = n * episode / (n * episode / rate + r["reset"])
        # the env step over the bare state-space update of the same ROM (native envs)
        overhead = f"{n / rate / r['gemm_s']:.2f}" if "gemm_s" in r else ""
        print(
            f"{name:<34s}{n:>6d}{rate:>14,.0f}{1e6 / rate:>13.2f}{r['reset']:>15.3f}"
            f"{amortised:>14,.0f}{overhead:>18s}"
        )


# ---------------------------------------------------------------------- ROM accuracy
#: the cases of the accuracy table: (label, actuator, gust or None, random commands?)
ACCURACY_CASES = (
    ("flap, random", "flap", None),
    ("camber, random", "camber", None),
    ("pitch, random", "pitch", None),
    ("flap+pitch, random", "flap+pitch", None),
    ("sharp 5 m/s + f+p", "flap+pitch", "sharp"),
    ("1-cos H=9m + f+p", "flap+pitch", "1cos"),
    ("von Karman + f+p", "flap+pitch", "vonkarman"),
)


def _gust(name: str, chord: float):
    if name == "sharp":
        return SharpEdgedGust(5.0, onset=2.0 * chord)
    if name == "1cos":
        return OneMinusCosineGust(gradient=9.0, amplitude=8.0, onset=2.0 * chord)
    return VonKarmanTurbulence(intensity=4.0, seed=5)


def rom_accuracy(machs, steps: int, seed: int = 7):
    """ROM-minus-full errors through the env for every case of :data:`ACCURACY_CASES`."""
    rows = []
    for mach in machs:
        cfg0 = GustEnvConfig(mach=mach, airspeed=50.0 if mach == 0 else None)
        spec = rom_spec(cfg0)
        cached = cache_path(spec).exists()
        t0 = time.perf_counter()
        model = load(spec, progress=False)
        t_load = time.perf_counter() - t0
        cases = []
        for label, actuator, gust in ACCURACY_CASES:
            cfg = replace(
                cfg0,
                actuator=actuator,
                episode_steps=steps,
                gusts=GustDistribution(families=("calm",)),
            )
            actions = random_actions(len(cfg.surfaces), steps, seed)
            g = None if gust is None else _gust(gust, cfg.chord)
            cases.append((label, rom_vs_full(cfg, actions, gust=g)))
        rows.append(
            {
                "mach": mach,
                "order": model.order,
                "states": model.system.A.shape[0],
                "id_error": model.error,
                "source": ("cache" if cached else "identified") + f" {t_load:.1f} s",
                "cases": cases,
            }
        )
    return rows


def print_rom_accuracy(rows, steps: int) -> None:
    print()
    print(
        "ROM against the full solver through the env (default config, 40 panels), "
        f"{steps} control steps of uniformly random commands (seed 7); "
        "max |rom - full| / max |full| [%] (absolute max |rom - full|) for cl / cm / ch"
    )
    header = f"{'M':>5s}{'order':>7s}{'states':>8s}{'id err':>10s}  {'case':<20s}{'cl':>18s}"
    header += f"{'cm':>18s}{'ch':>18s}"
    print(header)
    print("-" * len(header))
    worst = np.zeros(3)
    for r in rows:
        for j, (label, cmp) in enumerate(r["cases"]):
            cells = "".join(
                f"{100 * e:>8.3f} ({a:.1e})"
                for e, a in zip(cmp.rel_error, cmp.abs_error, strict=True)
            )
            lead = (
                f"{r['mach']:>5.2f}{r['order']:>7d}{r['states']:>8d}{r['id_error']:>10.2e}"
                if j == 0
                else " " * 30
            )
            print(f"{lead}  {label:<20s}{cells}")
            worst = np.maximum(worst, cmp.rel_error)
        print(f"{'':30s}  ({r['source']})")
    print(
        "worst ROM error [% of peak] cl / cm / ch: " + " / ".join(f"{100 * w:.3f}" for w in worst)
    )


# ---------------------------------------------------------------------- main
def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument(
        "--steps", type=int, default=None, help="timed control steps per env (default 300)"
    )
    parser.add_argument(
        "--quick", action="store_true", help="fewer steps; ROM table at M = 0.6 only"
    )
    parser.add_argument(
        "--part",
        choices=("all", "throughput", "accuracy"),
        default="all",
        help="run both parts, or only the throughput or only the ROM accuracy (default: all)",
    )
    args = parser.parse_args(argv)
    steps = args.steps if args.steps is not None else (40 if args.quick else 300)
    if steps < 1:
        parser.error("--steps must be >= 1")
    t_start = time.perf_counter()
    if args.part != "accuracy":
        rows = throughput(steps)
        print_throughput(rows, steps)
    if args.part != "throughput":
        machs = (0.6,) if args.quick else (0.0, 0.3, 0.5, 0.8, 0.95, 1.2, 2.0)
        acc_steps = 200 if args.quick else 400
        accuracy = rom_accuracy(machs, acc_steps)
        print_rom_accuracy(accuracy, acc_steps)
    if args.part == "accuracy":
        print()
        print(f"total benchmark time {time.perf_counter() - t_start:.0f} s")
        return 0
    rates = {(name, r["envs"]): r["rate"] for name, r in rows}
    native = rates[("native vector env (rom)", 4096)]
    sync = rates[("SyncVectorEnv 16 x single (rom)", 16)]
    # each single env over the Pendulum-v1 run timed in alternation with it: CPU time (the
    # envs' own cost, without the time a busy machine gives other processes) and wall time
    ratio = {n: r["pendulum_cpu_rate"] / r["cpu_rate"] for n, r in rows if "cpu_rate" in r}
    wall = {n: r["pendulum_rate"] / r["rate"] for n, r in rows if "pendulum_rate" in r}
    print()
    print(f"total benchmark time {time.perf_counter() - t_start:.0f} s")
    print(f"ratio native4096/sync16 {native / sync:.1f}")
    # the single env's step time over Pendulum-v1's, measured side by side (the default
    # env: ROM, flap; then every other actuator, the elastic section and the full fidelity)
    print(f"single_vs_pendulum {ratio['gym.make single (rom)']:.2f}")
    print(f"single_vs_pendulum_wall {wall['gym.make single (rom)']:.2f}")
    for name, suffix, *_ in SINGLE_VARIANTS + SINGLE_FULL:
        print(f"single_vs_pendulum_{suffix} {ratio[name]:.2f} (wall {wall[name]:.2f})")
    for name, label in (("native vector env (rom)", "rigid"),
                        ("native vector env, elastic (rom)", "elastic")):  # fmt: skip
        r = next(r for n, r in rows if n == name and r["envs"] == 4096)
        print(f"overhead_vs_gemm {label} {4096 / r['rate'] / r['gemm_s']:.2f}")
        # what the bare products alone allow: the ceiling of the env's steps/s at 4096
        print(f"gemm_bound_steps_per_s {label} {4096 / r['gemm_s']:.0f}")
    elastic = rates[("native vector env, elastic (rom)", 4096)]
    unreduced = rates[("  ... unreduced coupled ROM", 4096)]
    states = {name: r["states"] for name, r in rows if "states" in r}
    print(
        f"elastic_states {states['native vector env, elastic (rom)']} "
        f"(unreduced {states['  ... unreduced coupled ROM']})"
    )
    print(f"elastic_reduced_vs_unreduced {elastic / unreduced:.2f}")
    print(f"vector_steps_per_s_elastic {int(round(elastic))}")
    print(f"vector_steps_per_s {int(round(native))}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
