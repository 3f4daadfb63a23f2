"""Transient multi-node OSF counter-flow exchanger (docs/model.md §7.6, §8.4): physics and
derivatives."""

import numpy as np
import openmdao.api as om
import pytest
from openmdao.utils.assert_utils import assert_check_partials, assert_near_equal
from scipy.integrate import solve_ivp

from t2t_mdao.components.constants import MATERIALS, P_STD, SIDES
from t2t_mdao.components.hx.film_correlations import (
    film_coefficient,
    gnielinski_nusselt,
    laminar_nusselt_rectangular,
    manglik_bergles_nusselt,
)
from t2t_mdao.components.hx.interface import STATIC_INPUTS, ZeroRates
from t2t_mdao.components.hx.thermo import (
    cp_polynomial,
    cp_polynomials,
    cp_value,
    enthalpy_change,
    mixing_entropy,
    x_minus_log1p,
)
from t2t_mdao.components.hx.transient import (
    TransientOSFHX,
    default_dynamic,
    transient_hx_states,
    transient_hx_steady_state,
)
from t2t_mdao.components.properties.fluids import Fluid, PropertyRangeError, get_fluid
from t2t_mdao.config.data import read_design_points
from t2t_mdao.config.sizing_case import load_sizing_case
from t2t_mdao.studies.hx_transient import hx_time_constants

from helpers import shipped_global_designs, shipped_global_geometry

POINTS = read_design_points()
HX_IDS = list(POINTS)


# ------------------------------------------------------------------------------------------
# helpers
# ------------------------------------------------------------------------------------------
class ConstantFluid(Fluid):
    """Incompressible fluid with constant properties (for exact eps-Ntu comparisons)."""

    T_min, T_max = 150.0, 600.0

    def __init__(self, cp=2000.0, rho=800.0, k=0.12, mu=5e-3, name="const", is_gas=False):
        self._p = dict(cp=cp, rho=rho, k=k, mu=mu)
        self.name, self.is_gas = name, is_gas

    def _const(self, key, T):
        return self._p[key] + 0.0 * T, 0.0 * T, 0.0 * T

    def cp(self, T, P=P_STD):
        return self._const("cp", T)

    def rho(self, T, P=P_STD):
        return self._const("rho", T)

    def k(self, T, P=P_STD):
        return self._const("k", T)

    def mu(self, T, P=P_STD):
        return self._const("mu", T)

    def enthalpy(self, T):
        return self._p["cp"] * (T - 298.15), self._p["cp"] + 0.0 * T

    def entropy(self, T, P=P_STD):
        return self._p["cp"] * np.log(T / 298.15), self._p["cp"] / T, 0.0 * T


class FrozenPropertyFluid(ConstantFluid):
    """A real fluid with its properties frozen where the sizing evaluates them (docs/model.md §7.4).

    c_p, k and rho at the inlet temperature, mu at the mean of inlet and approximate outlet.
    """

    def __init__(self, fluid, T_in, T_film, P=P_STD):
        f = get_fluid(fluid)
        super().__init__(cp=f.cp(T_in)[0], rho=f.rho(T_in, P)[0], k=f.k(T_in)[0],
                         mu=f.mu(T_film)[0], name=f"frozen_{f.name}", is_gas=False)


def exact_eps(ntu, cr):
    """Counter-flow effectiveness (Shah & Sekulic 2003, table 3.3)."""
    if abs(cr - 1.0) < 1e-12:
        return ntu / (1.0 + ntu)
    e = np.exp(-ntu * (1.0 - cr))
    return (1.0 - e) / (1.0 - cr * e)


def exact_profiles(x, T_c_in, T_h_in, C_c, C_h, UA):
    """Exact counter-flow temperatures at x/L (hot enters at x = 0, cold at x = 1)."""
    a = UA * (1.0 / C_h - 1.0 / C_c)

    def shape(z):  # (1 - exp(-a z)) / a, -> z for balanced flow
        return z if abs(a) < 1e-12 else -np.expm1(-a * z) / a

    dT0 = (T_h_in - T_c_in) / (UA / C_h * shape(1.0) + np.exp(-a))
    T_h = T_h_in - UA / C_h * dT0 * shape(x)
    return T_h - dT0 * np.exp(-a * x), T_h


CONST_GEOM = {"A_s": [20.0, 15.0], "A_c": [0.01, 0.01], "D_h": [1.5e-3, 1.5e-3],
              "alpha": [0.08, 0.08], "delta": [0.02, 0.04], "gamma": [0.12, 0.12],
              "eta_0": [0.8, 0.8], "L": [0.4], "m_metal": [10.0], "m_fluid": [3.0, 3.0]}


def _ua_and_c(fluids, T_in, mdot, geom, correlation="manglik_bergles"):
    g = {k: np.asarray(v, dtype=float) for k, v in geom.items()}
    h, _, _ = film_coefficient(correlation, fluids, np.asarray(T_in, float),
                               np.asarray(mdot, float), g["A_c"], g["D_h"], g["alpha"],
                               g["delta"], g["gamma"], g["L"][0])
    hA = g["eta_0"] * h * g["A_s"]
    C = np.asarray(mdot) * np.array([f.cp(300.0)[0] for f in fluids])
    return 1.0 / np.sum(1.0 / hA), C


