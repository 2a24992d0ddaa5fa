"""Benchmark suites: stated parameters, CS-25 amplitude law, episode lengths, reproducibility."""

import itertools
import math
from dataclasses import replace

import numpy as np
import pytest

from gustenv.atmosphere import eas_to_tas
from gustenv.benchmark import suites
from gustenv.benchmark.suites import (
    BENCHMARK_ALTITUDE,
    DECAY_CHORDS,
    SUITES,
    episode_duration,
    make_suite,
)
from gustenv.envs import GustEnvConfig
from gustenv.gusts import cs25_design_gust_velocity, cs25_turbulence_intensity


def _covers(case, distance, decay=DECAY_CHORDS):
    """The episode lasts the gust passage plus the decay, to within one control step."""
    cfg = case.config
    needed = (distance / cfg.chord + decay) * cfg.flight.seconds_per_chord
    return needed - 1e-9 <= case.duration < needed + cfg.control_dt + 1e-9


def test_suite_names_and_sizes():
    sizes = {name: len(make_suite(name)) for name in SUITES}
    assert sizes == {
        "cs25-1cos": 18,
        "von-karman": 5,
        "sharp-edged": 6,
        "vortex": 4,
        "smoke": 2,
        "aeroelastic-cs25": 18,
        "aeroelastic-von-karman": 5,
        "flutter-suppression": 3,
        "robustness": 79,
        "aeroelastic-smoke": 1,
        "flutter-smoke": 1,
    }
    for name in SUITES:
        names = [c.name for c in make_suite(name)]
        assert len(set(names)) == len(names), name


def test_cs25_parameters_and_common_settings():
    cases = make_suite("cs25-1cos")
    grid = {(c.mach, c.gradient) for c in cases}
    assert grid == set(itertools.product((0.3, 0.5, 0.7), (9.0, 20.0, 35.0, 50.0, 75.0, 107.0)))
    default = GustEnvConfig()
    for case in cases:
        cfg = case.config
        assert case.family == "1cos"
        assert cfg.chord == 2.0 and cfg.altitude == BENCHMARK_ALTITUDE == 5000.0
        assert cfg.fidelity == "rom" and cfg.actuator == "flap"
        assert cfg.flap_limit_deg == default.flap_limit_deg
        assert cfg.flap_rate_limit_deg == default.flap_rate_limit_deg
        # the gust starts at the env's onset, ahead of the furthest preview sensor
        assert case.gust.onset == cfg.gust_onset
        assert cfg.gust_onset > max(cfg.preview_distances) * cfg.chord
        assert case.gust.gradient == case.gradient
        assert _covers(case, cfg.gust_onset + 2.0 * case.gradient)


def test_cs25_amplitude_law():
    cases = make_suite("cs25-1cos")
    # U_ref at 5000 m by hand: linear between 13.41 m/s (4572 m) and 6.36 m/s (18288 m), EAS
    u_ref = 13.41 + (6.36 - 13.41) * (5000.0 - 4572.0) / (18288.0 - 4572.0)
    for case in cases:
        expected = float(eas_to_tas(u_ref * (case.gradient / 107.0) ** (1.0 / 6.0), 5000.0))
        # rtol: only rounding differs between the two evaluations
        assert case.amplitude == pytest.approx(expected, rel=1e-12)
        assert case.gust.amplitude == pytest.approx(
            float(cs25_design_gust_velocity(case.gradient, 5000.0, 1.0)), rel=1e-12
        )
        assert case.amplitude > u_ref * (case.gradient / 107.0) ** (1.0 / 6.0)  # TAS > EAS
    # the amplitude depends on H only, not on the Mach number
    by_h = {}
    for case in cases:
        by_h.setdefault(case.gradient, set()).add(case.amplitude)
    assert all(len(v) == 1 for v in by_h.values())
    ratio = by_h[9.0].pop() / by_h[107.0].pop()
    assert ratio == pytest.approx((9.0 / 107.0) ** (1.0 / 6.0), rel=1e-12)


