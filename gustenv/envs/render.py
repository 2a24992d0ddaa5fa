"""Rendering of the gust-alleviation environment with matplotlib (imported lazily).

One frame has four panels: the airfoil (camber line with the deflected flap / camber mode and
pitch, exaggerated) with the chordwise loading drawn on it, the chordwise pressure jump
:math:`\\Delta c_p(x)`, the gust profile :math:`w_g/U` over the window from the furthest preview
sensor to the trailing edge with the sensors marked, and the recent lift history.

* ``"rgb_array"``: drawn off-screen on an Agg canvas (no pyplot, no display needed); returns an
  ``(H, W, 3)`` uint8 array.
* ``"human"``: a pyplot window updated in place. Where matplotlib runs a non-interactive backend
  (headless machines, CI) nothing can be shown: the frame is drawn off-screen instead, without
  error or warning (a message is logged once at INFO level).
"""

from __future__ import annotations

import logging
from dataclasses import dataclass

import numpy as np

__all__ = ["RenderFrame", "EnvRenderer"]

_LOG = logging.getLogger(__name__)
_NON_INTERACTIVE = {"agg", "cairo", "pdf", "pgf", "ps", "svg", "template"}
#: vertical exaggeration of the airfoil deformation in the drawing
_EXAGGERATION = 3.0


@dataclass(frozen=True)
class RenderFrame:
    """What one frame shows (all arrays are copies owned by the frame).

    Attributes
    ----------
    time : float
        Time of the loads [s].
    x : numpy.ndarray
        Control points ``x/c``, shape ``(n,)`` [-].
    dcp : numpy.ndarray
        Pressure jump at the control points, shape ``(n,)`` [-].
    x_line, z_line : numpy.ndarray
        Camber line of the deformed airfoil, ``x/c`` and ``z/c`` (positive up), shape ``(m,)``.
    hinge : float or None
        Hinge ``x_h/c`` to mark, or None [-].
    x_gust, w_gust : numpy.ndarray
        Gust window: positions ``x/c`` (negative upstream) and ``w_g/U``, shape ``(k,)`` [-].
    x_preview, w_preview : numpy.ndarray
        Preview sensor positions ``x/c`` (<= 0) and their readings ``w_g/U``, shape ``(p,)``.
    t_history, cl_history : numpy.ndarray
        Recent times [s] and lift coefficients [-], shape ``(h,)``.
    cl_uncontrolled : numpy.ndarray or None
        Lift of the uncontrolled airfoil at ``t_history``, or None [-].
    title : str
        Figure title (scenario, actuator positions).
    """

    time: float
    x: np.ndarray
    dcp: np.ndarray
    x_line: np.ndarray
    z_line: np.ndarray
    hinge: float | None
    x_gust: np.ndarray
    w_gust: np.ndarray
    x_preview: np.ndarray
    w_preview: np.ndarray
    t_history: np.ndarray
    cl_history: np.ndarray
    cl_uncontrolled: np.ndarray | None
    title: str


def _backend_is_interactive() -> bool:
    import matplotlib

    backend = matplotlib.get_backend().lower()
    try:
        from matplotlib.backends import BackendFilter, backend_registry

        non_interactive = set(backend_registry.list_builtin(BackendFilter.NON_INTERACTIVE))
    except ImportError:  # matplotlib < 3.9
        non_interactive = _NON_INTERACTIVE
    if backend in non_interactive or backend.startswith("module://matplotlib_inline"):
        return False
    return True


