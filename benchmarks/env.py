"""Env throughput (single, SyncVectorEnv, native vector env) and ROM accuracy, in one run.

Usage: ``python benchmarks/env.py [--steps K] [--quick]``.

Part 1 times random-action env steps per second, side by side in one process:
``gymnasium.make`` single env (``fidelity="rom"``), a gymnasium ``SyncVectorEnv`` of 64
single envs, the native :class:`~gustenv.envs.vector.GustAlleviationVectorEnv` with 64,
1024 and 4096 sub-environments, and the single env with ``fidelity="full"`` for
reference. Every env is warmed up (one reset and a few steps) before ``K`` timed control
steps (each step of a vector env advances all of its sub-environments; no episode ends
inside the timed window). The reset of all sub-environments is timed separately (the
gust of every episode is built and tabulated there) and folded into an "incl. resets"
rate, amortised over one default episode.

Part 2 is the accuracy of the reduced-order model of the default env configuration at
M = 0.3, 0.6, 0.8 and 1.5 (loaded from the cache, or identified and cached): order,
states, identification error, the max time-domain error relative to the peak
(:func:`gustenv.rom.check.time_error`) against the full solver fed the same
first-order-hold input, on a 1-cos gust, a von Karman record and a random flap
sequence, and the frequency-response error ``|H_rom - H_full| / |H_full|`` of the lift
at reduced frequencies up to ``k = pi / (10 T)`` (10 samples per period).

The last line printed is ``vector_steps_per_s <N>`` (native env, 4096 sub-environments).
"""

from __future__ import annotations

import argparse
import math
import os
import time

import gymnasium as gym
import numpy as np

import gustenv  # noqa: F401  (registers the id)
from gustenv.envs import GustEnvConfig
from gustenv.envs.rom_core import rom_spec
from gustenv.envs.vector import GustAlleviationVectorEnv
from gustenv.gusts import OneMinusCosineGust, VonKarmanTurbulence
from gustenv.rom import INPUTS, load
from gustenv.rom.cache import cache_path
from gustenv.rom.check import frequency_response, solver_incidence, time_error
from gustenv.validation.checks import harmonic_amplitude

ENV_ID = "gustenv/GustAlleviation-v0"
WARMUP_STEPS = 5
#: the timed steps are split into this many chunks; the fastest chunk is reported
CHUNKS = 3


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


def time_single(steps: int, fidelity: str, seed: int = 0) -> dict:
    """Steps per second of one ``gymnasium.make`` env (resets when an episode ends)."""
    env = gym.make(ENV_ID, fidelity=fidelity)
    t0 = time.perf_counter()
    env.reset(seed=seed)
    t_reset = time.perf_counter() - t0
    for a in _actions(env.action_space, WARMUP_STEPS, seed + 1):
        env.step(a)
    actions = _actions(env.action_space, steps, seed)
    env.reset(seed=seed)

    def step(a):
        _, _, terminated, truncated, _ = env.step(a)
        if terminated or truncated:
            env.reset()

    rate = _best_rate(step, actions, CHUNKS)
    episode = env.unwrapped.max_episode_steps
    env.close()
    return {"envs": 1, "rate": rate, "reset": t_reset, "episode": episode}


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


