"""Argument checks shared by the gust classes.

Every check raises :class:`ValueError` with a message that names the field, its allowed range and
the value received, so that a bad configuration is diagnosed at construction time.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray


def finite_scalar(name: str, value: Any) -> float:
    """Return ``value`` as a float, or raise if it is not a finite real number."""
    if isinstance(value, bool) or not isinstance(value, (int, float, np.integer, np.floating)):
        raise ValueError(f"{name} must be a finite real number, got {value!r}")
    result = float(value)
    if not math.isfinite(result):
        raise ValueError(f"{name} must be finite, got {result!r}")
    return result


def positive_scalar(name: str, value: Any, unit: str) -> float:
    """Return ``value`` as a float, or raise if it is not finite and > 0."""
    result = finite_scalar(name, value)
    if result <= 0.0:
        raise ValueError(f"{name} must be > 0 {unit}, got {result!r}")
    return result


def nonnegative_scalar(name: str, value: Any, unit: str) -> float:
    """Return ``value`` as a float, or raise if it is not finite and >= 0."""
    result = finite_scalar(name, value)
    if result < 0.0:
        raise ValueError(f"{name} must be >= 0 {unit}, got {result!r}")
    return result


def scalar_in_range(
    name: str, value: Any, low: float, high: float, unit: str, *, low_open: bool = False
) -> float:
    """Return ``value`` as a float, or raise if outside ``[low, high]`` (``(low, high]``)."""
    result = finite_scalar(name, value)
    below = result <= low if low_open else result < low
    if below or result > high:
        bracket = "(" if low_open else "["
        raise ValueError(
            f"{name} must be in {bracket}{low:g}, {high:g}] {unit}, got {result!r}".rstrip()
        )
    return result


def finite_array(name: str, value: ArrayLike) -> NDArray[np.float64]:
    """Return ``value`` as a float array, or raise if it is empty or holds non-finite entries."""
    try:
        result = np.asarray(value, dtype=np.float64)
    except (TypeError, ValueError) as error:
        raise ValueError(f"{name} must be an array of real numbers") from error
    if result.size == 0:
        raise ValueError(f"{name} must not be empty")
    if not np.all(np.isfinite(result)):
        raise ValueError(f"{name} must hold finite values only")
    return result


def array_in_range(
    name: str, value: ArrayLike, low: float, high: float, unit: str
) -> NDArray[np.float64]:
    """Return ``value`` as a finite float array, or raise if an entry is outside ``[low, high]``."""
    result = finite_array(name, value)
    if np.any(result < low) or np.any(result > high):
        raise ValueError(
            f"{name} must be in [{low:g}, {high:g}] {unit}, got values in "
            f"[{result.min():g}, {result.max():g}]"
        )
    return result


def as_output(result: NDArray[np.float64], like: NDArray[np.float64]) -> Any:
    """Return a Python float for a 0-d input ``like``, the array otherwise."""
    if np.ndim(like) == 0:
        return float(result)
    return result
