"""Base class of the frozen, convected gust fields and their sum.

A gust is a vertical velocity field frozen in the air and convected past the airfoil at the
airspeed :math:`U`. It is described by its spatial profile :math:`w(X)` [m/s] in the penetration
distance :math:`X = U t - x` [m], where :math:`x` [m] is measured from the airfoil leading edge,
positive aft. The gust "front" :math:`X = 0` reaches the leading edge at :math:`t = 0` and the point
:math:`x` at :math:`t = x/U`; points with :math:`x < 0` lie upstream (preview sensors). Upwash is
positive up. The upwash on the chord is then

.. math:: w_g(x, t) = w(U t - x).
"""

from __future__ import annotations

import abc
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from gustenv.gusts._validation import (
    as_output,
    finite_array,
    nonnegative_scalar,
    positive_scalar,
)

__all__ = ["GustField", "GustSum"]


class GustField(abc.ABC):
    """A vertical gust field frozen in the air and convected at the airspeed.

    Subclasses are frozen dataclasses that implement :meth:`_profile` (the spatial profile on an
    array of penetration distances) and, where the gust has a natural end, :attr:`extent`.

    Gusts can be added: ``a + b`` is a :class:`GustSum` whose profile is the sum of the parts, and
    ``sum([a, b, c])`` works as well.
    """

    @abc.abstractmethod
    def _profile(self, distance: NDArray[np.float64]) -> NDArray[np.float64]:
        """Profile on a finite float array of penetration distances [m]; same shape out [m/s]."""

    def profile(self, distance: ArrayLike) -> Any:
        """Upwash as a function of the penetration distance.

        Parameters
        ----------
        distance : float or array_like
            Penetration distance X = U t - x, any shape [m].

        Returns
        -------
        float or ndarray
            Upwash w(X), positive up, of the shape of ``distance`` (a float for a scalar input)
            [m/s].

        Raises
        ------
        ValueError
            If ``distance`` is empty or holds non-finite values.
        """
        x = finite_array("distance", distance)
        return as_output(np.asarray(self._profile(x), dtype=np.float64), x)

    def upwash(self, x: ArrayLike, t: ArrayLike, airspeed: float) -> Any:
        """Upwash at chordwise positions and times, w_g(x, t) = w(U t - x).

        Parameters
        ----------
        x : float or array_like
            Chordwise position measured from the leading edge, positive aft; negative values are
            upstream (preview) positions [m].
        t : float or array_like
            Time, broadcast against ``x``; e.g. ``x`` of shape (n,) and ``t`` of shape (K, 1) give
            an output of shape (K, n) [s].
        airspeed : float
            Convection speed U (true airspeed), > 0 [m/s].

        Returns
        -------
        float or ndarray
            Upwash of the broadcast shape of ``x`` and ``t``, positive up [m/s].

        Raises
        ------
        ValueError
            If ``airspeed`` is not finite and positive, or ``x`` or ``t`` is empty or non-finite.
        """
        speed = positive_scalar("airspeed", airspeed, "m/s")
        position = finite_array("x", x)
        time = finite_array("t", t)
        return self.profile(speed * time - position)

    @property
    def extent(self) -> float | None:
        """Penetration distance [m] beyond which the gust is zero for good; None if unbounded.

        The gust has passed the point ``x`` once ``U t - x >= extent``, i.e. for
        ``t >= (extent + x) / U``. Useful to size an episode; see :meth:`duration`.
        """
        return None

    def duration(self, airspeed: float, chord: float = 0.0) -> float | None:
        """Time [s] after which the gust has passed the point ``x = chord``; None if unbounded.

        Parameters
        ----------
        airspeed : float
            Convection speed U, > 0 [m/s].
        chord : float, optional
            Position that the gust's end must have passed, e.g. the trailing edge, >= 0 [m].

        Returns
        -------
        float or None
            ``(extent + chord) / airspeed`` [s], or None if :attr:`extent` is None.
        """
        speed = positive_scalar("airspeed", airspeed, "m/s")
        length = nonnegative_scalar("chord", chord, "m")
        end = self.extent
        return None if end is None else (end + length) / speed

    def __add__(self, other: object) -> GustSum:
        if not isinstance(other, GustField):
            return NotImplemented
        return GustSum((self, other))

    def __radd__(self, other: object) -> GustField:
        # sum() starts from the integer 0
        if isinstance(other, (int, float)) and other == 0:
            return self
        return NotImplemented


@dataclass(frozen=True)
class GustSum(GustField):
    """Superposition of gust fields, w(X) = sum of the parts' profiles.

    Nested sums are flattened, so ``(a + b) + c`` has the three parts ``(a, b, c)``.

    Parameters
    ----------
    parts : tuple of GustField
        The gusts to add; at least one.

    Raises
    ------
    ValueError
        If ``parts`` is empty or holds something that is not a :class:`GustField`.
    """

    parts: tuple[GustField, ...]

    def __post_init__(self) -> None:
        try:
            parts = tuple(self.parts)
        except TypeError as error:
            raise ValueError("parts must be a sequence of GustField objects") from error
        if not parts:
            raise ValueError("parts must hold at least one GustField")
        flat: list[GustField] = []
        for part in parts:
            if not isinstance(part, GustField):
                raise ValueError(f"parts must hold GustField objects only, got {part!r}")
            flat.extend(part.parts if isinstance(part, GustSum) else (part,))
        object.__setattr__(self, "parts", tuple(flat))

    def _profile(self, distance: NDArray[np.float64]) -> NDArray[np.float64]:
        total = np.zeros_like(distance)
        for part in self.parts:
            total = total + part._profile(distance)
        return total

    @property
    def extent(self) -> float | None:
        """Largest extent of the parts [m]; None if any part is unbounded."""
        ends = [part.extent for part in self.parts]
        if any(end is None for end in ends):
            return None
        return max(ends)  # type: ignore[type-var]
