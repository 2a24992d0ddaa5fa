"""Score a trained run on a benchmark suite, like the classical controllers.

Usage::

    python agents/evaluate.py runs/NAME --suite cs25-1cos --out DIR [--compare]
        [--controllers zero,pid,feedforward,lqg,mpc,oracle] [--fidelity rom|full] [--name LABEL]
        [--model model.zip] [--no-plots] [--no-progress]

Loads ``RUN/model.zip`` (algorithm from ``RUN/config.yaml``) and ``RUN/vecnormalize.pkl``
(``training=False``, ``norm_reward=False``) through :func:`gustenv.benchmark.load_sb3_controller`
(a RecurrentPPO policy carries its LSTM state from step to step and starts each episode afresh;
a run trained with the zoo's ``frame_stack`` sees the same stack of observations) and runs it
with :func:`gustenv.benchmark.run_suite`: the same cases, uncontrolled reference and metrics as
``gustenv benchmark``. ``--compare`` adds the classical controllers
(:func:`gustenv.control.make_controller`, built per case: by default ``zero, pid, feedforward,
lqg, mpc``) and the ``oracle`` lower bound (:mod:`gustenv.benchmark.oracle`; its row fails with
the reason on the cases it does not solve), on the same cases; every row gets the
``optimality_gap`` against the oracle where it exists, ``oracle.csv`` is written, and
``protocol.md`` holds the protocol's figures per controller and per algorithm (IQM and 95 %
bootstrap interval of J, the optimality gap and the peak load reduction over the runs of the
training seeds pooled; the episodes held without termination).

A run of an elastic task (``AeroelasticGustAlleviation-v0``, ``FlutterSuppression-v0``, its
``env_id`` in ``config.yaml``) is scored on the elastic suites (``aeroelastic-*``,
``flutter-*``) only, a run of the clamped airfoil on the others.

The cases get the trained env's observation and actuator settings (preview sensors, pressure
taps, actuator and its limits, time steps) where these differ from the defaults, so that the
policy sees the observation layout it was trained on; the suite's Mach numbers and episode
lengths are kept. The overrides are printed and apply to every controller of the run.

``DIR/results.csv`` and ``DIR/summary.md`` are written with
:func:`gustenv.benchmark.write_report`; rows already in ``DIR/results.csv`` are kept, except
those of the same (case, controller) pairs, which are replaced: evaluating several runs into one
folder builds one table. The printed table, ``summary.md`` and ``seeds.md`` (per algorithm, when
the folder holds two runs or more) are all made from that merged set of rows; which run belongs
to which algorithm, and the suite and fidelity of the folder, are kept in ``DIR/runs.json``. A
folder evaluated on another suite or fidelity is refused (exit code 2), not mixed.
"""

from __future__ import annotations

import argparse
import csv
import dataclasses
import json
import os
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
    "air_data",
    "accelerometers",
)
#: classical controllers of --compare by default: every design of gustenv.control and the
#: oracle bound (gustenv.benchmark.oracle; its row fails, with the reason, on cases it does not
#: solve: those scored after a burn-in and those longer than its step limit)
COMPARE_DEFAULT = "zero,pid,feedforward,lqg,mpc,oracle"
#: suites of the elastic section (a policy of an elastic task is scored on these only)
ELASTIC_SUITE_PREFIXES = ("aeroelastic", "flutter")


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


#: the folder's record of the evaluated runs (label -> algorithm) and of its suite and fidelity
RUNS_FILE = "runs.json"


def read_runs_record(out: Path) -> dict[str, Any]:
    """``DIR/runs.json``: ``{"suite", "fidelity", "runs": {label: algo}}`` (empty if none)."""
    path = out / RUNS_FILE
    if not path.is_file():
        return {}
    try:
        data = json.loads(path.read_text(encoding="utf-8"))
    except (OSError, ValueError) as exc:
        raise ValueError(f"{path} cannot be read ({exc}); remove it or use another --out") from None
    return data if isinstance(data, dict) else {}