def _model_problem(nn=3, n=4, **opts):
    prob = om.Problem(reports=False)
    prob.model.add_subsystem("hx", TransientOSFHX(num_nodes=nn, n_axial=n, **opts),
                             promotes=["*"])
    prob.setup(force_alloc_complex=True)
    return prob


def _random_state(prob, rng, nn, n, fluids, T_in=(280.0, 330.0), mdot=(3.0, 1.5)):
    prob.set_val("T_in", np.array(T_in) + rng.uniform(-5, 5, (nn, 2)))
    prob.set_val("mdot", np.array(mdot) * rng.uniform(0.6, 1.4, (nn, 2)))
    prob.set_val("P_in", np.array([1.2e5, 2.0e5]) * rng.uniform(0.9, 1.1, (nn, 2)))
    prob.set_val("T0", rng.uniform(270, 300, nn))
    prob.set_val("T_wall", rng.uniform(285, 325, (nn, n)))
    for x, side in enumerate(SIDES):
        name = f"T_{side}"
        if name in transient_hx_states(n, fluids, prob.model.hx.options["dynamic"]):
            prob.set_val(name, rng.uniform(283, 328, (nn, n)))


@pytest.fixture(scope="module")
def sized():
    """Geometry of the six exchangers at their shipped global optima (docs/model.md §9)."""
    return {hx_id: shipped_global_geometry(hx_id) for hx_id in HX_IDS}


# ------------------------------------------------------------------------------------------
# derivatives
# ------------------------------------------------------------------------------------------
PARTIAL_CASES = [
    (("air", "pao"), None, "manglik_bergles"),  # quasi-steady cold, dynamic hot
    (("air", "air"), None, "gnielinski"),  # both quasi-steady
    (("pao", "jp8"), None, "manglik_bergles"),  # both dynamic
    (("jp8", "pao"), (False, True), "gnielinski"),  # liquid forced quasi-steady
    (("air", "pao"), (True, False), "manglik_bergles"),  # gas forced dynamic
]


@pytest.mark.parametrize("n", [1, 4])
@pytest.mark.parametrize("fluids,dynamic,correlation", PARTIAL_CASES)
def test_partials_against_complex_step(fluids, dynamic, correlation, n):
    # every component of the model, at random (non-equilibrium) states: analytic partials
    # are exact, so they agree with complex step to round-off; 1e-8 relative (+1e-8 absolute
    # on entries of order 1e-2..1e8) leaves room only for round-off.
    nn = 3
    prob = _model_problem(nn, n, fluids=fluids, dynamic=dynamic, correlation=correlation)
    _random_state(prob, np.random.default_rng(n), nn, n, fluids)
    prob.run_model()
    data = prob.check_partials(method="cs", out_stream=None)
    assert_check_partials(data, atol=1e-8, rtol=1e-8)


@pytest.mark.parametrize("fluids,dynamic,correlation", PARTIAL_CASES[:3])
def test_partials_with_the_variable_fin_efficiency(fluids, dynamic, correlation):
    # eta_0 follows each cell's film coefficient (statics b, t_f, phi_fin instead of eta_0)
    nn, n = 3, 4
    prob = _model_problem(nn, n, fluids=fluids, dynamic=dynamic, correlation=correlation,
                          fin_efficiency="variable", material="stainless_316")
    _random_state(prob, np.random.default_rng(11), nn, n, fluids)
    prob.run_model()
    data = prob.check_partials(method="cs", out_stream=None, includes=["*heat*"])
    assert_check_partials(data, atol=1e-8, rtol=1e-8)


@pytest.mark.parametrize("hx_id", ["1", "4", "5"])
def test_variable_fin_efficiency_rates_its_own_sizing_at_the_design_point(hx_id):
    # a core sized with the variable fin efficiency, rated by the multi-node model with the
    # straight-fin efficiency of each cell's film coefficient and the sizing's (frozen)
    # properties: the design duty within 0.5 % at 20 nodes (the axial discretization, as
    # for the fixed eta_0 above)
    from dataclasses import replace

    from t2t_mdao.studies.hx_transient import sized_geometry

    dp = POINTS[hx_id]
    _, bounds, settings = load_sizing_case()
    settings = replace(settings, fin_efficiency="variable")
    geom = sized_geometry(dp, shipped_global_designs()[hx_id]["design"], settings, bounds)
    o = transient_hx_steady_state(geom, dp.T_in, dp.mdot, dp.P, n_axial=20,
                                  fluids=_frozen_fluids(dp), dynamic=default_dynamic(dp.fluids),
                                  fin_efficiency="variable", return_outputs=True)["outputs"]
    assert abs(o["Q"] / dp.Q - 1.0) < 5e-3
    assert np.all(geom["eta_0"] < 0.999) and np.all(geom["eta_0"] > 0.3)


@pytest.mark.parametrize("gas_density", ["inlet", "local"])
def test_pressure_drop_partials_both_density_options(gas_density):
    nn, n, fluids = 3, 4, ("air", "air")
    prob = _model_problem(nn, n, fluids=fluids, gas_density=gas_density)
    _random_state(prob, np.random.default_rng(7), nn, n, fluids)
    prob.run_model()
    data = prob.check_partials(method="cs", out_stream=None, includes=["*pressure*"])
    assert_check_partials(data, atol=1e-8, rtol=1e-8)


