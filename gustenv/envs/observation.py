"""The layout of the env observation and the standard sensor-noise model (no Gymnasium here).

:class:`ObservationChannels` says where each measured quantity sits in the observation of
:class:`~gustenv.envs.GustAlleviationEnv` (the table of its docstring), so that error models
(:mod:`gustenv.benchmark.robustness`, :mod:`gustenv.envs.randomization`) act on the right
entries. :data:`SENSOR_NOISE` holds the standard deviations of a representative set of flight
sensors in physical units, and :func:`sensor_noise_std` turns them into scaled observation units.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from gustenv.envs.config import GustEnvConfig

__all__ = ["ObservationChannels", "SENSOR_NOISE", "sensor_noise_std"]

#: standard deviations of white sensor noise in physical units: lift and moment coefficients
#: ``cl``, ``cm`` [-]; actuator ``position`` and ``rate`` as fractions of their limits [-];
#: pressure taps ``tap`` (dcp) [-]; ``acceleration`` [g]; plunge strain ``plunge`` as a
#: fraction of the semichord b [-]; pitch strain ``pitch`` [rad]. Orders of magnitude of
#: flight-test load and strain instrumentation (a balance-free estimate of c_l from
#: accelerometers and pressure taps is good to about 0.01).
SENSOR_NOISE = {
    "cl": 0.01,
    "cm": 0.0025,
    "position": 0.005,
    "rate": 0.01,
    "tap": 0.01,
    "acceleration": 0.01,
    "plunge": 0.001,
    "pitch": 0.0002,
}


@dataclass(frozen=True)
class ObservationChannels:
    """Where each measured quantity sits in the env observation, and its scale.

    The layout is that of :class:`~gustenv.envs.GustAlleviationEnv` (its docstring's table):
    ``c_l``, ``c_m``, the actuator positions and rates, the preview upwash, the pressure taps,
    with a ``structure`` the accelerometers, the plunge and the pitch strain, and with
    ``air_data`` the Mach number and the dynamic pressure.

    Attributes
    ----------
    cl, cm, positions, rates, preview, taps, accelerometers, plunge, pitch, air_data : slice
        Entries of each quantity (empty slices where absent).
    n_obs : int
        Length of the observation.
    preview_distances : numpy.ndarray
        Preview sensor ranges upstream of the leading edge, ``(P,)`` [chords].
    airspeed : float
        True airspeed U of the configuration [m/s] (to turn m/s into ``w/U``).
    semichord : float
        b = c / 2 [m].
    high : numpy.ndarray
        Observation bounds (the env clips to ``[-high, high]``), ``(n_obs,)``.
    """

    cl: slice
    cm: slice
    positions: slice
    rates: slice
    preview: slice
    taps: slice
    accelerometers: slice
    plunge: slice
    pitch: slice
    air_data: slice
    n_obs: int
    preview_distances: np.ndarray
    airspeed: float
    semichord: float
    high: np.ndarray

    @classmethod
    def from_config(cls, config: GustEnvConfig) -> ObservationChannels:
        """The layout of the observation of an env of ``config``.

        Parameters
        ----------
        config : GustEnvConfig
            The env configuration.

        Returns
        -------
        ObservationChannels
            The layout.
        """
        from gustenv.envs.reward import OBS_BOUND

        n_act = len(config.surfaces)
        n_prev = len(config.preview_distances)
        k = 0

        def take(n: int) -> slice:
            nonlocal k
            s = slice(k, k + n)
            k += n
            return s

        cl, cm = take(1), take(1)
        positions, rates = take(n_act), take(n_act)
        preview, taps = take(n_prev), take(config.n_taps)
        n_acc = len(config.accelerometers) if config.structure is not None else 0
        accelerometers = take(n_acc)
        plunge = take(1 if config.structure is not None else 0)
        pitch = take(1 if config.structure is not None else 0)
        air_data = take(2 if config.air_data else 0)
        high = np.full(k, OBS_BOUND, dtype=np.float64)
        high[positions] = 1.0
        high[rates] = 1.0
        return cls(
            cl=cl,
            cm=cm,
            positions=positions,
            rates=rates,
            preview=preview,
            taps=taps,
            accelerometers=accelerometers,
            plunge=plunge,
            pitch=pitch,
            air_data=air_data,
            n_obs=k,
            preview_distances=np.asarray(config.preview_distances, dtype=np.float64),
            airspeed=float(config.flight.airspeed),
            semichord=0.5 * config.chord,
            high=high,
        )


def sensor_noise_std(channels: ObservationChannels, **std: float) -> np.ndarray:
    """Standard deviation of white noise on each observation entry, in scaled units.

    Parameters
    ----------
    channels : ObservationChannels
        The observation layout.
    **std : float
        Physical standard deviations, keys of :data:`SENSOR_NOISE` (missing keys take its
        values); units as there. The preview and the air data get none (the preview's errors
        are :class:`~gustenv.benchmark.robustness.LidarError`'s).

    Returns
    -------
    numpy.ndarray
        ``(n_obs,)`` [-]: each physical value divided by its observation scale
        (:mod:`gustenv.envs.reward`, :mod:`gustenv.envs.structure`).

    Raises
    ------
    ValueError
        For an unknown key or a negative or non-finite value.
    """
    from gustenv.envs.reward import CL_SCALE, CM_SCALE, DCP_SCALE
    from gustenv.envs.structure import PITCH_SCALE, PLUNGE_SCALE

    unknown = sorted(set(std) - set(SENSOR_NOISE))
    if unknown:
        raise ValueError(f"unknown sensor(s) {unknown}; the sensors are {list(SENSOR_NOISE)}")
    values = {**SENSOR_NOISE, **std}
    for name, value in values.items():
        if not (np.isfinite(value) and value >= 0.0):
            raise ValueError(f"sensor noise {name} must be finite and >= 0, got {value!r}")
    out = np.zeros(channels.n_obs)
    out[channels.cl] = values["cl"] / CL_SCALE
    out[channels.cm] = values["cm"] / CM_SCALE
    out[channels.positions] = values["position"]
    out[channels.rates] = values["rate"]
    out[channels.taps] = values["tap"] / DCP_SCALE
    out[channels.accelerometers] = values["acceleration"]  # the scale is one g
    out[channels.plunge] = values["plunge"] / PLUNGE_SCALE
    out[channels.pitch] = values["pitch"] / PITCH_SCALE
    return out
