"""The identified model against the full solver on inputs it was not identified on."""

import numpy as np
import pytest

from gustenv import reference as ref
from gustenv.rom import INPUTS, RomSpec, identify, load
from gustenv.rom.check import frequency_response, solver_incidence, time_error
from gustenv.validation.checks import harmonic_amplitude


@pytest.fixture(scope="module", params=[0.6, 1.5])
def model(request):
    return identify(RomSpec(mach=request.param))


def one_minus_cosine_gust(k_samples, length_samples, amplitude=0.01):
    k = np.arange(k_samples)
    u = np.zeros((k_samples, len(INPUTS)))
    g = np.where(k < length_samples, 0.5 * (1 - np.cos(2 * np.pi * k / length_samples)), 0.0)
    u[:, INPUTS.index("gust")] = amplitude * g
    return u


def random_flap(k_samples, sample_time, seed=0):
    rng = np.random.default_rng(seed)
    f = np.repeat(rng.uniform(-1, 1, k_samples // 5 + 1), 5)[:k_samples] * 0.05
    u = np.zeros((k_samples, len(INPUTS)))
    u[:, INPUTS.index("flap")] = f
    u[1:, INPUTS.index("flap_rate")] = np.diff(f) / sample_time
    return u


def test_stable_with_exact_steady_gain(model):
    a = model.system.A
    assert np.max(np.abs(np.linalg.eigvals(a))) < 1.0
    gain = model.system.D + model.system.C @ np.linalg.solve(np.eye(a.shape[0]) - a, model.system.B)
    np.testing.assert_allclose(gain, model.steady_gain, rtol=1e-9, atol=1e-12)
    mach = model.spec.mach
    slope = ref.prandtl_glauert_lift_slope(mach) if mach < 1 else ref.ackeret_lift_slope(mach)
    # the scheme's steady flat-plate lift is exactly 2 pi/beta (4/beta) at any n
    assert gain[0, INPUTS.index("alpha")] == pytest.approx(slope, rel=1e-9)
    assert model.error <= model.spec.error_target


def test_held_out_inputs_within_one_percent_of_peak(model):
    T = model.spec.sample_time
    for u in (one_minus_cosine_gust(300, 45), random_flap(300, T)):
        err = time_error(model, u)
        assert np.all(err[:3] < 0.01), err


def test_frequency_response_matches_the_solver(model):
    spec = model.spec
    T = spec.sample_time
    sol = spec.solver()
    for k in (0.2, 1.0):
        omega = 2 * k
        n = int(np.ceil(4 * 2 * np.pi / omega / T))
        u = np.zeros((n, len(INPUTS)))
        u[:, INPUTS.index("alpha")] = np.cos(omega * T * np.arange(n))
        res = sol.run(solver_incidence(model, u))
        s = (np.arange(n)) * T
        cl = res.cl[spec.steps_per_sample - 1 :: spec.steps_per_sample]
        full = harmonic_amplitude(s, cl, omega, s[-1] - 2 * np.pi / omega)
        rom = frequency_response(model, k, "alpha")[0, 0]
        assert abs(abs(rom) / abs(full) - 1) < 0.01
        assert abs(np.degrees(np.angle(rom / full))) < 1.0


def test_cache_round_trip_and_corruption(tmp_path):
    spec = RomSpec(mach=0.5, n_panels=20, dt=0.05, steps_per_sample=2, n_samples=200)
    m1 = load(spec, directory=tmp_path, progress=False)
    files = list(tmp_path.glob("rom-*.npz"))
    assert len(files) == 1
    m2 = load(spec, directory=tmp_path, progress=False)
    np.testing.assert_array_equal(m1.system.A, m2.system.A)
    assert "cache_path" in m2.meta
    # corrupt the entry: it is detected and rebuilt, never used
    files[0].write_bytes(files[0].read_bytes()[:100])
    with pytest.warns(UserWarning, match="rebuilding"):
        m3 = load(spec, directory=tmp_path, progress=False)
    np.testing.assert_allclose(m3.system.A, m1.system.A)


def test_spec_validation():
    with pytest.raises(ValueError, match="taps"):
        RomSpec(mach=0.5, taps=(1.5,))
    with pytest.raises(ValueError, match="steps_per_sample"):
        RomSpec(mach=0.5, steps_per_sample=0)