def test_zero_rates_partials():
    # the closure of the steady-state group: residual = rate (identity partials)
    states = transient_hx_states(3, ("pao", "jp8"))
    prob = om.Problem(reports=False)
    prob.model.add_subsystem("z", ZeroRates(num_nodes=2, states=states), promotes=["*"])
    prob.setup(force_alloc_complex=True)
    for s in states.values():
        prob.set_val(s["rate_source"], np.random.default_rng(0).normal(size=(2, 3)))
    prob.run_model()
    assert_check_partials(prob.check_partials(method="cs", out_stream=None), atol=1e-12,
                          rtol=1e-12)


# ------------------------------------------------------------------------------------------
# correlations and thermodynamic helpers
# ------------------------------------------------------------------------------------------
def test_gnielinski_blend_limits_and_smoothness():
    alpha, DL = 0.1, 0.0
    # laminar floor: below Re 500 the blend is the Shah-London duct value (to 1e-6: the
    # turbulent part is below 1e-3 of it and enters at the 6th power)
    nul, _ = laminar_nusselt_rectangular(np.array(alpha))
    for Re in (1.0, 50.0, 500.0):
        assert_near_equal(gnielinski_nusselt(np.array(Re), np.array(0.7), alpha, DL)[0], nul, 1e-6)
    # inside each correlation's own range, away from the blends, the blend is that
    # correlation (1 %: the neighbouring weight is below 1e-2 there)
    Re, Pr = 5000.0, 5.0
    f = (1.58 * np.log(Re) - 3.28) ** -2
    nu1 = f / 2 * (Re - 1000) * Pr / (1 + 12.7 * np.sqrt(f / 2) * (Pr ** (2 / 3) - 1))
    assert_near_equal(gnielinski_nusselt(np.array(Re), np.array(Pr), alpha, DL)[0], nu1, 1e-2)
    Re = 2e5
    assert_near_equal(gnielinski_nusselt(np.array(Re), np.array(0.7), alpha, DL)[0],
                      0.0214 * (Re**0.8 - 100) * 0.7**0.4, 1e-2)
    assert_near_equal(gnielinski_nusselt(np.array(Re), np.array(20.0), alpha, DL)[0],
                      0.012 * (Re**0.87 - 280) * 20.0**0.4, 1e-2)
    # C1 smooth: the change of the log-slope between neighbouring points of a fine ln Re
    # grid halves when the spacing halves (ratio 2 within 5 %); a switch between
    # correlations would leave an O(0.1) jump that does not shrink. Nu never decreases.
    for Pr in (0.7, 1.5, 20.0, 200.0):
        jumps = []
        for step in (1e-3, 5e-4):
            lnRe = np.arange(0.0, np.log(1e6), step)
            one = np.ones_like(lnRe)
            Nu, d = gnielinski_nusselt(np.exp(lnRe), Pr * one, alpha * one, 1e-3 * one)
            jumps.append(np.max(np.abs(np.diff(d["Re"]))))
            assert np.all(np.diff(Nu) >= -1e-12 * Nu[1:])
        assert 1.9 < jumps[0] / jumps[1] < 2.1


def test_correlation_log_derivatives_against_complex_step():
    rng = np.random.default_rng(3)
    Re, Pr = 10 ** rng.uniform(0, 6, 300), 10 ** rng.uniform(-0.6, 3, 300)
    al, de, ga, DL = (10 ** rng.uniform(-1.2, 0.3, 300), 10 ** rng.uniform(-2, -0.5, 300),
                      10 ** rng.uniform(-1.5, -0.5, 300), 10 ** rng.uniform(-4, -1, 300))
    h = 1e-30
    for fn, args, names in ((gnielinski_nusselt, [Re, Pr, al, DL], ["Re", "Pr", "alpha", "Dh_L"]),
                            (manglik_bergles_nusselt, [Re, Pr, al, de, ga],
                             ["Re", "Pr", "alpha", "delta", "gamma"])):
        _, d = fn(*args)
        for i, name in enumerate(names):
            a = list(args)
            a[i] = a[i] * np.exp(1j * h)
            # complex step is exact to round-off: 1e-12 absolute on O(1) log-slopes
            assert np.max(np.abs(np.log(fn(*a)[0]).imag / h - d[name])) < 1e-12


@pytest.mark.parametrize("name", ["air", "pao", "jp8"])
def test_thermo_helpers_match_fluid_functions(name):
    fl = get_fluid(name)
    b = cp_polynomial(name)
    T = np.linspace(fl.T_min, min(fl.T_max, 420.0), 23)
    assert_near_equal(np.polyval(b[::-1], T / 298.15), fl.cp(T)[0], 1e-12)  # exact polynomial
    Ta, Tb = T[:-1], T[1:]
    dh = enthalpy_change(b, Ta, Tb)[0]
    # differences of the module's enthalpy (relative to 298.15 K) lose at most ~1e-13 here
    assert_near_equal(dh, fl.enthalpy(Ta)[0] - fl.enthalpy(Tb)[0], 1e-11)
    phi = mixing_entropy(b, Ta, Tb)[0]
    naive = (fl.enthalpy(Ta)[0] - fl.enthalpy(Tb)[0]) / Tb - (fl.entropy(Ta)[0] - fl.entropy(Tb)[0])
    assert_near_equal(phi, naive, 1e-9)  # the naive form cancels ~5 digits at 10 K steps
    # sign-definite where the naive difference is swamped by round-off (1e-6 K apart)
    Tu = T + 1e-6
    assert np.all(mixing_entropy(b, Tu, T)[0] > 0.0)
    assert np.all(mixing_entropy(b, T - 1e-6, T)[0] > 0.0)


