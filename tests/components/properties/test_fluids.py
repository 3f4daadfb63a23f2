"""Fluid properties against CoolProp (air) and published data (PAO, JP-8).

Tolerances: air within 2 % of CoolProp's reference equation of state and transport models
(the issue's figure; ideal gas plus Sutherland / US Std. Atm. laws are accurate to about
that at 1 atm); PAO and JP-8 within the scatter of the product data they were fitted to.
"""

import numpy as np
import openmdao.api as om
import pytest
from openmdao.utils.assert_utils import assert_check_partials, assert_near_equal

from t2t_mdao.components.properties.fluids import (
    FLUIDS,
    FluidProperties,
    PropertyRangeError,
    get_fluid,
)

CP = pytest.importorskip("CoolProp.CoolProp")

T_GRID = np.linspace(220.0, 420.0, 21)


@pytest.mark.parametrize("prop,key", [("rho", "D"), ("cp", "C"), ("k", "L"), ("mu", "V")])
@pytest.mark.parametrize("P", [101325.0, 30000.0])
def test_air_against_coolprop(prop, key, P):
    air = FLUIDS["air"]
    ours = getattr(air, prop)(T_GRID, P)[0]
    ref = np.array([CP.PropsSI(key, "T", T, "P", P, "Air") for T in T_GRID])
    assert np.max(np.abs(ours / ref - 1.0)) < 0.02


# JP-8: CRC Handbook of Aviation Fuel Properties (1983) data points (T in C).
JP8_DATA = {
    "rho": [(-40.0, 852.0), (0.0, 822.0), (20.0, 808.0), (90.0, 758.0)],
    "cp": [(31.3, 2000.0), (60.0, 2125.0), (100.0, 2300.0)],
    "k": [(-6.8, 0.12), (49.3, 0.101), (118.0, 0.098)],
    "mu": [(-40.0, 0.0095), (-20.0, 0.0042), (30.0, 0.0014), (70.0, 0.0008), (110.0, 0.00053)],
}
JP8_TOL = {"rho": 0.01, "cp": 0.01, "k": 0.10, "mu": 0.03}


@pytest.mark.parametrize("prop", list(JP8_DATA))
def test_jp8_against_crc_handbook(prop):
    # k scatters by up to 10 % between the handbook's sources; the others fit within 1-3 %.
    fuel = FLUIDS["jp8"]
    for T_C, ref in JP8_DATA[prop]:
        val = getattr(fuel, prop)(T_C + 273.15)[0]
        assert abs(val / ref - 1.0) < JP8_TOL[prop], (prop, T_C, val, ref)


def test_pao_against_product_data():
    # 2-cSt PAO (SpectraSyn 2 / Synfluid PAO 2 cSt): SG 0.798 at 15.6 C; 5.0 cSt at 40 C,
    # 1.7 cSt at 100 C; about 260 cSt at -40 C (the ASTM D341 line predicts within 5 %).
    pao = FLUIDS["pao"]
    assert_near_equal(pao.rho(288.7056)[0], 798.0, 1e-6)
    assert_near_equal(pao.nu(313.15)[0], 5.0e-6, 1e-6)
    assert_near_equal(pao.nu(373.15)[0], 1.7e-6, 1e-6)
    assert abs(pao.nu(233.15)[0] / 262e-6 - 1.0) < 0.05
    # density falls about 0.07 %/K (ASTM D1250 lubricating oils); c_p 2.2 kJ/(kg K) at 25 C
    # rising by the Watson-Nelson slope (4.6 J/(kg K^2)); conductivity 0.14-0.15 W/(m K)
    assert 0.0006 < -pao.rho(300.0)[1] / pao.rho(300.0)[0] < 0.0009
    assert_near_equal(pao.cp(298.15)[0], 2200.0, 1e-12)
    assert 4.0 < pao.cp(300.0)[1] < 5.0
    assert 0.13 < pao.k(300.0)[0] < 0.15


@pytest.mark.parametrize("name", list(FLUIDS))
def test_derivatives_by_complex_step(name):
    fluid = get_fluid(name)
    T = np.linspace(fluid.T_min + 1.0, min(fluid.T_max, 420.0) - 1.0, 7)
    h = 1e-30
    for prop in ("rho", "cp", "k", "mu"):
        val, dT, dP = getattr(fluid, prop)(T, 9.0e4)
        assert_near_equal(dT, getattr(fluid, prop)(T + 1j * h, 9.0e4)[0].imag / h, 1e-10)
        if fluid.is_gas:
            assert_near_equal(np.broadcast_to(dP, T.shape),
                              getattr(fluid, prop)(T, 9.0e4 + 1j * h)[0].imag / h, 1e-10)
    # enthalpy and entropy are consistent with c_p: dh/dT = c_p, ds/dT = c_p / T
    hval, cp = fluid.enthalpy(T)
    assert_near_equal(cp, fluid.cp(T)[0], 1e-12)
    assert_near_equal(fluid.enthalpy(T + 1j * h)[0].imag / h, fluid.cp(T)[0], 1e-10)
    s, dsdT, _ = fluid.entropy(T, 9.0e4)
    assert_near_equal(fluid.entropy(T + 1j * h, 9.0e4)[0].imag / h, fluid.cp(T)[0] / T, 1e-10)
    assert_near_equal(dsdT, fluid.cp(T)[0] / T, 1e-12)


def test_air_entropy_against_coolprop():
    # s(T2, P2) - s(T1, P1) of the ideal-gas mixture within 1 J/(kg K) of CoolProp at low P
    air = FLUIDS["air"]
    (T1, P1), (T2, P2) = (250.0, 50e3), (400.0, 150e3)
    ours = air.entropy(T2, P2)[0] - air.entropy(T1, P1)[0]
    ref = CP.PropsSI("S", "T", T2, "P", P2, "Air") - CP.PropsSI("S", "T", T1, "P", P1, "Air")
    assert abs(ours - ref) < 1.0


def test_out_of_range_is_a_clear_error():
    prob = om.Problem(reports=False)
    prob.model.add_subsystem("props", FluidProperties(num_nodes=2, fluids=("air", "jp8")))
    prob.setup()
    prob.set_val("props.T", [[300.0, 300.0], [300.0, 450.0]])
    with pytest.raises(PropertyRangeError, match=r"jp8 temperature .* 450 K .*\[220, 420\] K"):
        prob.run_model()
    assert issubclass(PropertyRangeError, om.AnalysisError)


@pytest.mark.parametrize("num_nodes", [None, 3])
def test_fluid_properties_partials(num_nodes):
    prob = om.Problem(reports=False)
    prob.model.add_subsystem("props", FluidProperties(num_nodes=num_nodes,
                                                      fluids=("air", "pao", "jp8")))
    prob.setup(force_alloc_complex=True)
    shape = (3,) if num_nodes is None else (num_nodes, 3)
    rng = np.random.default_rng(1)
    prob.set_val("props.T", rng.uniform(240.0, 400.0, shape))
    prob.set_val("props.P", rng.uniform(2e4, 3e5, shape))
    prob.run_model()
    assert_check_partials(prob.check_partials(method="cs", out_stream=None), atol=1e-10, rtol=1e-10)
