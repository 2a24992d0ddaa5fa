"""Actuator: first-order lag, rate and position limits, exact integration."""

import math

import numpy as np
import pytest

from gustenv.kinematics import Actuator


def test_lag_step_response_reaches_63_percent_at_one_time_constant():
    tau = 0.05
    act = Actuator(position_limit=1.0, rate_limit=math.inf, time_constant=tau)
    # exact for any step: 10 steps or 1 step to t = tau give the same value
    positions, _ = act.response(np.full(10, 0.2), dt=tau / 10)
    assert positions[-1] / 0.2 == pytest.approx(1.0 - math.exp(-1.0), rel=1e-12)
    assert act.step(0.0, 0.2, tau).position == pytest.approx(positions[-1], rel=1e-12)


def test_rate_limit_saturates_then_lag_takes_over():
    act = Actuator(position_limit=1.0, rate_limit=2.0, time_constant=0.1)
    out = act.step(0.0, 0.5, 0.05)  # error 0.5 > r tau = 0.2: saturated all step
    assert out.rate_limited and out.position == pytest.approx(0.1)
    assert out.rate == pytest.approx(2.0)
    # saturated until the error is r tau = 0.2 (t = 0.15 s), then exponential
    out = act.step(0.0, 0.5, 0.25)
    assert out.position == pytest.approx(0.5 - 0.2 * math.exp(-0.1 / 0.1))
    # small steps never exceed the rate limit
    _, rates = act.response(np.full(400, 0.5), dt=1e-3)
    assert np.max(np.abs(rates)) <= 2.0 + 1e-12


def test_position_limit_clips_the_command():
    act = Actuator(position_limit=0.2, rate_limit=10.0, time_constant=0.0)
    positions, _ = act.response(np.full(100, 5.0), dt=0.01)
    assert positions.max() == pytest.approx(0.2) and positions.max() <= 0.2
    out = act.step(0.0, -5.0, 0.01)
    assert out.position_limited and out.command == -0.2
    assert not act.step(0.0, 0.1, 0.01).position_limited


def test_pure_rate_limiter_and_ideal_actuator():
    act = Actuator(position_limit=1.0, rate_limit=1.0, time_constant=0.0)
    out = act.step(0.0, 0.5, 0.1)
    assert out.position == pytest.approx(0.1) and out.rate_limited
    ideal = Actuator(position_limit=1.0, rate_limit=math.inf)
    out = ideal.step(0.1, 0.3, 0.01)
    assert out.position == 0.3 and out.mean_position == pytest.approx(0.2)
    assert out.rate == pytest.approx(20.0) and not out.rate_limited


def test_mean_rate_integrates_to_the_displacement():
    act = Actuator(position_limit=0.3, rate_limit=1.5, time_constant=0.02)
    rng = np.random.default_rng(0)
    dt = 1e-3
    positions, rates = act.response(rng.uniform(-0.5, 0.5, 300), dt=dt)
    assert positions[-1] == pytest.approx(np.sum(rates) * dt, abs=1e-12)
    assert np.max(np.abs(positions)) <= 0.3


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        (dict(position_limit=0.0, rate_limit=1.0), "position_limit"),
        (dict(position_limit=0.1, rate_limit=-1.0), "rate_limit"),
        (dict(position_limit=0.1, rate_limit=1.0, time_constant=-0.1), "time_constant"),
    ],
)
def test_parameter_errors(kwargs, match):
    with pytest.raises(ValueError, match=match):
        Actuator(**kwargs)


def test_step_errors():
    act = Actuator(0.1, 1.0)
    with pytest.raises(ValueError, match="command"):
        act.step(0.0, math.nan, 0.01)
    with pytest.raises(ValueError, match="dt"):
        act.step(0.0, 0.0, 0.0)
