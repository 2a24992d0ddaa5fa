"""Tests of the sharp-edged, 1-cos and sinusoidal gusts (gustenv/gusts/discrete.py)."""

import dataclasses
import math

import numpy as np
import pytest
from scipy import integrate

from gustenv.gusts import OneMinusCosineGust, SharpEdgedGust, SinusoidalGust
from gustenv.gusts.certification import cs25_design_gust_velocity


def test_sharp_edged_gust_is_a_step_at_the_onset():
    gust = SharpEdgedGust(amplitude=-3.0, onset=2.0)
    np.testing.assert_array_equal(gust.profile([-1.0, 1.999, 2.0, 50.0]), [0.0, 0.0, -3.0, -3.0])
    assert gust.extent is None
    # Kussner convention: the front reaches the LE at t = 0 and the point x at t = x / U
    kussner = SharpEdgedGust(amplitude=1.0)
    assert kussner.upwash(0.0, 0.0, 100.0) == 1.0
    assert kussner.upwash(0.5, 0.004, 100.0) == 0.0
    assert kussner.upwash(0.5, 0.005, 100.0) == 1.0


def test_one_minus_cosine_shape():
    h, u_ds, onset = 12.0, 4.0, 3.0
    gust = OneMinusCosineGust(gradient=h, amplitude=u_ds, onset=onset)
    assert gust.profile(onset + h) == pytest.approx(u_ds, rel=1e-15)  # peak at X - X0 = H
    assert gust.profile(onset) == 0.0
    assert gust.profile(onset + 2 * h) == pytest.approx(0.0, abs=1e-15)
    outside = np.r_[np.linspace(-50.0, onset - 1e-9, 50), np.linspace(onset + 2 * h + 1e-9, 99, 50)]
    np.testing.assert_array_equal(gust.profile(outside), 0.0)
    s = np.linspace(0.0, h, 17)
    np.testing.assert_allclose(gust.profile(onset + h - s), gust.profile(onset + h + s), atol=1e-14)
    assert gust.length == 2 * h
    assert gust.extent == onset + 2 * h


def test_one_minus_cosine_integral_is_amplitude_times_gradient():
    gust = OneMinusCosineGust(gradient=30.0, amplitude=7.0, onset=-5.0)
    area, _ = integrate.quad(gust.profile, -5.0, 55.0, epsabs=1e-12)
    assert area == pytest.approx(7.0 * 30.0, rel=1e-10)


def test_cs25_constructor_uses_the_design_gust_velocity():
    gust = OneMinusCosineGust.cs25(gradient=50.0, altitude=9000.0, flight_profile_alleviation=0.8)
    assert gust.gradient == 50.0
    assert gust.amplitude == pytest.approx(cs25_design_gust_velocity(50.0, 9000.0, 0.8))
    eas_gust = OneMinusCosineGust.cs25(
        50.0, altitude=9000.0, flight_profile_alleviation=0.8, eas=True
    )
    assert eas_gust.amplitude < gust.amplitude  # TAS > EAS at altitude
    # at sea level with H = 107 m and F_g = 1, U_ds = U_ref = 17.07 m/s
    assert OneMinusCosineGust.cs25(107.0).amplitude == pytest.approx(17.07, rel=1e-7)
    down = dataclasses.replace(gust, amplitude=-gust.amplitude)
    assert down.profile(50.0) == pytest.approx(-gust.amplitude)


@pytest.mark.parametrize("gradient", [8.99, 107.01, -10.0, math.nan])
def test_cs25_constructor_rejects_gradients_outside_9_to_107_m(gradient):
    with pytest.raises(ValueError, match=r"gradient must be"):
        OneMinusCosineGust.cs25(gradient)