def write_runs_record(out: Path, record: dict[str, Any]) -> Path:
    """Write ``DIR/runs.json`` atomically."""
    path = out / RUNS_FILE
    tmp = path.with_name(f".{RUNS_FILE}.{os.getpid()}.tmp")
    tmp.write_text(json.dumps(record, indent=1) + "\n", encoding="utf-8")
    os.replace(tmp, path)
    return path


def parse_args(argv: list[str] | None) -> argparse.Namespace:
    from gustenv.benchmark import SUITES
    from gustenv.cli import HelpFormatter
    from gustenv.control import CONTROLLERS

    p = argparse.ArgumentParser(
        prog="agents/evaluate.py",
        description="Benchmark a trained run (model.zip + vecnormalize.pkl) on a gust suite.",
        formatter_class=HelpFormatter,
    )
    p.add_argument(
        "runs",
        type=Path,
        nargs="+",
        metavar="RUN",
        help="run folder(s) written by agents/train.py (several: one table, grouped by algorithm)",
    )
    p.add_argument(
        "--suite",
        choices=list(SUITES),
        default="cs25-1cos",
        metavar="SUITE",
        help=f"gust suite, one of {', '.join(SUITES)}",
    )
    p.add_argument(
        "--out", type=Path, default=None, help="report folder (default RUN/benchmark; one run)"
    )
    p.add_argument(
        "--compare",
        action="store_true",
        help="also run the classical controllers and the oracle bound on the same cases",
    )
    p.add_argument(
        "--controllers",
        default=COMPARE_DEFAULT,
        help="comma-separated classical controllers of --compare, from "
        f"{', '.join((*CONTROLLERS, 'oracle'))}",
    )
    p.add_argument(
        "--fidelity",
        choices=["rom", "full"],
        default=None,
        help="aerodynamic model, rom or full (default: the suite's, rom)",
    )
    p.add_argument(
        "--robustness",
        default=None,
        metavar="LIST",
        help="comma-separated perturbations (gustenv.benchmark.robustness, e.g. "
        "mach-0.6-fixed,sensor-noise,lidar,delay-1,rate-limit-0.7) flown on every case of the "
        "suite besides the nominal one; on --suite robustness the subset of its grid",
    )
    p.add_argument(
        "--robustness-seed",
        type=int,
        default=0,
        help="seed of the perturbations' random errors (>= 0)",
    )
    p.add_argument("--name", default=None, help="label of the policy (default: the run folder)")
    p.add_argument("--model", default="model.zip", help="model file in RUN")
    p.add_argument("--threads", type=int, default=1, help="torch CPU threads")
    p.add_argument("--no-plots", action="store_true", help="tables only")
    p.add_argument("--no-progress", action="store_true", help="no progress bar")
    args = p.parse_args(argv)
    known = (*CONTROLLERS, "oracle")
    unknown = [n for n in (c.strip() for c in args.controllers.split(",")) if n and n not in known]
    if unknown:
        p.error(f"unknown controller(s) {unknown}; choose from {', '.join(known)}")
    return args


def _load_run(run: Path, model: str):
    """``(algo, resolved config, SB3 controller)`` of a run folder."""
    from gustenv.benchmark import load_sb3_controller

    config_path = run / "config.yaml"
    if not config_path.is_file():
        raise FileNotFoundError(f"{config_path} not found: is {run} a run of agents/train.py?")
    with config_path.open(encoding="utf-8") as handle:
        resolved = yaml.safe_load(handle) or {}
    algo = resolved.get("algo", "ppo")
    vn_path = run / "vecnormalize.pkl"
    # the zoo's frame_stack (recorded among the hyperparameters): the policy sees that many
    # consecutive observations; a recurrent policy carries its LSTM state (PolicyController)
    frame_stack = int((resolved.get("hyperparameters") or {}).get("frame_stack", 1))
    stack = {"frame_stack": frame_stack} if frame_stack > 1 else {}
    policy = load_sb3_controller(run / model, vn_path if vn_path.is_file() else None, algo, **stack)
    return algo, resolved, policy