def test_von_karman_suite():
    cases = make_suite("von-karman")
    sigma = 0.2 * float(cs25_turbulence_intensity(5000.0))
    assert [c.seed for c in cases] == [301, 302, 303, 304, 305]
    for case in cases:
        assert case.mach == 0.5 and case.family == "vonkarman"
        assert case.gust.intensity == pytest.approx(sigma, rel=1e-12)
        assert case.gust.length_scale == 762.0
        # at least 60 s scored after the burn-in (CS-25.341(b) spectra need long records),
        # and the record covers the whole episode
        assert case.burn_in == 5.0
        assert abs(case.duration - 65.0) <= case.config.control_dt
        flown = case.duration * case.config.flight.airspeed
        assert case.gust.record_length >= flown
    # seeded: a second build gives the same records; different seeds differ
    again = make_suite("von-karman")
    x = np.linspace(0.0, 100.0, 257)
    np.testing.assert_array_equal(cases[0].gust.profile(x), again[0].gust.profile(x))
    assert not np.allclose(cases[0].gust.profile(x), cases[1].gust.profile(x))


def test_sharp_edged_and_vortex_suites():
    sharp = make_suite("sharp-edged")
    assert {(c.mach, c.amplitude) for c in sharp} == set(
        itertools.product((0.3, 0.5, 0.7), (5.0, 10.0))
    )
    for case in sharp:
        assert case.gust.onset == case.config.gust_onset
        assert _covers(case, case.config.gust_onset)
    vortex = make_suite("vortex")
    assert [c.miss_distance for c in vortex] == [0.25, 0.5, 1.0, 2.0]
    for case in vortex:
        assert case.mach == 0.5
        g = case.gust
        assert g.miss_distance == case.miss_distance * case.config.chord
        assert g.onset > case.config.gust_onset
        # peak upwash of the Scully vortex, at |x - x_v| = sqrt(z^2 + r_c^2): 10 m/s
        x = np.linspace(g.onset - 3 * g.peak_offsets, g.onset + 3 * g.peak_offsets, 20001)
        assert np.max(np.abs(g.profile(x))) == pytest.approx(10.0, rel=1e-6)


def test_suites_are_reproducible():
    for name in SUITES:
        assert make_suite(name) == make_suite(name), name


def test_overrides_and_fidelity():
    full = make_suite("cs25-1cos", fidelity="full")
    assert all(c.config.fidelity == "full" for c in full)
    flap_pitch = make_suite("smoke", {"actuator": "flap+pitch", "altitude": 3000.0})
    assert all(c.config.actuator == "flap+pitch" for c in flap_pitch)
    # the CS-25 amplitude follows the altitude of the configuration
    assert flap_pitch[0].amplitude == pytest.approx(
        float(cs25_design_gust_velocity(9.0, 3000.0)), rel=1e-12
    )
    with pytest.raises(ValueError, match="mach"):
        make_suite("cs25-1cos", {"mach": 0.6})
    with pytest.raises(ValueError, match="episode"):
        make_suite("cs25-1cos", {"episode_steps": 10})
    with pytest.raises(ValueError, match="unknown GustEnvConfig field"):
        make_suite("smoke", {"flap": 1})
    with pytest.raises(ValueError, match="suite must be one of"):
        make_suite("nope")


def test_episode_duration_is_capped():
    cfg = replace(GustEnvConfig(), chord=0.1)
    assert episode_duration(cfg, 1e4) == pytest.approx(
        suites.MAX_EPISODE_CHORDS * cfg.flight.seconds_per_chord
    )
    assert episode_duration(cfg, 0.0) == pytest.approx(DECAY_CHORDS * cfg.flight.seconds_per_chord)
    assert math.isclose(episode_duration(cfg, 1.0, decay_chords=0.0), 1.0 / cfg.flight.airspeed)
