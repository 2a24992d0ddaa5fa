"""Input checks shared by the reference-solution modules (private).

Every public function of :mod:`gustenv.reference` converts its arguments with
:func:`real_array` and then states its regime with :func:`require_range`, so a
bad argument always raises :class:`ValueError` naming the parameter and the
allowed range.
"""

from __future__ import annotations

from typing import Any

import numpy as np


def real_array(value: Any, name: str) -> np.ndarray:
    """Return `value` as a finite float ndarray, or raise ValueError naming `name`."""
    try:
        arr = np.asarray(value, dtype=float)
    except (TypeError, ValueError) as exc:
        raise ValueError(f"{name} must be a real number or array of real numbers") from exc
    if not np.all(np.isfinite(arr)):
        raise ValueError(f"{name} must be finite (no NaN or inf); got {value!r}")
    return arr


def complex_array(value: Any, name: str) -> np.ndarray:
    """Return `value` as a finite complex ndarray, or raise ValueError naming `name`."""
    try:
        arr = np.asarray(value, dtype=complex)
    except (TypeError, ValueError) as exc:
        raise ValueError(f"{name} must be a (complex) number or array of numbers") from exc
    if not np.all(np.isfinite(arr)):
        raise ValueError(f"{name} must be finite (no NaN or inf); got {value!r}")
    return arr


def require_range(
    arr: np.ndarray,
    name: str,
    *,
    low: float | None = None,
    high: float | None = None,
    low_inclusive: bool = True,
    high_inclusive: bool = True,
    regime: str = "",
) -> None:
    """Raise ValueError unless every element of `arr` lies in the stated interval."""
    ok = np.ones(arr.shape, dtype=bool)
    if low is not None:
        ok &= (arr >= low) if low_inclusive else (arr > low)
    if high is not None:
        ok &= (arr <= high) if high_inclusive else (arr < high)
    if np.all(ok):
        return
    lo = "-inf" if low is None else f"{low:g}"
    hi = "inf" if high is None else f"{high:g}"
    interval = f"{'[' if low_inclusive and low is not None else '('}{lo}, {hi}"
    interval += "]" if high_inclusive and high is not None else ")"
    bad = np.asarray(arr)[~ok].ravel()[0]
    suffix = f" ({regime})" if regime else ""
    raise ValueError(f"{name} must lie in {interval}{suffix}; got {name} = {bad:g}")


def finish(result: np.ndarray) -> Any:
    """Return a Python scalar for 0-d results, the ndarray otherwise."""
    result = np.asarray(result)
    if result.ndim == 0:
        return result.item()
    return result