def test_side_by_side_polynomials_equal_each_fluids_own():
    # cp_polynomials pads the liquids' linear c_p with zeros to air's degree 4: c_p, its
    # slope and the enthalpy difference of all three streams at once are bit for bit those
    # of each fluid's own polynomial
    names = ("air", "pao", "jp8")
    B = cp_polynomials(names)
    assert B.shape == (5, 3)
    T = np.linspace(250.0, 400.0, 12)[:, None] + np.array([0.0, 3.0, 7.0])
    Tb = T + 2.5
    cp, dcp = cp_value(B, T)
    dh, cpa, mcpb = enthalpy_change(B, T, Tb)
    for x, name in enumerate(names):
        b = cp_polynomial(name)
        for got, ref in zip((cp[:, x], dcp[:, x]), cp_value(b, T[:, x])):
            assert np.array_equal(got, ref), name
        for got, ref in zip(
            (dh[:, x], cpa[:, x], mcpb[:, x]), enthalpy_change(b, T[:, x], Tb[:, x])
        ):
            assert np.array_equal(got, ref), name


def test_x_minus_log1p_is_accurate_across_the_series_switch():
    x = np.array([-0.5, -0.0500001, -0.0499999, -1e-6, 1e-6, 0.0499999, 0.0500001, 3.0])
    ref = np.array([float(xi - np.log1p(xi)) if abs(xi) > 1e-3 else xi**2 / 2 - xi**3 / 3
                    + xi**4 / 4 for xi in x])
    assert_near_equal(x_minus_log1p(x)[0], ref, 1e-12)


# ------------------------------------------------------------------------------------------
# steady state against the exact counter-flow solution
# ------------------------------------------------------------------------------------------
CR_CASES = {"C_hot<C_cold": (1.0, 0.5), "C_hot=C_cold": (1.0, 0.8), "C_hot>C_cold": (0.6, 1.2)}
FLUIDS_C = (ConstantFluid(cp=2000.0), ConstantFluid(cp=2500.0))


@pytest.mark.parametrize("dynamic", [(False, False), (True, True), (False, True)])
@pytest.mark.parametrize("case", list(CR_CASES))
def test_effectiveness_converges_to_exact_counterflow(case, dynamic):
    # constant properties: the exact eps(Ntu, C*) of the same UA and capacity rates. The
    # cells are exact for a uniform wall, so the error falls at second order; below 1 %
    # at 20 nodes (the requirement), and monotonically with n.
    mdot = np.array(CR_CASES[case])
    T_in = np.array([290.0, 330.0])
    UA, C = _ua_and_c(FLUIDS_C, T_in, mdot, CONST_GEOM)
    ex = exact_eps(UA / C.min(), C.min() / C.max())
    errs = []
    for n in (1, 2, 5, 10, 20, 40):
        o = transient_hx_steady_state(CONST_GEOM, T_in, mdot, n_axial=n, fluids=FLUIDS_C,
                                      dynamic=dynamic, return_outputs=True)["outputs"]
        errs.append(abs(o["Q"] / (C.min() * 40.0) / ex - 1.0))
    assert np.all(np.diff(errs) < 0.0)
    assert errs[4] < 1e-2
    assert errs[5] < errs[4] / 3.0  # second order: halving the cell quarters the error


@pytest.mark.parametrize("case", list(CR_CASES))
def test_profiles_have_the_exact_curvature(case):
    # Shah & Sekulic (2003) fig. 3.7: T(x) of both streams is concave along the hot flow
    # for C_hot > C_cold, straight for C_hot = C_cold, convex for C_hot < C_cold. At 40
    # nodes the cell temperatures lie within 0.2 % of the inlet difference of the exact
    # profiles (second-order cells), and the sign of every second difference matches.
    mdot = np.array(CR_CASES[case])
    T_in = np.array([290.0, 330.0])
    n = 40
    UA, C = _ua_and_c(FLUIDS_C, T_in, mdot, CONST_GEOM)
    o = transient_hx_steady_state(CONST_GEOM, T_in, mdot, n_axial=n, fluids=FLUIDS_C,
                                  return_outputs=True)["outputs"]
    TF = o["T_fluid"]
    x_hot, x_cold = (np.arange(n) + 1.0) / n, np.arange(n) / n  # cell outlets
    Tc_ex, _ = exact_profiles(x_cold, *T_in, *C, UA)
    _, Th_ex = exact_profiles(x_hot, *T_in, *C, UA)
    assert np.max(np.abs(TF[:, 0] - Tc_ex)) < 2e-3 * 40.0
    assert np.max(np.abs(TF[:, 1] - Th_ex)) < 2e-3 * 40.0
    for T in (TF[:, 0], TF[:, 1]):
        d2 = np.diff(T, 2)
        scale = np.max(np.abs(np.diff(T)))
        if case == "C_hot>C_cold":
            assert np.all(d2 < 0.0)
        elif case == "C_hot<C_cold":
            assert np.all(d2 > 0.0)
        else:
            assert np.max(np.abs(d2)) < 1e-9 * scale  # parallel straight lines


