"""Shared fixtures: one small instance of every gust type."""

import numpy as np
import pytest

from gustenv.gusts import (
    ConvectedVortex,
    DrydenTurbulence,
    OneMinusCosineGust,
    SharpEdgedGust,
    SinusoidalGust,
    TimeSeriesGust,
    VonKarmanTurbulence,
)

_EXAMPLES = {
    "sharp_edged": SharpEdgedGust(amplitude=2.0, onset=1.0),
    "one_minus_cosine": OneMinusCosineGust(gradient=10.0, amplitude=3.0, onset=2.0),
    "cs25": OneMinusCosineGust.cs25(gradient=30.0, altitude=5000.0),
    "sinusoidal": SinusoidalGust(amplitude=1.5, wavelength=7.0, phase=0.3),
    "sinusoidal_onset": SinusoidalGust(amplitude=1.5, wavelength=7.0, onset=4.0),
    "von_karman": VonKarmanTurbulence(
        1.0, length_scale=50.0, seed=3, record_length=4096.0, spacing=0.5
    ),
    "dryden": DrydenTurbulence(1.0, length_scale=50.0, seed=4, record_length=4096.0, spacing=0.5),
    "vortex": ConvectedVortex(circulation=20.0, miss_distance=0.5, onset=3.0, core_radius=0.1),
    "vortex_lamb_oseen": ConvectedVortex(
        20.0, -0.5, onset=3.0, core_radius=0.2, core_model="lamb_oseen"
    ),
    "time_series": TimeSeriesGust(
        times=np.linspace(0.0, 1.0, 11), values=np.sin(np.linspace(0.0, np.pi, 11)), airspeed=30.0
    ),
    "sum": SharpEdgedGust(1.0) + SinusoidalGust(0.5, 3.0),
}


@pytest.fixture(params=list(_EXAMPLES.values()), ids=list(_EXAMPLES))
def any_gust(request):
    """Every gust type, one at a time."""
    return request.param
