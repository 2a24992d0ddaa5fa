r"""International Standard Atmosphere (ISA) from sea level to 20 km.

The model has two layers, both in **geopotential** altitude :math:`h` [m]:

* troposphere, :math:`0 \le h \le 11\,000` m: temperature falls linearly,
  :math:`T = T_0 - \lambda h` with :math:`\lambda = 0.0065` K/m, and
  :math:`p = p_0 (T/T_0)^{g_0/(R\lambda)}`;
* lower stratosphere, :math:`11\,000 < h \le 20\,000` m: isothermal at 216.65 K,
  :math:`p = p_{11} \exp[-g_0 (h - 11\,000)/(R T_{11})]`.

Density follows from the ideal-gas law :math:`\rho = p/(RT)` and the speed of sound from
:math:`a = \sqrt{\gamma R T}`. Geopotential and geometric altitude differ by
:math:`z - h = h^2/(r_0 - h)`, about 63 m at 20 km (:math:`r_0 = 6\,356\,766` m); flight
levels and the CS-25 gust tables are pressure altitudes, i.e. geopotential altitudes in the ISA, so
no conversion is made here.

Equivalent airspeed (EAS) and true airspeed (TAS) are related by
:math:`V_{EAS} = V_{TAS}\sqrt{\rho/\rho_0}`.

References
----------
.. [1] ISO 2533:1975, *Standard Atmosphere*. International Organization for Standardization.
.. [2] ICAO Doc 7488/3, *Manual of the ICAO Standard Atmosphere (extended to 80 kilometres)*,
   3rd ed., 1993.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

__all__ = [
    "SEA_LEVEL_DENSITY",
    "SEA_LEVEL_PRESSURE",
    "SEA_LEVEL_TEMPERATURE",
    "MAX_ALTITUDE",
    "AtmosphereState",
    "isa",
    "density",
    "speed_of_sound",
    "eas_to_tas",
    "tas_to_eas",
]

#: Sea-level temperature T_0 [K] (ISO 2533).
SEA_LEVEL_TEMPERATURE = 288.15
#: Sea-level pressure p_0 [Pa] (ISO 2533).
SEA_LEVEL_PRESSURE = 101325.0
#: Specific gas constant of dry air R [J/(kg K)] (ISO 2533: R* / M = 8.31432 / 0.0289644).
GAS_CONSTANT = 287.05287
#: Ratio of specific heats of air (ISO 2533).
HEAT_CAPACITY_RATIO = 1.4
#: Standard acceleration of gravity g_0 [m/s^2] (ISO 2533).
STANDARD_GRAVITY = 9.80665
#: Tropospheric temperature lapse rate [K/m] (ISO 2533).
LAPSE_RATE = 0.0065
#: Geopotential altitude of the tropopause [m] (ISO 2533).
TROPOPAUSE_ALTITUDE = 11000.0
#: Highest altitude covered by this two-layer model [m] (top of the isothermal layer).
MAX_ALTITUDE = 20000.0
#: Sea-level density rho_0 = p_0 / (R T_0) [kg/m^3], 1.2250 kg/m^3.
SEA_LEVEL_DENSITY = SEA_LEVEL_PRESSURE / (GAS_CONSTANT * SEA_LEVEL_TEMPERATURE)

_TROPOPAUSE_TEMPERATURE = SEA_LEVEL_TEMPERATURE - LAPSE_RATE * TROPOPAUSE_ALTITUDE
_PRESSURE_EXPONENT = STANDARD_GRAVITY / (GAS_CONSTANT * LAPSE_RATE)
_TROPOPAUSE_PRESSURE = (
    SEA_LEVEL_PRESSURE * (_TROPOPAUSE_TEMPERATURE / SEA_LEVEL_TEMPERATURE) ** _PRESSURE_EXPONENT
)


def _checked_altitude(altitude: ArrayLike) -> NDArray[np.float64]:
    try:
        h = np.asarray(altitude, dtype=np.float64)
    except (TypeError, ValueError) as error:
        raise ValueError("altitude must be a real number or an array of real numbers") from error
    if h.size == 0:
        raise ValueError("altitude must not be empty")
    if not np.all(np.isfinite(h)) or np.any(h < 0.0) or np.any(h > MAX_ALTITUDE):
        raise ValueError(
            f"altitude must be finite and in [0, {MAX_ALTITUDE:g}] m (ISA troposphere and "
            f"isothermal layer), got {altitude!r}"
        )
    return h


def _output(value: NDArray[np.float64]) -> Any:
    return float(value) if np.ndim(value) == 0 else value


@dataclass(frozen=True)
class AtmosphereState:
    """State of the ISA at one altitude (or an array of altitudes).

    Created by :func:`isa`. The fields are scalars for a scalar altitude and arrays of the
    altitude's shape otherwise. Density and speed of sound are derived from the stored temperature
    and pressure and are therefore properties.

    Parameters
    ----------
    altitude : float or ndarray
        Geopotential altitude [m].
    temperature : float or ndarray
        Static temperature [K].
    pressure : float or ndarray
        Static pressure [Pa].

    References
    ----------
    .. [1] ISO 2533:1975, *Standard Atmosphere*.
    """

    altitude: Any
    temperature: Any
    pressure: Any

    @property
    def density(self) -> Any:
        """Density from the ideal-gas law, rho = p / (R T) [kg/m^3]."""
        return self.pressure / (GAS_CONSTANT * self.temperature)

    @property
    def speed_of_sound(self) -> Any:
        """Speed of sound a = sqrt(gamma R T) [m/s]."""
        return np.sqrt(HEAT_CAPACITY_RATIO * GAS_CONSTANT * self.temperature) + 0.0

    @property
    def density_ratio(self) -> Any:
        """Density ratio rho / rho_0 (sigma in the EAS relation), dimensionless."""
        return self.density / SEA_LEVEL_DENSITY


def isa(altitude: ArrayLike) -> AtmosphereState:
    """International Standard Atmosphere at a geopotential altitude.

    Parameters
    ----------
    altitude : float or array_like
        Geopotential altitude, 0 <= altitude <= 20000 [m].

    Returns
    -------
    AtmosphereState
        Temperature, pressure (and the derived density and speed of sound) at ``altitude``; scalars
        for a scalar input, arrays of the input's shape otherwise.

    Raises
    ------
    ValueError
        If any altitude is non-finite or outside [0, 20000] m.

    References
    ----------
    .. [1] ISO 2533:1975, *Standard Atmosphere*, Tables 1-4 (two lowest layers).
    .. [2] ICAO Doc 7488/3, *Manual of the ICAO Standard Atmosphere*, 1993.

    Examples
    --------
    >>> round(isa(11000.0).pressure)
    22632
    """
    h = _checked_altitude(altitude)
    in_troposphere = h <= TROPOPAUSE_ALTITUDE
    temperature = np.where(
        in_troposphere, SEA_LEVEL_TEMPERATURE - LAPSE_RATE * h, _TROPOPAUSE_TEMPERATURE
    )
    troposphere_pressure = (
        SEA_LEVEL_PRESSURE * (temperature / SEA_LEVEL_TEMPERATURE) ** _PRESSURE_EXPONENT
    )
    stratosphere_pressure = _TROPOPAUSE_PRESSURE * np.exp(
        -STANDARD_GRAVITY * (h - TROPOPAUSE_ALTITUDE) / (GAS_CONSTANT * _TROPOPAUSE_TEMPERATURE)
    )
    pressure = np.where(in_troposphere, troposphere_pressure, stratosphere_pressure)
    return AtmosphereState(
        altitude=_output(h), temperature=_output(temperature), pressure=_output(pressure)
    )


def density(altitude: ArrayLike) -> Any:
    """ISA density [kg/m^3] at a geopotential altitude.

    Parameters
    ----------
    altitude : float or array_like
        Geopotential altitude, 0 <= altitude <= 20000 [m].

    Returns
    -------
    float or ndarray
        Density [kg/m^3].

    References
    ----------
    .. [1] ISO 2533:1975, *Standard Atmosphere*.
    """
    return isa(altitude).density


def speed_of_sound(altitude: ArrayLike) -> Any:
    """ISA speed of sound [m/s] at a geopotential altitude.

    Parameters
    ----------
    altitude : float or array_like
        Geopotential altitude, 0 <= altitude <= 20000 [m].

    Returns
    -------
    float or ndarray
        Speed of sound a = sqrt(gamma R T) [m/s].

    References
    ----------
    .. [1] ISO 2533:1975, *Standard Atmosphere*.
    """
    return isa(altitude).speed_of_sound


def _checked_speed(name: str, value: ArrayLike) -> NDArray[np.float64]:
    try:
        speed = np.asarray(value, dtype=np.float64)
    except (TypeError, ValueError) as error:
        raise ValueError(f"{name} must be a real number or an array of real numbers") from error
    if not np.all(np.isfinite(speed)):
        raise ValueError(f"{name} must be finite, got {value!r}")
    return speed


def eas_to_tas(eas: ArrayLike, altitude: ArrayLike) -> Any:
    """Convert equivalent airspeed to true airspeed in the ISA.

    V_TAS = V_EAS sqrt(rho_0 / rho(h)). Works for any velocity defined in EAS (airspeeds, gust
    velocities); negative values (downward gusts) keep their sign.

    Parameters
    ----------
    eas : float or array_like
        Equivalent airspeed [m/s].
    altitude : float or array_like
        Geopotential altitude, 0 <= altitude <= 20000 [m]; broadcast against ``eas``.

    Returns
    -------
    float or ndarray
        True airspeed [m/s].

    References
    ----------
    .. [1] ISO 2533:1975, *Standard Atmosphere* (density).
    """
    speed = _checked_speed("eas", eas)
    return _output(speed / np.sqrt(isa(altitude).density_ratio))


def tas_to_eas(tas: ArrayLike, altitude: ArrayLike) -> Any:
    """Convert true airspeed to equivalent airspeed in the ISA.

    V_EAS = V_TAS sqrt(rho(h) / rho_0).

    Parameters
    ----------
    tas : float or array_like
        True airspeed [m/s].
    altitude : float or array_like
        Geopotential altitude, 0 <= altitude <= 20000 [m]; broadcast against ``tas``.

    Returns
    -------
    float or ndarray
        Equivalent airspeed [m/s].

    References
    ----------
    .. [1] ISO 2533:1975, *Standard Atmosphere* (density).
    """
    speed = _checked_speed("tas", tas)
    return _output(speed * np.sqrt(isa(altitude).density_ratio))