def test_wall_step_response_is_first_order_with_the_wall_time_constant():
    # One node, quasi-steady fluids of constant properties: the wall obeys
    # m c dT_w/dt = sum_x a_x (T_in,x - T_w), a_x = C_x (1 - exp(-N_x)), N = G/C, a first-order
    # lag with tau = m c / sum(a_x). The model's rate is that straight line in T_w (1e-10
    # relative at three wall temperatures), and a BDF integration of the model after a 10 K
    # step of the hot inlet follows the exponential to 1e-5 K (integrator rtol 1e-8).
    geom = dict(CONST_GEOM, A_s=[4.0, 3.0], m_metal=[20.0])  # G/C ~ 1: no exponent saturation
    fl = FLUIDS_C
    mdot = np.array([1.0, 0.8])
    T_step = np.array([290.0, 340.0])
    prob = _model_problem(1, 1, fluids=fl, dynamic=(False, False))
    for k, v in geom.items():
        prob.set_val(k, v)
    prob.set_val("mdot", mdot.reshape(1, 2))
    T0 = transient_hx_steady_state(geom, [290.0, 330.0], mdot, n_axial=1, fluids=fl,
                                   dynamic=(False, False))["T_wall"]
    prob.set_val("T_in", T_step.reshape(1, 2))

    def rate(t, y):
        prob.set_val("T_wall", y.reshape(1, 1))
        prob.run_model()
        return prob.get_val("dT_wall_dt").ravel()

    g = {k: np.asarray(v, float) for k, v in geom.items()}
    h, _, _ = film_coefficient("manglik_bergles", fl, T_step, mdot, g["A_c"], g["D_h"],
                               g["alpha"], g["delta"], g["gamma"])
    C = mdot * np.array([2000.0, 2500.0])
    N = g["eta_0"] * h * g["A_s"] / C
    N = N * (1.0 + (N / 16.0) ** 8) ** (-1.0 / 8.0)  # the model's documented saturation
    a = C * -np.expm1(-N)
    T_eq = (a[0] * T_step[0] + a[1] * T_step[1]) / a.sum()
    tau = 20.0 * MATERIALS["aluminium"]["cp"] / a.sum()
    for Tw in (295.0, 310.0, 335.0):
        assert_near_equal(rate(0.0, np.array([Tw])), (T_eq - Tw) / tau, 1e-10)
    sol = solve_ivp(rate, (0.0, 5.0 * tau), T0, method="BDF", rtol=1e-8, atol=1e-9,
                    dense_output=True)
    t = np.linspace(0.0, 5.0 * tau, 21)
    exact = T_eq + (T0[0] - T_eq) * np.exp(-t / tau)
    assert np.max(np.abs(sol.sol(t)[0] - exact)) < 1e-5
    assert 0.5 < tau < 20.0  # the wall is the slow state of this case


# ------------------------------------------------------------------------------------------
# the six design points
# ------------------------------------------------------------------------------------------
def _frozen_fluids(dp):
    """Each side's fluid with the sizing's property temperatures (docs/model.md §7.4 step 1)."""
    sign = np.array([1.0, -1.0])
    out = []
    for x, name in enumerate(dp.fluids):
        f = get_fluid(name)
        T_film = dp.T_in[x] + sign[x] * dp.Q / (2.0 * dp.mdot[x] * f.cp(dp.T_in[x])[0])
        out.append(FrozenPropertyFluid(name, dp.T_in[x], T_film, dp.P[x]))
    return tuple(out)


@pytest.mark.parametrize("hx_id", HX_IDS)
def test_sized_core_with_the_sizings_properties_reproduces_the_design_duty(sized, hx_id):
    # The claim, isolated: with the sizing's correlation, eta_0 and properties
    # (c_p, k at the inlet, mu at the film temperature, frozen along the core) the rated
    # sized core gives the design duty up to the axial discretization: within 0.5 % at
    # 20 nodes (the discretization error of the eps-Ntu test is 0.2-0.4 % at Ntu 1-6).
    dp = POINTS[hx_id]
    o = transient_hx_steady_state(sized[hx_id], dp.T_in, dp.mdot, dp.P, n_axial=20,
                                  fluids=_frozen_fluids(dp), dynamic=default_dynamic(dp.fluids),
                                  return_outputs=True)["outputs"]
    assert abs(o["Q"] / dp.Q - 1.0) < 5e-3


@pytest.mark.parametrize("hx_id", HX_IDS)
def test_design_point_duty_with_local_properties(sized, hx_id):
    # Properties at the local fluid temperature (the model as used in the mission), 20
    # nodes, Manglik-Bergles: within 3 % of the design duty (the sizing takes c_p and k at
    # the inlet; along the core they vary, most for HX 5 whose PAO cools by 40 K at an
    # effectiveness of 0.93), and below the thermodynamic maximum mdot (h(T_hot,in) -
    # h(T_cold,in)) of the C_min stream.
    dp = POINTS[hx_id]
    o = transient_hx_steady_state(sized[hx_id], dp.T_in, dp.mdot, dp.P, n_axial=20,
                                  fluids=dp.fluids, return_outputs=True)["outputs"]
    fc, fh = (get_fluid(f) for f in dp.fluids)
    q_max = min(dp.mdot[1] * (fh.enthalpy(dp.T_in[1])[0] - fh.enthalpy(dp.T_in[0])[0]),
                dp.mdot[0] * (fc.enthalpy(dp.T_in[1])[0] - fc.enthalpy(dp.T_in[0])[0]))
    assert o["Q"] < q_max
    assert abs(o["Q"] / dp.Q - 1.0) < 0.03


