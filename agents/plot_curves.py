"""Learning curves of training runs, with the classical controllers' level on the same episodes.

``python agents/plot_curves.py runs/sac-* runs/ppo-* --out curves.png`` reads each run's
``train_log.csv`` (written by ``agents/train.py``: the mean episode return of the
deterministic policy on the "validation" gust set at each evaluation) and plots, per algorithm,
the mean over the runs against the training steps with a band from the worst to the best run.
The classical controllers of ``--reference`` (default ``pid,lqg``) are run on the same
validation episodes (at each Mach number) of the first run's env configuration and drawn as
horizontal lines, so that the curves can be read against them. The numbers are also written
beside the figure as CSV.
"""

from __future__ import annotations

import argparse
import csv
import dataclasses
import sys
from pathlib import Path

import numpy as np
import yaml

sys.path.insert(0, str(Path(__file__).resolve().parent))

from train import ENV_ID, build_env_config  # noqa: E402  (sibling script)


def read_log(run: Path) -> tuple[str, np.ndarray, np.ndarray]:
    """``(algo, timesteps, eval_mean_reward)`` of a run folder."""
    config_path, log_path = run / "config.yaml", run / "train_log.csv"
    for path in (config_path, log_path):
        if not path.is_file():
            raise FileNotFoundError(f"{path} not found: is {run} a run of agents/train.py?")
    with config_path.open(encoding="utf-8") as handle:
        algo = (yaml.safe_load(handle) or {}).get("algo", "?")
    steps, rewards = [], []
    with log_path.open(newline="") as handle:
        for row in csv.DictReader(handle):
            value = row.get("eval_mean_reward", "")
            if value not in ("", "nan"):
                steps.append(int(row["timesteps"]))
                rewards.append(float(value))
    if not steps:
        raise ValueError(f"{log_path} has no evaluation (train with --eval-freq > 0)")
    return algo, np.asarray(steps), np.asarray(rewards)


