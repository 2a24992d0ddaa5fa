"""Balanced truncation with the unstable part kept (gustenv.rom.reduction).

The references are the theory's: the H-infinity error bound ``2 sum`` of the discarded Hankel
singular values, checked on the frequency response evaluated directly from the matrices; the
Hankel singular values against ``sqrt(eig(P Q))`` of the Gramians; the unstable eigenvalues
and the feed-through, kept exactly.
"""

import numpy as np
import pytest
import scipy.linalg as sla

from gustenv.rom.reduction import balanced_truncation


def _random_system(n, m, p, seed, unstable=()):
    """A real system with n - len(unstable) eigenvalues in the disc |z| < 0.97 (pairs and
    reals, decaying spread) and the given unstable ones, in a random basis."""
    rng = np.random.default_rng(seed)
    blocks = []
    k = n - len(unstable)
    while k > 0:
        r = 0.97 * rng.uniform(0.2, 1.0) ** 0.5
        if k >= 2 and rng.uniform() < 0.7:
            th = rng.uniform(0.05, 3.0)
            blocks.append(r * np.array([[np.cos(th), np.sin(th)], [-np.sin(th), np.cos(th)]]))
            k -= 2
        else:
            blocks.append(np.array([[r * np.sign(rng.uniform(-1, 1))]]))
            k -= 1
    for lam in unstable:
        blocks.append(np.array([[lam]]))
    t = rng.standard_normal((n, n))
    a = t @ sla.block_diag(*blocks) @ np.linalg.inv(t)
    # decaying input and output couplings, so that the Hankel singular values decay
    decay = np.exp(-np.arange(n) / 6.0)
    b = np.linalg.inv(t) @ (rng.standard_normal((n, m)) * decay[:, None])
    c = (rng.standard_normal((p, n)) * decay[None, :]) @ t
    d = rng.standard_normal((p, m))
    return a, b, c, d


def _response(a, b, c, d, z):
    """``C (zI - A)^-1 B + D`` at each z, ``(len(z), p, m)``."""
    eye = np.eye(a.shape[0])
    return np.array([c @ np.linalg.solve(zi * eye - a, b) + d for zi in z])


@pytest.mark.parametrize("tol", [1e-2, 1e-4])
def test_the_frequency_response_error_is_within_the_bound(tol):
    a, b, c, d = _random_system(40, 3, 4, seed=1)
    a_r, b_r, c_r, d_r, info = balanced_truncation(a, b, c, d, tol)
    assert info.unstable == 0 and info.reduced_order < 40 and info.error_bound <= tol
    np.testing.assert_array_equal(d_r, d)
    z = np.exp(1j * np.linspace(0.0, np.pi, 400))
    err = _response(a_r, b_r, c_r, d_r, z) - _response(a, b, c, d, z)
    # each output in units of its H2 norm: the largest singular value of the error's rows
    scaled = err / info.output_scales[None, :, None]
    worst = max(np.linalg.norm(e, 2) for e in scaled)
    assert worst <= info.error_bound * (1 + 1e-9)
    assert worst > 0.0  # something was discarded


def test_the_hankel_singular_values_are_those_of_the_gramians():
    a, b, c, d = _random_system(20, 2, 3, seed=2)
    *_, info = balanced_truncation(a, b, c, d, 1e-3)
    p = sla.solve_discrete_lyapunov(a, b @ b.T)
    h2 = np.sqrt(np.diag(c @ p @ c.T) + np.sum(d * d, 1))
    np.testing.assert_allclose(info.output_scales, h2, rtol=1e-10)
    cw = c / h2[:, None]
    q = sla.solve_discrete_lyapunov(a.T, cw.T @ cw)
    ref = np.sort(np.sqrt(np.abs(np.linalg.eigvals(p @ q))))[::-1]
    np.testing.assert_allclose(info.hankel_singular_values[:8], ref[:8], rtol=1e-7)


def test_the_unstable_part_is_kept_exactly_and_the_stable_part_reduced():
    a, b, c, d = _random_system(30, 2, 3, seed=3, unstable=(1.02, -1.1, 1.0))
    a_r, b_r, c_r, d_r, info = balanced_truncation(a, b, c, d, 1e-3)
    assert info.unstable == 3 and info.reduced_order < 30
    lam = np.linalg.eigvals(a_r)
    outside = np.sort(lam[np.abs(lam) >= 1.0 - 1e-12].real)
    np.testing.assert_allclose(outside, [-1.1, 1.0, 1.02], rtol=1e-9)
    assert np.all(np.abs(lam[np.abs(lam) < 1.0 - 1e-12]) < 1.0)
    # the pulse response over 60 steps (growing) agrees to the bound's order
    x, xr = b.copy(), b_r.copy()
    for _ in range(60):
        y, yr = c @ x, c_r @ xr
        assert np.abs(yr - y).max() <= 1e-2 * max(np.abs(y).max(), 1.0)
        x, xr = a @ x, a_r @ xr


@pytest.mark.parametrize("tol", [0.0, -1e-3, float("nan"), float("inf")])
def test_a_bad_tolerance_is_refused(tol):
    a, b, c, d = _random_system(6, 1, 1, seed=4)
    with pytest.raises(ValueError, match="tolerance"):
        balanced_truncation(a, b, c, d, tol)


def test_inconsistent_shapes_are_refused():
    a, b, c, d = _random_system(6, 1, 1, seed=4)
    with pytest.raises(ValueError, match="shapes"):
        balanced_truncation(a, b[:5], c, d, 1e-3)