def _spread(values: list[float], scale: float = 1.0, digits: int = 1) -> str:
    import math

    import numpy as np

    finite = [v * scale for v in values if math.isfinite(v)]
    if not finite:
        return "n/a"
    if len(finite) == 1:
        return f"{finite[0]:.{digits}f}"
    return f"{np.mean(finite):.{digits}f} ± {np.std(finite, ddof=1):.{digits}f}"


def format_seed_table(results: list, groups: dict[str, list[str]]) -> str:
    """Mean ± sample standard deviation over the runs of each group, beside the others.

    Parameters
    ----------
    results : list of BenchmarkResult
        Rows of every controller and run.
    groups : dict
        Group label -> the controller names (runs) it averages; controllers in no group
        (the classical ones) get a row of their own.

    Returns
    -------
    str
        A markdown table: runs, mean peak and RMS ΔC_l reduction [%], mean cost J [-] and
        cost reduction [%] (each the mean over the suite's cases, then mean ± std over runs),
        and the best run by mean peak-lift reduction.
    """
    from gustenv.benchmark.report import summary_rows

    rows = {r["controller"]: r for r in summary_rows(results)}
    grouped = {name for names in groups.values() for name in names}
    table = [
        "| controller | runs | peak ΔC_l red. [%] | RMS ΔC_l red. [%] | mean cost J [-] "
        "| cost red. [%] | best run (peak ΔC_l red. [%]) |",
        "|:---|---:|---:|---:|---:|---:|:---|",
    ]
    for name, row in rows.items():
        if name in grouped:
            continue
        table.append(
            f"| {name} | 1 | {_spread([row['mean_peak_reduction_cl']], 100)} "
            f"| {_spread([row['mean_rms_reduction_cl']], 100)} "
            f"| {_spread([row['mean_cost']], 1, 3)} "
            f"| {_spread([row['mean_cost_reduction']], 100)} | |"
        )
    for label, names in groups.items():
        members = [rows[n] for n in names if n in rows]
        peaks = [m["mean_peak_reduction_cl"] for m in members]
        best = members[max(range(len(members)), key=lambda i: peaks[i])]
        table.append(
            f"| {label} | {len(members)} | {_spread(peaks, 100)} "
            f"| {_spread([m['mean_rms_reduction_cl'] for m in members], 100)} "
            f"| {_spread([m['mean_cost'] for m in members], 1, 3)} "
            f"| {_spread([m['mean_cost_reduction'] for m in members], 100)} "
            f"| {best['controller']} ({100 * best['mean_peak_reduction_cl']:.1f}) |"
        )
    return "\n".join(table)


