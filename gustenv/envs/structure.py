"""The elastic section as the envs see it: physical quantities, sensors, loads and reward terms.

Both fidelities describe the section at the end of each control step by its state
``X = (xi, alpha, xi', alpha')`` and accelerations ``(xi'', alpha'')`` in the solver's units
(``xi = h / b`` positive down, primes per chord travelled; :mod:`gustenv.aeroelastic.section`).
:class:`StructureView` turns them, batched over ``N`` airfoils, into

* the ``info`` quantities: plunge ``h`` [m] (positive down), pitch ``alpha`` [rad] (nose up),
  their rates [m/s, rad/s], the bending and torsion loads per span carried by the springs,
  ``K_h h`` [N/m] and ``K_alpha alpha`` [N m/m], and their coefficients ``K_h h / (q c)`` and
  ``K_alpha alpha / (q c^2)``;
* the sensors a wing can carry: vertical accelerometers at chord stations ``x`` (up positive,
  ``-(h'' + (x - x_ea) alpha'')`` [m/s^2]) and the bending and torsion strains, i.e. ``h`` and
  ``alpha``, each scaled to order 1 (:data:`ACCELERATION_SCALE`, :data:`PLUNGE_SCALE`,
  :data:`PITCH_SCALE`);
* the reward terms of the structural loads (:func:`gustenv.envs.reward.reward_terms`), and of
  the kinetic energy through the "kinetic loads" ``m omega_h h_dot`` [N/m] and ``I_alpha
  omega_alpha alpha_dot`` [N m/m] (:meth:`StructureView.kinetic_loads`): in a free oscillation
  of one degree of freedom at its natural frequency ``omega`` the amplitude of ``m omega
  h_dot`` is that of the spring force ``K h = m omega^2 h``, so the sum of the squared spring
  and kinetic loads is ``2 m omega^2`` times the energy ``K h^2 / 2 + m h_dot^2 / 2`` of that
  degree of freedom at every instant (Bisplinghoff, Ashley & Halfman, *Aeroelasticity*, 1955,
  Sec. 2-4, for the section's energies).
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np

from gustenv.envs.config import GustEnvConfig

__all__ = ["StructureView", "ACCELERATION_SCALE", "PLUNGE_SCALE", "PITCH_SCALE"]

#: observation scale of the accelerometers: one standard gravity [m/s^2]
ACCELERATION_SCALE = 9.80665
#: observation scale of the plunge (bending strain): h / (PLUNGE_SCALE b) [-]
PLUNGE_SCALE = 0.1
#: observation scale of the pitch (torsion strain): alpha / PITCH_SCALE [rad]
PITCH_SCALE = 0.02


class StructureView:
    """Physical quantities of ``N`` elastic sections from their solver-unit states.

    Parameters
    ----------
    config : GustEnvConfig
        A configuration with a ``structure``.
    """

    def __init__(self, config: GustEnvConfig):
        sec = config.section
        if sec is None:
            raise ValueError("StructureView needs a config with a structure")
        flight = config.flight
        self.config = config
        self.section = sec
        self.semichord = sec.semichord
        self.speed_index = config.speed_index
        self.rate_scale = 1.0 / flight.seconds_per_chord  # d/dt = (U/c) d/ds
        omega_a = 2.0 * math.pi * sec.pitch_frequency
        mass = sec.mass_ratio * math.pi * flight.density * sec.semichord**2  # [kg/m]
        self.k_h = mass * (sec.frequency_ratio * omega_a) ** 2  # [N/m per m]
        self.k_alpha = mass * (sec.radius_of_gyration * sec.semichord * omega_a) ** 2  # [N m/m]
        q = flight.dynamic_pressure
        self.bending_coefficient = self.k_h / (q * config.chord)  # per m of plunge
        self.torsion_coefficient = self.k_alpha / (q * config.chord**2)  # per rad
        # the kinetic loads m omega_h h_dot and I_alpha omega_alpha alpha_dot, as coefficients
        # (config.reward_kinetic): per m/s of plunge rate and per rad/s of pitch rate
        omega_h = sec.frequency_ratio * omega_a
        inertia = mass * (sec.radius_of_gyration * sec.semichord) ** 2  # I_alpha [kg m^2/m]
        self.plunge_kinetic_coefficient = mass * omega_h / (q * config.chord)
        self.pitch_kinetic_coefficient = inertia * omega_a / (q * config.chord**2)
        # accelerometer arms from the elastic axis [m]
        x_ea = sec.elastic_axis_chord * config.chord
        self.arms = np.asarray(config.accelerometers, float) * config.chord - x_ea
        self._arm_list = self.arms.tolist()
        self.n_sensors = self.arms.size + 2
        self.max_plunge = config.max_plunge
        self.max_pitch = (
            None if config.max_pitch_deg is None else math.radians(config.max_pitch_deg)
        )

    def quantities(self, state: np.ndarray, acceleration: np.ndarray) -> dict[str, np.ndarray]:
        """The physical quantities of the sections.

        Parameters
        ----------
        state : numpy.ndarray
            ``(xi, alpha, xi', alpha')`` per airfoil, ``(N, 4)`` [solver units].
        acceleration : numpy.ndarray
            ``(xi'', alpha'')`` per airfoil, ``(N, 2)`` [per chord^2].

        Returns
        -------
        dict
            ``plunge`` [m], ``pitch`` [rad], ``plunge_rate`` [m/s], ``pitch_rate`` [rad/s],
            ``plunge_acceleration`` [m/s^2], ``pitch_acceleration`` [rad/s^2],
            ``bending_per_span`` [N/m], ``torsion_per_span`` [N m/m], ``bending_coefficient``,
            ``torsion_coefficient`` [-], ``acceleration_up`` ``(N, n_stations)`` [m/s^2].
        """
        b, w = self.semichord, self.rate_scale
        h = state[:, 0] * b
        alpha = state[:, 1]
        h_acc = acceleration[:, 0] * b * w * w
        a_acc = acceleration[:, 1] * w * w
        return {
            "plunge": h,
            "pitch": alpha,
            "plunge_rate": state[:, 2] * b * w,
            "pitch_rate": state[:, 3] * w,
            "plunge_acceleration": h_acc,
            "pitch_acceleration": a_acc,
            "bending_per_span": self.k_h * h,
            "torsion_per_span": self.k_alpha * alpha,
            "bending_coefficient": self.bending_coefficient * h,
            "torsion_coefficient": self.torsion_coefficient * alpha,
            "acceleration_up": -(h_acc[:, None] + self.arms[None, :] * a_acc[:, None]),
        }

    def kinetic_loads(self, quantities: dict) -> tuple:
        """The kinetic loads as coefficients, ``m omega_h h_dot / (q c)`` and ``I_alpha
        omega_alpha alpha_dot / (q c^2)`` [-], from :meth:`quantities` (arrays ``(N,)``) or
        :meth:`scalars` (floats); scaled like the bending and torsion coefficients.

        Parameters
        ----------
        quantities : dict
            With ``plunge_rate`` [m/s] and ``pitch_rate`` [rad/s].

        Returns
        -------
        tuple
            ``(plunge, pitch)`` kinetic load coefficients [-].
        """
        return (
            self.plunge_kinetic_coefficient * quantities["plunge_rate"],
            self.pitch_kinetic_coefficient * quantities["pitch_rate"],
        )

    def kinetic_rows(self, outputs: Sequence[str]) -> np.ndarray:
        """The kinetic load coefficients as rows on a model's outputs ``y``: ``rows @ y`` is
        :meth:`kinetic_loads` from the outputs ``xi_rate`` and ``alpha_rate`` (``h_dot = xi' b
        U / c`` [m/s], ``alpha_dot = alpha' U / c`` [rad/s], primes per chord travelled).

        Parameters
        ----------
        outputs : sequence of str
            The model's output names (with ``"xi_rate"`` and ``"alpha_rate"``).

        Returns
        -------
        numpy.ndarray
            ``(2, len(outputs))``: plunge, then pitch.
        """
        outputs = tuple(outputs)
        rows = np.zeros((2, len(outputs)))
        rows[0, outputs.index("xi_rate")] = (
            self.plunge_kinetic_coefficient * self.semichord * self.rate_scale
        )
        rows[1, outputs.index("alpha_rate")] = self.pitch_kinetic_coefficient * self.rate_scale
        return rows

    def scalars(
        self, state: Sequence[float], acceleration: Sequence[float]
    ) -> dict[str, float | list[float]]:
        """:meth:`quantities` of ONE section on python floats (the single env's).

        The arithmetic of :meth:`quantities` element by element (the same IEEE operations in
        the same order), so every value is bit for bit that of :meth:`quantities`.

        Parameters
        ----------
        state : sequence of float
            ``(xi, alpha, xi', alpha')`` [solver units].
        acceleration : sequence of float
            ``(xi'', alpha'')`` [per chord^2].

        Returns
        -------
        dict
            The keys of :meth:`quantities` in its order, floats, and ``acceleration_up`` a
            list of floats, one per accelerometer [m/s^2].
        """
        xi, alpha, xi_rate, alpha_rate = state
        xi_acc, alpha_acc = acceleration
        b, w = self.semichord, self.rate_scale
        h = xi * b
        h_acc = xi_acc * b * w * w
        a_acc = alpha_acc * w * w
        up = []
        for arm in self._arm_list:
            up.append(-(h_acc + arm * a_acc))
        return {
            "plunge": h,
            "pitch": alpha,
            "plunge_rate": xi_rate * b * w,
            "pitch_rate": alpha_rate * w,
            "plunge_acceleration": h_acc,
            "pitch_acceleration": a_acc,
            "bending_per_span": self.k_h * h,
            "torsion_per_span": self.k_alpha * alpha,
            "bending_coefficient": self.bending_coefficient * h,
            "torsion_coefficient": self.torsion_coefficient * alpha,
            "acceleration_up": up,
        }

    def observation_scalars(self, scalars: dict) -> list[float]:
        """:meth:`observation` of ONE section from :meth:`scalars`, as a list of floats
        (the same divisions)."""
        out = []
        for v in scalars["acceleration_up"]:
            out.append(v / ACCELERATION_SCALE)
        out.append(scalars["plunge"] / (PLUNGE_SCALE * self.semichord))
        out.append(scalars["pitch"] / PITCH_SCALE)
        return out

    def exceeded_scalars(self, scalars: dict) -> bool:
        """:meth:`exceeded` of ONE section from :meth:`scalars`."""
        if self.max_plunge is not None and abs(scalars["plunge"]) > self.max_plunge:
            return True
        return self.max_pitch is not None and abs(scalars["pitch"]) > self.max_pitch

    def observation(self, quantities: dict) -> np.ndarray:
        """Scaled sensors ``(N, n_stations + 2)``: accelerometers, then ``h`` and ``alpha``."""
        return np.concatenate(
            [
                quantities["acceleration_up"] / ACCELERATION_SCALE,
                (quantities["plunge"] / (PLUNGE_SCALE * self.semichord))[:, None],
                (quantities["pitch"] / PITCH_SCALE)[:, None],
            ],
            axis=1,
        )

    def observation_names(self) -> list[str]:
        """Names of :meth:`observation`'s entries."""
        return [f"accel_{x:g}c" for x in self.config.accelerometers] + ["plunge", "pitch"]

    def exceeded(self, quantities: dict) -> np.ndarray:
        """Whether ``|h| > max_plunge`` or ``|alpha| > max_pitch_deg``, ``(N,)`` bool."""
        out = np.zeros(quantities["plunge"].shape, dtype=bool)
        if self.max_plunge is not None:
            out |= np.abs(quantities["plunge"]) > self.max_plunge
        if self.max_pitch is not None:
            out |= np.abs(quantities["pitch"]) > self.max_pitch
        return out
