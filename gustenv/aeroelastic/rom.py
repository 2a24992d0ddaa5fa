r"""The coupled reduced-order model: the aerodynamic ROM closed with the discretised section.

The coupling is that of the full-fidelity marching (:mod:`gustenv.aeroelastic.coupled`), step by
step: an aerodynamic ROM sampled at the **solver step** (``steps_per_sample = 1``, identified
with the pitch axis at the elastic axis) gives the loads of every solver step; the structure is
integrated exactly over the step with the step's generalised force held (zero-order hold,
:func:`~gustenv.aeroelastic.section.discrete_structure`) and enters the ROM's pitch and plunge
inputs through its positions at the step's boundaries. The force depends on the ROM's
feed-through of the very positions it moves, an algebraic loop solved exactly (a ``2 x 2``
system): the coupled ROM reproduces the coupled marching up to the aerodynamic ROM's own error.

The result is one discrete state space per solver step,

``z_{j+1} = A z_j + B e_j``, ``y_j = C z_j + D e_j``,

with the state ``z = (x_aero, X_j)`` (``X = (xi, alpha, xi', alpha')``), the external inputs
``e`` (the flap, camber and gust channels of the aerodynamic ROM present in it) and the outputs
of :data:`COUPLED_OUTPUTS`. :meth:`CoupledModel.lifted` turns it into a model sampled every
``q`` solver steps (a control period), whose input holds each external channel's values at the
``q`` boundaries of the period, exactly like the clamped airfoil's ROM. For a given Mach number
one aerodynamic ROM serves every speed index: only the structure changes.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass

import numpy as np
import scipy.signal as ss

from gustenv.aeroelastic.section import TypicalSection, discrete_structure
from gustenv.kinematics._checks import positive

__all__ = ["CoupledModel", "coupled_rom", "aero_spec", "COUPLED_OUTPUTS", "EXTERNAL_CHANNELS"]

#: external input channels of a coupled model (those of its aerodynamic ROM), in this order
EXTERNAL_CHANNELS = ("flap", "camber", "gust")
#: outputs of the coupled model (then the pressure taps of the aerodynamic ROM, if any):
#: aerodynamic loads of the last solver step of the period, and the structure at its end
COUPLED_OUTPUTS = (
    "cl",
    "cm_c4",
    "ch",
    "xi",
    "alpha",
    "xi_rate",
    "alpha_rate",
    "xi_acc",
    "alpha_acc",
    "cm_ea",
)


def aero_spec(section: TypicalSection, mach: float, **spec_fields):
    """The aerodynamic :class:`~gustenv.rom.RomSpec` of a section: pitch axis at the elastic axis,
    sampled at the solver step (``steps_per_sample = 1`` unless given).

    Parameters
    ----------
    section : TypicalSection
        The section.
    mach : float
        Mach number [-].
    **spec_fields
        Other :class:`~gustenv.rom.RomSpec` fields (``n_panels``, ``dt``, ``steps_per_sample``,
        ``hinge``, ``taps``, ...).

    Returns
    -------
    gustenv.rom.RomSpec
    """
    from gustenv.rom import RomSpec

    spec_fields.setdefault("steps_per_sample", 1)
    return RomSpec(mach=mach, pivot=section.elastic_axis_chord, **spec_fields)


@dataclass(frozen=True)
class CoupledModel:
    """A coupled aeroelastic ROM at one Mach number and speed index.

    Attributes
    ----------
    system : scipy.signal.dlti
        ``(A, B, C, D)`` with ``dt`` = the sample time [chords].
    section : TypicalSection
        The structure.
    speed_index : float
        :math:`V` [-].
    aero : gustenv.rom.ReducedOrderModel
        The aerodynamic ROM it closes.
    outputs : tuple of str
        Output names (:data:`COUPLED_OUTPUTS`, then the aerodynamic taps).
    channels : tuple of str
        External input channels, each a block of ``steps_per_sample`` boundary values.
    steps_per_sample : int
        Solver steps per sample [-].
    reduction : gustenv.rom.reduction.Reduction or None
        The balanced truncation that made this model (:meth:`reduced`), None if none.
    """

    system: ss.dlti
    section: TypicalSection
    speed_index: float
    aero: object
    outputs: tuple
    channels: tuple = EXTERNAL_CHANNELS
    steps_per_sample: int = 1
    reduction: object = None

    @property
    def matrices(self) -> tuple:
        """``(A, B, C, D)``."""
        s = self.system
        return s.A, s.B, s.C, s.D

    def input_slice(self, channel: str) -> slice:
        """Columns of an external channel: its values at the period's solver-step boundaries."""
        if channel not in self.channels:
            raise ValueError(f"channel must be one of {self.channels}, got {channel!r}")
        q = self.steps_per_sample
        j = self.channels.index(channel)
        return slice(j * q, (j + 1) * q)

    def lifted(self, steps_per_sample: int) -> CoupledModel:
        """The model sampled every ``q`` solver steps (a control period).

        With ``Z_k`` the state before the first step of period ``k`` and ``e_{k,i}`` the
        inputs of its step ``i = 1 .. q``: ``Z_{k+1} = A^q Z_k + sum_i A^(q-i) B e_{k,i}`` and
        the outputs of the period's last step ``y_k = C A^(q-1) Z_k + sum_(i<q) C A^(q-1-i) B
        e_{k,i} + D e_{k,q}``. Exact (a re-sampling, no approximation).

        Parameters
        ----------
        steps_per_sample : int
            ``q >= 1`` [-].

        Returns
        -------
        CoupledModel
        """
        if self.steps_per_sample != 1:
            raise ValueError("lift a model sampled at the solver step")
        q = int(steps_per_sample)
        if q < 1:
            raise ValueError(f"steps_per_sample must be >= 1, got {steps_per_sample}")
        a, b, c, d = self.matrices
        powers = [np.eye(a.shape[0])]
        for _ in range(q):
            powers.append(a @ powers[-1])
        n_e = b.shape[1]
        b_l = np.zeros((a.shape[0], n_e * q))
        d_l = np.zeros((c.shape[0], n_e * q))
        for i in range(1, q + 1):
            cols = np.arange(n_e) * q + (i - 1)  # channel-major blocks of q boundaries
            b_l[:, cols] = powers[q - i] @ b
            d_l[:, cols] = c @ powers[q - 1 - i] @ b if i < q else d
        return CoupledModel(
            system=ss.dlti(powers[q], b_l, c @ powers[q - 1], d_l, dt=self.system.dt * q),
            section=self.section,
            speed_index=self.speed_index,
            aero=self.aero,
            outputs=self.outputs,
            channels=self.channels,
            steps_per_sample=q,
        )

    def reduced(self, tolerance: float) -> CoupledModel:
        """The model reduced by balanced truncation, its unstable part kept exactly.

        :func:`gustenv.rom.reduction.balanced_truncation`: the smallest order whose error bound
        (H-infinity norm of the error of every output, in units of that output's H2 norm) is at
        most ``tolerance``. The outputs, inputs, feed-through and unstable eigenvalues are
        those of this model; the states are no longer ``(x_aero, X)`` (the structure's state
        is an output). What was done is in :attr:`reduction`.

        Parameters
        ----------
        tolerance : float
            > 0 [-].

        Returns
        -------
        CoupledModel
        """
        from gustenv.rom.reduction import balanced_truncation

        a_r, b_r, c_r, d_r, info = balanced_truncation(*self.matrices, tolerance)
        system = ss.dlti(a_r, b_r, c_r, d_r, dt=self.system.dt)
        return dataclasses.replace(self, system=system, reduction=info)

    def output_index(self, name: str) -> int:
        """Row of an output."""
        return self.outputs.index(name)

    def eigenvalues(self) -> np.ndarray:
        """Eigenvalues of ``A`` (discrete, per sample period)."""
        return np.linalg.eigvals(self.system.A)

    def simulate(self, e: np.ndarray, z0=None) -> np.ndarray:
        """Outputs for external inputs ``e`` of shape ``(K, n_e)``, from rest (or ``z0``)."""
        a, b, c, d = self.matrices
        z = np.zeros(a.shape[0]) if z0 is None else np.asarray(z0, float)
        y = np.empty((e.shape[0], c.shape[0]))
        for k in range(e.shape[0]):
            y[k] = c @ z + d @ e[k]
            z = a @ z + b @ e[k]
        return y


