"""Tests of the turbulence spectra (gustenv/gusts/spectra.py), formulas.md Sec. 8.2-8.3."""

import functools
import math

import numpy as np
import pytest
from scipy import integrate, signal

from gustenv.gusts import dryden_psd, dryden_shaping_filter, temporal_psd, von_karman_psd


@pytest.mark.parametrize(
    ("psd", "tolerance"),
    [
        # the rounded constant 1.339 (exactly 1.33904...) leaves the integral at 0.99999
        (von_karman_psd, 2e-5),
        (dryden_psd, 1e-8),
    ],
)
@pytest.mark.parametrize(("sigma", "length"), [(1.0, 762.0), (2.5, 533.4), (0.3, 1.0)])
def test_normalisation_integral_is_the_variance(psd, tolerance, sigma, length):
    def integrand(u):  # Omega = u / L spreads the knee to u ~ 1 for quad
        return psd(u / length, sigma, length) / length

    head, _ = integrate.quad(integrand, 0.0, 1.0, epsabs=0, epsrel=1e-12)
    tail, _ = integrate.quad(integrand, 1.0, np.inf, epsabs=0, epsrel=1e-12, limit=200)
    assert (head + tail) / sigma**2 == pytest.approx(1.0, abs=tolerance)


def test_von_karman_self_check_value():
    # formulas.md 8.2: normalised integral 0.99999 with L = 2500 ft
    length_ft = 2500.0
    value, _ = integrate.quad(lambda w: von_karman_psd(w, 1.0, length_ft), 0, np.inf, limit=400)
    assert round(value, 5) == 0.99999


def test_low_and_high_frequency_limits():
    sigma, length = 2.0, 300.0
    # Phi(0) = sigma^2 L / pi for both
    assert von_karman_psd(0.0, sigma, length) == pytest.approx(sigma**2 * length / math.pi)
    assert dryden_psd(0.0, sigma, length) == pytest.approx(sigma**2 * length / math.pi)
    # inertial range: von Karman falls as Omega^(-5/3), Dryden as Omega^(-2)
    omega = np.array([1e3, 1e4]) / length
    slope_vk = np.diff(np.log(von_karman_psd(omega, sigma, length))) / np.log(10.0)
    slope_dr = np.diff(np.log(dryden_psd(omega, sigma, length))) / np.log(10.0)
    assert slope_vk[0] == pytest.approx(-5 / 3, abs=1e-4)
    assert slope_dr[0] == pytest.approx(-2.0, abs=1e-5)


def test_dryden_shaping_filter_is_exact():
    sigma, length, airspeed = 1.7, 533.4, 120.0
    system = dryden_shaping_filter(sigma, length, airspeed)
    omega = np.geomspace(1e-3, 1e3, 61)
    _, response = signal.freqresp(system, omega)
    target = temporal_psd(
        functools.partial(dryden_psd, intensity=sigma, length_scale=length), omega, airspeed
    )
    np.testing.assert_allclose(np.abs(response) ** 2, target, rtol=1e-12)


def test_temporal_psd_conserves_the_variance():
    psd = functools.partial(von_karman_psd, intensity=1.0, length_scale=762.0)
    omega = np.linspace(0.0, 5.0, 11)
    np.testing.assert_allclose(temporal_psd(psd, omega, 200.0), psd(omega / 200.0) / 200.0)


@pytest.mark.parametrize("psd", [von_karman_psd, dryden_psd])
def test_validation(psd):
    with pytest.raises(ValueError, match=r"spatial_frequency must be in \[0, inf\] rad/m"):
        psd(-1.0, 1.0, 100.0)
    with pytest.raises(ValueError, match="spatial_frequency must hold finite values"):
        psd([0.0, math.nan], 1.0, 100.0)
    with pytest.raises(ValueError, match="intensity must be >= 0 m/s"):
        psd(1.0, -1.0, 100.0)
    with pytest.raises(ValueError, match="length_scale must be > 0 m"):
        psd(1.0, 1.0, 0.0)
    with pytest.raises(ValueError, match="spatial_frequency must not be empty"):
        psd([], 1.0, 1.0)


def test_filter_and_temporal_validation():
    with pytest.raises(ValueError, match="airspeed must be > 0"):
        dryden_shaping_filter(1.0, 100.0, 0.0)
    with pytest.raises(ValueError, match="angular_frequency must be in"):
        temporal_psd(lambda w: w, -1.0, 10.0)
