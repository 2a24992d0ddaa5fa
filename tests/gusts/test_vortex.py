"""Tests of the convected vortex (gustenv/gusts/vortex.py).

The sign is checked against the velocity field of the complex potential of a counter-clockwise
point vortex, F = -i Gamma/(2 pi) ln(zeta - zeta_v), differentiated numerically.
"""

import math

import numpy as np
import pytest

from gustenv.gusts import ConvectedVortex


def potential(x, z, x_v, z_v, circulation):
    """Velocity potential phi = Re F of a point vortex at (x_v, z_v) [m^2/s]."""
    zeta = (x - x_v) + 1j * (z - z_v)
    return np.real(-1j * circulation / (2 * np.pi) * np.log(zeta))


def test_complex_potential_is_counter_clockwise_positive():
    # circulation = line integral of u . dl along a counter-clockwise circle around the vortex
    circulation, radius, h = 3.0, 0.7, 1e-6
    theta = np.linspace(0.0, 2 * np.pi, 2001)[:-1]
    x, z = radius * np.cos(theta), radius * np.sin(theta)
    u = (potential(x + h, z, 0, 0, circulation) - potential(x - h, z, 0, 0, circulation)) / (2 * h)
    w = (potential(x, z + h, 0, 0, circulation) - potential(x, z - h, 0, 0, circulation)) / (2 * h)
    # the branch cut of ln lies on the negative real axis; drop the two points next to it
    keep = np.abs(np.abs(theta) - np.pi) > 0.01
    dl = 2 * np.pi * radius / theta.size
    integrand = (-u * np.sin(theta) + w * np.cos(theta)) * dl
    assert np.sum(integrand[keep]) * theta.size / keep.sum() == pytest.approx(circulation, rel=1e-6)


@pytest.mark.parametrize("miss_distance", [0.4, -0.4])
def test_sign_matches_the_complex_potential(miss_distance):
    circulation, onset, airspeed = 5.0, 2.0, 50.0
    vortex = ConvectedVortex(circulation=circulation, miss_distance=miss_distance, onset=onset)
    x = np.linspace(-3.0, 3.0, 61)
    h = 1e-6
    for t in (0.0, 0.02, 0.05):
        x_v = airspeed * t - onset
        w_potential = (
            potential(x, h, x_v, miss_distance, circulation)
            - potential(x, -h, x_v, miss_distance, circulation)
        ) / (2 * h)
        np.testing.assert_allclose(vortex.upwash(x, t, airspeed), w_potential, atol=1e-7)
        assert vortex.position(t, airspeed) == pytest.approx(x_v)
    # counter-clockwise: upwash downstream of (behind) the vortex, downwash upstream
    assert vortex.upwash(1.0, 0.0, airspeed) > 0.0  # the LE region is downstream at t = 0
    assert vortex.upwash(-3.0, 0.0, airspeed) < 0.0


def test_extrema_at_plus_minus_the_miss_distance():
    circulation, miss = 4.0, 0.3
    vortex = ConvectedVortex(circulation=circulation, miss_distance=miss, onset=0.0)
    # x - x_v = onset - X; on a fine grid of x - x_v
    offset = np.linspace(-3.0, 3.0, 600001)
    w = vortex.profile(-offset)
    assert offset[np.argmax(w)] == pytest.approx(miss, abs=2e-5)
    assert offset[np.argmin(w)] == pytest.approx(-miss, abs=2e-5)
    assert w.max() == pytest.approx(circulation / (4 * math.pi * miss), rel=1e-9)
    np.testing.assert_allclose(w, -w[::-1], atol=1e-13)  # antisymmetric (round-off in linspace)
    assert vortex.peak_offsets == miss


def test_scully_core_moves_the_extrema_out_and_lowers_them():
    circulation, miss, core = 4.0, 0.3, 0.4
    vortex = ConvectedVortex(circulation, miss, core_radius=core)
    offset = np.linspace(0.0, 3.0, 300001)
    w = vortex.profile(-offset)
    peak = math.hypot(miss, core)
    assert vortex.peak_offsets == pytest.approx(peak)
    assert offset[np.argmax(w)] == pytest.approx(peak, abs=2e-5)
    assert w.max() == pytest.approx(circulation / (4 * math.pi * peak), rel=1e-9)


@pytest.mark.parametrize("core_model", ["scully", "lamb_oseen"])
def test_cores_tend_to_the_point_vortex(core_model):
    point = ConvectedVortex(2.0, 0.5, onset=1.0)
    cored = ConvectedVortex(2.0, 0.5, onset=1.0, core_radius=0.05, core_model=core_model)
    far = np.array([-40.0, -20.0, 20.0, 40.0])
    np.testing.assert_allclose(cored.profile(far), point.profile(far), rtol=1e-5)
    tiny = ConvectedVortex(2.0, 0.5, onset=1.0, core_radius=1e-9, core_model=core_model)
    grid = np.linspace(-5, 5, 101)
    np.testing.assert_allclose(tiny.profile(grid), point.profile(grid), rtol=1e-9, atol=1e-12)


def test_lamb_oseen_core_is_solid_body_near_the_centre():
    # v_theta -> Gamma r / (2 pi r_c^2) for r << r_c, so w -> Gamma dx / (2 pi r_c^2)
    vortex = ConvectedVortex(2.0, 1e-4, core_radius=1.0, core_model="lamb_oseen")
    dx = 1e-3
    assert vortex.profile(-dx) == pytest.approx(2.0 * dx / (2 * math.pi), rel=1e-5)


def test_upwash_is_zero_under_the_vortex_and_it_convects():
    vortex = ConvectedVortex(3.0, 0.2, onset=4.0, core_radius=0.1)
    airspeed = 80.0
    t = np.linspace(0.0, 0.1, 11)
    np.testing.assert_allclose(
        vortex.upwash(vortex.position(t, airspeed), t, airspeed), 0.0, atol=1e-12
    )
    assert vortex.extent is None


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        ({"miss_distance": 0.0}, r"miss_distance must be nonzero"),
        ({"miss_distance": math.nan}, r"miss_distance must be finite"),
        ({"circulation": math.inf}, r"circulation must be finite"),
        ({"onset": math.nan}, r"onset must be finite"),
        ({"core_radius": -0.1}, r"core_radius must be >= 0 m"),
        ({"core_model": "rankine"}, r"core_model must be one of"),
    ],
)
def test_validation(kwargs, message):
    arguments = {"circulation": 1.0, "miss_distance": 0.5} | kwargs
    with pytest.raises(ValueError, match=message):
        ConvectedVortex(**arguments)
