"""Checks of a reduced-order model against the full solver, in time and in frequency.

The model's inputs are samples every ``T`` chords, linearly interpolated in time in
between (first-order hold); the gust sample at the leading edge is convected over the
chord at ``U``. :func:`solver_response` feeds the full solver exactly that input, so
that comparisons measure the model-reduction error alone.
"""

from __future__ import annotations

import numpy as np

from .model import INPUTS, ReducedOrderModel, _channel_shapes, _outputs

__all__ = ["solver_incidence", "solver_response", "time_error", "frequency_response"]


def _foh(u: np.ndarray, t: np.ndarray) -> np.ndarray:
    """Linear interpolation of samples ``u[k]`` (at ``k = 0, 1, ...``, zero before) at ``t``."""
    k = np.arange(-1, u.shape[0])
    padded = np.concatenate([np.zeros(1), u])
    return np.interp(t, k, padded, right=u[-1] if u.size else 0.0)


def solver_incidence(model: ReducedOrderModel, u: np.ndarray) -> np.ndarray:
    """Solver incidence at every solver step for sampled model inputs.

    Parameters
    ----------
    model : ReducedOrderModel
        The model (its spec fixes lattice, time step, hinge, pivot).
    u : numpy.ndarray
        Inputs at the samples, shape ``(K, n_inputs)``.

    Returns
    -------
    numpy.ndarray
        Incidence, shape ``(K * steps_per_sample, n_panels)`` [rad], the sample
        ``k`` period being the solver steps ``(k-1) q .. k q - 1`` shifted so that the
        output of the last step of period ``k`` is compared with ``y_k``.
    """
    spec = model.spec
    sol = spec.solver()
    x = sol.control_points
    q = spec.steps_per_sample
    steps = u.shape[0] * q
    t = (np.arange(steps) + 0.5) / q - 1.0  # in samples; first period is (-1, 0]
    shapes = _channel_shapes(spec, x)
    shapes["plunge_rate"] = -np.ones_like(x)
    inc = np.zeros((steps, x.size))
    for j, name in enumerate(INPUTS):
        if name == "gust" or not np.any(u[:, j]):
            continue
        inc += _foh(u[:, j], t)[:, None] * shapes[name][None, :]
    g = u[:, INPUTS.index("gust")]
    if np.any(g):
        tt = t[:, None] - x[None, :] / spec.sample_time
        inc += _foh(g, tt.ravel()).reshape(tt.shape)
    return inc


def solver_response(model: ReducedOrderModel, u: np.ndarray) -> np.ndarray:
    """Full-solver outputs at the samples for the model's input convention.

    Parameters
    ----------
    model : ReducedOrderModel
    u : numpy.ndarray
        Inputs at the samples, shape ``(K, n_inputs)``.

    Returns
    -------
    numpy.ndarray
        Outputs, shape ``(K, n_outputs)``.
    """
    spec = model.spec
    sol = spec.solver()
    res = sol.run(solver_incidence(model, u))
    q = spec.steps_per_sample
    return _outputs(res, spec, sol.control_points)[q - 1 :: q]


def time_error(model: ReducedOrderModel, u: np.ndarray) -> np.ndarray:
    """Max error of the model over the full solver, per output, relative to the peak.

    Returns
    -------
    numpy.ndarray
        ``max_k |y_rom - y_full| / max_k |y_full|`` per output, shape ``(n_outputs,)``.
    """
    full = solver_response(model, u)
    rom = model.simulate(u)
    peak = np.max(np.abs(full), axis=0)
    return np.max(np.abs(rom - full), axis=0) / np.where(peak > 0, peak, 1.0)


def frequency_response(model: ReducedOrderModel, reduced_frequency, channel: str) -> np.ndarray:
    """Model frequency response of every output to one input channel.

    Parameters
    ----------
    model : ReducedOrderModel
    reduced_frequency : array_like
        ``k = omega c / (2 U)``, shape ``(F,)`` [-].
    channel : str
        Input name (one of ``INPUTS``).

    Returns
    -------
    numpy.ndarray
        Complex gains ``y / u`` for ``u = exp(i omega t)`` sampled at the model
        samples, shape ``(F, n_outputs)``.
    """
    a, b, c, d = model.matrices
    j = INPUTS.index(channel)
    k = np.atleast_1d(np.asarray(reduced_frequency, dtype=float))
    z = np.exp(1j * 2.0 * k * model.spec.sample_time)
    eye = np.eye(a.shape[0])
    return np.array([c @ np.linalg.solve(zi * eye - a, b[:, j]) + d[:, j] for zi in z])