@pytest.mark.parametrize("hx_id", HX_IDS)
def test_steady_energy_balance_and_entropy(sized, hx_id):
    # The discrete energy equations are exact enthalpy differences, so at steady state the
    # wall duty equals both streams' enthalpy changes (fluids.py h(T)) to the Newton floor:
    # 1e-8 relative (the figure; measured ~1e-14). Sgen >= 0 at every node.
    dp = POINTS[hx_id]
    for corr in ("manglik_bergles", "gnielinski"):
        o = transient_hx_steady_state(sized[hx_id], dp.T_in, dp.mdot, dp.P, n_axial=10,
                                      fluids=dp.fluids, correlation=corr,
                                      return_outputs=True)["outputs"]
        fc, fh = (get_fluid(f) for f in dp.fluids)
        q_cold = dp.mdot[0] * (fc.enthalpy(o["T_out"][0])[0] - fc.enthalpy(dp.T_in[0])[0])
        q_hot = dp.mdot[1] * (fh.enthalpy(dp.T_in[1])[0] - fh.enthalpy(o["T_out"][1])[0])
        assert_near_equal(q_cold, o["Q"], 1e-8)
        assert_near_equal(q_hot, o["Q"], 1e-8)
        assert_near_equal(-np.sum(o["Q_wall"][:, 0]), o["Q"], 1e-8)
        assert np.all(o["Sgen_nodes"] > 0.0) and np.all(o["Sgen_parts"] >= 0.0)
        assert_near_equal(o["Xdot_des"], 288.15 * o["Sgen"], 1e-14)


def test_default_fluid_treatment_follows_the_time_constants(sized):
    # At 10 nodes, quasi-steady (gas) cells are >300x faster than the wall; dynamic
    # (liquid) cells hold at least a quarter of its time constant, so freezing them would
    # drop a heat capacity as large as the wall's.
    for hx_id in HX_IDS:
        dp = POINTS[hx_id]
        tc = hx_time_constants(sized[hx_id], dp.fluids, dp.T_in, dp.mdot, n_axial=10)
        for x, dyn in enumerate(default_dynamic(dp.fluids)):
            ratio = tc["tau_fluid"][x] / tc["tau_wall"]
            assert (ratio > 0.25) if dyn else (ratio < 3e-3), (hx_id, x, ratio)


# ------------------------------------------------------------------------------------------
# entropy generation in transients
# ------------------------------------------------------------------------------------------
@pytest.mark.parametrize("fluids,dynamic,correlation", PARTIAL_CASES)
def test_entropy_generation_non_negative_in_random_transients(fluids, dynamic, correlation):
    # 200 random states far from equilibrium (walls and fluid cells +-20 K apart, random
    # flows and pressures): every node's Sgen and every part is >= 0 (it is a sum of
    # sign-definite terms), and the sign-definite form equals the explicit entropy
    # balances (storage m c/T dT/dt, flow mdot (s_in - s_out), heat Q/T, v dP/T) to 1e-8
    # relative (terms cancel by up to ~1e3 in those balances).
    nn, n = 200, 5
    prob = _model_problem(nn, n, fluids=fluids, dynamic=dynamic, correlation=correlation)
    _random_state(prob, np.random.default_rng(7), nn, n, fluids)
    prob.run_model()
    assert np.all(prob["Sgen_nodes"] >= 0.0)
    assert np.all(prob["Sgen_parts"] >= 0.0) and np.all(prob["Sgen_dP"] >= 0.0)
    assert_near_equal(prob["Sgen"], prob["Sgen_nodes"].sum(axis=1), 1e-12)
    # explicit balances
    fl = [get_fluid(f) for f in fluids]
    TF, PF, QW = prob["T_fluid"], prob["P_fluid"], prob["Q_wall"]
    Tw, T_in, P_in, mdot = prob["T_wall"], prob["T_in"], prob["P_in"], prob["mdot"]
    mf = prob["m_fluid"]
    dyn = prob.model.hx.options["dynamic"] or default_dynamic(fluids)
    s_fluid = np.zeros((nn, 2))
    for x in range(2):
        order = np.arange(n) if x == 1 else np.arange(n)[::-1]
        T, P, Q = TF[:, order, x], PF[:, order, x], QW[:, order, x]
        Tu = np.concatenate([T_in[:, x:x + 1], T[:, :-1]], axis=1)
        Pu = np.concatenate([P_in[:, x:x + 1], P[:, :-1]], axis=1)
        flow = mdot[:, x:x + 1] * (fl[x].entropy(Tu, Pu)[0] - fl[x].entropy(T, P)[0])
        s = -flow + Q / T
        if not fl[x].is_gas:
            s = s + mdot[:, x:x + 1] * (Pu - P) / (fl[x].rho(T)[0] * T)
        if dyn[x]:
            rate = prob[f"dT_{SIDES[x]}_dt"][:, order]
            s = s + mf[x] / n * fl[x].cp(T)[0] / T * rate
        s_fluid[:, x] = s.sum(axis=1)
    s_wall = (prob["m_metal"][0] / n * MATERIALS["aluminium"]["cp"] / Tw * prob["dT_wall_dt"]
              - QW[..., 0] / TF[..., 0] - QW[..., 1] / TF[..., 1]).sum(axis=1)
    assert_near_equal(prob["Sgen_parts"][:, :2], s_fluid, 1e-8)
    assert_near_equal(prob["Sgen_parts"][:, 2], s_wall, 1e-8)


