"""Tests of the CS-25.341 gust and turbulence levels (gustenv/gusts/certification.py).

Reference values: formulas.md Sec. 8.1-8.2 (CS-25.341 / 14 CFR 25.341, in feet and in metres).
"""

import math

import numpy as np
import pytest

from gustenv.atmosphere import eas_to_tas
from gustenv.gusts import (
    cs25_design_gust_velocity,
    cs25_flight_profile_alleviation,
    cs25_reference_gust_velocity,
    cs25_turbulence_intensity,
)

FT = 0.3048  # [m]


def test_reference_gust_velocity_table():
    np.testing.assert_allclose(
        cs25_reference_gust_velocity([0.0, 4572.0, 18288.0]), [17.07, 13.41, 6.36], rtol=1e-15
    )
    # linear in each segment
    assert cs25_reference_gust_velocity(2286.0) == pytest.approx((17.07 + 13.41) / 2)
    assert cs25_reference_gust_velocity(4572.0 + 13716.0 / 4) == pytest.approx(
        13.41 - (13.41 - 6.36) / 4
    )


def test_reference_gust_velocity_self_check_at_30000_ft():
    # formulas.md 8.1: U_ref(30 000 ft) = 36.287 ft/s EAS. The metric table rounds 56 ft/s to
    # 17.07 m/s etc. (< 0.01 %), hence the tolerance. The DLR divisor bug, (18288 - 7315),
    # would give 10.47 m/s = 34.4 ft/s here.
    assert cs25_reference_gust_velocity(30000 * FT) / FT == pytest.approx(36.287, rel=2e-4)


@pytest.mark.parametrize(
    ("gradient_ft", "ratio"), [(30.0, 0.66401), (100.0, 0.81156), (200.0, 0.91095), (350.0, 1.0)]
)
def test_design_gust_velocity_gradient_law(gradient_ft, ratio):
    # (H/350)^(1/6) in feet vs (H/107)^(1/6) in metres: 350 ft = 106.68 m, so the metric law
    # is lower by (106.68/107)^(1/6) - 1 = -0.05 %
    u_ds = cs25_design_gust_velocity(gradient_ft * FT, 0.0, eas=True)
    assert u_ds / 17.07 == pytest.approx(ratio, rel=6e-4)
    assert u_ds / 17.07 == pytest.approx((gradient_ft * FT / 107.0) ** (1 / 6), rel=1e-14)


def test_design_gust_velocity_alleviation_and_tas():
    h, altitude, f_g = 60.0, 9000.0, 0.85
    eas = cs25_design_gust_velocity(h, altitude, f_g, eas=True)
    assert eas == pytest.approx(cs25_reference_gust_velocity(altitude) * f_g * (h / 107) ** (1 / 6))
    assert cs25_design_gust_velocity(h, altitude, f_g) == pytest.approx(eas_to_tas(eas, altitude))
    # vectorised over gradients
    values = cs25_design_gust_velocity(np.array([9.0, 107.0]), 0.0, eas=True)
    np.testing.assert_allclose(values, [17.07 * (9 / 107) ** (1 / 6), 17.07])


def test_flight_profile_alleviation_formula():
    r1, r2, z_mo = 0.8, 0.6, 12000.0
    f_gz = 1 - z_mo / 76200
    f_gm = math.sqrt(r2 * math.tan(math.pi * r1 / 4))
    f_g0 = 0.5 * (f_gz + f_gm)
    assert f_g0 == pytest.approx(0.751383, abs=1e-6)  # hand calculation
    assert cs25_flight_profile_alleviation(r1, r2, z_mo) == pytest.approx(f_g0, rel=1e-14)
    # linear rise to 1 at Z_mo, 1 above
    assert cs25_flight_profile_alleviation(r1, r2, z_mo, altitude=z_mo / 2) == pytest.approx(
        (f_g0 + 1) / 2
    )
    np.testing.assert_allclose(
        cs25_flight_profile_alleviation(r1, r2, z_mo, altitude=[z_mo, 15000.0]), 1.0
    )


def test_turbulence_intensity():
    np.testing.assert_allclose(
        cs25_turbulence_intensity([0.0, 7315.0, 12000.0]), [27.43, 24.08, 24.08], rtol=1e-15
    )
    assert cs25_turbulence_intensity(7315.0 / 2, 0.9) == pytest.approx(0.9 * (27.43 + 24.08) / 2)


@pytest.mark.parametrize(
    ("call", "message"),
    [
        (lambda: cs25_reference_gust_velocity(-1.0), r"altitude must be in \[0, 18288\] m"),
        (lambda: cs25_reference_gust_velocity(18288.5), r"altitude must be in \[0, 18288\] m"),
        (lambda: cs25_reference_gust_velocity(math.nan), r"altitude must hold finite values"),
        (lambda: cs25_design_gust_velocity(8.0, 0.0), r"gradient must be in \[9, 107\] m"),
        (lambda: cs25_design_gust_velocity(108.0, 0.0), r"gradient must be in \[9, 107\] m"),
        (lambda: cs25_design_gust_velocity(30.0, 0.0, 1.2), r"flight_profile_alleviation"),
        (lambda: cs25_design_gust_velocity(30.0, 0.0, -0.1), r"flight_profile_alleviation"),
        (lambda: cs25_flight_profile_alleviation(0.0, 0.5, 1e4), r"mlw_over_mtow must be in \(0"),
        (lambda: cs25_flight_profile_alleviation(0.8, 1.5, 1e4), r"mzfw_over_mtow must be in"),
        (lambda: cs25_flight_profile_alleviation(0.8, 0.6, 0.0), r"max_operating_altitude"),
        (lambda: cs25_flight_profile_alleviation(0.8, 0.6, 1e4, -5.0), r"altitude must be in"),
        (lambda: cs25_turbulence_intensity(-1.0), r"altitude must be in"),
        (lambda: cs25_turbulence_intensity(0.0, 0.0), r"flight_profile_alleviation must be in"),
    ],
)
def test_validation(call, message):
    with pytest.raises(ValueError, match=message):
        call()
