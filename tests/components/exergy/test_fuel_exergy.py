"""Fuel exergy H*: LHV default and the JP-8 surrogate Gibbs-energy formulation (docs/model.md
§8.2)."""

import numpy as np
import openmdao.api as om
import pytest
from openmdao.utils.assert_utils import assert_check_partials, assert_near_equal

from t2t_mdao.components.constants import LHV_JP8
from t2t_mdao.components.exergy.fuel_exergy import FuelExergy
from t2t_mdao.config.data import read_jp8_surrogate

FUEL = read_jp8_surrogate()


def test_compound_heating_values_are_textbook():
    # -dH_r / M of each vapour compound against its known lower heating value (MJ/kg,
    # e.g. n-dodecane 44.5 gas-phase, m-xylene 41.2); 1 % covers the formation-data scatter
    lhv = -FUEL.dH298 / FUEL.M / 1e6
    known = np.array([44.7, 43.7, 41.2, 44.5, 41.0, 44.4])
    assert np.max(np.abs(lhv / known - 1.0)) < 0.01


@pytest.mark.parametrize("T0,P0", [(298.15, 101325.0), (220.0, 23000.0), (270.0, 60000.0)])
def test_surrogate_exergy_within_a_few_percent_of_lhv(T0, P0):
    # the spec: the original found H* within 2 % of the LHV; for hydrocarbons the Gibbs
    # energy of combustion exceeds the heating value by 2-4 % (entropy of reaction > 0)
    H, _, _ = FUEL.exergy(T0, P0)
    assert 1.0 < H[0] / LHV_JP8 < 1.04


def test_gibbs_helmholtz_consistency():
    # d(dG)/dT = -dS: the derivative of the analytic form matches complex step
    T = np.array([230.0, 260.0, 300.0])
    P = np.array([3e4, 6e4, 1e5])
    H, dT, dP = FUEL.exergy(T, P)
    h = 1e-30
    assert_near_equal(dT, FUEL.exergy(T + 1j * h, P)[0].imag / h, 1e-10)
    assert_near_equal(dP, FUEL.exergy(T, P + 1j * h)[0].imag / h, 1e-10)


@pytest.mark.parametrize("model", ["lhv", "surrogate"])
def test_component(model):
    prob = om.Problem(reports=False)
    prob.model.add_subsystem("fx", FuelExergy(num_nodes=4, model=model, surrogate=FUEL),
                             promotes=["*"])
    prob.setup(force_alloc_complex=True)
    prob.set_val("T0", [220.0, 240.0, 270.0, 290.0])
    prob.set_val("P0", [2.5e4, 4e4, 7e4, 9.5e4])
    prob.run_model()
    if model == "lhv":
        assert_near_equal(prob["H_star"], LHV_JP8 * np.ones(4), 1e-15)
    else:
        assert np.all(np.abs(prob["H_star_over_LHV"] - 1.0) < 0.04)
        assert_check_partials(
            prob.check_partials(method="cs", out_stream=None), atol=1e-9, rtol=1e-9
        )
