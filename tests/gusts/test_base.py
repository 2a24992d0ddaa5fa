"""Tests of the GustField contract (gustenv/gusts/base.py) on every gust type."""

import pickle

import numpy as np
import pytest

from gustenv.gusts import (
    GustField,
    GustSum,
    OneMinusCosineGust,
    SharpEdgedGust,
    SinusoidalGust,
)

DISTANCES = np.linspace(-60.0, 60.0, 481)


def test_profile_keeps_the_shape_and_returns_floats_for_scalars(any_gust):
    grid = np.linspace(-60.0, 60.0, 60).reshape(3, 4, 5)
    assert any_gust.profile(grid).shape == grid.shape
    assert isinstance(any_gust.profile(1.25), float)
    assert np.all(np.isfinite(any_gust.profile(DISTANCES)))


def test_upwash_broadcasts_x_against_t(any_gust):
    x = np.linspace(-0.5, 1.0, 7)  # preview points ahead of the LE and the chord
    t = np.linspace(0.0, 0.4, 5)[:, None]
    airspeed = 40.0
    w = any_gust.upwash(x, t, airspeed)
    assert w.shape == (5, 7)
    # definition: w_g(x, t) = w(U t - x)
    np.testing.assert_array_equal(w, any_gust.profile(airspeed * t - x))


def test_field_is_frozen_in_the_air(any_gust):
    # convection: what is at x at time t is at x + U dt at time t + dt
    airspeed, dt = 25.0, 0.0375
    x = np.linspace(-1.0, 2.0, 31)
    t = np.linspace(0.0, 1.5, 41)[:, None]
    np.testing.assert_allclose(
        any_gust.upwash(x + airspeed * dt, t + dt, airspeed),
        any_gust.upwash(x, t, airspeed),
        rtol=1e-12,
        atol=1e-12,  # round-off in U t - x only; the sharp edge sits exactly on grid points
    )


def test_pickle_round_trip(any_gust):
    clone = pickle.loads(pickle.dumps(any_gust))
    assert type(clone) is type(any_gust)
    np.testing.assert_array_equal(clone.profile(DISTANCES), any_gust.profile(DISTANCES))
    assert clone.extent == any_gust.extent


def test_extent_bounds_the_support(any_gust):
    end = any_gust.extent
    if end is None:
        return
    beyond = end + np.linspace(1e-9, 100.0, 200)
    np.testing.assert_array_equal(any_gust.profile(beyond), 0.0)


def test_duration_is_the_time_for_the_end_to_pass_a_point():
    gust = OneMinusCosineGust(gradient=10.0, amplitude=1.0, onset=5.0)
    assert gust.extent == 25.0
    assert gust.duration(50.0) == pytest.approx(0.5)
    assert gust.duration(50.0, chord=2.0) == pytest.approx(27.0 / 50.0)
    assert SharpEdgedGust(1.0).duration(50.0) is None
    with pytest.raises(ValueError, match="airspeed must be > 0"):
        gust.duration(0.0)
    with pytest.raises(ValueError, match="chord must be >= 0"):
        gust.duration(10.0, chord=-1.0)


def test_sum_adds_profiles_and_flattens():
    a = OneMinusCosineGust(gradient=5.0, amplitude=2.0)
    b = SharpEdgedGust(amplitude=-1.0, onset=3.0)
    c = SinusoidalGust(amplitude=0.5, wavelength=4.0)
    total = (a + b) + c
    assert isinstance(total, GustSum)
    assert total.parts == (a, b, c)
    np.testing.assert_allclose(
        total.profile(DISTANCES),
        a.profile(DISTANCES) + b.profile(DISTANCES) + c.profile(DISTANCES),
    )
    assert sum([a, b, c]).parts == (a, b, c)
    assert sum([a]) is a


def test_sum_extent_is_the_latest_end_or_unbounded():
    a = OneMinusCosineGust(gradient=5.0, amplitude=2.0)
    b = OneMinusCosineGust(gradient=20.0, amplitude=1.0, onset=-10.0)
    assert (a + b).extent == 30.0
    assert (a + SharpEdgedGust(1.0)).extent is None


def test_sum_rejects_bad_parts():
    with pytest.raises(ValueError, match="parts must hold at least one"):
        GustSum(())
    with pytest.raises(ValueError, match="parts must hold GustField objects"):
        GustSum((SharpEdgedGust(1.0), 3.0))
    with pytest.raises(TypeError):
        SharpEdgedGust(1.0) + 1.0  # noqa: B018


def test_upwash_and_profile_validate_their_arguments():
    gust = SharpEdgedGust(1.0)
    with pytest.raises(ValueError, match="airspeed must be > 0"):
        gust.upwash(0.0, 0.0, -5.0)
    with pytest.raises(ValueError, match="airspeed must be finite"):
        gust.upwash(0.0, 0.0, np.nan)
    with pytest.raises(ValueError, match="distance must hold finite values"):
        gust.profile([0.0, np.inf])
    with pytest.raises(ValueError, match="distance must not be empty"):
        gust.profile([])
    with pytest.raises(ValueError, match="t must hold finite values"):
        gust.upwash(0.0, np.nan, 10.0)
    with pytest.raises(ValueError, match="x must not be empty"):
        gust.upwash([], 0.0, 10.0)


def test_gust_field_is_abstract():
    with pytest.raises(TypeError):
        GustField()  # type: ignore[abstract]