def test_entropy_generation_non_negative_near_isothermal():
    # Temperatures 1e-7 K apart: the naive balance would be round-off of either sign; the
    # model's sign-definite form stays >= 0.
    nn, n = 20, 3
    prob = _model_problem(nn, n, fluids=("air", "pao"))
    rng = np.random.default_rng(1)
    prob.set_val("T_in", 300.0 + rng.uniform(-1e-7, 1e-7, (nn, 2)))
    prob.set_val("T_wall", 300.0 + rng.uniform(-1e-7, 1e-7, (nn, n)))
    prob.set_val("T_hot", 300.0 + rng.uniform(-1e-7, 1e-7, (nn, n)))
    prob.run_model()
    assert np.all(prob["Sgen_nodes"] >= 0.0) and np.all(prob["Sgen_parts"] >= 0.0)


# ------------------------------------------------------------------------------------------
# interface and failure modes
# ------------------------------------------------------------------------------------------
def test_state_listing_matches_the_model_and_steady_state_zeroes_the_rates(sized):
    dp = POINTS["1"]
    n = 6
    states = transient_hx_states(n, dp.fluids)
    assert list(states) == ["T_wall", "T_hot"]  # PAO hot side dynamic, air quasi-steady
    prob = _model_problem(1, n, fluids=dp.fluids)
    for k in STATIC_INPUTS:
        prob.set_val(k, sized["1"][k])
    ss = transient_hx_steady_state(sized["1"], dp.T_in, dp.mdot, dp.P, n_axial=n,
                                   fluids=dp.fluids)
    prob.set_val("T_in", dp.T_in.reshape(1, 2))
    prob.set_val("mdot", dp.mdot.reshape(1, 2))
    metas = {}
    for iotype in ("input", "output"):
        for m in prob.model.get_io_metadata(iotypes=(iotype,), metadata_keys=["tags", "shape"],
                                            return_rel_names=False).values():
            if not m["prom_name"].startswith("_auto_ivc"):
                metas.setdefault(m["prom_name"], m)
    for name, s in states.items():
        assert metas[s["targets"][0]]["shape"] == (1,) + s["shape"]
        assert f"dymos.state_rate_source:{name}" in metas[s["rate_source"]]["tags"]
        prob.set_val(name, ss[name].reshape(1, n))
    for name in STATIC_INPUTS:
        assert "dymos.static_target" in metas[name]["tags"]
    prob.run_model()
    for s in states.values():
        # the rates of the returned state vanish: below 1e-7 K/s against ~1e3 K/s scales
        assert np.max(np.abs(prob[s["rate_source"]])) < 1e-7
    assert TransientOSFHX(n_axial=n, fluids=dp.fluids).state_info() == states


def test_non_physical_inputs_raise_analysis_error():
    prob = _model_problem(2, 3, fluids=("air", "pao"))
    prob.run_model()
    prob.set_val("mdot", np.array([[1.0, -0.1], [1.0, 1.0]]))
    with pytest.raises(om.AnalysisError, match="mass flows must be positive"):
        prob.run_model()
    prob.set_val("mdot", np.ones((2, 2)))
    prob.set_val("T_hot", 500.0 * np.ones((2, 3)))
    with pytest.raises(PropertyRangeError, match="pao"):
        prob.run_model()
    prob.set_val("T_hot", 300.0 * np.ones((2, 3)))
    # an air flow whose pressure drop exceeds its inlet pressure: the incompressible default
    # is still defined (the fans make up the drop); the compressible march refuses it
    prob.set_val("mdot", np.array([[40.0, 1.0], [1.0, 1.0]]))
    prob.run_model()
    assert prob.get_val("dP")[0, 0] > prob.get_val("P_in")[0, 0]
    local = _model_problem(2, 3, fluids=("air", "pao"), gas_density="local")
    local.set_val("mdot", np.array([[40.0, 1.0], [1.0, 1.0]]))
    with pytest.raises(om.AnalysisError, match="pressure drop exceeds"):
        local.run_model()


