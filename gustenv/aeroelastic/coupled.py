r"""The typical section coupled to the compressible UVLM, marched at full fidelity.

Each solver step (of ``dt`` chords) is solved **monolithically**: the structure's motion over the
step depends on the aerodynamic loads of that same step, and both are found together.

* The structure (:mod:`gustenv.aeroelastic.section`) is integrated exactly over the step with
  the generalised force of the step held (zero-order hold of the loads at the step midpoint, the
  exponential midpoint rule, second order): ``X_j = Phi X_{j-1} + Gamma F_j``.
* The solver sees the motion over the step as the env's actuators are seen (paper Eq. 2, step
  means): pitch about the elastic axis with the mean angle ``(alpha_{j-1} + alpha_j) / 2`` and the
  mean rate ``(alpha_j - alpha_{j-1}) / dt``, plunge with the mean rate
  ``(h_j - h_{j-1}) / (U dt)`` (incidence ``+h'/U``, ``h`` positive down).
* ``F_j = [-4 c_l / (pi mu), 8 c_{m,ea} / (pi mu)]`` is linear in the step's pressure jump,
  which is linear in the step's unknown potential increment: the incidence of the step is the
  known part plus a rank-2 term in the unknown, and
  :meth:`~gustenv.solver.CompressibleUVLM.step_coupled` solves the whole linear system exactly
  (Sherman-Morrison-Woodbury on the factorised influence matrix).

This is implicit in the coupling, so its stability depends neither on the step nor on the mass
ratio (a staggered explicit scheme, loads of the previous step driving the structure, is
unstable at low mass ratio: the added mass of the fluid then exceeds the structure's).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from gustenv.aeroelastic.section import TypicalSection, discrete_structure
from gustenv.kinematics._checks import positive
from gustenv.solver import CompressibleUVLM, StepLoads

__all__ = ["CoupledSection", "CoupledStep", "StructuralState", "motion_incidence_maps"]


@dataclass(frozen=True)
class StructuralState:
    r"""State of the section at a solver-step boundary (solver units).

    Attributes
    ----------
    xi, alpha : float
        Plunge ``h / b`` (positive down) [-] and pitch (nose up) [rad].
    xi_rate, alpha_rate : float
        Their rates per chord travelled, ``d/ds`` [1/chord].
    """

    xi: float
    alpha: float
    xi_rate: float
    alpha_rate: float

    def as_array(self) -> np.ndarray:
        """``(xi, alpha, xi', alpha')``, shape ``(4,)``."""
        return np.array([self.xi, self.alpha, self.xi_rate, self.alpha_rate])


@dataclass(frozen=True)
class CoupledStep:
    """One coupled step: the loads at its midpoint and the structure at its end.

    Attributes
    ----------
    loads : StepLoads
        The solver's loads (``cl``, ``cm_c4``, ``ch``, ``dcp``) at the step midpoint.
    cm_ea : float
        Moment about the elastic axis, nose up, per ``q c^2`` [-].
    state : numpy.ndarray
        ``(xi, alpha, xi', alpha')`` at the end of the step, shape ``(4,)``.
    force : numpy.ndarray
        Generalised force held over the step, shape ``(2,)`` [-].
    """

    loads: StepLoads
    cm_ea: float
    state: np.ndarray
    force: np.ndarray


def motion_incidence_maps(x: np.ndarray, x_ea: float, dt: float) -> tuple[np.ndarray, np.ndarray]:
    """Incidence of a step from the section's positions at its two boundaries.

    ``incidence = E0 @ (xi, alpha)_{j-1} + E1 @ (xi, alpha)_j``: the mean pitch angle, the mean
    pitch rate about ``x_ea`` and the mean plunge rate ``+ (xi_j - xi_{j-1}) / (2 dt)`` (``h/c =
    xi / 2`` positive down gives the incidence ``+h'``).

    Parameters
    ----------
    x : numpy.ndarray
        Control points ``x/c``, shape ``(n,)`` [-].
    x_ea : float
        Elastic axis ``x_ea/c`` [-].
    dt : float
        Step [chords travelled].

    Returns
    -------
    E0, E1 : numpy.ndarray
        Shapes ``(n, 2)`` [rad per unit ``xi`` or ``alpha``].
    """
    arm = (x - x_ea) / dt
    e1 = np.stack([np.full_like(x, 0.5 / dt), 0.5 + arm], axis=1)
    e0 = np.stack([np.full_like(x, -0.5 / dt), 0.5 - arm], axis=1)
    return e0, e1


class CoupledSection:
    """The typical section on the compressible UVLM, stepped at full fidelity.

    Parameters
    ----------
    section : TypicalSection
        The structure.
    mach : float
        Mach number (solver range) [-].
    speed_index : float
        :math:`V = U / (b\\,\\omega_\\alpha)`, > 0 [-].
    n_panels : int, optional
        Chordwise panels [-].
    dt : float, optional
        Solver step [chords travelled].
    hinge : float or None, optional
        Flap hinge ``x_h/c`` for the hinge moment [-].

    Attributes
    ----------
    state : numpy.ndarray
        ``(xi, alpha, xi', alpha')`` at the end of the last step, shape ``(4,)`` [-, rad, per
        chord].
    force : numpy.ndarray
        Generalised force held over the last step, shape ``(2,)`` (zeros after a reset) [-].

    Notes
    -----
    :meth:`step_unchecked` and :meth:`advance_unchecked` (the env's) use the coupling that the
    constructor (and every :meth:`step`) sets on :attr:`solver`
    (:meth:`~gustenv.solver.CompressibleUVLM.set_coupling`), unchecked: after coupling
    :attr:`solver` to other matrices, take a :meth:`step` (or set the coupling again) before
    the next unchecked one.

    Examples
    --------
    >>> from gustenv.aeroelastic import TypicalSection, CoupledSection
    >>> sec = TypicalSection(20.0, -0.2, 0.1, 0.49, 0.4)
    >>> sim = CoupledSection(sec, mach=0.5, speed_index=1.0, n_panels=20, dt=0.05)
    >>> step = sim.step(np.zeros(20))
    """

    def __init__(
        self,
        section: TypicalSection,
        mach: float,
        speed_index: float,
        n_panels: int = 40,
        dt: float = 0.025,
        hinge: float | None = None,
    ):
        if not isinstance(section, TypicalSection):
            raise TypeError(f"section must be a TypicalSection, got {type(section).__name__}")
        self.section = section
        self.speed_index = positive("speed_index", speed_index, "-")
        self.solver = CompressibleUVLM(mach, n_panels, dt, hinge=hinge)
        self.dt = self.solver.dt
        x = self.solver.control_points
        self.x_ea = section.elastic_axis_chord
        self._e0, self._e1 = motion_incidence_maps(x, self.x_ea, self.dt)
        self._phi, self._gamma = discrete_structure(section, self.speed_index, self.dt)
        h = self.solver.lattice.h
        edges = self.solver.lattice.nodes
        w_le = -(edges[1:] ** 2 - edges[:-1] ** 2) / 2.0
        # (c_l, c_m,ea) = P @ dcp; F = G (c_l, c_m,ea)
        self._p = np.stack([np.full(x.size, h), w_le + self.x_ea * h])
        self._g = section.force_matrix()
        # incidence per unit generalised force held over the step: E1 S Gamma
        self._gain = self._e1 @ self._gamma[:2] @ self._g
        self.solver.set_coupling(self._gain, self._p)
        self.reset()

    def reset(self, state=None) -> None:
        """Undisturbed flow; the structure at rest, or released from ``state``.

        Parameters
        ----------
        state : StructuralState or array_like, optional
            Initial ``(xi, alpha, xi', alpha')`` [-, rad, per chord]; default all zero.
        """
        self.solver.reset()
        if state is None:
            x0 = np.zeros(4)
        elif isinstance(state, StructuralState):
            x0 = state.as_array()
        else:
            x0 = np.asarray(state, dtype=float).reshape(-1)
            if x0.shape != (4,) or not np.all(np.isfinite(x0)):
                raise ValueError("state must be 4 finite numbers (xi, alpha, xi', alpha')")
        self.state = x0
        self.force = np.zeros(2)

    def step(self, incidence) -> CoupledStep:
        """One coupled solver step.

        Parameters
        ----------
        incidence : array_like
            Incidence of everything but the section's motion (flap, gust) at the control
            points at the step midpoint, shape ``(n_panels,)`` [rad].

        Returns
        -------
        CoupledStep
        """
        x_prev = self.state
        free = self._phi @ x_prev
        known = np.asarray(incidence, dtype=float) + self._e0 @ x_prev[:2] + self._e1 @ free[:2]
        loads = self.solver.step_coupled(known, self._gain, self._p)
        cm_ea = self._move(free, loads.cl, loads.cm_le)
        return CoupledStep(loads=loads, cm_ea=cm_ea, state=self.state.copy(), force=self.force)

    def _move(self, free: np.ndarray, cl: float, cm_le: float) -> float:
        """The structure at the end of a step from its free motion and the step's loads;
        ``cm_ea``."""
        cm_ea = cm_le + self.x_ea * cl
        self.force = force = self._g @ np.array([cl, cm_ea])
        self.state = free + self._gamma @ force
        return cm_ea

    def step_unchecked(self, incidence: np.ndarray) -> StepLoads:
        """:meth:`step` for a finite float64 ``(n_panels,)`` incidence, unchecked, returning
        the loads only (the same numbers; :attr:`state` and :attr:`force` as after
        :meth:`step`).

        Parameters
        ----------
        incidence : numpy.ndarray
            Incidence of everything but the section's motion at the control points at the
            step midpoint, finite float64, shape ``(n_panels,)`` [rad].

        Returns
        -------
        StepLoads
            The solver's loads at the step midpoint.
        """
        x_prev = self.state
        free = self._phi @ x_prev
        known = incidence + self._e0 @ x_prev[:2] + self._e1 @ free[:2]
        loads = self.solver.step_coupled_unchecked(known)
        self._move(free, loads.cl, loads.cm_le)
        return loads

    def advance_unchecked(self, incidence: np.ndarray) -> None:
        """:meth:`step_unchecked` without the loads (the same state and force afterwards).

        Parameters
        ----------
        incidence : numpy.ndarray
            As for :meth:`step_unchecked`, shape ``(n_panels,)`` [rad].
        """
        x_prev = self.state
        free = self._phi @ x_prev
        known = incidence + self._e0 @ x_prev[:2] + self._e1 @ free[:2]
        cl, cm_le = self.solver.advance_coupled_unchecked(known)
        self._move(free, cl, cm_le)

    def run(self, steps: int, incidence=None, state=None) -> dict:
        """March ``steps`` steps from undisturbed flow.

        Parameters
        ----------
        steps : int
            Number of solver steps, >= 1.
        incidence : array_like, optional
            External incidence per step, shape ``(steps, n_panels)`` [rad]; default 0.
        state : StructuralState or array_like, optional
            Initial structural state (see :meth:`reset`).

        Returns
        -------
        dict
            ``s`` (step midpoints [chords], ``(steps,)``), ``cl``, ``cm_c4``, ``cm_ea``,
            ``ch`` ``(steps,)``, and ``state`` ``(steps + 1, 4)`` at the step boundaries.
        """
        n = self.solver.n_panels
        if incidence is None:
            incidence = np.zeros((steps, n))
        incidence = np.asarray(incidence, dtype=float)
        if incidence.shape != (steps, n):
            raise ValueError(f"incidence must have shape ({steps}, {n}), got {incidence.shape}")
        self.reset(state)
        out = {k: np.empty(steps) for k in ("cl", "cm_c4", "cm_ea", "ch")}
        states = np.empty((steps + 1, 4))
        states[0] = self.state
        for j in range(steps):
            r = self.step(incidence[j])
            out["cl"][j], out["cm_c4"][j] = r.loads.cl, r.loads.cm_c4
            out["cm_ea"][j], out["ch"][j] = r.cm_ea, r.loads.ch
            states[j + 1] = r.state
        out["s"] = (np.arange(steps) + 0.5) * self.dt
        out["state"] = states
        return out
