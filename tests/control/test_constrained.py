"""The receding-horizon (constrained) preview LQ: QP solver, actuator inverse, LQR equivalence,
and its effect on rate-limited gusts."""

import numpy as np
import pytest
import scipy.optimize as so

from gustenv.control import closed_loop, make_controller
from gustenv.control.constrained import command_for_increment, solve_qp
from gustenv.control.tuning import design_config, design_lqg
from gustenv.envs import GustEnvConfig
from gustenv.gusts import OneMinusCosineGust
from gustenv.kinematics.actuator import actuator_step_batch


@pytest.fixture(scope="module")
def config():
    return design_config(GustEnvConfig(mach=0.5))


@pytest.mark.parametrize("tau", [0.0, 0.005, 0.02, 0.2])
@pytest.mark.parametrize("fraction", [-1.0, -0.97, -0.3, 1e-4, 0.5, 0.9, 0.99, 1.0])
def test_command_for_increment_inverts_the_actuator(tau, fraction):
    rate, dt, p0 = np.radians(60.0), 0.00125, 0.01
    increment = fraction * rate * dt
    command = p0 + command_for_increment(increment, dt, rate, tau)
    end, _, _ = actuator_step_batch(
        np.array([[p0]]),
        np.array([[command]]),
        dt,
        np.array([1.0]),
        np.array([rate]),
        np.array([tau]),
    )
    assert end[0, 0] - p0 == pytest.approx(increment, rel=1e-9, abs=1e-15)


def test_solve_qp_matches_slsqp_on_random_problems():
    rng = np.random.default_rng(3)
    for _ in range(20):
        n = 8
        m = rng.normal(size=(n, n))
        hess = m @ m.T + 0.1 * np.eye(n)
        f = rng.normal(size=n) * 5.0
        cum = np.tril(np.ones((n, n)))
        g = np.vstack([np.eye(n), -np.eye(n), cum, -cum])
        h = np.concatenate([np.full(2 * n, 0.4), np.full(2 * n, 1.0)])
        x, ok = solve_qp(hess, f, g, h, np.zeros(n))
        assert ok
        assert np.all(g @ x <= h + 1e-10)
        ref = _slsqp(hess, f, g, h)
        cost = 0.5 * x @ hess @ x + f @ x
        assert cost <= ref.fun + 1e-8 * max(1.0, abs(ref.fun))
        np.testing.assert_allclose(x, ref.x, atol=1e-5)


def _slsqp(hess, f, g, h):
    return so.minimize(
        lambda v: 0.5 * v @ hess @ v + f @ v,
        np.zeros(f.size),
        jac=lambda v: hess @ v + f,
        constraints=[{"type": "ineq", "fun": lambda v: h - g @ v, "jac": lambda v: -g}],
        method="SLSQP",
        options={"ftol": 1e-14, "maxiter": 500},
    )


def test_solve_qp_unconstrained_optimum_is_returned_when_feasible():
    hess = np.diag([2.0, 4.0])
    f = np.array([-1.0, 2.0])
    g = np.vstack([np.eye(2), -np.eye(2)])
    x, ok = solve_qp(hess, f, g, np.full(4, 10.0), np.zeros(2))
    assert ok
    np.testing.assert_allclose(x, [0.5, -0.5])


def test_first_move_is_the_lqr_law_when_no_limit_is_active(config):
    ctrl = design_lqg(config)
    qp = ctrl.constrained
    rng = np.random.default_rng(0)
    for _ in range(5):
        z = rng.normal(size=ctrl.K.shape[1]) * 1e-4
        p0 = z[qp.sel.argmax(axis=1)]
        command, plan = qp.first_move(z, p0)
        assert np.all(np.abs(plan) < qp.rho)  # inactive
        np.testing.assert_allclose(command, -ctrl.K @ z, rtol=1e-8, atol=1e-14)


def test_plans_respect_the_limits(config):
    ctrl = design_lqg(config)
    qp = ctrl.constrained
    rng = np.random.default_rng(1)
    z = rng.normal(size=ctrl.K.shape[1]) * 0.5  # far beyond the limits
    p0 = np.array([0.1])
    _, plan = qp.first_move(z, p0)
    assert np.all(np.abs(plan) <= qp.rho * (1 + 1e-9))
    assert np.all(np.abs(p0 + np.cumsum(plan)) <= qp.pmax * (1 + 1e-9))


def test_constrained_lqg_beats_the_clipped_linear_law_on_rate_limited_gusts(config):
    # H = 9 and 20 m need more than the 60 deg/s flap rate at M = 0.5; H = 75 m does not
    gusts = [
        OneMinusCosineGust.cs25(h, altitude=config.altitude, onset=config.gust_onset)
        for h in (9.0, 20.0, 75.0)
    ]
    ref = np.max(np.abs(closed_loop(config, gusts, make_controller("zero", config))["cl"]), 0)
    red = {}
    for name in ("lqg", "lqg-linear"):
        run = closed_loop(config, gusts, make_controller(name, config))
        red[name] = 1.0 - np.max(np.abs(run["cl"]), 0) / ref
    # planning inside the rate limit gains several points where the limit binds ...
    assert np.all(red["lqg"][:2] > red["lqg-linear"][:2] + 0.02)
    # ... and changes nothing where it does not
    assert red["lqg"][2] == pytest.approx(red["lqg-linear"][2], abs=1e-3)


@pytest.mark.parametrize(
    "kwargs, match",
    [
        ({"horizon": -1}, "horizon"),
        ({"horizon": 2.5}, "horizon"),
        ({"gust_correlation": -1.0}, "gust_correlation"),
        ({"gust_correlation": float("nan")}, "gust_correlation"),
    ],
)
def test_design_lqg_rejects_bad_arguments(config, kwargs, match):
    with pytest.raises(ValueError, match=match):
        design_lqg(config, **kwargs)


def test_unconstrained_cost_is_the_measured_cost_where_no_limit_is_active():
    """J_lin of the linear model equals the env's J of the LQG where the limits stay inactive."""
    from gustenv.benchmark import make_suite, run_suite
    from gustenv.control.tuning import unconstrained_lqg_cost

    case = next(c for c in make_suite("cs25-1cos") if c.gradient == 50.0 and c.config.mach == 0.5)
    rows = run_suite([case], {"lqg": lambda cfg: make_controller("lqg", cfg)}, progress=False)
    lqg = next(r for r in rows if r.controller == "lqg")
    assert not lqg.limit_hit
    j_lin = unconstrained_lqg_cost(case.config, case.gust, case.steps)
    assert j_lin == pytest.approx(lqg.cost, rel=1e-3)
    assert j_lin < 0.1 * next(r for r in rows if r.controller == "uncontrolled").cost
