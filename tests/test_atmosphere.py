"""Tests of gustenv.atmosphere against the ISO 2533 / ICAO Doc 7488 standard atmosphere tables."""

import dataclasses
import math

import numpy as np
import pytest

from gustenv.atmosphere import (
    SEA_LEVEL_DENSITY,
    AtmosphereState,
    density,
    eas_to_tas,
    isa,
    speed_of_sound,
    tas_to_eas,
)

# ICAO Doc 7488 tabulated values; tolerances are the tables' printed precision.
TABLE = [
    # altitude [m], T [K], p [Pa], rho [kg/m^3], a [m/s]
    (0.0, 288.15, 101325.0, 1.225, 340.294),
    (11000.0, 216.65, 22632.0, 0.36392, 295.07),
    (20000.0, 216.65, 5474.9, 0.088035, 295.07),
]


@pytest.mark.parametrize(("altitude", "temperature", "pressure", "rho", "sound"), TABLE)
def test_isa_matches_the_standard_tables(altitude, temperature, pressure, rho, sound):
    state = isa(altitude)
    assert state.altitude == altitude
    assert state.temperature == pytest.approx(temperature, abs=1e-9)
    # printed to 5-6 significant digits in the tables
    assert state.pressure == pytest.approx(pressure, rel=2e-5)
    assert state.density == pytest.approx(rho, rel=2e-5)
    assert state.speed_of_sound == pytest.approx(sound, rel=2e-5)


def test_isa_troposphere_lapse_rate_and_isothermal_layer():
    # 1000 m below the tropopause the temperature is 6.5 K higher; above it it is constant
    assert isa(10000.0).temperature == pytest.approx(223.15, abs=1e-9)
    assert isa(15000.0).temperature == pytest.approx(216.65, abs=1e-9)
    # pressure continuous across 11 km, and the isothermal layer decays exponentially
    below, above = isa(11000.0 - 1e-6).pressure, isa(11000.0 + 1e-6).pressure
    assert below == pytest.approx(above, rel=1e-9)
    ratio = isa(16000.0).pressure / isa(11000.0).pressure
    assert ratio == pytest.approx(math.exp(-9.80665 * 5000.0 / (287.05287 * 216.65)), rel=1e-12)


def test_isa_is_vectorised_and_consistent_with_the_scalar_form():
    altitudes = np.array([[0.0, 5000.0], [11000.0, 18000.0]])
    state = isa(altitudes)
    assert state.density.shape == (2, 2)
    for index in np.ndindex(altitudes.shape):
        assert state.density[index] == pytest.approx(isa(altitudes[index]).density, rel=1e-14)
    assert isinstance(isa(1000.0).density, float)


def test_density_and_speed_of_sound_helpers():
    assert density(0.0) == pytest.approx(SEA_LEVEL_DENSITY)
    assert speed_of_sound(11000.0) == pytest.approx(isa(11000.0).speed_of_sound)
    # ideal gas: p = rho R T
    state = isa(7000.0)
    assert state.pressure == pytest.approx(state.density * 287.05287 * state.temperature)


def test_state_is_frozen():
    with pytest.raises(dataclasses.FrozenInstanceError):
        isa(0.0).temperature = 300.0  # type: ignore[misc]
    assert isinstance(isa(0.0), AtmosphereState)


def test_eas_tas_conversion():
    assert eas_to_tas(100.0, 0.0) == pytest.approx(100.0, rel=1e-7)
    tas = eas_to_tas(100.0, 11000.0)
    assert tas == pytest.approx(100.0 * math.sqrt(1.225 / 0.363918), rel=1e-5)
    assert tas_to_eas(tas, 11000.0) == pytest.approx(100.0, rel=1e-14)
    # signs (downward gust velocities) are kept, arrays broadcast
    np.testing.assert_allclose(
        eas_to_tas([-10.0, 10.0], 5000.0), np.array([-1.0, 1.0]) * eas_to_tas(10.0, 5000.0)
    )


@pytest.mark.parametrize("altitude", [-1.0, 20000.1, math.nan, math.inf, [0.0, 25000.0]])
def test_isa_rejects_altitudes_outside_the_model(altitude):
    with pytest.raises(ValueError, match=r"altitude must be .*\[0, 20000\] m"):
        isa(altitude)


def test_conversions_reject_bad_input():
    with pytest.raises(ValueError, match="altitude"):
        eas_to_tas(10.0, 30000.0)
    with pytest.raises(ValueError, match="eas"):
        eas_to_tas(math.nan, 0.0)
    with pytest.raises(ValueError, match="tas"):
        tas_to_eas(math.inf, 0.0)
    with pytest.raises(ValueError, match="altitude must not be empty"):
        isa([])
