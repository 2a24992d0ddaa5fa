"""Reward and observation scales of the gust-alleviation environments (no Gymnasium here).

One definition of the reward, shared by the single env, the batched ROM core, the controller
design (:mod:`gustenv.control`) and the benchmark cost: :func:`reward_terms`. The scales turn the
physical quantities into the order-1 entries of the observation.
"""

from __future__ import annotations

import numpy as np

__all__ = [
    "CL_SCALE",
    "CM_SCALE",
    "UPWASH_SCALE",
    "DCP_SCALE",
    "MACH_SCALE",
    "DYNAMIC_PRESSURE_SCALE",
    "OBS_BOUND",
    "air_data_values",
    "reward_terms",
]

#: observation scale of the lift coefficient: observed value c_l / CL_SCALE [-]
CL_SCALE = 1.0
#: observation scale of the quarter-chord moment coefficient: c_m / CM_SCALE [-]
CM_SCALE = 0.25
#: observation scale of the preview upwash: (w_g / U) / UPWASH_SCALE [-]
UPWASH_SCALE = 0.1
#: observation scale of the pressure taps: dcp / DCP_SCALE [-]
DCP_SCALE = 2.0
#: observation scale of the air data's Mach number: M / MACH_SCALE [-]
MACH_SCALE = 1.0
#: observation scale of the air data's dynamic pressure: q / DYNAMIC_PRESSURE_SCALE [Pa]
#: (10 kPa: 0.34 at M = 0.3 and 2.4 at M = 0.8, 5000 m ISA)
DYNAMIC_PRESSURE_SCALE = 1.0e4
#: bound of the scaled loads, upwash and taps in the observation space [-]
OBS_BOUND = 10.0


def air_data_values(config) -> list[float]:
    """The two air-data entries of the observation (``config.air_data``), scaled.

    An air-data computer measures the flight condition from the pitot-static system; the
    observation carries its Mach number and dynamic pressure, constant over an episode.

    Parameters
    ----------
    config : GustEnvConfig
        Supplies the flight condition (:attr:`~gustenv.envs.GustEnvConfig.flight`).

    Returns
    -------
    list of float
        ``[M / MACH_SCALE, q / DYNAMIC_PRESSURE_SCALE]`` with q = rho U^2 / 2 [Pa] [-].
    """
    flight = config.flight
    return [
        float(flight.mach) / MACH_SCALE,
        float(flight.dynamic_pressure) / DYNAMIC_PRESSURE_SCALE,
    ]


def reward_terms(
    config, cl, cm, positions, rates, terminated, bending=None, torsion=None, kinetic=None
):
    """The env's reward terms (see the Rewards section of :class:`GustAlleviationEnv`).

    Parameters
    ----------
    config : GustEnvConfig
        Supplies the weights ``reward_cl``, ``reward_cm``, ``reward_effort``, ``reward_rate``,
        ``reward_bending``, ``reward_torsion`` and ``termination_penalty``.
    cl, cm : float or numpy.ndarray
        Lift and quarter-chord moment coefficients [-], shape ``(...)``.
    positions, rates : numpy.ndarray
        Actuator positions and rates as fractions of their limits [-], ``(..., n_act)``.
    terminated : bool or numpy.ndarray
        Whether the step ended the episode (``cl_limit``, or the structure's limits), ``(...)``.
    bending, torsion : float or numpy.ndarray, optional
        With an elastic section: the bending and torsion load coefficients ``K_h h / (q c)``
        and ``K_alpha alpha / (q c^2)`` [-], ``(...)``, scaled like ``c_l`` and ``c_m``; None
        (the clamped airfoil): no such terms.
    kinetic : tuple of (float or numpy.ndarray), optional
        With an elastic section and ``reward_kinetic > 0``: the plunge and pitch kinetic load
        coefficients ``m omega_h h_dot / (q c)`` and ``I_alpha omega_alpha alpha_dot / (q
        c^2)`` [-] (:meth:`~gustenv.envs.structure.StructureView.kinetic_loads`), each
        ``(...)``, scaled like the bending and torsion coefficients.

    Returns
    -------
    dict
        ``"cl"``, ``"cm"``, ``"effort"``, ``"rate"``, (with a structure) ``"bending"``,
        ``"torsion"``, (with ``kinetic``) ``"kinetic"``, and ``"termination"``, each ``(...)``;
        their sum is the reward.
    """
    terms = {
        "cl": -config.reward_cl * (cl / CL_SCALE) ** 2,
        "cm": -config.reward_cm * (cm / CM_SCALE) ** 2,
        "effort": -config.reward_effort * np.sum(positions * positions, axis=-1),
        "rate": -config.reward_rate * np.sum(rates * rates, axis=-1),
    }
    if bending is not None:
        terms["bending"] = -config.reward_bending * (bending / CL_SCALE) ** 2
        terms["torsion"] = -config.reward_torsion * (torsion / CM_SCALE) ** 2
    if kinetic is not None:
        plunge, pitch = kinetic[0] / CL_SCALE, kinetic[1] / CM_SCALE
        terms["kinetic"] = -config.reward_kinetic * (plunge * plunge + pitch * pitch)
    terms["termination"] = np.where(terminated, -config.termination_penalty, 0.0)
    return terms