def test_outlet_mach_number_is_the_gas_velocity_over_the_speed_of_sound():
    # M = V / a with V = mdot / (rho A_c), rho = P_out / (R T_out), a = sqrt(gamma R T_out):
    # the identity, side by side; the PAO side reports 0; a drop beyond the inlet pressure
    # (possible with the incompressible gas density) gives a large, finite number
    from t2t_mdao.components.constants import R_AIR

    nn, n, fluids = 2, 3, ("air", "pao")
    prob = _model_problem(nn, n, fluids=fluids)
    _random_state(prob, np.random.default_rng(3), nn, n, fluids)
    prob.run_model()
    mach = prob.get_val("mach_out")
    T, P_out = prob.get_val("T_out")[:, 0], (prob.get_val("P_in") - prob.get_val("dP"))[:, 0]
    cp = get_fluid("air").cp(T)[0]
    V = prob.get_val("mdot")[:, 0] / (P_out / (R_AIR * T) * prob.get_val("A_c")[0])
    assert np.allclose(mach[:, 0], V / np.sqrt(cp / (cp - R_AIR) * R_AIR * T), rtol=1e-12)
    assert np.all(mach[:, 1] == 0.0)
    prob.set_val("P_in", [[2.0e3, 2.0e5], [2.0e3, 2.0e5]])
    prob.run_model()
    assert np.all(np.isfinite(prob.get_val("mach_out"))) and np.all(
        prob.get_val("mach_out")[:, 0] > 1.0)


# ------------------------------------------------------------------------------------------
# the engineering pressure drop (docs/model.md §7.11)
# ------------------------------------------------------------------------------------------
@pytest.mark.parametrize("fluids", [("air", "pao"), ("air", "air"), ("pao", "jp8")])
def test_engineering_partials_against_complex_step(fluids):
    # the friction march, the cell means, the compressible header-to-header drop and the
    # header pressures, at random non-equilibrium states: exact partials (round-off only)
    nn, n = 3, 4
    prob = _model_problem(nn, n, fluids=fluids, physics="engineering", on_choke="flag",
                          fin_efficiency="variable")
    prob.set_val("sigma", [0.75, 0.8])
    _random_state(prob, np.random.default_rng(5), nn, n, fluids)
    prob.run_model()
    data = prob.check_partials(method="cs", out_stream=None,
                               excludes=["*heat*", "*storage*", "*entropy*"])
    assert_check_partials(data, atol=1e-8, rtol=1e-8)


def test_engineering_drop_ends_at_the_outlet_header_and_closes_the_entropy():
    # the cells' pressures end at P_in - dP of the compressible march, so the friction part
    # of each gas stream's entropy generation is mdot R ln(P_in / P_out) (the terms telescope:
    # round-off); the air side's drop exceeds the original's core friction by the entrance,
    # exit and acceleration terms the original leaves out
    from t2t_mdao.components.constants import R_AIR

    nn, n, fluids = 2, 6, ("air", "pao")
    T_in, mdot, P_in = [[284.0, 321.0]] * nn, [[1.0, 1.8], [1.2, 1.8]], [[2.0e5, 3.0e5]] * nn
    out = {ph: transient_hx_steady_state(CONST_GEOM, T_in, mdot, P_in, n_axial=n, fluids=fluids,
                                         physics=ph, return_outputs=True)["outputs"]
           for ph in ("original", "engineering")}
    eng = out["engineering"]
    P_out = np.array(P_in)[:, 0] - eng["dP"][:, 0]
    assert_near_equal(eng["Sgen_dP"][:, 0], np.array(mdot)[:, 0] * R_AIR
                      * np.log(np.array(P_in)[:, 0] / P_out), 1e-10)
    assert np.all(eng["dP"][:, 0] > out["original"]["dP"][:, 0])
    # heat transfer does not depend on the pressure: the same duty
    assert_near_equal(eng["Q"], out["original"]["Q"], 1e-9)


def test_engineering_drop_at_low_mach_is_the_incompressible_one_with_its_end_losses():
    # at 20 bar the gas is incompressible (inlet Mach ~0.02): the header-to-header drop is
    # the original's core friction plus the end losses G**2/(2 rho) (K_c + K_e) and the
    # acceleration of the heated gas G**2 (1/rho_out - 1/rho_in), within 0.5 % (the
    # cell-mean friction factor and density at the mean temperature against the cells' own)
    from t2t_mdao.components.hx.compressible import loss_coefficients

    n, fluids = 6, ("air", "pao")
    T_in, mdot, P_in = [[284.0, 321.0]], [[4.0, 1.8]], [[2.0e6, 3.0e5]]
    geom = dict(CONST_GEOM, sigma=[0.8, 0.8])
    out = {ph: transient_hx_steady_state(geom, T_in, mdot, P_in, n_axial=n, fluids=fluids,
                                         physics=ph, return_outputs=True)["outputs"]
           for ph in ("original", "engineering")}
    Re = np.mean(out["engineering"]["Re"][0, :, 0])
    Kc, Ke, _, _ = loss_coefficients(np.array([0.8]), np.array([Re]))
    T_mean = np.mean(out["engineering"]["T_fluid"][0, :, 0])
    G = 4.0 / CONST_GEOM["A_c"][0]
    air = get_fluid("air")
    end = G**2 / (2.0 * air.rho(T_mean, 2.0e6)[0]) * (Kc[0] + Ke[0])
    T_out = out["engineering"]["T_out"][0, 0]
    accel = G**2 * (1.0 / air.rho(T_out, 2.0e6)[0] - 1.0 / air.rho(T_in[0][0], 2.0e6)[0])
    assert_near_equal(out["engineering"]["dP"][0, 0],
                      out["original"]["dP"][0, 0] + end + accel, 5e-3)
