"""The record of one validation check and small analysis helpers shared by the cases."""

from __future__ import annotations

import csv
from dataclasses import asdict, dataclass
from pathlib import Path

import numpy as np

__all__ = [
    "Check",
    "write_csv",
    "write_summary",
    "harmonic_amplitude",
    "relative_error",
    "max_relative_error",
]


@dataclass(frozen=True)
class Check:
    """One row of ``summary.csv``.

    Attributes
    ----------
    case : str
        Case name (e.g. ``"fig6_subsonic_lift"``).
    quantity : str
        What is compared, with its conditions (e.g. ``"max |cl/cl_lomax - 1|, M=0.5"``).
    reference : float
        Reference value of the compared quantity (0 for error norms).
    value : float
        Value obtained by the solver (or the error norm itself).
    error : float
        The error that is compared with the tolerance.
    tolerance : float
        The allowed error.
    passed : bool
        ``error <= tolerance``.
    """

    case: str
    quantity: str
    reference: float
    value: float
    error: float
    tolerance: float
    passed: bool

    @classmethod
    def of(cls, case, quantity, reference, value, error, tolerance) -> Check:
        """Build a check, deciding ``passed`` from ``error <= tolerance`` (NaN fails)."""
        error = float(error)
        return cls(
            case,
            quantity,
            float(reference),
            float(value),
            error,
            float(tolerance),
            bool(np.isfinite(error) and error <= tolerance),
        )


def write_csv(path: Path, header: list[str], columns: list[np.ndarray]) -> None:
    """Write equal-length columns to a CSV file with the given header (units in names).

    Parameters
    ----------
    path : pathlib.Path
        Output file.
    header : list of str
        Column names, with units in brackets or as a suffix (``s_chords``).
    columns : list of numpy.ndarray
        Columns, each shape ``(K,)``.
    """
    rows = np.column_stack([np.asarray(c, dtype=float) for c in columns])
    with open(path, "w", newline="") as fh:
        writer = csv.writer(fh)
        writer.writerow(header)
        for row in rows:
            writer.writerow([f"{v:.10g}" for v in row])


def write_summary(path: Path, checks: list[Check]) -> None:
    """Write ``summary.csv``: columns ``case,quantity,reference,value,error,tolerance,passed``.

    Parameters
    ----------
    path : pathlib.Path
        Output file.
    checks : list of Check
        The rows.
    """
    fields = ["case", "quantity", "reference", "value", "error", "tolerance", "passed"]
    with open(path, "w", newline="") as fh:
        writer = csv.DictWriter(fh, fieldnames=fields)
        writer.writeheader()
        for c in checks:
            row = asdict(c)
            for k in ("reference", "value", "error", "tolerance"):
                row[k] = f"{row[k]:.6g}"
            writer.writerow(row)


def harmonic_amplitude(s: np.ndarray, y: np.ndarray, omega: float, start: float) -> complex:
    """Complex amplitude ``Y`` of ``y(s) ~ Re[Y exp(i omega s)]`` by least squares.

    Parameters
    ----------
    s : numpy.ndarray
        Time, shape ``(K,)`` [chords travelled].
    y : numpy.ndarray
        Signal, shape ``(K,)``.
    omega : float
        Angular frequency ``omega c / U = 2 k`` [rad per chord].
    start : float
        Only ``s >= start`` is fitted (after the start-up transient) [chords].

    Returns
    -------
    complex
        ``Y`` (modulus = amplitude, argument = phase lead).
    """
    sel = s >= start
    basis = np.column_stack([np.cos(omega * s[sel]), -np.sin(omega * s[sel]), np.ones(sel.sum())])
    coef = np.linalg.lstsq(basis, y[sel], rcond=None)[0]
    return complex(coef[0], coef[1])


def relative_error(value: np.ndarray, reference: np.ndarray, scale=None) -> np.ndarray:
    """``|value - reference| / scale`` with ``scale = |reference|`` by default."""
    scale = np.abs(reference) if scale is None else scale
    return np.abs(np.asarray(value) - np.asarray(reference)) / scale


def max_relative_error(value, reference, scale=None) -> float:
    """Maximum of :func:`relative_error` (``nan`` for empty input)."""
    err = relative_error(value, reference, scale)
    return float(np.max(err)) if np.size(err) else float("nan")
