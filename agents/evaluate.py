"""Score a trained run on a benchmark suite, like the classical controllers.

Usage::

    python agents/evaluate.py runs/NAME --suite cs25-1cos --out DIR [--compare]
        [--controllers zero,pid,feedforward,lqg] [--fidelity rom|full] [--name LABEL]
        [--model model.zip] [--no-plots] [--no-progress]

Loads ``RUN/model.zip`` (algorithm from ``RUN/config.yaml``) and ``RUN/vecnormalize.pkl``
(``training=False``, ``norm_reward=False``) through :func:`gustenv.benchmark.load_sb3_controller`
and runs it with :func:`gustenv.benchmark.run_suite`: the same cases, uncontrolled reference and
metrics as ``gustenv benchmark``. ``--compare`` adds the classical controllers
(:func:`gustenv.control.make_controller`, built per case).

The cases get the trained env's observation and actuator settings (preview sensors, pressure
taps, actuator and its limits, time steps) where these differ from the defaults, so that the
policy sees the observation layout it was trained on; the suite's Mach numbers and episode
lengths are kept. The overrides are printed and apply to every controller of the run.

``DIR/results.csv`` and ``DIR/summary.md`` are written with
:func:`gustenv.benchmark.write_report`; rows already in ``DIR/results.csv`` are kept, except
those of the same (case, controller) pairs, which are replaced: evaluating several runs into one
folder builds one table.
"""

from __future__ import annotations

import argparse
import csv
import dataclasses
import sys
from pathlib import Path
from typing import Any

import yaml

#: GustEnvConfig fields that define the observation and the action of a trained policy
POLICY_FIELDS = (
    "chord",
    "altitude",
    "dt",
    "control_period",
    "n_panels",
    "actuator",
    "hinge",
    "pitch_pivot",
    "flap_limit_deg",
    "flap_rate_limit_deg",
    "flap_time_constant",
    "pitch_limit_deg",
    "pitch_rate_limit_deg",
    "pitch_time_constant",
    "gust_onset_chords",
    "preview_distances",
    "n_taps",
    "observation_noise",
)


def suite_overrides(env_config: dict[str, Any]) -> dict[str, Any]:
    """The trained env's settings of :data:`POLICY_FIELDS` that differ from the suite's."""
    from gustenv.benchmark.suites import make_suite

    reference = make_suite("smoke")[0].config
    overrides = {}
    for name in POLICY_FIELDS:
        if name not in env_config:
            continue
        value = env_config[name]
        value = tuple(value) if isinstance(value, list) else value
        if value != getattr(reference, name):
            overrides[name] = value
    return overrides


def _converter(annotation: str):
    text = str(annotation).replace(" ", "")
    optional = "None" in text
    if text.startswith("bool"):
        return lambda s: s.strip().lower() == "true"
    if text.startswith("int"):
        return lambda s: int(s) if s != "" else 0
    if text.startswith("float"):
        return lambda s: None if (optional and s == "") else float(s)
    return lambda s: s


def read_results_csv(path: Path) -> list:
    """Rows of an existing ``results.csv`` as BenchmarkResult objects (without histories)."""
    from gustenv.benchmark import BenchmarkResult

    fields = {f.name: f for f in dataclasses.fields(BenchmarkResult)}
    rows = []
    with path.open(newline="") as handle:
        for record in csv.DictReader(handle):
            values = {
                name: _converter(fields[name].type)(text)
                for name, text in record.items()
                if name in fields and name != "history"
            }
            rows.append(BenchmarkResult(**values))
    return rows


def merge_results(old: list, new: list) -> list:
    """``old`` rows without the (case, controller) pairs of ``new``, then ``new``."""
    replaced = {(r.case, r.controller) for r in new}
    return [r for r in old if (r.case, r.controller) not in replaced] + list(new)


def parse_args(argv: list[str] | None) -> argparse.Namespace:
    from gustenv.benchmark import SUITES

    p = argparse.ArgumentParser(
        prog="agents/evaluate.py",
        description="Benchmark a trained run (model.zip + vecnormalize.pkl) on a gust suite.",
    )
    p.add_argument("run", type=Path, help="run folder written by agents/train.py")
    p.add_argument("--suite", choices=list(SUITES), default="cs25-1cos", help="gust suite")
    p.add_argument("--out", type=Path, default=None, help="report folder (default RUN/benchmark)")
    p.add_argument("--compare", action="store_true", help="also run the classical controllers")
    p.add_argument(
        "--controllers",
        default="zero,pid,feedforward,lqg",
        help="classical controllers of --compare (default zero,pid,feedforward,lqg)",
    )
    p.add_argument("--fidelity", choices=["rom", "full"], default=None, help="aerodynamic model")
    p.add_argument("--name", default=None, help="label of the policy (default: the run folder)")
    p.add_argument("--model", default="model.zip", help="model file in RUN (default model.zip)")
    p.add_argument("--threads", type=int, default=1, help="torch CPU threads (default 1)")
    p.add_argument("--no-plots", action="store_true", help="tables only")
    p.add_argument("--no-progress", action="store_true", help="no progress bar")
    return p.parse_args(argv)


def evaluate(args: argparse.Namespace) -> int:
    import functools

    import torch

    from gustenv.benchmark import (
        REFERENCE,
        format_summary_table,
        load_sb3_controller,
        run_suite,
        write_report,
    )

    run: Path = args.run
    config_path = run / "config.yaml"
    if not config_path.is_file():
        raise FileNotFoundError(f"{config_path} not found: is {run} a run of agents/train.py?")
    with config_path.open(encoding="utf-8") as handle:
        resolved = yaml.safe_load(handle) or {}
    algo = resolved.get("algo", "ppo")
    model_path = run / args.model
    vn_path = run / "vecnormalize.pkl"
    torch.set_num_threads(args.threads)
    policy = load_sb3_controller(model_path, vn_path if vn_path.is_file() else None, algo)
    name = args.name or run.resolve().name
    if name == REFERENCE:
        raise ValueError(f"--name {REFERENCE!r} is reserved for the reference")

    controllers: dict[str, Any] = {}
    if args.compare:
        from gustenv.control import make_controller

        for controller in (n.strip() for n in args.controllers.split(",")):
            if controller:
                controllers[controller] = functools.partial(make_controller, controller)
    if name in controllers:
        raise ValueError(f"--name {name!r} clashes with a classical controller")
    controllers[name] = policy

    overrides = suite_overrides(resolved.get("env_config", {}))
    if overrides:
        print(f"suite cases use the trained env's settings: {overrides}")
    results = run_suite(
        args.suite,
        controllers,
        progress=not args.no_progress,
        fidelity=args.fidelity,
        config_overrides=overrides or None,
    )
    out: Path = args.out or (run / "benchmark")
    previous = out / "results.csv"
    merged = merge_results(read_results_csv(previous), results) if previous.is_file() else results
    fidelity = args.fidelity or "rom"
    paths = write_report(
        merged,
        out,
        plots=not args.no_plots,
        title=f"Benchmark {args.suite} ({fidelity}): {name} ({algo})",
    )
    print(format_summary_table(results))
    for path in paths.values():
        print(f"wrote {path}")
    return 0


def main(argv: list[str] | None = None) -> int:
    """Command-line entry point; exit code 2 for a missing or unusable run."""
    args = parse_args(argv)
    try:
        return evaluate(args)
    except (FileNotFoundError, ValueError, ImportError) as exc:
        print(f"evaluate.py: error: {exc}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())