def throughput(steps: int) -> list[tuple[str, dict]]:
    rows = [("gym.make single (rom)", time_single(steps, "rom"))]
    sync = gym.vector.SyncVectorEnv([lambda: gym.make(ENV_ID) for _ in range(64)])
    rows.append(("SyncVectorEnv 64 x single (rom)", time_vector(sync, steps)))
    for n in (64, 1024, 4096):
        rows.append(("native vector env (rom)", time_vector(GustAlleviationVectorEnv(n), steps)))
    rows.append(("gym.make single (full)", time_single(max(20, steps // 4), "full")))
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
        f"{'reset all [s]':>15s}{'incl. resets':>14s}"
    )
    print(header)
    print("-" * len(header))
    for name, r in rows:
        n, rate, episode = r["envs"], r["rate"], r["episode"]
        # one reset of every sub-environment per episode of `episode` steps
        amortised = n * episode / (n * episode / rate + r["reset"])
        print(
            f"{name:<34s}{n:>6d}{rate:>14,.0f}{1e6 / rate:>13.2f}{r['reset']:>15.3f}"
            f"{amortised:>14,.0f}"
        )


# ---------------------------------------------------------------------- ROM accuracy
def _gust_input(profile_w_over_u: np.ndarray) -> np.ndarray:
    u = np.zeros((profile_w_over_u.size, len(INPUTS)))
    u[:, INPUTS.index("gust")] = profile_w_over_u
    return u


def one_minus_cosine_input(cfg: GustEnvConfig, samples: int) -> np.ndarray:
    """The shortest CS-25 1-cos gust (H = 9 m), w/U at the leading edge at the samples."""
    spacing = rom_spec(cfg).sample_time * cfg.chord  # [m] travelled per sample
    gust = OneMinusCosineGust(gradient=9.0, amplitude=10.0, onset=5.0 * cfg.chord)
    return _gust_input(gust.profile(spacing * np.arange(samples)) / cfg.flight.airspeed)


def von_karman_input(cfg: GustEnvConfig, samples: int, seed: int = 7) -> np.ndarray:
    """A von Karman record (sigma_w = 5 m/s, L = 762 m) sampled at the model spacing, w/U."""
    spacing = rom_spec(cfg).sample_time * cfg.chord
    gust = VonKarmanTurbulence(
        intensity=5.0, seed=seed, spacing=spacing, record_length=2**16 * spacing
    )
    return _gust_input(gust.profile(spacing * np.arange(samples)) / cfg.flight.airspeed)


def random_flap_input(sample_time: float, samples: int, seed: int = 0) -> np.ndarray:
    """Flap held for 5 samples at random positions (+-0.05 rad), with its rate channel."""
    rng = np.random.default_rng(seed)
    f = np.repeat(rng.uniform(-1, 1, samples // 5 + 1), 5)[:samples] * 0.05
    u = np.zeros((samples, len(INPUTS)))
    u[:, INPUTS.index("flap")] = f
    u[1:, INPUTS.index("flap_rate")] = np.diff(f) / sample_time
    return u


def harmonic_error(model, channel: str, k: float, settle_chords: float = 40.0) -> float:
    """``|H_rom - H_full| / |H_full|`` of the lift to ``channel`` at reduced frequency ``k``.

    The solver is fed the sampled cosine (first-order hold, as the model sees it) from
    rest; its harmonic amplitude is fitted over the last period, after at least
    ``settle_chords`` of start-up transient (as in ``tests/rom/test_model.py``).
    """
    spec = model.spec
    T = spec.sample_time
    omega = 2.0 * k  # [rad per chord]
    period = 2.0 * math.pi / omega
    periods = max(4, math.ceil(settle_chords / period) + 1)
    n = int(math.ceil(periods * period / T))
    u = np.zeros((n, len(INPUTS)))
    u[:, INPUTS.index(channel)] = np.cos(omega * T * np.arange(n))
    res = spec.solver().run(solver_incidence(model, u))
    s = np.arange(n) * T
    cl = res.cl[spec.steps_per_sample - 1 :: spec.steps_per_sample]
    full = harmonic_amplitude(s, cl, omega, s[-1] - period)
    rom = frequency_response(model, k, channel)[0, 0]
    return abs(rom - full) / abs(full)


def rom_accuracy(machs, samples: int, freqs_per_channel: int):
    rows = []
    for mach in machs:
        cfg = GustEnvConfig(mach=mach)
        spec = rom_spec(cfg)
        cached = cache_path(spec).exists()
        t0 = time.perf_counter()
        model = load(spec, progress=False)
        t_load = time.perf_counter() - t0
        T = spec.sample_time
        k_max = math.pi / (10.0 * T)
        ks = np.geomspace(0.05, k_max, freqs_per_channel)
        errors = {
            "1cos": time_error(model, one_minus_cosine_input(cfg, samples)),
            "vonkarman": time_error(model, von_karman_input(cfg, samples)),
            "flap": time_error(model, random_flap_input(T, samples)),
        }
        freq = {ch: [harmonic_error(model, ch, float(k)) for k in ks] for ch in ("gust", "flap")}
        rows.append(
            {
                "mach": mach,
                "order": model.order,
                "states": model.system.A.shape[0],
                "id_error": model.error,
                "source": ("cache" if cached else "identified") + f" {t_load:.1f} s",
                "time": errors,
                "ks": ks,
                "freq": freq,
                "T": T,
            }
        )
    return rows


def print_rom_accuracy(rows, samples: int) -> None:
    print()
    print(
        f"ROM accuracy, default env config (40 panels, T = control period); time errors: "
        f"max |y_rom - y_full| / max |y_full| over {samples} samples, cl / cm / ch"
    )
    header = (
        f"{'M':>5s}{'order':>7s}{'states':>8s}{'id err':>9s}{'1-cos H=9m':>24s}"
        f"{'von Karman':>24s}{'random flap':>24s}   source"
    )
    print(header)
    print("-" * len(header))
    for r in rows:
        cols = "".join(
            f"{'/'.join(f'{v:.1e}' for v in e[:3]):>24s}"
            for e in (r["time"]["1cos"], r["time"]["vonkarman"], r["time"]["flap"])
        )
        print(
            f"{r['mach']:>5.2f}{r['order']:>7d}{r['states']:>8d}{r['id_error']:>9.2e}"
            f"{cols}   {r['source']}"
        )
    print()
    print("frequency-response error of the lift |H_rom - H_full| / |H_full| (gust ; flap)")
    for r in rows:
        ks = ", ".join(
            f"k={k:.2f}: {g:.1e} ; {f:.1e}"
            for k, g, f in zip(r["ks"], r["freq"]["gust"], r["freq"]["flap"], strict=True)
        )
        print(f"M = {r['mach']:.2f} (k_max = pi/(10 T) = {math.pi / (10 * r['T']):.2f}): {ks}")


# ---------------------------------------------------------------------- main
def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument(
        "--steps", type=int, default=None, help="timed control steps per env (default 300)"
    )
    parser.add_argument(
        "--quick", action="store_true", help="fewer steps; ROM table at M = 0.6 only"
    )
    args = parser.parse_args(argv)
    steps = args.steps if args.steps is not None else (40 if args.quick else 300)
    if steps < 1:
        parser.error("--steps must be >= 1")
    t_start = time.perf_counter()
    rows = throughput(steps)
    print_throughput(rows, steps)
    machs = (0.6,) if args.quick else (0.3, 0.6, 0.8, 1.5)
    samples = 300 if args.quick else 600
    accuracy = rom_accuracy(machs, samples, 3 if args.quick else 5)
    print_rom_accuracy(accuracy, samples)
    rates = {(name, r["envs"]): r["rate"] for name, r in rows}
    native = rates[("native vector env (rom)", 4096)]
    sync = rates[("SyncVectorEnv 64 x single (rom)", 64)]
    print()
    print(f"total benchmark time {time.perf_counter() - t_start:.0f} s")
    print(f"ratio native4096/sync64 {native / sync:.1f}")
    print(f"vector_steps_per_s {int(round(native))}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
