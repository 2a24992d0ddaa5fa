import numpy as np
import pytest

from gustenv.rom.era import block_hankel, era, pulse_response


def test_era_recovers_a_known_system():
    rng = np.random.default_rng(0)
    n, p, m = 6, 2, 3
    q, _ = np.linalg.qr(rng.normal(size=(n, n)))
    a = q @ np.diag(rng.uniform(-0.9, 0.9, n)) @ q.T
    b, c, d = rng.normal(size=(n, m)), rng.normal(size=(p, n)), rng.normal(size=(p, m))
    markov = pulse_response(a, b, c, d, 60)
    a2, b2, c2, d2 = era(markov, n, 20, 20)
    np.testing.assert_allclose(pulse_response(a2, b2, c2, d2, 60), markov, atol=1e-9)
    np.testing.assert_allclose(
        np.sort(np.abs(np.linalg.eigvals(a2))), np.sort(np.abs(np.linalg.eigvals(a))), atol=1e-8
    )


def test_hankel_needs_enough_samples():
    with pytest.raises(ValueError, match="Markov parameters"):
        block_hankel(np.zeros((10, 1, 1)), 5, 5)
