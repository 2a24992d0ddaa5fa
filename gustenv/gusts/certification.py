r"""Certification gust and turbulence levels of CS-25.341 / 14 CFR 25.341.

Discrete gust, CS-25.341(a): a 1-cos gust of gradient :math:`H` (half its length, 9 to 107 m) and
design velocity

.. math:: U_{ds} = U_{ref}\,F_g\,(H/107)^{1/6} \quad \text{[EAS]},

with the reference gust velocity :math:`U_{ref}` (at :math:`V_B`-:math:`V_C`) 17.07 m/s EAS at sea
level, decreasing linearly to 13.41 m/s at 4572 m (15 000 ft) and then linearly to 6.36 m/s at
18 288 m (60 000 ft). The 14 CFR form is the same in feet: 56 ft/s, 44 ft/s, 20.86 ft/s and
:math:`(H/350)^{1/6}`. The flight-profile alleviation factor :math:`F_g` is

.. math::
   F_g(0) = \tfrac12 (F_{gz} + F_{gm}),\quad F_{gz} = 1 - Z_{mo}/76\,200,\quad
   F_{gm} = \sqrt{R_2 \tan(\pi R_1/4)},

with :math:`R_1 = \mathrm{MLW/MTOW}`, :math:`R_2 = \mathrm{MZFW/MTOW}` and :math:`Z_{mo}` [m] the
maximum operating altitude; it rises linearly from :math:`F_g(0)` at sea level to 1 at
:math:`Z_{mo}`.

Continuous turbulence, CS-25.341(b): :math:`U_\sigma = U_{\sigma,ref} F_g` (TAS) with
:math:`U_{\sigma,ref}` 27.43 m/s at sea level, decreasing linearly to 24.08 m/s at 7315 m
(24 000 ft) and constant above.

Altitudes are pressure altitudes, i.e. ISA geopotential altitudes [m].

References
----------
.. [1] EASA, *Certification Specifications for Large Aeroplanes CS-25*, CS 25.341 "Gust and
   turbulence loads", (a) discrete gust design criteria, (b) continuous turbulence design criteria.
.. [2] 14 CFR 25.341, "Gust and turbulence loads".
.. [3] DLR, ``dlr-ft-gla/GLA-Benchmark``, ``common_functions/Turbulence_generation/CS25_341_Fg.m``,
   ``CS25_341_U_ds.m``, ``CS25_341_U_sigma_ref.m`` (CS-25 Amdt 26). Note that ``CS25_341_U_ds.m``
   divides the 4572-18288 m segment by (18288 - 7315); the linear law used here divides by
   (18288 - 4572).
"""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from gustenv import atmosphere
from gustenv.gusts._validation import (
    array_in_range,
    as_output,
    scalar_in_range,
)

__all__ = [
    "CS25_MIN_GRADIENT",
    "CS25_MAX_GRADIENT",
    "CS25_MAX_ALTITUDE",
    "cs25_reference_gust_velocity",
    "cs25_design_gust_velocity",
    "cs25_flight_profile_alleviation",
    "cs25_turbulence_intensity",
]

#: Shortest gust gradient to investigate, CS-25.341(a)(3) [m] (30 ft).
CS25_MIN_GRADIENT = 9.0
#: Longest gust gradient to investigate, CS-25.341(a)(3) [m] (350 ft).
CS25_MAX_GRADIENT = 107.0
#: Highest altitude of the CS-25.341(a)(5) reference gust velocity table [m] (60 000 ft).
CS25_MAX_ALTITUDE = 18288.0
#: Altitude at which F_gz vanishes, CS-25.341(a)(6) [m] (250 000 ft).
_ZERO_FGZ_ALTITUDE = 76200.0

_U_REF_ALTITUDES = (0.0, 4572.0, CS25_MAX_ALTITUDE)  # [m]
_U_REF_VALUES = (17.07, 13.41, 6.36)  # [m/s EAS]
_U_SIGMA_REF_ALTITUDES = (0.0, 7315.0)  # [m]
_U_SIGMA_REF_VALUES = (27.43, 24.08)  # [m/s TAS]


def cs25_reference_gust_velocity(altitude: ArrayLike) -> Any:
    """Reference gust velocity U_ref of the discrete-gust criterion.

    Piecewise linear in altitude: 17.07 m/s EAS at sea level, 13.41 m/s at 4572 m, 6.36 m/s at
    18 288 m (the values for V_B to V_C).

    Parameters
    ----------
    altitude : float or array_like
        Pressure altitude, 0 <= altitude <= 18288 [m].

    Returns
    -------
    float or ndarray
        U_ref [m/s EAS].

    Raises
    ------
    ValueError
        If an altitude is non-finite or outside [0, 18288] m.

    References
    ----------
    .. [1] EASA CS-25, CS 25.341(a)(5)(i).
    .. [2] 14 CFR 25.341(a)(5)(i) (56, 44 and 20.86 ft/s at 0, 15 000 and 60 000 ft).
    """
    h = array_in_range("altitude", altitude, 0.0, CS25_MAX_ALTITUDE, "m")
    return as_output(np.interp(h, _U_REF_ALTITUDES, _U_REF_VALUES), h)


