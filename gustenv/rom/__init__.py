"""Reduced-order models of the solver (Markov parameters -> ERA -> state space), cached.

* :mod:`~gustenv.rom.era` - the Eigensystem Realization Algorithm;
* :mod:`~gustenv.rom.model` - :class:`RomSpec`, :func:`identify`, :class:`ReducedOrderModel`;
* :mod:`~gustenv.rom.cache` - :func:`load` (identify once, then read from disk).
"""

from .cache import cache_dir, load
from .model import INPUTS, ReducedOrderModel, RomSpec, identify

__all__ = ["INPUTS", "ReducedOrderModel", "RomSpec", "identify", "load", "cache_dir"]
