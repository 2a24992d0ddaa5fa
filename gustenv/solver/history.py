"""History sums of the time marching: the normal velocity that all earlier layers
induce at the control points when a new layer is solved for.

At step ``k`` the earlier layers ``p < k`` (of lags ``m = k - p >= 1``) induce

``H_k = sum_{m=1}^{k} A_m dmu_{k-m}``,

a causal matrix convolution. Two interchangeable implementations, both online (one
step at a time, as the environment needs):

* :class:`DirectHistory` evaluates the sum as written, ``O(n^2 k)`` per step and
  ``O(n^2 K^2)`` for ``K`` steps. It is the reference.
* :class:`DyadicFFTHistory` splits the lags dyadically: lags within a base block of
  ``b`` steps are summed directly with dense matrices; every completed block of
  ``L = b, 2b, 4b, ...`` steps whose index is even adds its contribution to the
  next ``L`` steps at once, by a 2-D FFT convolution in (time, chordwise offset)
  that exploits the Toeplitz structure of the bound-vortex influence. Each pair
  ``(p, k)`` is counted exactly once, so the result is the direct sum up to
  round-off; the cost is ``O(n K log^2 K)`` (amortised ``O(n^2 b)`` per step).

References
----------
E. Hairer, Ch. Lubich and M. Schlichte, "Fast numerical solution of nonlinear
Volterra convolution equations", SIAM J. Sci. Stat. Comput. 6(3), 1985 (the
dyadic splitting of a causal convolution).
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
import scipy.fft as sfft

from .lattice import dense_influence

__all__ = ["DirectHistory", "DyadicFFTHistory"]

#: compact influence of layers of the given lags: lags (m,) -> (g (m, 2n-1), c (m, n))
InfluenceFn = Callable[[np.ndarray], tuple[np.ndarray, np.ndarray]]


class _Storage:
    """Growable per-step storage of the layer strengths."""

    def __init__(self, n: int):
        self.n = n
        self.x = np.zeros((64, n))
        self.count = 0

    def reset(self) -> None:
        self.x[:] = 0.0
        self.count = 0

    def ensure(self, rows: int) -> None:
        if rows > self.x.shape[0]:
            new = np.zeros((max(rows, 2 * self.x.shape[0]), self.n))
            new[: self.x.shape[0]] = self.x
            self.x = new


class DirectHistory:
    """Plain history sum, ``O(n^2 k)`` per step (the reference method).

    Parameters
    ----------
    influence : callable
        ``influence(lags) -> (g, c)``, the compact influence of layers of lag
        ``m`` (age ``(m + 1/2) dt``), see :func:`gustenv.solver.lattice.layer_influence`.
    n : int
        Number of panels.
    """

    def __init__(self, influence: InfluenceFn, n: int):
        self._influence = influence
        self._store = _Storage(n)
        self._a = np.zeros((1, n, n))  # _a[m] = A_m, lag 0 unused here

    def reset(self) -> None:
        self._store.reset()

    def _ensure_lags(self, m_max: int) -> None:
        have = self._a.shape[0]
        if m_max < have:
            return
        new_have = max(m_max + 1, 2 * have)
        lags = np.arange(have, new_have)
        self._a = np.concatenate([self._a, dense_influence(*self._influence(lags))])

    def pending(self) -> np.ndarray:
        """History sum ``H_k`` for the next step ``k``, shape ``(n,)``."""
        k = self._store.count
        if k == 0:
            return np.zeros(self._store.n)
        self._ensure_lags(k)
        past = self._store.x[:k][::-1]
        return np.tensordot(self._a[1 : k + 1], past, axes=([0, 2], [0, 1]))

    def push(self, x: np.ndarray) -> None:
        """Record the solved layer strengths of the current step, shape ``(n,)``."""
        st = self._store
        st.ensure(st.count + 1)
        st.x[st.count] = x
        st.count += 1


class DyadicFFTHistory:
    """Dyadically blocked FFT history sum (the fast default).

    Parameters
    ----------
    influence : callable
        ``influence(lags) -> (g, c)`` as for :class:`DirectHistory`.
    n : int
        Number of panels.
    base : int, optional
        Base block length ``b`` (a power of two): lags below ``b`` inside a block
        are summed directly [steps].
    """

    def __init__(self, influence: InfluenceFn, n: int, base: int = 16):
        if base < 1 or base & (base - 1):
            raise ValueError(f"base must be a power of two >= 1, got {base}")
        self._influence = influence
        self._n = n
        self._base = base
        self._store = _Storage(n)
        self._h = np.zeros((64, n))
        # dense lags base-1 .. 1 side by side, (n, (base-1) n): the in-block sum is one
        # matrix-vector product with the stacked recent layers
        lags = np.arange(base - 1, 0, -1)
        dense = dense_influence(*influence(lags)) if base > 1 else np.zeros((0, n, n))
        self._dense_rev = np.ascontiguousarray(dense.transpose(1, 0, 2).reshape(n, -1))
        self._spectra: dict[int, tuple[np.ndarray, np.ndarray]] = {}

    def reset(self) -> None:
        self._store.reset()
        self._h[:] = 0.0

    def _level_spectra(self, block: int) -> tuple[np.ndarray, np.ndarray]:
        """FFTs of the kernel over lags ``0 .. 2 block - 1`` (cached per level)."""
        spec = self._spectra.get(block)
        if spec is None:
            n = self._n
            g, c = self._influence(np.arange(2 * block))
            circ = np.zeros((2 * block, 2 * n))
            circ[:, :n] = g[:, n - 1 :]  # offsets d = 0 .. n-1
            circ[:, n + 1 :] = g[:, : n - 1]  # offsets d = -(n-1) .. -1 at 2n + d
            spec = (sfft.rfft2(circ), sfft.rfft(c, axis=0))
            self._spectra[block] = spec
        return spec

    def _ensure_rows(self, rows: int) -> None:
        self._store.ensure(rows)
        if rows > self._h.shape[0]:
            new = np.zeros((max(rows, 2 * self._h.shape[0]), self._n))
            new[: self._h.shape[0]] = self._h
            self._h = new

    def pending(self) -> np.ndarray:
        """History sum ``H_k`` for the next step ``k``, shape ``(n,)``."""
        st = self._store
        k = st.count
        self._ensure_rows(k + 1)
        start = (k // self._base) * self._base
        out = self._h[k].copy()
        if k > start:
            first = (self._base - 1 - (k - start)) * self._n
            out += self._dense_rev[:, first:] @ st.x[start:k].ravel()
        return out

    def push(self, x: np.ndarray) -> None:
        """Record the solved layer strengths of the current step, shape ``(n,)``."""
        st = self._store
        self._ensure_rows(st.count + 1)
        st.x[st.count] = x
        st.count += 1
        block = self._base
        while st.count % block == 0:
            j = st.count // block - 1
            if j % 2 == 0:
                self._add_block(j * block, block)
            block *= 2

    def _add_block(self, first: int, block: int) -> None:
        """Add the influence of layers ``first .. first+block-1`` on the next ``block`` steps."""
        n = self._n
        gf, cf = self._level_spectra(block)
        self._ensure_rows(first + 2 * block)
        src = self._store.x[first : first + block]
        bound = sfft.irfft2(gf * sfft.rfft2(src, s=(2 * block, 2 * n)), s=(2 * block, 2 * n))
        wake = sfft.irfft(cf * sfft.rfft(src[:, n - 1], n=2 * block)[:, None], n=2 * block, axis=0)
        self._h[first + block : first + 2 * block] += bound[block:, :n] + wake[block:]
