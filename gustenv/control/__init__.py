"""Classical gust-load-alleviation controllers (numpy / scipy only), one interface:
``reset()`` and ``predict(obs, deterministic=True) -> (action, state)``.

* :mod:`~gustenv.control.plant` - the linear design model (ROM + actuator lag);
* :mod:`~gustenv.control.controllers` - Zero, PID, preview feed-forward, preview LQG;
* :mod:`~gustenv.control.constrained` - the LQG's receding-horizon solution with the
  actuator limits as constraints;
* :mod:`~gustenv.control.tuning` - tuning / design against the ROM, :func:`make_controller`.
"""

from .constrained import ConstrainedPreviewLQ
from .controllers import LQGController, PIDController, PreviewFeedforward, ZeroController
from .plant import Plant
from .tuning import CONTROLLERS, closed_loop, make_controller, tune_pid

__all__ = [
    "ZeroController",
    "PIDController",
    "PreviewFeedforward",
    "LQGController",
    "ConstrainedPreviewLQ",
    "Plant",
    "CONTROLLERS",
    "closed_loop",
    "make_controller",
    "tune_pid",
]
