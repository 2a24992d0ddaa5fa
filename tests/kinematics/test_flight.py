"""FlightCondition: derived scales, the incompressible path, validation."""

import dataclasses
import math

import pytest

from gustenv.atmosphere import isa
from gustenv.kinematics import FlightCondition


def test_derived_quantities_from_isa():
    fc = FlightCondition(mach=0.5, chord=2.0, altitude=5000.0)
    a = isa(5000.0).speed_of_sound
    assert fc.sound_speed == pytest.approx(a)
    assert fc.airspeed == pytest.approx(0.5 * a)
    assert fc.seconds_per_chord == pytest.approx(2.0 / (0.5 * a))
    assert fc.density == pytest.approx(isa(5000.0).density)
    assert fc.dynamic_pressure == pytest.approx(0.5 * isa(5000.0).density * (0.5 * a) ** 2)
    # the non-dimensionalisation written out: s = U t / c, rate * c / U, k = omega c / (2 U)
    assert fc.chords_traveled(fc.seconds(3.0)) == pytest.approx(3.0)
    assert fc.nondimensional_rate(1.0) == pytest.approx(2.0 / fc.airspeed)
    assert fc.reduced_frequency(10.0) == pytest.approx(10.0 * 2.0 / (2 * fc.airspeed))
    assert fc.lift_per_span(0.5) == pytest.approx(fc.dynamic_pressure * 2.0 * 0.5)
    assert fc.moment_per_span(0.1) == pytest.approx(fc.dynamic_pressure * 4.0 * 0.1)


def test_sea_level_default_and_speed_of_sound_override():
    assert FlightCondition(0.3, 1.0).sound_speed == pytest.approx(isa(0.0).speed_of_sound)
    fc = FlightCondition(0.8, 1.0, altitude=3000.0, speed_of_sound=300.0)
    assert fc.airspeed == pytest.approx(240.0)
    assert fc.density == pytest.approx(isa(3000.0).density)


def test_incompressible_needs_airspeed():
    fc = FlightCondition(mach=0.0, chord=2.0, airspeed=50.0)
    assert fc.incompressible and fc.seconds_per_chord == pytest.approx(0.04)
    with pytest.raises(ValueError, match="airspeed must be given"):
        FlightCondition(mach=0.0, chord=2.0)


def test_airspeed_is_checked_against_mach_never_drifts():
    fc = FlightCondition(0.5, 2.0, altitude=5000.0)
    assert FlightCondition(0.5, 2.0, altitude=5000.0, airspeed=fc.airspeed) == fc
    with pytest.raises(ValueError, match="inconsistent"):
        FlightCondition(0.5, 2.0, airspeed=100.0)
    with pytest.raises(ValueError, match="inconsistent"):
        dataclasses.replace(fc, mach=0.6)
    assert dataclasses.replace(fc, mach=0.6, airspeed=None).airspeed == pytest.approx(
        1.2 * fc.airspeed
    )


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        (dict(mach=-0.1, chord=1.0), "mach"),
        (dict(mach=1.0, chord=1.0), "transonic"),
        (dict(mach=math.nan, chord=1.0), "mach"),
        (dict(mach=0.5, chord=0.0), "chord"),
        (dict(mach=0.5, chord=1.0, altitude=25000.0), "altitude"),
        (dict(mach=0.5, chord=1.0, speed_of_sound=-1.0), "speed_of_sound"),
        (dict(mach=0.0, chord=1.0, airspeed=-5.0), "airspeed"),
    ],
)
def test_errors_name_the_field(kwargs, match):
    with pytest.raises(ValueError, match=match):
        FlightCondition(**kwargs)


def test_invariance_equal_reduced_time_for_any_chord():
    # same Mach and atmosphere: the time per chord scales with the chord
    a = FlightCondition(0.5, 1.0, altitude=1000.0)
    b = FlightCondition(0.5, 3.0, altitude=1000.0)
    assert b.seconds_per_chord == pytest.approx(3.0 * a.seconds_per_chord)
    assert b.chords_traveled(3.0) == pytest.approx(a.chords_traveled(1.0))
