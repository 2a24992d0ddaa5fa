"""Tests of gustenv.reference.steady against formulas.md Sec. 6.

Printed check values: tolerance half a unit of the last printed digit (+1e-12).
"""

import numpy as np
import pytest

from gustenv.reference import (
    ackeret_lift_slope,
    lomax_step_lift,
    piston_pressure_jump,
    piston_step_lift,
    prandtl_glauert_lift_slope,
    steady_lift_slope,
    supersonic_step_lift,
)


def assert_printed(value, printed: str):
    """Equal to the printed decimal within half a unit of its last digit."""
    decimals = len(printed.split(".")[1]) if "." in printed else 0
    tol = 0.5 * 10.0 ** (-decimals) + 1e-12
    assert abs(value - float(printed)) <= tol, f"{value!r} != {printed} (tol {tol:g})"


@pytest.mark.parametrize("mach, printed", [(0.5, "7.25520"), (0.8, "10.47198")])
def test_prandtl_glauert_values_sec_6(mach, printed):
    assert_printed(prandtl_glauert_lift_slope(mach), printed)
    assert_printed(steady_lift_slope(mach), printed)


@pytest.mark.parametrize("mach, printed", [(1.5, "3.57771"), (2.0, "2.30940"), (3.0, "1.41421")])
def test_ackeret_values_sec_6(mach, printed):
    assert_printed(ackeret_lift_slope(mach), printed)
    assert_printed(steady_lift_slope(mach), printed)


def test_incompressible_limit_and_dispatch():
    assert prandtl_glauert_lift_slope(0.0) == pytest.approx(2 * np.pi, rel=1e-15)
    mach = np.array([0.0, 0.3, 0.9, 1.1, 2.5])
    expected = np.where(
        mach < 1, 2 * np.pi / np.sqrt(np.abs(1 - mach**2)), 4 / np.sqrt(np.abs(mach**2 - 1))
    )
    np.testing.assert_allclose(steady_lift_slope(mach), expected, rtol=1e-15)


def test_piston_theory_values():
    """Sec. 6: impulsive lift 4/M, and dcp = 4 w / (M U)."""
    mach = np.array([0.3, 0.8, 2.0, 5.0])
    np.testing.assert_allclose(piston_step_lift(mach), 4 / mach, rtol=1e-15)
    np.testing.assert_allclose(piston_pressure_jump(0.01, mach), 0.04 / mach, rtol=1e-15)
    assert piston_pressure_jump(-0.02, 2.0) == pytest.approx(-0.04, rel=1e-15)
    # the exact indicial solutions start at the piston value
    assert lomax_step_lift(0.0, 0.6) == pytest.approx(piston_step_lift(0.6), rel=1e-15)
    assert supersonic_step_lift(0.0, 2.0) == pytest.approx(piston_step_lift(2.0), rel=1e-15)


def test_ackeret_is_the_late_time_supersonic_lift():
    mach = np.array([1.2, 2.0, 4.0])
    np.testing.assert_allclose(
        supersonic_step_lift(mach / (mach - 1) + 1.0, mach), ackeret_lift_slope(mach), rtol=1e-14
    )


def test_return_types():
    assert isinstance(steady_lift_slope(0.5), float)
    assert steady_lift_slope([[0.1, 2.0]]).shape == (1, 2)


@pytest.mark.parametrize("mach", [1.0, -0.1, np.nan, np.inf])
def test_steady_lift_slope_bad_mach_raises(mach):
    with pytest.raises(ValueError, match="mach"):
        steady_lift_slope(mach)


def test_regime_errors():
    with pytest.raises(ValueError, match="mach"):
        prandtl_glauert_lift_slope(1.0)
    with pytest.raises(ValueError, match="mach"):
        prandtl_glauert_lift_slope(-0.5)
    with pytest.raises(ValueError, match="mach"):
        ackeret_lift_slope(1.0)
    with pytest.raises(ValueError, match="mach"):
        ackeret_lift_slope(0.5)
    with pytest.raises(ValueError, match="mach"):
        piston_step_lift(0.0)
    with pytest.raises(ValueError, match="mach"):
        piston_pressure_jump(0.1, -1.0)
    with pytest.raises(ValueError, match="normal_velocity_ratio"):
        piston_pressure_jump(np.nan, 2.0)
    with pytest.raises(ValueError, match="mach"):
        steady_lift_slope([0.5, 1.0])