def run_eval_episodes(run: Path) -> int:
    """Validation episodes per Mach number of a run's evaluations (its ``config.yaml``).

    ``eval.episodes_per_mach``, or for runs of an older train.py ``eval.episodes`` (the total
    over the Mach numbers) divided by the number of Mach numbers.
    """
    with (run / "config.yaml").open(encoding="utf-8") as handle:
        evaluation = (yaml.safe_load(handle) or {}).get("eval") or {}
    if "episodes_per_mach" in evaluation:
        return int(evaluation["episodes_per_mach"])
    if "episodes" in evaluation:
        machs = evaluation.get("mach") or [None]
        return max(1, int(evaluation["episodes"]) // len(machs))
    raise ValueError(f"{run / 'config.yaml'} has no eval.episodes; give --episodes")


def validation_returns(run: Path, names: list[str], episodes: int) -> dict[str, float]:
    """Mean return of classical controllers on the run's validation episodes.

    The episodes are those of the training script's evaluation: the env of ``run``'s
    configuration with ``scenario_set="validation"``, scenarios ``0 .. episodes-1`` at each of
    its Mach numbers (``mach`` may be a list).
    """
    from gustenv.control import make_controller
    from gustenv.envs import GustAlleviationEnv

    with (run / "config.yaml").open(encoding="utf-8") as handle:
        resolved = yaml.safe_load(handle) or {}
    env_config = dict(resolved.get("env_config", {}))
    machs = env_config.get("mach", 0.5)
    machs = machs if isinstance(machs, list) else [machs]
    env_config["mach"] = machs[0]
    base = build_env_config(
        [(str(run / "config.yaml"), env_config)], resolved.get("env_id", ENV_ID)
    )
    from tqdm.auto import tqdm

    out = {}
    bar = tqdm(total=len(names) * len(machs) * episodes, desc="reference episodes", unit="ep")
    for name in names:
        total, count = 0.0, 0
        for mach in machs:
            config = dataclasses.replace(base, mach=mach, scenario_set="validation")
            env = GustAlleviationEnv(config)
            try:
                controller = make_controller(name, config)
            except (ValueError, RuntimeError) as exc:  # no admissible design (e.g. PID at flutter)
                print(f"plot_curves.py: no {name} line at M = {mach:g}: {exc}", file=sys.stderr)
                bar.update(episodes)
                count = 0
                break
            for i in range(episodes):
                obs, _ = env.reset(seed=i, options={"scenario_index": i})
                controller.reset()
                done = False
                while not done:
                    action, _ = controller.predict(obs, deterministic=True)
                    obs, reward, terminated, truncated, _ = env.step(action)
                    total += reward
                    done = terminated or truncated
                count += 1
                bar.update()
        if count:
            out[name] = total / count
    bar.close()
    return out


def plot(groups: dict[str, list[tuple[np.ndarray, np.ndarray]]], references, path: Path):
    """Mean curve and worst-best band per group, reference lines; returns ``path``."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(6.4, 4.0), layout="constrained")
    for label, curves in groups.items():
        grid = np.unique(np.concatenate([s for s, _ in curves]))
        values = np.array([np.interp(grid, s, r, left=np.nan, right=np.nan) for s, r in curves])
        mean = np.nanmean(values, axis=0)
        line = ax.plot(grid, mean, label=f"{label} (mean of {len(curves)})")[0]
        if len(curves) > 1:
            ax.fill_between(
                grid,
                np.nanmin(values, 0),
                np.nanmax(values, 0),
                color=line.get_color(),
                alpha=0.2,
                lw=0,
            )
    styles = ["--", ":", "-."]
    for i, (name, value) in enumerate(references.items()):
        ax.axhline(value, color="k", ls=styles[i % 3], lw=1.0, label=f"{name} (same episodes)")
    ax.set_xscale("log")
    ax.set_xlabel("training steps [-]")
    ax.set_ylabel("mean validation return [-]")
    ax.set_title("Learning curves on the validation gusts (band: worst to best run)")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return path


def main(argv: list[str] | None = None) -> int:
    """Command-line entry point; exit code 2 for a missing or unusable run."""
    from gustenv.cli import HelpFormatter

    p = argparse.ArgumentParser(
        prog="agents/plot_curves.py",
        description=__doc__.split("\n")[0],
        formatter_class=HelpFormatter,
    )
    p.add_argument("runs", type=Path, nargs="+", metavar="RUN", help="run folders")
    p.add_argument("--out", type=Path, default=Path("learning_curves.png"), help="PNG file")
    p.add_argument("--reference", default="pid,lqg", help="classical controllers ('' for none)")
    p.add_argument(
        "--episodes",
        type=int,
        default=None,
        help="validation episodes per Mach number for the reference lines (default: those of "
        "the first run's evaluation, from its config.yaml)",
    )
    args = p.parse_args(argv)
    if args.episodes is not None and args.episodes < 1:
        p.error(f"--episodes must be >= 1, got {args.episodes}")
    try:
        groups: dict[str, list] = {}
        for run in args.runs:
            algo, steps, rewards = read_log(run)
            groups.setdefault(algo, []).append((steps, rewards))
        names = [n.strip() for n in args.reference.split(",") if n.strip()]
        episodes = args.episodes or run_eval_episodes(args.runs[0])
        if names:
            print(f"reference lines on {episodes} validation episode(s) per Mach number")
        references = validation_returns(args.runs[0], names, episodes) if names else {}
    except (FileNotFoundError, ValueError) as exc:
        print(f"plot_curves.py: error: {exc}", file=sys.stderr)
        return 2
    args.out.parent.mkdir(parents=True, exist_ok=True)
    plot(groups, references, args.out)
    table = args.out.with_suffix(".csv")
    with table.open("w", newline="") as handle:
        writer = csv.writer(handle)
        writer.writerow(["series", "timesteps", "mean_validation_return"])
        for algo, curves in groups.items():
            for i, (steps, rewards) in enumerate(curves):
                rows = zip(steps, rewards, strict=True)
                writer.writerows([f"{algo}[{i}]", s, r] for s, r in rows)
        for name, value in references.items():
            writer.writerow([name, "", value])
    for name, value in references.items():
        print(f"{name}: mean validation return {value:.4g}")
    print(f"wrote {args.out}\nwrote {table}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
