"""Kernels: incompressible limit, sign convention, wave-front support."""

import numpy as np
import pytest

from gustenv.solver.kernels import (
    bound_vortex_downwash,
    free_vortex_downwash,
    piston_self_downwash,
    supersonic_local_factor,
)


def test_bound_kernel_is_biot_savart_at_mach_zero():
    dx = np.array([-0.3, -0.01, 0.02, 0.7])
    w = bound_vortex_downwash(dx, 0.37, 0.0)
    np.testing.assert_array_equal(w, -1.0 / (2 * np.pi * dx))


def test_clockwise_vortex_gives_downwash_behind():
    # clockwise-positive circulation: downwash (w < 0) behind, upwash ahead
    assert bound_vortex_downwash(0.1, 5.0, 0.3) < 0
    assert bound_vortex_downwash(-0.1, 5.0, 0.3) > 0


def test_free_kernel_centred_on_convected_vortex():
    # at M = 0 the free vortex at x0 + age acts like a bound vortex there
    age, dx = 0.4, np.array([-0.5, 0.1, 0.9])
    np.testing.assert_allclose(
        free_vortex_downwash(dx, age, 0.0), bound_vortex_downwash(dx - age, 1.0, 0.0)
    )


@pytest.mark.parametrize("mach", [0.5, 2.0])
def test_zero_outside_the_acoustic_circle(mach):
    age = 0.2
    radius = age / mach
    centre = age
    outside = np.array([centre - 1.01 * radius, centre + 1.01 * radius])
    inside = np.array([centre - 0.9 * radius, centre + 0.9 * radius])
    inside = inside[np.abs(inside) > 1e-12]
    assert np.all(bound_vortex_downwash(outside, age, mach) == 0.0)
    assert np.all(bound_vortex_downwash(inside, age, mach) != 0.0)


def test_subsonic_kernel_tends_to_prandtl_glauert_vortex():
    # steady compressible vortex on the axis: w = -beta / (2 pi dx)
    mach, dx = 0.6, 0.3
    beta = np.sqrt(1 - mach**2)
    w = bound_vortex_downwash(dx, 1e7, mach)
    assert w == pytest.approx(-beta / (2 * np.pi * dx), rel=1e-6)


def test_piston_and_local_terms():
    assert piston_self_downwash(0.5, 0.01) == pytest.approx(-25.0)
    assert supersonic_local_factor(np.sqrt(5.0), 0.1) == pytest.approx(-10.0)