def coupled_rom(section: TypicalSection, aero, speed_index: float) -> CoupledModel:
    """Close an aerodynamic ROM sampled at the solver step with the section at a speed index.

    Parameters
    ----------
    section : TypicalSection
        The structure.
    aero : gustenv.rom.ReducedOrderModel
        The aerodynamic ROM, identified with ``steps_per_sample = 1`` and ``pivot =
        section.elastic_axis_chord`` (:func:`aero_spec`), with the pitch and plunge channels.
    speed_index : float
        :math:`V = U / (b \\omega_\\alpha)`, > 0 [-].

    Returns
    -------
    CoupledModel
        Sampled at the solver step; see :meth:`CoupledModel.lifted` for a control period.

    Notes
    -----
    The model reproduces the coupled marching's responses to its inputs from rest. It has no
    state for "the air at rest, the section displaced" (the aerodynamic ROM is an input-output
    realisation, and no input history of the flow reaches that state): disturb the section
    through an input (a gust, the flap), as the envs do.
    """
    v = positive("speed_index", speed_index, "-")
    spec = aero.spec
    x_ea = section.elastic_axis_chord
    if not math.isclose(spec.pivot, x_ea, rel_tol=0.0, abs_tol=1e-12):
        raise ValueError(
            f"the aerodynamic ROM's pitch axis ({spec.pivot:g} c) must be the elastic axis "
            f"({x_ea:g} c): identify it with gustenv.aeroelastic.aero_spec"
        )
    if spec.steps_per_sample != 1:
        raise ValueError(
            "the aerodynamic ROM must be sampled at the solver step (steps_per_sample = 1), "
            f"got {spec.steps_per_sample}: the structure is coupled step by step"
        )
    if not {"pitch", "plunge"} <= set(aero.channels):
        raise ValueError(
            f"the aerodynamic ROM needs the pitch and plunge channels, has {aero.channels}"
        )
    dt = spec.dt
    a, b, c, d = aero.matrices
    nx, p = a.shape[0], c.shape[0]
    phi, gamma = discrete_structure(section, v, dt)
    # the ROM's pitch and plunge inputs at the step's end boundary: alpha_j and h_up / c =
    # -xi_j / 2, with X_j = Phi X_{j-1} + Gamma F_j
    n_in = b.shape[1]
    sel = np.zeros((n_in, 4))
    sel[aero.input_slice("pitch").start, 1] = 1.0
    sel[aero.input_slice("plunge").start, 0] = -0.5
    wx = sel @ phi
    wf = sel @ gamma
    ext_channels = tuple(ch for ch in EXTERNAL_CHANNELS if ch in aero.channels)
    ext = np.array([aero.input_slice(ch).start for ch in ext_channels], dtype=int)
    b_e, d_e = b[:, ext], d[:, ext]
    # F = H y with y = (cl, cm_c4, ch, taps): cm_ea = cm_c4 + (x_ea - 1/4) cl
    py = np.zeros((2, p))
    py[0, 0] = 1.0
    py[1, 0], py[1, 1] = x_ea - 0.25, 1.0
    h = section.force_matrix() @ py
    r = np.linalg.inv(np.eye(2) - h @ d @ wf)
    f_x = r @ h @ c  # F_j = f_x x_j + f_X X_{j-1} + f_e e_j
    f_X = r @ h @ d @ wx
    f_e = r @ h @ d_e
    u_x, u_X, u_e = wf @ f_x, wx + wf @ f_X, wf @ f_e
    nz, n_e = nx + 4, ext.size
    ix, iX = slice(0, nx), slice(nx, nz)
    az = np.zeros((nz, nz))
    bz = np.zeros((nz, n_e))
    az[ix, ix] = a + b @ u_x
    az[ix, iX] = b @ u_X
    bz[ix] = b_e + b @ u_e
    az[iX, ix] = gamma @ f_x
    az[iX, iX] = phi + gamma @ f_X
    bz[iX] = gamma @ f_e
    # outputs of step j: the loads, the structure at the step's end (= next X), its
    # accelerations from the equations of motion with F_j, and cm_ea
    cy = np.hstack([c + d @ u_x, d @ u_X])
    dy = d_e + d @ u_e
    cx, dx = az[iX], bz[iX]
    minv = np.linalg.inv(section.mass_matrix())
    k_s, c_s = section.stiffness_damping(v)
    ks_cs = np.hstack([k_s, c_s])
    acc_c = minv @ (np.hstack([f_x, f_X]) - ks_cs @ cx)
    acc_d = minv @ (f_e - ks_cs @ dx)
    cm_c = cy[1] + (x_ea - 0.25) * cy[0]
    cm_d = dy[1] + (x_ea - 0.25) * dy[0]
    c_all = np.vstack([cy[:3], cx, acc_c, cm_c[None], cy[3:]])
    d_all = np.vstack([dy[:3], dx, acc_d, cm_d[None], dy[3:]])
    return CoupledModel(
        system=ss.dlti(az, bz, c_all, d_all, dt=dt),
        section=section,
        speed_index=v,
        aero=aero,
        outputs=COUPLED_OUTPUTS + tuple(aero.outputs[3:]),
        channels=ext_channels,
        steps_per_sample=1,
    )
