import numpy as np
import pytest

from gustenv import reference as ref
from gustenv.solver import inputs, observed_order, richardson_run


def test_observed_order_of_a_known_sequence():
    h = np.array([1.0, 0.5, 0.25])
    f = 3.0 + 2.0 * h[:, None] ** 0.5 * np.ones((3, 4))
    assert observed_order(*f) == pytest.approx(0.5, abs=1e-12)


@pytest.mark.parametrize("mach", [0.5, 0.8])
def test_richardson_reaches_lomax_within_one_percent(mach):
    lo, hi = 0.05, ref.lomax_validity_limit(mach) - 0.02
    ext = richardson_run(mach, inputs.step_alpha, hi + 0.01, window=(lo, hi))
    sel = (ext.s >= lo) & (ext.s <= hi)
    err = np.max(np.abs(ext.cl[sel] / ref.lomax_step_lift(ext.s[sel], mach) - 1))
    single = np.max(np.abs(ext.runs[0].cl[sel] / ref.lomax_step_lift(ext.s[sel], mach) - 1))
    assert err < 0.01
    assert err < single / 3
    assert 0.3 < ext.order["cl"] < 0.8


def test_levels_must_allow_an_order():
    with pytest.raises(ValueError, match="levels"):
        richardson_run(0.5, inputs.step_alpha, 0.2, levels=2)