def test_cs25_constructor_rejects_bad_alleviation_and_altitude():
    with pytest.raises(ValueError, match=r"flight_profile_alleviation must be in \(0, 1\]"):
        OneMinusCosineGust.cs25(30.0, flight_profile_alleviation=0.0)
    with pytest.raises(ValueError, match=r"altitude must be in \[0, 18288\] m"):
        OneMinusCosineGust.cs25(30.0, altitude=19000.0)


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        ({"gradient": -1.0, "amplitude": 1.0}, r"gradient must be > 0 m"),
        ({"gradient": 0.0, "amplitude": 1.0}, r"gradient must be > 0 m"),
        ({"gradient": 5.0, "amplitude": math.inf}, r"amplitude must be finite"),
        ({"gradient": 5.0, "amplitude": 1.0, "onset": math.nan}, r"onset must be finite"),
        ({"gradient": "5", "amplitude": 1.0}, r"gradient must be a finite real number"),
    ],
)
def test_one_minus_cosine_validation(kwargs, message):
    with pytest.raises(ValueError, match=message):
        OneMinusCosineGust(**kwargs)


def test_sharp_edged_validation():
    with pytest.raises(ValueError, match="amplitude must be finite"):
        SharpEdgedGust(math.nan)
    with pytest.raises(ValueError, match="onset must be finite"):
        SharpEdgedGust(1.0, onset=-math.inf)


def test_sinusoidal_wavelength_from_reduced_frequency():
    chord, k = 2.0, 0.25
    gust = SinusoidalGust.from_reduced_frequency(amplitude=1.0, reduced_frequency=k, chord=chord)
    # k = omega c / (2U) = pi c / lambda
    assert gust.wavelength == pytest.approx(math.pi * chord / k)
    assert gust.reduced_frequency(chord) == pytest.approx(k)
    # the reduced frequency of the signal seen at the leading edge, for any airspeed
    for airspeed in (10.0, 250.0):
        omega = gust.angular_frequency(airspeed)
        assert omega * chord / (2 * airspeed) == pytest.approx(k)


def test_sinusoidal_upwash_at_the_leading_edge():
    gust = SinusoidalGust(amplitude=2.0, wavelength=8.0, phase=0.4)
    airspeed = 16.0
    t = np.linspace(0.0, 3.0, 301)
    omega = 2 * math.pi * airspeed / 8.0
    np.testing.assert_allclose(
        gust.upwash(0.0, t, airspeed), 2.0 * np.sin(omega * t + 0.4), atol=1e-13
    )
    assert gust.extent is None
    # defined everywhere without an onset, periodic in X
    np.testing.assert_allclose(gust.profile(-3.0), gust.profile(-3.0 + 8.0), atol=1e-14)


def test_sinusoidal_with_onset_starts_at_the_onset():
    gust = SinusoidalGust(amplitude=2.0, wavelength=8.0, onset=5.0)
    np.testing.assert_array_equal(gust.profile(np.linspace(-10.0, 4.999, 20)), 0.0)
    assert gust.profile(5.0) == 0.0  # continuous start for zero phase
    assert gust.profile(7.0) == pytest.approx(2.0)  # a quarter wavelength in


@pytest.mark.parametrize(
    ("call", "message"),
    [
        (lambda: SinusoidalGust(1.0, 0.0), r"wavelength must be > 0 m"),
        (lambda: SinusoidalGust(1.0, -2.0), r"wavelength must be > 0 m"),
        (lambda: SinusoidalGust(math.nan, 2.0), r"amplitude must be finite"),
        (lambda: SinusoidalGust(1.0, 2.0, phase=math.inf), r"phase must be finite"),
        (lambda: SinusoidalGust(1.0, 2.0, onset=math.nan), r"onset must be finite"),
        (lambda: SinusoidalGust.from_reduced_frequency(1.0, 0.0, 1.0), r"reduced_frequency must"),
        (lambda: SinusoidalGust.from_reduced_frequency(1.0, 0.1, -1.0), r"chord must be > 0 m"),
        (lambda: SinusoidalGust(1.0, 2.0).reduced_frequency(0.0), r"chord must be > 0 m"),
        (lambda: SinusoidalGust(1.0, 2.0).angular_frequency(-3.0), r"airspeed must be > 0"),
    ],
)
def test_sinusoidal_validation(call, message):
    with pytest.raises(ValueError, match=message):
        call()


def test_gusts_are_frozen():
    with pytest.raises(dataclasses.FrozenInstanceError):
        OneMinusCosineGust(10.0, 1.0).gradient = 3.0  # type: ignore[misc]