def evaluate(args: argparse.Namespace) -> int:
    import functools

    import torch

    from gustenv.benchmark import REFERENCE, format_summary_table, run_suite, write_report
    from gustenv.benchmark.suites import make_suite

    runs: list[Path] = list(args.runs)
    if len(runs) > 1 and args.name:
        raise ValueError("--name labels a single run; several runs are labelled by folder")
    if len(runs) > 1 and args.out is None:
        raise ValueError("--out is required with several runs")
    torch.set_num_threads(args.threads)

    controllers: dict[str, Any] = {}
    if args.compare:
        from gustenv.benchmark.oracle import ORACLE, oracle_factory
        from gustenv.control import make_controller

        for controller in (n.strip() for n in args.controllers.split(",")):
            if controller == ORACLE:
                controllers[controller] = oracle_factory
            elif controller:
                controllers[controller] = functools.partial(make_controller, controller)
    groups: dict[str, list[str]] = {}
    overrides: dict[str, Any] | None = None
    for run in runs:
        algo, resolved, policy = _load_run(run, args.model)
        name = args.name or run.resolve().name
        if name == REFERENCE:
            raise ValueError(f"--name {REFERENCE!r} is reserved for the reference")
        if name in controllers:
            raise ValueError(f"run label {name!r} clashes with another controller or run")
        elastic_run = resolved.get("env_id", "gustenv/GustAlleviation-v0") != (
            "gustenv/GustAlleviation-v0"
        )
        if elastic_run != args.suite.startswith(ELASTIC_SUITE_PREFIXES):
            raise ValueError(
                f"{run} was trained on {resolved.get('env_id', 'gustenv/GustAlleviation-v0')}; "
                f"suite {args.suite!r} is "
                f"{'of the elastic section' if not elastic_run else 'of the clamped airfoil'}: "
                "its observation differs"
            )
        controllers[name] = policy
        groups.setdefault(algo, []).append(name)
        mine = suite_overrides(resolved.get("env_config", {}))
        if overrides is not None and mine != overrides:
            raise ValueError(
                f"{run}: its env settings {mine} differ from the first run's {overrides}; "
                "evaluate runs of one observation layout together"
            )
        overrides = mine
    if overrides:
        print(f"suite cases use the trained env's settings: {overrides}")
    out: Path = args.out or (runs[0] / "benchmark")
    fidelity = args.fidelity or "rom"
    previous = out / "results.csv"
    record = read_runs_record(out)
    if previous.is_file() and record:
        for key, value in (("suite", args.suite), ("fidelity", fidelity)):
            if record.get(key) != value:
                raise ValueError(
                    f"--out {out} holds results of {key} {record.get(key)!r}, not {value!r}: "
                    "they would be mixed into one table; use another --out"
                )
    if out.exists() and not out.is_dir():
        raise ValueError(f"--out {out} exists and is not a folder")
    old_rows = read_results_csv(previous) if previous.is_file() else []
    cases = make_suite(args.suite, overrides or None, fidelity=args.fidelity)
    robust = args.robustness is not None or args.suite == "robustness"
    if robust:
        from gustenv.benchmark.robustness import cli_cases

        cases = cli_cases(args.suite, cases, args.robustness, args.robustness_seed, args.fidelity)
    if previous.is_file() and record and record.get("robustness") != args.robustness:
        raise ValueError(
            f"--out {out} holds results of --robustness {record.get('robustness')!r}, not "
            f"{args.robustness!r}: they would be mixed into one table; use another --out"
        )
    suite_cases = {c.name for c in cases}
    foreign = sorted({r.case for r in old_rows} - suite_cases)
    if foreign:  # a results.csv of another suite (written without runs.json)
        raise ValueError(
            f"--out {out}: its results.csv holds cases that are not in suite {args.suite!r} "
            f"({', '.join(foreign[:3])}); use another --out"
        )
    results = run_suite(cases, controllers, progress=not args.no_progress)
    merged = merge_results(old_rows, results)
    known = dict(record.get("runs", {})) if previous.is_file() else {}
    known.update({name: algo for algo, names in groups.items() for name in names})
    present = {r.controller for r in merged}
    all_groups: dict[str, list[str]] = {}
    for name, algo in known.items():
        if name in present:
            all_groups.setdefault(algo, []).append(name)
    label = ", ".join(all_groups)
    names = ", ".join(n for members in all_groups.values() for n in members)
    paths = write_report(
        merged,
        out,
        plots=not args.no_plots,
        title=f"Benchmark {args.suite} ({fidelity}): {names} ({label})",
    )
    if robust:
        from gustenv.benchmark.robustness import write_robustness_report

        write_robustness_report(cases, merged, paths)
    paths["runs"] = write_runs_record(
        out,
        {"suite": args.suite, "fidelity": fidelity, "robustness": args.robustness, "runs": known},
    )
    kept = len(merged) - len(results)
    if kept:
        print(f"{kept} earlier row(s) of {previous} kept; the table holds the merged rows")
    print(format_summary_table(merged))
    n_runs = sum(len(members) for members in all_groups.values())
    if n_runs > 1:
        seeds = format_seed_table(
            merged, {f"{a} ({len(n)} runs)": n for a, n in all_groups.items()}
        )
        seeds_path = out / "seeds.md"
        seeds_path.write_text(
            f"# {args.suite} ({fidelity}): mean ± standard deviation over runs\n\n"
            "Each run's figure is its mean over the suite's cases; the spread is the sample "
            "standard deviation over the runs of one algorithm.\n\n" + seeds + "\n",
            encoding="utf-8",
        )
        print(seeds)
        paths["seeds"] = seeds_path
    if any(r.controller == "oracle" for r in merged):
        from gustenv.benchmark.oracle import format_oracle_markdown, write_oracle_csv

        paths["oracle"] = write_oracle_csv(merged, out / "oracle.csv")
        text = format_oracle_markdown(merged)
        with Path(paths["summary"]).open("a", encoding="utf-8") as handle:
            handle.write("\n" + text)
    protocol = format_protocol_table(merged, all_groups)
    protocol_path = out / "protocol.md"
    protocol_path.write_text(
        f"# {args.suite} ({fidelity}): the protocol's figures per controller\n\n"
        + PROTOCOL_NOTE
        + "\n\n"
        + protocol
        + "\n",
        encoding="utf-8",
    )
    print(protocol)
    paths["protocol"] = protocol_path
    for path in paths.values():
        print(f"wrote {path}")
    return 0


