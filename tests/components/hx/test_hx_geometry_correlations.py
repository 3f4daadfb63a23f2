"""Plate-fin geometry and the Manglik-Bergles correlations (docs/model.md §7.2, §7.3)."""

import numpy as np
import openmdao.api as om
import pytest
from openmdao.utils.assert_utils import assert_check_partials, assert_near_equal

from t2t_mdao.components.hx.geometry import PlateFinGeometry
from t2t_mdao.components.hx.osf_correlations import ManglikBerglesFactors, manglik_bergles


def _published_f_j(Re, a, d, g):
    """Manglik & Bergles (1995) eqs. 34-35, typed in directly from the paper."""
    f = (9.6243 * Re**-0.7422 * a**-0.1856 * d**0.3053 * g**-0.2659
         * (1 + 7.669e-8 * Re**4.429 * a**0.920 * d**3.767 * g**0.236) ** 0.1)
    j = (0.6522 * Re**-0.5403 * a**-0.1541 * d**0.1499 * g**-0.0678
         * (1 + 5.269e-5 * Re**1.340 * a**0.504 * d**0.456 * g**-1.055) ** 0.1)
    return f, j


@pytest.mark.parametrize("Re", [10.0, 300.0, 2000.0, 1e4, 1e5])
def test_manglik_bergles_matches_published_form(Re):
    a, d, g = 0.25, 0.05, 0.12
    f, j, _, _ = manglik_bergles(Re, a, d, g)
    f_ref, j_ref = _published_f_j(Re, a, d, g)
    assert_near_equal(f, f_ref, 1e-13)
    assert_near_equal(j, j_ref, 1e-13)


def test_manglik_bergles_asymptotes():
    # laminar: f ~ Re**-0.74, j ~ Re**-0.54; turbulent: f ~ Re**-0.3, j ~ Re**-0.41
    a, d, g = 0.3, 0.04, 0.1
    _, _, dlnf, dlnj = manglik_bergles(np.array([1.0, 1e7]), a, d, g)
    assert_near_equal(dlnf[0][0], -0.7422, 1e-4)
    assert_near_equal(dlnj[0][0], -0.5403, 1e-4)
    assert_near_equal(dlnf[0][1], -0.7422 + 0.4429, 1e-3)
    assert_near_equal(dlnj[0][1], -0.5403 + 0.1340, 1e-3)


def test_geometry_values():
    # s = 1, h = 4, l = 3, t_f = 0.5, t = 1 (mm): hand-computed
    prob = om.Problem(reports=False)
    prob.model.add_subsystem("g", PlateFinGeometry(n_sides=1))
    prob.setup()
    for name, val in dict(s=1.0, h=4.0, l=3.0, t_f=0.5, t=1.0).items():
        prob.set_val(f"g.{name}", val * 1e-3)
    prob.run_model()
    den = 2 * (1 * 3 + 4 * 3 + 0.5 * 4) + 0.5 * 1  # 34.5 mm**2
    assert_near_equal(prob["g.D_h"], 4 * 1 * 4 * 3 / den * 1e-3, 1e-14)
    assert_near_equal(prob["g.b"], 4.5e-3, 1e-14)
    assert_near_equal(prob["g.sigma"], 1 * 4 / (1.5 * 5.5), 1e-14)
    assert_near_equal(prob["g.beta"], 4 * (4 / 8.25) / (48 / den * 1e-3), 1e-14)
    assert_near_equal(prob["g.alpha"], 0.25, 1e-14)
    assert_near_equal(prob["g.delta"], 0.5 / 3, 1e-14)
    assert_near_equal(prob["g.gamma"], 0.5, 1e-14)
    assert_near_equal(prob["g.phi_fin"], 2 * 4 * 3.5 / den, 1e-14)


def test_geometry_partials():
    prob = om.Problem(reports=False)
    prob.model.add_subsystem("g", PlateFinGeometry())
    prob.setup(force_alloc_complex=True)
    for name, val in dict(s=[1.2, 1.9], h=[9.0, 3.0], l=[5.0, 2.6], t_f=[0.3, 0.1],
                          t=[2.0, 15.0]).items():
        prob.set_val(f"g.{name}", np.array(val) * 1e-3)
    prob.run_model()
    assert_check_partials(prob.check_partials(method="cs", out_stream=None), atol=1e-10, rtol=1e-9)


@pytest.mark.parametrize("num_nodes", [None, 4])
def test_factors_partials(num_nodes):
    prob = om.Problem(reports=False)
    prob.model.add_subsystem("mb", ManglikBerglesFactors(num_nodes=num_nodes))
    prob.setup(force_alloc_complex=True)
    shape = (2,) if num_nodes is None else (num_nodes, 2)
    prob.set_val("mb.Re", np.geomspace(5.0, 5e4, int(np.prod(shape))).reshape(shape))
    prob.set_val("mb.alpha", [0.1, 0.4])
    prob.set_val("mb.delta", [0.02, 0.1])
    prob.set_val("mb.gamma", [0.05, 0.3])
    prob.run_model()
    assert_check_partials(prob.check_partials(method="cs", out_stream=None), atol=1e-10, rtol=1e-9)
