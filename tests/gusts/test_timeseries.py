"""Tests of the user-record gust and its CSV format (gustenv/gusts/timeseries.py)."""

import math

import numpy as np
import pytest

from gustenv.gusts import TimeSeriesGust


def make_gust(**overrides):
    arguments = {
        "times": np.linspace(0.0, 2.0, 21),
        "values": np.sin(np.linspace(0.0, 2.0, 21)) ** 2,
        "airspeed": 50.0,
    } | overrides
    return TimeSeriesGust(**arguments)


def test_profile_is_the_record_in_space():
    gust = make_gust()
    # w(X = U t_j) = w_j, linear in between, zero outside the record
    np.testing.assert_allclose(gust.profile(50.0 * gust.times), gust.values, atol=1e-15)
    assert gust.profile(50.0 * 0.05) == pytest.approx(0.5 * (gust.values[0] + gust.values[1]))
    np.testing.assert_array_equal(gust.profile([-1.0, 100.0 + 1e-9, 500.0]), 0.0)
    assert gust.extent == pytest.approx(100.0)
    # at the recording airspeed the leading-edge history is the record itself
    np.testing.assert_allclose(gust.upwash(0.0, gust.times, 50.0), gust.values, atol=1e-15)


def test_hold_fill_keeps_the_end_values():
    gust = make_gust(fill="hold")
    assert gust.profile(-10.0) == gust.values[0]
    assert gust.profile(1e4) == gust.values[-1]
    assert gust.extent is None


def test_arrays_are_copied_and_read_only():
    times = np.array([0.0, 1.0, 2.0])
    gust = TimeSeriesGust(times, [0.0, 1.0, 0.0], 10.0)
    times[1] = 1.5
    assert gust.times[1] == 1.0
    with pytest.raises(ValueError):
        gust.values[0] = 3.0


def test_csv_round_trip(tmp_path):
    gust = make_gust(
        times=np.array([-0.1, 0.0, 0.1 / 3, 0.25]), values=np.array([0.0, 1e-17, -2.0 / 3, 4.5])
    )
    path = tmp_path / "gust.csv"
    gust.to_csv(path)
    assert path.read_text().splitlines()[1] == "t_s,w_mps"
    back = TimeSeriesGust.from_csv(path, airspeed=50.0)
    np.testing.assert_array_equal(back.times, gust.times)  # full precision
    np.testing.assert_array_equal(back.values, gust.values)


def test_csv_accepts_extra_columns_in_any_order(tmp_path):
    path = tmp_path / "gust.csv"
    path.write_text("# comment\nw_mps,note,t_s\n1.0,a,0.0\n2.0,b,0.5\n")
    gust = TimeSeriesGust.from_csv(path, airspeed=10.0)
    np.testing.assert_array_equal(gust.times, [0.0, 0.5])
    np.testing.assert_array_equal(gust.values, [1.0, 2.0])


@pytest.mark.parametrize(
    ("text", "message"),
    [
        ("", r"no header row"),
        ("time,w_mps\n0,1\n1,2\n", r"missing column 't_s'"),
        ("t_s,w\n0,1\n1,2\n", r"missing column 'w_mps'"),
        ("0.0,1.0\n1.0,2.0\n", r"missing column 't_s'"),  # no header at all
        ("t_s,w_mps\n0,1\n", r"at least 2 data rows are needed, got 1"),
        ("t_s,w_mps\n", r"at least 2 data rows are needed, got 0"),
        ("t_s,w_mps\n0,1\n2,2\n1,3\n", r"t_s must be strictly increasing"),
        ("t_s,w_mps\n0,1\n0,2\n", r"t_s must be strictly increasing"),
        ("t_s,w_mps\n0,1\n1,nan\n", r"data row 3 holds a non-finite value"),
        ("t_s,w_mps\n0,1\ninf,1\n", r"data row 3 holds a non-finite value"),
        ("t_s,w_mps\n0,1\n1,abc\n", r"data row 3 is not numeric"),
        ("t_s,w_mps\n0,1\n1\n", r"data row 3 is not numeric"),
    ],
)
def test_bad_csv_files(tmp_path, text, message):
    path = tmp_path / "bad.csv"
    path.write_text(text)
    with pytest.raises(ValueError, match=message):
        TimeSeriesGust.from_csv(path, airspeed=10.0)


@pytest.mark.parametrize(
    ("overrides", "message"),
    [
        ({"times": [0.0], "values": [1.0]}, r"times must be 1-D with at least 2 samples"),
        ({"times": np.zeros((2, 2)), "values": np.zeros((2, 2))}, r"times must be 1-D"),
        ({"times": [0.0, 1.0], "values": [1.0, 2.0, 3.0]}, r"values must have the shape"),
        ({"times": [0.0, 1.0, 0.5], "values": [1.0, 2.0, 3.0]}, r"strictly increasing"),
        ({"times": [0.0, math.nan], "values": [1.0, 2.0]}, r"times must hold finite values"),
        ({"times": [0.0, 1.0], "values": [1.0, math.inf]}, r"values must hold finite values"),
        ({"times": [], "values": []}, r"times must not be empty"),
        ({"airspeed": 0.0}, r"airspeed must be > 0 m/s"),
        ({"fill": "extrapolate"}, r"fill must be one of"),
    ],
)
def test_constructor_validation(overrides, message):
    with pytest.raises(ValueError, match=message):
        make_gust(**overrides)
