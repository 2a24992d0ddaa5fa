"""Argument checks of the kinematics package.

Every check raises :class:`ValueError` naming the parameter, its allowed range (with the unit in
brackets) and the value received.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray


def _unit(unit: str) -> str:
    return f" [{unit}]" if unit else ""


def real(name: str, value: Any, unit: str = "") -> float:
    """``value`` as a float, or raise if it is not a finite real number."""
    if isinstance(value, bool) or not isinstance(value, (int, float, np.integer, np.floating)):
        raise ValueError(f"{name} must be a finite real number{_unit(unit)}, got {value!r}")
    result = float(value)
    if not math.isfinite(result):
        raise ValueError(f"{name} must be finite{_unit(unit)}, got {result!r}")
    return result


def positive(name: str, value: Any, unit: str = "", *, allow_inf: bool = False) -> float:
    """``value`` as a float > 0 (``inf`` too with ``allow_inf``), or raise."""
    if allow_inf and isinstance(value, (float, np.floating)) and value == math.inf:
        return math.inf
    if isinstance(value, bool) or not isinstance(value, (int, float, np.integer, np.floating)):
        raise ValueError(f"{name} must be a real number > 0{_unit(unit)}, got {value!r}")
    result = float(value)
    if not math.isfinite(result) or result <= 0.0:
        extra = " (or inf)" if allow_inf else " and finite"
        raise ValueError(f"{name} must be > 0{extra}{_unit(unit)}, got {result!r}")
    return result


def nonnegative(name: str, value: Any, unit: str = "") -> float:
    """``value`` as a finite float >= 0, or raise."""
    result = real(name, value, unit)
    if result < 0.0:
        raise ValueError(f"{name} must be >= 0{_unit(unit)}, got {result!r}")
    return result


def in_open_interval(name: str, value: Any, low: float, high: float, unit: str = "") -> float:
    """``value`` as a float in ``(low, high)``, or raise."""
    result = real(name, value, unit)
    if not low < result < high:
        raise ValueError(f"{name} must be in ({low:g}, {high:g}){_unit(unit)}, got {result!r}")
    return result


def chord_points(x: ArrayLike) -> NDArray[np.float64]:
    """Chordwise positions ``x/c`` as a finite 1-D float array, or raise."""
    try:
        result = np.asarray(x, dtype=np.float64)
    except (TypeError, ValueError) as error:
        raise ValueError("x must be an array of real numbers [x/c]") from error
    if result.ndim != 1 or result.size == 0:
        raise ValueError(f"x must be a non-empty 1-D array [x/c], got shape {result.shape}")
    if not np.all(np.isfinite(result)):
        raise ValueError("x must hold finite values only [x/c]")
    return result
