"""The compressible unsteady vortex-lattice method (UVLM) for a thin profile.

Non-dimensional core: chord ``c = 1``, free stream ``U = 1``, time in chords
travelled ``s = U t / c`` (semichords are ``2 s``). The profile lies on ``0 <= x <= 1``
with the leading edge at ``x = 0``.

Time marching (Hernandes & Soviero, numerical model): layer ``k = 1, 2, ...`` of
dipole panels with unknown potential jumps ``dmu^k`` is created at ``(k - 1) dt``;
the boundary condition is enforced at the midpoint of its step,
``t_k = (k - 1/2) dt``, where layer ``k - m`` has age ``(m + 1/2) dt``. The normal
velocity induced by all layers must cancel the effective incidence:

``A_0 dmu^k = -alpha_eff(t_k) - sum_{m>=1} A_m dmu^{k-m}``,

with ``A_0`` carrying the piston term (paper Eq. 8) and, in supersonic flow, the
persistent local Ackeret term acting on the cumulative circulation. In subsonic
flow the trailing-edge node of every layer is a free vortex convected from the
trailing edge (the wake, Kutta condition).

Loads (paper Eq. 4, non-dimensional): ``dcp = 2 (d mu/dt + d mu/dx)`` with
``mu`` the cumulative potential jump; ``d mu/dt`` of a panel is its newest
increment over ``dt``; ``d mu/dx`` is centred in subsonic flow (node values are
averages of the adjacent panels, 0 at the leading edge, the last panel's value at
the trailing edge) and upwind in supersonic flow, so that in both
``integral d mu/dx dx`` is the trailing-edge potential jump.
``dcp`` is positive for lift, moments are positive nose-up.

Sign conventions (the one statement of them; the ROM, the env and the tools refer here)
---------------------------------------------------------------------------------------
* ``dcp = (p_lower - p_upper) / q`` is positive for lift; ``cl`` per ``q c`` is positive up.
* ``cm_le`` and ``cm_c4`` (about the leading edge and the quarter chord, per ``q c^2``) are
  positive **nose up**: ``cm_le = -int x dcp dx``.
* The flap angle ``delta`` is positive **trailing edge down** (camber line
  ``z = -delta (x - x_h)`` aft of the hinge, :class:`gustenv.kinematics.FlapMode`), the same
  rotation sense as a nose-up pitch.
* The **hinge moment** ``ch`` (per ``q c^2``) is the moment about the hinge ``x_h`` of the load
  aft of the hinge, ``ch = -int_{x_h}^1 (x - x_h) dcp dx``, **positive when it tends to
  deflect the trailing edge down**, i.e. in the sense of a positive ``delta`` (the NACA
  convention, and Theodorsen's ``T_beta``). Lift on the flap pushes its trailing edge up, so a
  trailing-edge-down flap has ``ch < 0`` (thin-airfoil theory: ``dch/ddelta = -0.0590`` per
  radian for ``x_h = 0.75`` at ``M = 0``, :func:`gustenv.reference.steady_flap_loads`).
* The hinge may lie inside a panel: the quadrature weights then split that panel at ``x_h``
  (``dcp`` is constant on each panel).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
import scipy.linalg as sla

from .history import DirectHistory, DyadicFFTHistory
from .kernels import piston_self_downwash, supersonic_local_factor
from .lattice import Lattice, dense_influence, layer_influence

__all__ = [
    "CompressibleUVLM",
    "SolverResult",
    "StepLoads",
    "SONIC_BAND",
    "MAX_PANELS",
    "solver_memory_bytes",
    "format_bytes",
]

#: Mach numbers with ``|M - 1| < SONIC_BAND`` are refused: there the linearised
#: theory is invalid (transonic flow), the Prandtl-Glauert / Ackeret factors exceed
#: ``1/sqrt(2 * SONIC_BAND) ~ 7`` and the subsonic transient (the trailing-edge wave
#: travels upstream at ``a - U``) lasts longer than ``1/SONIC_BAND`` = 100 chords.
SONIC_BAND = 0.01

_METHODS = ("fast", "direct")

#: LAPACK's getrs for float64, the routine that ``scipy.linalg.lu_solve`` calls for the
#: solver's factors (the same numbers, without its per-call argument handling, which took a
#: quarter of a step's time at 40 panels); module level, so that the solver pickles
_dgetrs = sla.lapack.dgetrs


@dataclass(frozen=True)
class StepLoads:
    """Loads of one time step, at its midpoint.

    Attributes
    ----------
    s : float
        Chords travelled at the step midpoint ``(k - 1/2) dt`` [chords].
    cl, cm_le, cm_c4, ch : float
        Lift, moment about the leading edge and the quarter chord (nose-up
        positive, per ``c^2``) and flap hinge moment (per ``c^2``, positive when it
        tends to deflect the trailing edge down; 0 without a hinge; module
        docstring) [-].
    dcp : numpy.ndarray
        Lifting pressure jump at the control points, shape ``(n_panels,)`` [-].
    """

    s: float
    cl: float
    cm_le: float
    cm_c4: float
    ch: float
    dcp: np.ndarray


@dataclass(frozen=True)
class SolverResult:
    """Time histories of a whole run (time on the first axis).

    Attributes
    ----------
    s : numpy.ndarray
        Chords travelled at the step midpoints, shape ``(n_steps,)`` [chords].
    cl, cm_le, cm_c4, ch : numpy.ndarray
        Lift, leading-edge and quarter-chord moments (nose-up positive) and hinge
        moment (positive when it tends to deflect the trailing edge down, see the
        module docstring), each shape ``(n_steps,)`` [-].
    dcp : numpy.ndarray
        Lifting pressure jump at the control points, ``(n_steps, n_panels)`` [-].
    control_points : numpy.ndarray
        ``x/c`` of the control points, shape ``(n_panels,)`` [-].
    mach, dt : float
        Mach number [-] and time step [chords].
    """

    s: np.ndarray
    cl: np.ndarray
    cm_le: np.ndarray
    cm_c4: np.ndarray
    ch: np.ndarray
    dcp: np.ndarray
    control_points: np.ndarray
    mach: float
    dt: float
    meta: dict = field(default_factory=dict)


#: Most panels the solver accepts. The fast history's dense in-block matrices take
#: ``(2 (b - 1) + 2) 8 n^2`` bytes while they are built (b = 16): about 1 GiB at 2048 panels.
MAX_PANELS = 2048


def format_bytes(size: float) -> str:
    """A byte count in binary units, e.g. ``"7.45 GiB"``.

    Parameters
    ----------
    size : float
        Number of bytes, >= 0 [bytes].

    Returns
    -------
    str
        Three significant digits and the unit (B, KiB, MiB, GiB, TiB, PiB, EiB).
    """
    units = ("B", "KiB", "MiB", "GiB", "TiB", "PiB")
    value = float(size)
    for unit in units:
        if abs(value) < 1024.0:
            return f"{value:.3g} {unit}"
        value /= 1024.0
    return f"{value:.3g} EiB"


def solver_memory_bytes(n_panels: int, method: str = "fast") -> int:
    """Memory that building a :class:`CompressibleUVLM` takes, before the first step [bytes].

    Parameters
    ----------
    n_panels : int
        Chordwise panels ``n`` [-].
    method : {"fast", "direct"}, optional
        History sum.

    Returns
    -------
    int
        The peak of the set-up: for ``"fast"`` the age-0 matrix and its LU factors (``2 n^2``
        floats) and the dense matrices of the lags below the base block (``b - 1 = 15`` of
        them, ``n^2`` floats each, built and then copied once); for ``"direct"`` the age-0
        matrix, its factors and one influence matrix (``3 n^2`` floats). The history then grows
        with the steps: about ``16 n`` bytes per step for ``"fast"``
        (:class:`~gustenv.solver.history.DyadicFFTHistory`), ``8 n^2`` for ``"direct"``.
    """
    n = int(n_panels)
    matrices = 2 + 2 * 15 if method == "fast" else 3
    return 8 * matrices * n * n


def _finite(loads: StepLoads) -> bool:
    """Whether every load of a step is finite (``cl`` sums ``dcp``: a non-finite ``dcp`` entry
    makes it non-finite too, so the scalars tell)."""
    return (
        math.isfinite(loads.cl)
        and math.isfinite(loads.cm_le)
        and math.isfinite(loads.cm_c4)
        and math.isfinite(loads.ch)
    )


def _real_array(incidence) -> np.ndarray:
    """``incidence`` as a float64 array, or a ValueError if it is not real-valued."""
    array = np.asarray(incidence)
    if array.dtype.kind not in "iuf":
        raise ValueError(
            "incidence must be real numbers [rad] (a float or integer array or scalar), got "
            f"{f'dtype {array.dtype}' if isinstance(incidence, np.ndarray) else repr(incidence)}"
        )
    return array.astype(np.float64, copy=False)


def _real(name: str, value, unit: str) -> float:
    """``value`` as a float, or a ValueError if it is not a real number (str, bool, complex)."""
    if isinstance(value, bool) or not isinstance(value, (int, float, np.integer, np.floating)):
        raise ValueError(f"{name} must be a real number [{unit}], got {value!r}")
    return float(value)


def _check_mach(mach) -> float:
    mach = _real("mach", mach, "-")
    if not math.isfinite(mach) or mach < 0.0:
        raise ValueError(f"mach must be finite and >= 0, got {mach}")
    if abs(mach - 1.0) < SONIC_BAND:
        raise ValueError(
            f"mach = {mach} is transonic: the linearised solver needs 0 <= M <= "
            f"{1 - SONIC_BAND} or M >= {1 + SONIC_BAND}"
        )
    return mach


def _check_panels(n_panels, method: str) -> int:
    requirement = f"an integer in [2, {MAX_PANELS}]"
    if isinstance(n_panels, bool) or not isinstance(n_panels, (int, np.integer)):
        raise ValueError(f"n_panels must be {requirement}, got {n_panels!r}")
    if n_panels < 2:
        raise ValueError(f"n_panels must be {requirement}, got {n_panels}")
    if n_panels > MAX_PANELS:
        raise ValueError(
            f"n_panels must be {requirement}: n_panels = {n_panels} would need about "
            f"{format_bytes(solver_memory_bytes(n_panels, method))} for the influence matrices "
            f"({format_bytes(solver_memory_bytes(MAX_PANELS, method))} at {MAX_PANELS})"
        )
    return int(n_panels)


class CompressibleUVLM:
    """Compressible unsteady vortex-lattice solver of a thin profile.

    Parameters
    ----------
    mach : float
        Free-stream Mach number, ``0 <= M <= 0.99`` (``M = 0`` is the exact
        incompressible limit) or ``M >= 1.01`` [-].
    n_panels : int
        Number of equal chordwise panels, in ``[2, MAX_PANELS]`` = [2, 2048] (the set-up
        takes ``solver_memory_bytes(n_panels)``, about 1 GiB at 2048) [-].
    dt : float
        Time step in chords travelled, ``U dt / c > 0`` [chords].
    method : {"fast", "direct"}, optional
        History sum: ``"fast"`` (dyadic FFT blocking, the default) or ``"direct"``
        (the plain ``O(n^2 K^2)`` sum, kept as the reference). Both give the
        same numbers up to round-off.
    hinge : float, optional
        Flap hinge position ``x_h / c`` in ``(0, 1)`` for the hinge moment ``ch``
        (any position; it need not be a panel edge) [-].
    wake_lag : float, optional
        Where the trailing-edge vortex of a layer of lag ``m`` sits in subsonic flow:
        ``x = 1 + (m + wake_lag) dt``. The default 0 is the paper's sequence: the
        trailing-edge vortex is bound at the trailing edge when its layer is solved
        and is shed at ``U`` during the following step. ``0.5`` convects it from the
        creation of its layer instead (half a step further); it roughly doubles the
        discretisation error of the lift at ``n = 100`` [steps].

    Examples
    --------
    >>> sol = CompressibleUVLM(mach=0.5, n_panels=100, dt=0.005)
    >>> res = sol.run(np.full((200, 100), 0.01))   # step of 0.01 rad
    >>> round(float(res.cl[0] / 0.01), 2)           # the piston value 4/M = 8 at the first step
    8.0

    References
    ----------
    F. Hernandes and P. A. O. Soviero, "Compressible unsteady vortex lattice method
    for arbitrary two-dimensional motion of thin profiles", Eqs. (1)-(8).
    """

    def __init__(
        self,
        mach: float,
        n_panels: int = 100,
        dt: float = 0.005,
        *,
        method: str = "fast",
        hinge: float | None = None,
        wake_lag: float = 0.0,
    ):
        self.mach = _check_mach(mach)
        if not isinstance(method, str) or method not in _METHODS:
            raise ValueError(f"method must be one of {_METHODS}, got {method!r}")
        self.method = method
        self.n_panels = _check_panels(n_panels, method)
        dt = _real("dt", dt, "chords travelled")
        if not math.isfinite(dt) or dt <= 0.0:
            raise ValueError(f"dt must be finite and > 0 [chords travelled], got {dt}")
        self.dt = dt
        if hinge is not None:
            hinge = _real("hinge", hinge, "x/c")
            if not (0.0 < hinge < 1.0):
                raise ValueError(f"hinge must be in (0, 1) [x/c], got {hinge}")
        self.hinge = hinge
        self.wake_lag = _real("wake_lag", wake_lag, "steps")
        if not (0.0 <= self.wake_lag <= 1.0):
            raise ValueError(f"wake_lag must be in [0, 1] [steps], got {wake_lag}")

        self.lattice = Lattice(self.n_panels)
        n, h = self.n_panels, self.lattice.h
        self.supersonic = self.mach > 1.0
        # matrix of the solve: newest layer (age dt/2) + piston (+ local Ackeret term)
        a0 = dense_influence(*self._influence(np.array([0])))[0]
        a0[np.diag_indices(n)] += piston_self_downwash(self.mach, dt)
        if self.supersonic:
            q = supersonic_local_factor(self.mach, h)
            self._local = q * (np.eye(n) - np.eye(n, k=-1))
            a0 += self._local
        else:
            self._local = None
        self._lu = sla.lu_factor(a0)
        x = self.lattice.control_points
        edges = self.lattice.nodes
        # quadrature weights of the moments (dcp is constant on each panel); the hinge
        # weight -int (x - x_h) dx over the part of each panel aft of x_h (module docstring)
        self._w_le = -(edges[1:] ** 2 - edges[:-1] ** 2) / 2.0
        if hinge is None:
            self._w_hinge = np.zeros(n)
        else:
            lo = np.maximum(edges[:-1], hinge) - hinge
            hi = np.maximum(edges[1:], hinge) - hinge
            self._w_hinge = -(hi**2 - lo**2) / 2.0
        self._x = x
        history_cls = DirectHistory if method == "direct" else DyadicFFTHistory
        self._history = history_cls(self._influence, n)
        self.reset()

    # ------------------------------------------------------------------ set-up
    def _influence(self, lags: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        lags = np.asarray(lags, dtype=float)
        ages = (lags + 0.5) * self.dt
        wake = None if self.supersonic else 1.0 + (lags + self.wake_lag) * self.dt
        return layer_influence(self.lattice, self.mach, ages, wake)

    @property
    def control_points(self) -> np.ndarray:
        """``x/c`` of the collocation points, shape ``(n_panels,)`` [-]."""
        return self._x.copy()

    @property
    def step_count(self) -> int:
        """Number of steps taken since the last reset [-]."""
        return self._k

    def reset(self) -> None:
        """Return to the undisturbed state (no layers, time 0)."""
        self._history.reset()
        self._mu = np.zeros(self.n_panels)
        self._k = 0

    # ------------------------------------------------------------------ marching
    def step(self, incidence) -> StepLoads:
        """Advance one time step.

        Parameters
        ----------
        incidence : array_like
            Effective local angle of attack at the control points at this step's
            midpoint, shape ``(n_panels,)`` or a scalar for a uniform value [rad]
            (an upwash gust ``w_g`` enters as ``w_g / U``).

        Returns
        -------
        StepLoads
            The loads at this step's midpoint.

        Raises
        ------
        ValueError
            If ``incidence`` has the wrong shape or is not finite, or if it is so large that
            the loads overflow float64 (checked on the result, since the scheme is linear and
            no input bound is universal; the solver state is then left unchanged).
        """
        alpha = _real_array(incidence)
        if alpha.ndim == 0:
            alpha = np.full(self.n_panels, float(alpha))
        if alpha.shape != (self.n_panels,):
            raise ValueError(
                f"incidence must have shape ({self.n_panels},) or be a scalar, got {alpha.shape}"
            )
        if not np.all(np.isfinite(alpha)):
            raise ValueError("incidence must be finite (got NaN or inf)")
        return self._step(alpha)

    def step_unchecked(self, incidence: np.ndarray) -> StepLoads:
        """:meth:`step` without the checks of its argument, for callers that guarantee them.

        Parameters
        ----------
        incidence : numpy.ndarray
            Finite float64 incidence at the control points, shape ``(n_panels,)`` [rad]
            (as for :meth:`step`; nothing is checked but the overflow of the loads).

        Returns
        -------
        StepLoads
            The loads at this step's midpoint, identical to :meth:`step`'s.
        """
        return self._step(incidence)

    def advance_unchecked(self, incidence: np.ndarray) -> None:
        """Advance one step like :meth:`step_unchecked` without computing its loads.

        For callers that need the loads of some steps only (the env reads those of the last
        solver step of a control step): the state after the step is exactly that of
        :meth:`step`. The step is committed only if its increments are finite.

        Parameters
        ----------
        incidence : numpy.ndarray
            Finite float64 incidence at the control points, shape ``(n_panels,)`` [rad].

        Raises
        ------
        ValueError
            If the increments overflow float64 (the solver state is then unchanged).
        """
        with np.errstate(over="ignore", invalid="ignore"):
            rhs = -incidence - self._history.pending()
            if self._local is not None:
                rhs -= self._local @ self._mu
            dmu = self._solve(rhs)
            mu = self._mu + dmu
        if not np.isfinite(dmu).all():
            raise ValueError(
                f"incidence too large: step {self._k + 1} overflows float64 (max |incidence| = "
                f"{np.abs(incidence).max():.3g} rad); the solver is linear, scale the input down"
            )
        self._history.push(dmu)
        self._mu = mu
        self._k += 1

    def _solve(self, rhs: np.ndarray) -> np.ndarray:
        """``A_0^{-1} rhs`` from the LU factors (``scipy.linalg.lu_solve``'s LAPACK call)."""
        x, info = _dgetrs(self._lu[0], self._lu[1], rhs, trans=0, overwrite_b=False)
        if info != 0:
            raise ValueError(f"illegal value in {-info}th argument of internal getrs")
        return x

    def _step(self, alpha: np.ndarray) -> StepLoads:
        # the step is computed first and committed only if it is finite: an incidence so
        # large that float64 overflows (the scheme is linear, so only the result can tell)
        # raises and leaves the solver as it was
        with np.errstate(over="ignore", invalid="ignore"):
            rhs = -alpha - self._history.pending()
            if self._local is not None:
                rhs -= self._local @ self._mu
            dmu = self._solve(rhs)
            mu = self._mu + dmu
            loads = self._loads(dmu, mu, self._k + 1)
        if not _finite(loads):
            raise ValueError(
                f"incidence too large: the loads of step {self._k + 1} overflow float64 "
                f"(max |incidence| = {np.abs(alpha).max():.3g} rad in this step); the solver is "
                "linear, scale the input down and the loads up"
            )
        self._history.push(dmu)
        self._mu = mu
        self._k += 1
        return loads

    def _loads(self, dmu: np.ndarray, mu: np.ndarray, k: float) -> StepLoads:
        """Loads at the midpoint of step ``k`` with increments ``dmu`` and potential ``mu``."""
        h = self.lattice.h
        dcp = self._pressure(dmu, mu)
        cl = float(dcp.sum() * h)
        cm_le = float(dcp @ self._w_le)
        return StepLoads(
            s=(k - 0.5) * self.dt,
            cl=cl,
            cm_le=cm_le,
            cm_c4=cm_le + 0.25 * cl,
            ch=float(dcp @ self._w_hinge),
            dcp=dcp,
        )

    def _pressure(self, dmu: np.ndarray, mu: np.ndarray) -> np.ndarray:
        """``dcp`` at the control points from a step's increments ``dmu`` and potential ``mu``."""
        h = self.lattice.h
        if self.supersonic:
            # upwind: the jump at node i belongs to panel i (information only travels
            # downstream; the same discretisation as the local Ackeret term)
            dmu_dx = np.diff(mu, prepend=0.0) / h
        else:
            # centred: node values are the averages of the adjacent panels, 0 at the
            # leading edge and the last panel's value at the trailing edge
            nodal = np.empty(self.n_panels + 1)
            nodal[0] = 0.0
            nodal[1:-1] = 0.5 * (mu[:-1] + mu[1:])
            nodal[-1] = mu[-1]
            dmu_dx = (nodal[1:] - nodal[:-1]) / h  # np.diff(nodal) / h
        return 2.0 * (dmu / self.dt + dmu_dx)

    def pressure_operator(self) -> tuple[np.ndarray, np.ndarray]:
        """The pressure jump as a linear map of this step's increment and the new potential.

        ``dcp = Q_dmu @ dmu + Q_mu @ mu`` with ``mu`` the cumulative potential jump after the
        step (paper Eq. 4; ``d mu/dx`` centred in subsonic flow, upwind in supersonic flow, as
        in :meth:`step`).

        Returns
        -------
        Q_dmu, Q_mu : numpy.ndarray
            Shapes ``(n_panels, n_panels)`` [per chord].
        """
        n, h = self.n_panels, self.lattice.h
        q_dmu = (2.0 / self.dt) * np.eye(n)
        if self.supersonic:
            d = (np.eye(n) - np.eye(n, k=-1)) / h
        else:
            nodal = np.zeros((n + 1, n))
            nodal[1:-1] = 0.5 * (np.eye(n)[:-1] + np.eye(n)[1:])
            nodal[-1, -1] = 1.0
            d = np.diff(nodal, axis=0) / h
        return q_dmu, 2.0 * d

    def step_coupled(self, incidence, gain: np.ndarray, functional: np.ndarray) -> StepLoads:
        """Advance one step with incidence that responds, within the step, to the loads.

        The effective incidence of the step is ``incidence + gain @ (functional @ dcp)``: a
        structure (or any linear system) whose motion over the step depends linearly on
        generalised loads ``g = functional @ dcp`` of this very step. The step is solved
        monolithically (exactly, for the linear system): with ``dcp = Q dmu + r``
        (:meth:`pressure_operator`), ``(A_0 + gain functional Q) dmu = -incidence -
        gain functional r - history``, a rank-``r`` update of the factorised ``A_0`` solved
        by the Sherman-Morrison-Woodbury identity. Stability therefore does not depend on
        the step or on the ratio of structural to added (fluid) mass.

        Parameters
        ----------
        incidence : array_like
            The part of the effective incidence known before the step, shape ``(n_panels,)``
            [rad].
        gain : numpy.ndarray
            Incidence per unit generalised load, shape ``(n_panels, r)`` [rad].
        functional : numpy.ndarray
            Generalised loads per unit ``dcp`` at the control points, shape ``(r, n_panels)``.

        Returns
        -------
        StepLoads
            The loads at this step's midpoint.

        References
        ----------
        W. W. Hager, "Updating the inverse of a matrix", SIAM Review 31(2), 1989 (the
        Woodbury identity).
        """
        alpha = np.asarray(incidence, dtype=float)
        if alpha.shape != (self.n_panels,) or not np.all(np.isfinite(alpha)):
            raise ValueError(f"incidence must be finite with shape ({self.n_panels},)")
        self.set_coupling(gain, functional)
        return self.step_coupled_unchecked(alpha)

    def set_coupling(self, gain: np.ndarray, functional: np.ndarray) -> None:
        """Factorise the coupled step of :meth:`step_coupled` for ``gain`` and ``functional``.

        :meth:`step_coupled` calls it at every step (it recomputes nothing if they are those
        of the last call); :meth:`step_coupled_unchecked` and :meth:`advance_coupled_unchecked`
        use the coupling set last.

        Parameters
        ----------
        gain : numpy.ndarray
            Incidence per unit generalised load, shape ``(n_panels, r)`` [rad].
        functional : numpy.ndarray
            Generalised loads per unit ``dcp`` at the control points, shape ``(r, n_panels)``.
        """
        gain = np.asarray(gain, dtype=float)
        functional = np.asarray(functional, dtype=float)
        key = (gain.tobytes(), functional.tobytes())
        if getattr(self, "_coupling_key", None) == key:
            return
        q_dmu, q_mu = self.pressure_operator()
        v = functional @ (q_dmu + q_mu)  # (r, n): generalised loads per dmu
        a_inv_u = sla.lu_solve(self._lu, gain, check_finite=False)
        small = np.eye(gain.shape[1]) + v @ a_inv_u
        self._coupling = (gain.copy(), functional @ q_mu, v, a_inv_u, np.linalg.inv(small))
        self._coupling_key = key

    def _coupled_increments(self, alpha: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """``(dmu, mu)`` of the coupled step (under the caller's ``errstate``), uncommitted."""
        gain, p_mu, v, a_inv_u, small_inv = self._coupling
        rhs = -alpha - gain @ (p_mu @ self._mu) - self._history.pending()
        if self._local is not None:
            rhs -= self._local @ self._mu
        y = self._solve(rhs)
        dmu = y - a_inv_u @ (small_inv @ (v @ y))
        return dmu, self._mu + dmu

    def step_coupled_unchecked(self, incidence: np.ndarray) -> StepLoads:
        """:meth:`step_coupled` with the coupling of the last :meth:`set_coupling`, unchecked.

        Parameters
        ----------
        incidence : numpy.ndarray
            Finite float64 known part of the incidence, shape ``(n_panels,)`` [rad].

        Returns
        -------
        StepLoads
            The loads at this step's midpoint, identical to :meth:`step_coupled`'s.

        Raises
        ------
        ValueError
            If the loads overflow float64 (the solver state is then unchanged).
        """
        with np.errstate(over="ignore", invalid="ignore"):
            dmu, mu = self._coupled_increments(incidence)
            loads = self._loads(dmu, mu, self._k + 1)
        if not _finite(loads):
            raise ValueError(
                f"the loads of coupled step {self._k + 1} overflow float64 (a diverging "
                "coupled system, or an incidence too large); the solver state is unchanged"
            )
        self._history.push(dmu)
        self._mu = mu
        self._k += 1
        return loads

    def advance_coupled_unchecked(self, incidence: np.ndarray) -> tuple[float, float]:
        """:meth:`step_coupled_unchecked` returning only ``(cl, cm_le)`` (the same state after).

        For a coupled structure whose force needs the lift and the moment of every step while
        its caller reads the other loads of some steps only (the env: the last solver step of
        a control step). The values are those of :meth:`step_coupled_unchecked`'s loads.

        Parameters
        ----------
        incidence : numpy.ndarray
            Finite float64 known part of the incidence, shape ``(n_panels,)`` [rad].

        Returns
        -------
        cl, cm_le : float
            Lift and moment about the leading edge (nose up) at the step midpoint [-].

        Raises
        ------
        ValueError
            If ``cl`` or ``cm_le`` overflows float64 (the solver state is then unchanged).
        """
        with np.errstate(over="ignore", invalid="ignore"):
            dmu, mu = self._coupled_increments(incidence)
            dcp = self._pressure(dmu, mu)
            cl = float(dcp.sum() * self.lattice.h)
            cm_le = float(dcp @ self._w_le)
        if not (math.isfinite(cl) and math.isfinite(cm_le)):
            raise ValueError(
                f"the loads of coupled step {self._k + 1} overflow float64 (a diverging "
                "coupled system, or an incidence too large); the solver state is unchanged"
            )
        self._history.push(dmu)
        self._mu = mu
        self._k += 1
        return cl, cm_le

    def steady(self, incidence) -> StepLoads:
        """Steady state of the scheme for a constant incidence (the limit ``t -> inf``).

        All layers are then infinitely old: the bound vortices induce the steady
        compressible (Prandtl-Glauert, ``-beta / (2 pi dx)``) velocity in subsonic flow
        and only the local Ackeret term in supersonic flow; the shed vortices are
        infinitely far downstream; ``d mu / dt = 0``. The lift of a flat plate tends to
        ``2 pi / beta`` (subsonic) or ``4 / beta`` (supersonic) as ``n -> inf``.

        Parameters
        ----------
        incidence : array_like
            Constant effective incidence at the control points, shape ``(n_panels,)``
            or a scalar [rad].

        Returns
        -------
        StepLoads
            Steady loads (``s = inf``).

        Raises
        ------
        ValueError
            If ``incidence`` has the wrong shape, is not finite or overflows the loads.
        """
        alpha = _real_array(incidence)
        if alpha.ndim == 0:
            alpha = np.full(self.n_panels, float(alpha))
        if alpha.shape != (self.n_panels,) or not np.all(np.isfinite(alpha)):
            raise ValueError(f"incidence must be finite with shape ({self.n_panels},)")
        n = self.n_panels
        if self.supersonic:
            a = self._local.copy()
        else:
            # bound kernel at infinite age; the trailing-edge node is shed (no column term)
            g, c = layer_influence(self.lattice, self.mach, np.array([1e12]), np.array([1e15]))
            a = dense_influence(g, c)[0]
        with np.errstate(over="ignore", invalid="ignore"):
            mu = np.linalg.solve(a, -alpha)
            out = self._loads(np.zeros(n), mu, math.inf)
        if not _finite(out):
            raise ValueError(
                f"incidence too large: the steady loads overflow float64 (max |incidence| = "
                f"{np.abs(alpha).max():.3g} rad); the solver is linear, scale the input down"
            )
        return out

    def run(self, incidence, *, progress: bool = False) -> SolverResult:
        """Run a whole time history from the undisturbed state.

        Parameters
        ----------
        incidence : array_like
            Effective local angle of attack at the control points at the step
            midpoints ``s_k = (k - 1/2) dt``, shape ``(n_steps, n_panels)``, or
            ``(n_steps,)`` for an incidence uniform over the chord [rad]. A step in
            ``alpha`` is a constant array, a gust ``w_g`` is ``w_g / U``, pitch
            about ``x_p`` is ``alpha + alpha_dot (x - x_p) / U``.
        progress : bool, optional
            Show a progress bar.

        Returns
        -------
        SolverResult
            Loads at every step midpoint.

        Raises
        ------
        ValueError
            If ``incidence`` has the wrong shape or is not finite, or if the loads of a step
            overflow float64 (the message names the step).
        """
        alpha = _real_array(incidence)
        if alpha.ndim == 1:
            alpha = np.repeat(alpha[:, None], self.n_panels, axis=1)
        if alpha.ndim != 2 or alpha.shape[1] != self.n_panels or alpha.shape[0] < 1:
            raise ValueError(
                "incidence must have shape (n_steps, n_panels) = (n_steps, "
                f"{self.n_panels}) or (n_steps,), got {np.shape(incidence)}"
            )
        if not np.all(np.isfinite(alpha)):
            raise ValueError("incidence must be finite (got NaN or inf)")
        self.reset()
        n_steps = alpha.shape[0]
        cl = np.empty(n_steps)
        cm_le = np.empty(n_steps)
        ch = np.empty(n_steps)
        dcp = np.empty((n_steps, self.n_panels))
        steps = range(n_steps)
        if progress:
            from tqdm.auto import tqdm

            steps = tqdm(steps, desc=f"UVLM M={self.mach:g} n={self.n_panels}", leave=False)
        for k in steps:
            out = self._step(alpha[k])
            cl[k], cm_le[k], ch[k] = out.cl, out.cm_le, out.ch
            dcp[k] = out.dcp
        return SolverResult(
            s=(np.arange(n_steps) + 0.5) * self.dt,
            cl=cl,
            cm_le=cm_le,
            cm_c4=cm_le + 0.25 * cl,
            ch=ch,
            dcp=dcp,
            control_points=self.control_points,
            mach=self.mach,
            dt=self.dt,
            meta={"n_panels": self.n_panels, "method": self.method, "hinge": self.hinge},
        )

    def steps_for(self, chords: float) -> int:
        """Number of steps that cover ``chords`` chords travelled [-]."""
        return max(1, int(round(chords / self.dt)))
