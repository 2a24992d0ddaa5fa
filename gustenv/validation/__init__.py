"""Validation suite: the seed paper's Figures 5-10, the incompressible limits
(Wagner, Küssner, Theodorsen, Sears), the steady limits and convergence studies.

Run it with ``gustenv validate --out DIR`` (``--quick`` for a reduced set). Every case
writes CSV data (units in the headers) and PNG figures into ``DIR``; the checks go to
``DIR/summary.csv`` with columns ``case,quantity,reference,value,error,tolerance,passed``.
"""

from __future__ import annotations

from pathlib import Path

from .cases import CASES
from .checks import Check, write_summary

__all__ = ["run_validation", "format_table", "format_markdown", "CASES", "Check"]


def run_validation(
    out: str | Path, *, quick: bool = False, cases: list[str] | None = None, progress: bool = True
) -> list[Check]:
    """Run the validation cases and write their outputs.

    Parameters
    ----------
    out : str or pathlib.Path
        Output directory (created if needed).
    quick : bool, optional
        Reduced Mach / frequency sets and shorter runs (for CI).
    cases : list of str, optional
        Names of the cases to run (default: all, see ``CASES``).
    progress : bool, optional
        Show a progress bar over the cases.

    Returns
    -------
    list of Check
        All checks; ``summary.csv`` holds the same rows.
    """
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    names = list(CASES) if cases is None else cases
    unknown = [n for n in names if n not in CASES]
    if unknown:
        raise ValueError(f"unknown validation case(s) {unknown}; known: {list(CASES)}")
    checks: list[Check] = []
    bar = None
    if progress:
        from tqdm.auto import tqdm

        bar = tqdm(names, desc="validation", unit="case")
        iterator = bar
    else:
        iterator = names
    for name in iterator:
        if bar is not None:
            bar.set_postfix_str(name)
        checks.extend(CASES[name](out, quick))
    write_summary(out / "summary.csv", checks)
    return checks


def format_table(checks: list[Check]) -> str:
    """Plain-text table of the checks (one line each)."""
    lines = [f"{'case':<24} {'quantity':<62} {'value':>10} {'error':>10} {'tol':>8}  ok"]
    for c in checks:
        lines.append(
            f"{c.case:<24} {c.quantity[:62]:<62} {c.value:>10.4g} {c.error:>10.3g} "
            f"{c.tolerance:>8.3g}  {'PASS' if c.passed else 'FAIL'}"
        )
    n_fail = sum(not c.passed for c in checks)
    lines.append(f"{len(checks) - n_fail} passed, {n_fail} failed")
    return "\n".join(lines)


def format_markdown(checks: list[Check]) -> str:
    """Markdown table of the checks (for README and reports)."""
    lines = [
        "| case | quantity | value | error | tolerance | passed |",
        "|---|---|---:|---:|---:|---|",
    ]
    for c in checks:
        lines.append(
            f"| {c.case} | {c.quantity} | {c.value:.4g} | {c.error:.3g} | {c.tolerance:.3g} | "
            f"{'yes' if c.passed else '**no**'} |"
        )
    return "\n".join(lines)
