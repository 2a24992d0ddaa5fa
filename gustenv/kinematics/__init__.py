r"""Airfoil kinematics: flight condition, motions and actuators, as solver boundary conditions.

* :mod:`~gustenv.kinematics.flight` - :class:`FlightCondition` (Mach, chord, ISA altitude or
  speed of sound; airspeed, c/U, dynamic pressure, rate and time scaling);
* :mod:`~gustenv.kinematics.motion` - pitch, plunge, trailing-edge flap and smooth camber mode as
  effective incidence at the control points (paper Eq. 2), and their camber lines;
* :mod:`~gustenv.kinematics.actuator` - :class:`Actuator`, a first-order lag with position and rate
  limits, integrated exactly.

Units: the functions of :mod:`~gustenv.kinematics.motion` are non-dimensional (``x/c``, angles in
rad, rates per chord travelled ``(d theta/dt) c / U``); :class:`FlightCondition` converts from SI.
numpy only (plus :mod:`gustenv.atmosphere`).
"""

from gustenv.kinematics.actuator import Actuator, ActuatorStep
from gustenv.kinematics.flight import FlightCondition
from gustenv.kinematics.motion import (
    MODES,
    CamberMode,
    FlapMode,
    PitchMode,
    camber_incidence,
    camber_mode_line,
    flap_camber_line,
    flap_incidence,
    pitch_camber_line,
    pitch_incidence,
    plunge_incidence,
)

__all__ = [
    "FlightCondition",
    "Actuator",
    "ActuatorStep",
    "pitch_incidence",
    "plunge_incidence",
    "flap_incidence",
    "camber_incidence",
    "pitch_camber_line",
    "flap_camber_line",
    "camber_mode_line",
    "PitchMode",
    "FlapMode",
    "CamberMode",
    "MODES",
]