def cs25_design_gust_velocity(
    gradient: ArrayLike,
    altitude: ArrayLike,
    flight_profile_alleviation: float = 1.0,
    eas: bool = False,
) -> Any:
    """Design gust velocity U_ds = U_ref F_g (H/107)^(1/6) of the discrete-gust criterion.

    Parameters
    ----------
    gradient : float or array_like
        Gust gradient H, half the length of the 1-cos gust, 9 <= H <= 107 [m].
    altitude : float or array_like
        Pressure altitude, 0 <= altitude <= 18288, broadcast against ``gradient`` [m].
    flight_profile_alleviation : float, optional
        F_g at this altitude, 0 < F_g <= 1 (see :func:`cs25_flight_profile_alleviation`) [-].
    eas : bool, optional
        If True return the equivalent airspeed of CS-25; if False (default) convert it to true
        airspeed through the ISA density, U_TAS = U_EAS sqrt(rho_0/rho).

    Returns
    -------
    float or ndarray
        U_ds [m/s], EAS or TAS as requested.

    Raises
    ------
    ValueError
        If ``gradient``, ``altitude`` or ``flight_profile_alleviation`` is outside its range.

    References
    ----------
    .. [1] EASA CS-25, CS 25.341(a)(4) (U_ds) and (a)(5) (U_ref).
    .. [2] ISO 2533:1975, *Standard Atmosphere* (EAS to TAS).
    """
    h_gust = array_in_range("gradient", gradient, CS25_MIN_GRADIENT, CS25_MAX_GRADIENT, "m")
    f_g = scalar_in_range(
        "flight_profile_alleviation", flight_profile_alleviation, 0.0, 1.0, "", low_open=True
    )
    h = array_in_range("altitude", altitude, 0.0, CS25_MAX_ALTITUDE, "m")
    u_ds = (
        np.asarray(cs25_reference_gust_velocity(h))
        * f_g
        * (h_gust / CS25_MAX_GRADIENT) ** (1.0 / 6.0)
    )
    if not eas:
        u_ds = np.asarray(atmosphere.eas_to_tas(u_ds, h))
    return as_output(u_ds, np.broadcast_to(h_gust, np.broadcast_shapes(h_gust.shape, h.shape)))


def cs25_flight_profile_alleviation(
    mlw_over_mtow: float,
    mzfw_over_mtow: float,
    max_operating_altitude: float,
    altitude: ArrayLike = 0.0,
) -> Any:
    """Flight-profile alleviation factor F_g of the CS-25 gust criteria.

    F_g(0) = (F_gz + F_gm)/2 with F_gz = 1 - Z_mo/76200 and F_gm = sqrt(R2 tan(pi R1/4)),
    increasing linearly to 1 at Z_mo and equal to 1 above.

    Parameters
    ----------
    mlw_over_mtow : float
        R1 = maximum landing weight / maximum take-off weight, 0 < R1 <= 1 [-].
    mzfw_over_mtow : float
        R2 = maximum zero-fuel weight / maximum take-off weight, 0 < R2 <= 1 [-].
    max_operating_altitude : float
        Maximum operating altitude Z_mo, 0 < Z_mo <= 76200 [m].
    altitude : float or array_like, optional
        Pressure altitude at which F_g is wanted, >= 0 (default sea level) [m].

    Returns
    -------
    float or ndarray
        F_g, in (0, 1] [-].

    Raises
    ------
    ValueError
        If an argument is outside its range.

    References
    ----------
    .. [1] EASA CS-25, CS 25.341(a)(6).
    .. [2] ``dlr-ft-gla/GLA-Benchmark``, ``CS25_341_Fg.m``.
    """
    r1 = scalar_in_range("mlw_over_mtow", mlw_over_mtow, 0.0, 1.0, "", low_open=True)
    r2 = scalar_in_range("mzfw_over_mtow", mzfw_over_mtow, 0.0, 1.0, "", low_open=True)
    z_mo = scalar_in_range(
        "max_operating_altitude",
        max_operating_altitude,
        0.0,
        _ZERO_FGZ_ALTITUDE,
        "m",
        low_open=True,
    )
    h = array_in_range("altitude", altitude, 0.0, np.inf, "m")
    f_gz = 1.0 - z_mo / _ZERO_FGZ_ALTITUDE
    f_gm = np.sqrt(r2 * np.tan(np.pi * r1 / 4.0))
    f_g0 = 0.5 * (f_gz + f_gm)
    f_g = f_g0 + (1.0 - f_g0) * np.minimum(h / z_mo, 1.0)
    return as_output(f_g, h)


def cs25_turbulence_intensity(altitude: ArrayLike, flight_profile_alleviation: float = 1.0) -> Any:
    """Design turbulence intensity U_sigma = U_sigma_ref F_g of the continuous-turbulence criterion.

    U_sigma_ref is 27.43 m/s TAS at sea level, decreasing linearly to 24.08 m/s at 7315 m and
    constant above. Use it as the ``intensity`` (sigma_w) of
    :class:`~gustenv.gusts.VonKarmanTurbulence`.

    Parameters
    ----------
    altitude : float or array_like
        Pressure altitude, 0 <= altitude <= 18288 [m].
    flight_profile_alleviation : float, optional
        F_g at this altitude, 0 < F_g <= 1 [-].

    Returns
    -------
    float or ndarray
        U_sigma [m/s TAS].

    Raises
    ------
    ValueError
        If an argument is outside its range.

    References
    ----------
    .. [1] EASA CS-25, CS 25.341(b)(3).
    .. [2] ``dlr-ft-gla/GLA-Benchmark``, ``CS25_341_U_sigma_ref.m``.
    """
    f_g = scalar_in_range(
        "flight_profile_alleviation", flight_profile_alleviation, 0.0, 1.0, "", low_open=True
    )
    h = array_in_range("altitude", altitude, 0.0, CS25_MAX_ALTITUDE, "m")
    return as_output(np.interp(h, _U_SIGMA_REF_ALTITUDES, _U_SIGMA_REF_VALUES) * f_g, h)
