"""Mean cost J and stable episodes per controller and perturbation, the seeds of a run pooled.

Usage::

    python agents/robustness_table.py DIR/results.csv [--pool PREFIX]

Reads the ``results.csv`` of ``agents/evaluate.py ... --robustness LIST`` (or of
``gustenv benchmark --robustness``) and prints a markdown table: per perturbation (rows) and
controller (columns), the mean of J over the cases and runs flown under it, and the number of
stable runs (not failed, not terminated, not diverged, no actuator cycling; the columns of
:data:`gustenv.benchmark.robustness.ROBUSTNESS_COLUMNS`) over all runs. Controllers whose name
starts with ``--pool`` (default ``ppo``) are pooled into one column (their training seeds).
"""

from __future__ import annotations

import argparse
import csv
import sys
from collections import defaultdict
from pathlib import Path

FALSE = ("false", "0", "")


def table(path: Path, pool: str = "ppo") -> str:
    """The markdown table of ``path`` (see the module docstring).

    Parameters
    ----------
    path : Path
        A robustness ``results.csv``.
    pool : str, optional
        Name prefix of the controllers pooled into one column.

    Returns
    -------
    str
        Rows: perturbations in file order; columns: controllers; entries ``J (stable/runs)``
        with J the mean cost [-].
    """
    with path.open(encoding="utf-8") as handle:
        rows = list(csv.DictReader(handle))
    if not rows or "perturbation" not in rows[0]:
        raise ValueError(f"{path}: not a robustness results.csv (no 'perturbation' column)")
    costs: dict[tuple[str, str], list[float]] = defaultdict(list)
    stable: dict[tuple[str, str], list[int]] = defaultdict(lambda: [0, 0])
    for r in rows:
        name = r["controller"]
        if name == "uncontrolled":
            continue
        name = pool if pool and name.startswith(pool) else name
        key = (name, r["perturbation"])
        costs[key].append(float(r["cost"]))
        ok = (
            r["failed"].lower() in FALSE
            and r["terminated"].lower() in FALSE
            and r.get("diverged", "").lower() in FALSE
            and r.get("actuator_cycling", "").lower() in FALSE
        )
        stable[key][0] += int(ok)
        stable[key][1] += 1
    perturbations = list(dict.fromkeys(r["perturbation"] for r in rows))
    controllers = list(dict.fromkeys(k[0] for k in costs))
    lines = [
        "| perturbation | " + " | ".join(f"{c}: J (stable)" for c in controllers) + " |",
        "|:---|" + "---:|" * len(controllers),
    ]
    for p in perturbations:
        cells = []
        for c in controllers:
            values = costs.get((c, p), [])
            if not values:
                cells.append("n/a")
                continue
            ok, n = stable[(c, p)]
            cells.append(f"{sum(values) / len(values):.3f} ({ok}/{n})")
        lines.append(f"| {p} | " + " | ".join(cells) + " |")
    return "\n".join(lines)


def main(argv: list[str] | None = None) -> int:
    """Command-line entry point; exit code 2 for a missing or unusable file."""
    p = argparse.ArgumentParser(
        prog="agents/robustness_table.py", description=__doc__.split("\n")[0]
    )
    p.add_argument("results", type=Path, help="results.csv of a robustness evaluation")
    p.add_argument("--pool", default="ppo", help="name prefix of the pooled controllers")
    args = p.parse_args(argv)
    try:
        print(table(args.results, args.pool))
    except (OSError, ValueError, KeyError) as exc:
        print(f"robustness_table.py: error: {exc}", file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main())