#: the explanation above the table of :func:`format_protocol_table`
PROTOCOL_NOTE = (
    "Interquartile mean (IQM) and 95 % BCa bootstrap confidence interval (2000 resamples, "
    "seed 0) over every (case, run) of a controller: the training seeds of one algorithm are "
    "pooled. J is the benchmark cost (the env's default weights; lower is better), the "
    "optimality gap J / J_oracle - 1 on the cases with an oracle row, the peak reduction of the "
    "headline load against the open loop (c_l on the clamped airfoil, the bending load on the "
    "elastic section), and held the episodes flown to the end without termination (the "
    "structure's limits). A classical controller has one run per case."
)


def format_protocol_table(results: list, groups: dict[str, list[str]]) -> str:
    """IQM [95 % CI] of J, optimality gap and peak load reduction; episodes held.

    Parameters
    ----------
    results : list of BenchmarkResult
        Rows of every controller and run (the reference row is left out).
    groups : dict
        Algorithm -> its runs' controller names (pooled into one row); every other controller
        gets its own row.

    Returns
    -------
    str
        A markdown table, one row per classical controller and per algorithm.
    """
    import math

    from gustenv.benchmark import REFERENCE
    from gustenv.benchmark.statistics import iqm_ci

    grouped = {n for names in groups.values() for n in names}
    order = []
    for r in results:
        if r.controller != REFERENCE and r.controller not in grouped and r.controller not in order:
            order.append(r.controller)
    rows_of = {name: [name] for name in order}
    rows_of.update({f"{algo} ({len(names)} runs)": names for algo, names in groups.items()})
    elastic = any(math.isfinite(r.peak_bending) for r in results)
    load = "bending" if elastic else "ΔC_l"
    table = [
        f"| controller | runs | IQM J [95 % CI] | IQM optimality gap [%] [95 % CI] "
        f"| IQM peak {load} red. [%] [95 % CI] | held |",
        "|:---|---:|---:|---:|---:|---:|",
    ]

    def estimate(values, scale=1.0):
        finite = [v for v in values if math.isfinite(v)]
        if not finite:
            return "n/a"
        if len(finite) == 1:
            return f"{finite[0] * scale:.4g}"
        return iqm_ci(finite).format(scale, 3)

    for label, names in rows_of.items():
        rows = [r for r in results if r.controller in names and not r.failed]
        if not rows:
            table.append(f"| {label} | 0 | failed | | | |")
            continue
        peak = [r.peak_reduction_bending if elastic else r.peak_reduction_cl for r in rows]
        held = sum(1 for r in rows if not r.terminated)
        table.append(
            f"| {label} | {len(rows)} | {estimate([r.cost for r in rows])} "
            f"| {estimate([r.optimality_gap for r in rows], 100.0)} "
            f"| {estimate(peak, 100.0)} | {held}/{len(rows)} |"
        )
    return "\n".join(table)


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
