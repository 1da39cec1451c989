"""The profile factors alpha, beta of the handbook estimate by Gauss-Legendre quadrature equal an
independent Simpson integration on a fine grid, and the exact parallel-plate limits 54/35, 6/5."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from mrshock.losses.analytic import annular_poiseuille_profile
from mrshock.losses.handbook import profile_energy_momentum_factors


@settings(max_examples=40, deadline=None)
@given(st.floats(1e-3, 0.05), st.floats(0.02, 3.0))
def test_gauss_legendre_equals_fine_simpson(inner_radius, relative_gap):
    from scipy.integrate import simpson

    outer_radius = inner_radius * (1.0 + relative_gap)
    r = np.linspace(inner_radius, outer_radius, 20001)
    u = annular_poiseuille_profile(r, inner_radius, outer_radius)
    area = outer_radius**2 - inner_radius**2
    alpha_ref = 2 * simpson(u**3 * r, x=r) / area
    beta_ref = 2 * simpson(u**2 * r, x=r) / area
    alpha, beta = profile_energy_momentum_factors(inner_radius, outer_radius)
    assert alpha == pytest.approx(alpha_ref, rel=1e-10)
    assert beta == pytest.approx(beta_ref, rel=1e-10)


def test_parallel_plate_limit():
    """Curvature shifts the factors by O((gap / radius)^2), about 1.5e-6 at this 1 % gap."""
    alpha, beta = profile_energy_momentum_factors(1.0, 1.01)
    assert alpha == pytest.approx(54 / 35, rel=1e-5)
    assert beta == pytest.approx(6 / 5, rel=1e-5)
