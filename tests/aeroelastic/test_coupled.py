"""Coupled marching of the section on the UVLM: monolithic, exact for the linear system, stable
at low mass ratio and large steps, and the coupled ROM against it."""

import math

import numpy as np
import pytest

from gustenv.aeroelastic import CoupledSection, TypicalSection
from gustenv.aeroelastic.rom import aero_spec, coupled_rom
from gustenv.gusts import OneMinusCosineGust
from gustenv.gusts.sampling import boundary_cells
from gustenv.kinematics import Actuator
from gustenv.rom import load
from gustenv.rom.model import boundary_incidence
from gustenv.solver import CompressibleUVLM

TEXTBOOK = TypicalSection(20.0, -0.2, 0.1, math.sqrt(0.24), 0.4)


@pytest.mark.parametrize("mach", [0.5, 1.5])
def test_coupled_step_satisfies_the_boundary_condition_it_solves(mach):
    # replaying the step on an uncoupled solver with the incidence the coupled step implied
    # (known part + the motion caused by this step's own loads) gives the same loads
    rng = np.random.default_rng(0)
    n = 20
    a, b = CompressibleUVLM(mach, n, 0.05), CompressibleUVLM(mach, n, 0.05)
    gain = rng.standard_normal((n, 2)) * 0.05
    functional = rng.standard_normal((2, n)) / n
    for _ in range(12):
        inc = rng.standard_normal(n) * 0.01
        got = b.step_coupled(inc, gain, functional)
        want = a.step(inc + gain @ (functional @ got.dcp))
        np.testing.assert_allclose(got.dcp, want.dcp, rtol=1e-12, atol=1e-14)


@pytest.mark.parametrize("dt", [0.0125, 0.05, 0.1])
def test_stable_at_low_mass_ratio_for_any_step(dt):
    # mu = 1: the fluid's added mass exceeds the section's; a staggered explicit coupling
    # diverges within a few steps there, the monolithic step does not (well below flutter)
    sec = TypicalSection(1.0, -0.2, 0.1, math.sqrt(0.24), 0.4)
    sim = CoupledSection(sec, mach=0.3, speed_index=0.5, n_panels=20, dt=dt)
    out = sim.run(int(round(40.0 / dt)), state=[0.0, 0.01, 0.0, 0.0])
    alpha = out["state"][:, 1]
    assert np.all(np.isfinite(alpha))
    assert np.max(np.abs(alpha[-int(round(5.0 / dt)) :])) < 0.2 * 0.01


def _flap_boundaries(spec, steps, seed, q=4):
    # random commands held over control periods of q solver steps, rate limit and lag active
    rng = np.random.default_rng(seed)
    period = q * spec.dt
    act = Actuator(0.1, 0.3 / period, 2 * period)
    p, out = 0.0, [0.0]
    for c in rng.uniform(-1, 1, steps // q):
        for _ in range(q):
            p = act.step(p, c * 0.1, spec.dt).position
            out.append(p)
    return np.array(out)


@pytest.mark.parametrize("mach, v", [(0.5, 1.5), (1.5, 3.0)])
@pytest.mark.parametrize("excitation", ["1cos", "flap"])
def test_coupled_rom_against_coupled_marching(mach, v, excitation):
    spec = aero_spec(TEXTBOOK, mach)  # sampled at the solver step
    aero = load(spec, progress=False)
    q, k_samples = 4, 400  # lifted to a control period of 4 solver steps
    model = coupled_rom(TEXTBOOK, aero, v).lifted(q)
    steps = k_samples * q
    e = np.zeros((k_samples, model.system.B.shape[1]))
    if excitation == "1cos":
        gust = OneMinusCosineGust(gradient=2.0, amplitude=0.01, onset=1.0)
        values = boundary_cells(gust, 1.0, spec.dt, steps + 1)
        channel = "gust"
    else:
        values = _flap_boundaries(spec, steps, seed=4, q=q)
        channel = "flap"
    e[:, model.input_slice(channel)] = values[1:].reshape(k_samples, q)
    rom = model.simulate(e)
    sim = CoupledSection(TEXTBOOK, mach, v, spec.n_panels, spec.dt, hinge=spec.hinge)
    full = sim.run(steps, incidence=boundary_incidence(spec, channel, values))
    ends = full["state"][q::q]
    for name, col in (("xi", 0), ("alpha", 1)):
        r, f = rom[:, model.output_index(name)], ends[:, col]
        err = np.max(np.abs(r - f)) / np.max(np.abs(f))
        # the bound is 1 % of the peak; achieved 0.02 % (M = 0.5) to 0.12 % (M = 1.5)
        assert err < 0.01 / 3, (name, err)


@pytest.mark.parametrize("mach", [0.5, 1.5])
def test_unchecked_steps_are_the_checked_step_bit_for_bit(mach):
    # the env's path (step_unchecked for the loads it reads, advance_unchecked for the others)
    # moves the section and the solver exactly as step does, whatever the mix of the two
    rng = np.random.default_rng(3)
    sims = [CoupledSection(TEXTBOOK, mach, 1.0, n_panels=20, dt=0.05, hinge=0.75) for _ in "ab"]
    for k in range(40):
        inc = rng.standard_normal(20) * 0.01
        ref = sims[0].step(inc)
        if k % 3:
            sims[1].advance_unchecked(inc)
        else:
            loads = sims[1].step_unchecked(inc)
            assert (loads.cl, loads.cm_le, loads.cm_c4, loads.ch) == (
                ref.loads.cl, ref.loads.cm_le, ref.loads.cm_c4, ref.loads.ch
            )  # fmt: skip
            np.testing.assert_array_equal(loads.dcp, ref.loads.dcp)
        np.testing.assert_array_equal(sims[1].state, ref.state)
        np.testing.assert_array_equal(sims[1].force, ref.force)
    np.testing.assert_array_equal(sims[1].solver._mu, sims[0].solver._mu)


def test_advance_coupled_returns_the_lift_and_moment_of_the_step():
    rng = np.random.default_rng(4)
    n = 20
    gain = rng.standard_normal((n, 2)) * 0.05
    functional = rng.standard_normal((2, n)) / n
    a, b = CompressibleUVLM(0.5, n, 0.05), CompressibleUVLM(0.5, n, 0.05)
    b.set_coupling(gain, functional)
    for _ in range(20):
        inc = rng.standard_normal(n) * 0.01
        want = a.step_coupled(inc, gain, functional)
        assert b.advance_coupled_unchecked(inc) == (want.cl, want.cm_le)
    with pytest.raises(ValueError, match="overflow"):
        b.advance_coupled_unchecked(np.full(n, 1e308))
    assert b.step_count == 20  # the failed step is not committed