class EnvRenderer:
    """Draws :class:`RenderFrame` objects, off-screen (``"rgb_array"``) or in a window.

    Parameters
    ----------
    mode : {"rgb_array", "human"}
        Render mode.
    figsize : (float, float), optional
        Figure size [in].
    dpi : int, optional
        Resolution [dots per inch]; the rgb array is ``figsize * dpi`` pixels.
    """

    def __init__(self, mode: str, figsize: tuple[float, float] = (9.0, 6.0), dpi: int = 80):
        if mode not in ("rgb_array", "human"):
            raise ValueError(f"mode must be 'rgb_array' or 'human', got {mode!r}")
        self.mode = mode
        self._figsize = figsize
        self._dpi = dpi
        self._fig = None
        self._canvas = None
        self._axes = None
        self._window = False

    # ------------------------------------------------------------------ set-up
    def _ensure_figure(self) -> None:
        if self._fig is not None:
            return
        if self.mode == "human" and _backend_is_interactive():
            import matplotlib.pyplot as plt

            plt.ion()
            self._fig = plt.figure(figsize=self._figsize, dpi=self._dpi)
            self._window = True
        else:
            if self.mode == "human":
                _LOG.info(
                    "render_mode='human' under a non-interactive matplotlib backend: frames are "
                    "drawn off-screen and not shown"
                )
            from matplotlib.backends.backend_agg import FigureCanvasAgg
            from matplotlib.figure import Figure

            self._fig = Figure(figsize=self._figsize, dpi=self._dpi)
            FigureCanvasAgg(self._fig)
        self._canvas = self._fig.canvas
        self._axes = self._fig.subplots(2, 2)

    # ------------------------------------------------------------------ drawing
    def draw(self, frame: RenderFrame) -> np.ndarray | None:
        """Draw a frame.

        Parameters
        ----------
        frame : RenderFrame
            What to show.

        Returns
        -------
        numpy.ndarray or None
            ``(H, W, 3)`` uint8 image in ``"rgb_array"`` mode, None in ``"human"`` mode.
        """
        self._ensure_figure()
        ax_foil, ax_dcp, ax_gust, ax_lift = self._axes.ravel()
        for ax in (ax_foil, ax_dcp, ax_gust, ax_lift):
            ax.clear()

        # airfoil with its loading
        ax_foil.plot(frame.x_line, _EXAGGERATION * frame.z_line, "k-", lw=2.5)
        scale = 0.15 / max(1.0, float(np.max(np.abs(frame.dcp), initial=0.0)))
        z_at = np.interp(frame.x, frame.x_line, _EXAGGERATION * frame.z_line)
        ax_foil.vlines(frame.x, z_at, z_at + scale * frame.dcp, colors="tab:blue", lw=1.0)
        if frame.hinge is not None:
            ax_foil.axvline(frame.hinge, color="0.6", ls=":", lw=1.0)
        ax_foil.set(
            xlim=(-0.1, 1.1),
            ylim=(-0.5, 0.5),
            xlabel="x/c",
            title=f"airfoil (z x{_EXAGGERATION:g}), loading",
        )
        ax_foil.set_aspect("auto")

        ax_dcp.plot(frame.x, frame.dcp, "tab:blue")
        ax_dcp.axhline(0.0, color="0.7", lw=0.8)
        ax_dcp.set(xlim=(0.0, 1.0), xlabel="x/c", ylabel="Δcp [-]", title="chordwise loading")

        ax_gust.plot(frame.x_gust, frame.w_gust, "tab:green")
        ax_gust.plot(frame.x_preview, frame.w_preview, "v", color="tab:red", label="preview")
        ax_gust.axvspan(0.0, 1.0, color="0.9", zorder=0, label="chord")
        if frame.x_preview.size:
            ax_gust.axvspan(
                float(frame.x_preview.min()), 0.0, color="tab:red", alpha=0.08, zorder=0
            )
        ax_gust.set(xlabel="x/c (negative: upstream)", ylabel="w_g/U [-]", title="gust")
        ax_gust.legend(loc="upper right", fontsize="small")

        ax_lift.plot(frame.t_history, frame.cl_history, "tab:blue", label="controlled")
        if frame.cl_uncontrolled is not None:
            ax_lift.plot(
                frame.t_history, frame.cl_uncontrolled, "k--", lw=1.0, label="uncontrolled"
            )
            ax_lift.legend(loc="upper left", fontsize="small")
        ax_lift.axhline(0.0, color="0.7", lw=0.8)
        ax_lift.set(xlabel="t [s]", ylabel="c_l [-]", title="lift history")

        self._fig.suptitle(frame.title, fontsize="medium")
        self._fig.tight_layout()
        if self._window:
            import matplotlib.pyplot as plt

            self._canvas.draw_idle()
            plt.pause(1e-3)
            return None
        self._canvas.draw()
        image = np.asarray(self._canvas.buffer_rgba())[..., :3].copy()
        return image if self.mode == "rgb_array" else None

    def close(self) -> None:
        """Close the figure (harmless when already closed)."""
        if self._fig is not None and self._window:
            import matplotlib.pyplot as plt

            plt.close(self._fig)
        self._fig = None
        self._canvas = None
        self._axes = None
        self._window = False
