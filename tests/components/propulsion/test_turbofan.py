"""The propulsion subsystem (docs/model.md §5): partials, physics, trends and limits."""

import dataclasses

import numpy as np
import openmdao.api as om
import pytest
from openmdao.utils.assert_utils import assert_check_partials

from t2t_mdao.components.properties.fluids import JP8, Air
from t2t_mdao.components.propulsion import turbofan as tf
from t2t_mdao.components.propulsion.turbofan import gas, jets

P = tf.DEFAULT_PARAMETERS
DZ = tf.design_turbofan()
TSFC_US = 3600.0 * 4.4482216152605 / 0.45359237  # kg/(N s) -> lbm/(lbf h)
CRUISE = dict(T_amb=218.808, P_amb=23842.3, mach=0.8)  # M0.8 / 35 kft, ISA
MID = dict(T_amb=248.526, P_amb=46563.3, mach=0.5)      # M0.5 / 20 kft
SLS = dict(T_amb=288.15, P_amb=101325.0, mach=0.0)


def run(**inputs):
    vals, _ = tf.evaluate_turbofan(inputs, DZ, derivatives=False)
    return vals


def random_nodes(n, seed=1):
    """Flight conditions over the mission envelope, thrust from below idle to above max."""
    rng = np.random.default_rng(seed)
    h = rng.uniform(0.0, 12000.0, n)
    T = np.where(h < 11000.0, 288.15 - 0.0065 * h, 216.65)
    Pa = np.where(h < 11000.0, 101325.0 * (T / 288.15) ** 5.25588,
                  22632.06 * np.exp(-9.80665 / (287.053 * 216.65) * (h - 11000.0)))
    return dict(T_amb=T, P_amb=Pa, mach=rng.uniform(0.0, 0.9, n),
                thrust_req=rng.uniform(-5e3, 100e3, n), W_bleed_fan=rng.uniform(0, 3, n),
                W_bleed_hpc=rng.uniform(0, 1, n), P_offtake=rng.uniform(0, 3e5, n),
                T_fuel=rng.uniform(250, 400, n))


def _gas_h(T, f=None):
    ff = None if f is None else jets.Jet(np.asarray(f, float))
    return gas.Gas(jets.Jet(np.asarray(T, float)), ff).h.v


def _gas_s(T, Pt, f=None):
    g = gas.Gas(jets.Jet(np.asarray(T, float)),
                None if f is None else jets.Jet(np.asarray(f, float)))
    return gas._entropy(g, jets.Jet(np.asarray(Pt, float))).v


# ------------------------------------------------------------------------------------------
# Gas model and design point
# ------------------------------------------------------------------------------------------
def test_air_properties_agree_with_the_fluids_module():
    # Both are fits to the same NASA data (fluids: Burcat's 200-1000 K polynomials; here a
    # 200-2200 K fit): within 0.1 % over the range they share.
    T = np.linspace(200.0, 1000.0, 81)
    np.testing.assert_allclose(gas.air_cp(T), Air().cp(T)[0], rtol=1e-3)
    # enthalpy is the exact integral of c_p (complex step of h gives c_p to 1e-12)
    h = 1e-30
    cs = gas.Gas(jets.Jet(T + 1j * h)).h.v.imag / h
    np.testing.assert_allclose(cs, gas.air_cp(T), rtol=1e-12)


def test_design_point():
    # The sized engine meets its own specification exactly (solver tolerance 1e-12).
    assert DZ.mixer_ER == pytest.approx(P.mixer_ER, rel=1e-10)
    assert DZ.fan_PR * DZ.hpc_PR == pytest.approx(P.OPR, rel=1e-12)
    assert 2.0 < DZ.fan_PR < 4.5 and 100.0 < DZ.W2 < 200.0  # F110/F118-class airflow
    # sea-level static TSFC of a mixed-flow engine of this BPR: 0.5-0.65 lbm/(lbf h)
    assert 0.5 < DZ.tsfc * TSFC_US < 0.65
    # bearing/oil heat at the design point: the 20-25 kW of the EFTMS design point
    oil = ((1 - P.eta_mech_hp) * DZ.stations["HPT_power"]
           + (1 - P.eta_mech_lp) * DZ.stations["LPT_power"])
    assert 20e3 < oil < 25e3


def test_off_design_reproduces_the_design_point():
    # At the design condition and T4_max the matching solve returns the design cycle
    # (tolerance 1e-6: Newton residuals 1e-10, the max point's T4 is exact).
    v = run(**SLS, thrust_req=1.0)
    assert v["thrust_max"][0] == pytest.approx(P.thrust_design, rel=1e-6)
    v = run(**SLS, thrust_req=1e6)
    assert v["BPR"][0] == pytest.approx(P.BPR, rel=1e-5)
    assert v["OPR"][0] == pytest.approx(P.OPR, rel=1e-5)
    assert v["fan_PR"][0] == pytest.approx(DZ.fan_PR, rel=1e-5)


def test_parameters_case_file_and_validation(tmp_path):
    case = tf.ENGINE_CASE
    assert tf.load_engine_parameters(case) == tf.DEFAULT_PARAMETERS
    assert set(tf.TurbofanParameters.describe()) == {f.name for f in dataclasses.fields(P)}
    f = tmp_path / "e.toml"
    f.write_text("[engine.parameters]\nBPR = 2.5\nT4_max = 1700\n")
    p = tf.load_engine_parameters(f)
    assert (p.BPR, p.T4_max, p.OPR) == (2.5, 1700.0, 30.0)
    with pytest.raises(ValueError, match=r"engine.bpr is not an engine parameter"):
        tf.TurbofanParameters.from_mapping({"bpr": 2})
    with pytest.raises(ValueError,
                       match=r"engine.OPR = 100 is out of range; allowed 5 <= OPR <= 60"):
        tf.TurbofanParameters.from_mapping({"OPR": 100})


# ------------------------------------------------------------------------------------------
# Partials
# ------------------------------------------------------------------------------------------
def _problem(nn, **opts):
    prob = om.Problem(reports=False)
    prob.model.add_subsystem("engine", tf.Turbofan(num_nodes=nn, **opts), promotes=["*"])
    prob.setup(force_alloc_complex=True)
    return prob


def test_component_partials_complex_step():
    # Nodes: thrust met at cruise, mid and sea level; a requirement above the maximum
    # (shortfall), one below idle (excess); every input non-zero. Analytic (implicit-function
    # theorem) against complex step: they agree to 1e-7 relative or better (the solutions
    # are converged to 1e-10 on normalized residuals; the error of the IFT partials is that
    # times the conditioning of the matching system); tolerance 1e-6.
    prob = _problem(6)
    prob.set_val("T_amb", [288.15, 218.808, 248.526, 270.0, 230.0, 260.0])
    prob.set_val("P_amb", [101325.0, 23842.3, 46563.3, 80000.0, 30000.0, 60000.0])
    prob.set_val("mach", [0.0, 0.8, 0.5, 0.7, 0.75, 0.45])
    prob.set_val("thrust_req", [60e3, 15e3, 25e3, 95e3, 100.0, 30e3])
    prob.set_val("W_bleed_fan", [0.5, 1.0, 1.5, 0.2, 0.8, 2.0])
    prob.set_val("W_bleed_hpc", [0.2, 0.4, 0.1, 0.3, 0.2, 0.6])
    prob.set_val("P_offtake", [50e3, 1e5, 2e5, 0.0, 1.5e5, 2.5e5])
    prob.set_val("T_fuel", [300.0, 310.0, 320.0, 330.0, 280.0, 350.0])
    prob.run_model()
    assert prob["thrust_shortfall"][3] > 1e4 and prob["thrust_excess"][4] > 1e2
    data = prob.check_partials(method="cs", out_stream=None)
    assert_check_partials(data, atol=1e-6, rtol=1e-6)


def test_totals_scale_with_engine_count():
    prob = _problem(2, n_engines=3)
    prob.set_val("thrust_req", [30e3, 50e3])
    prob.run_model()
    np.testing.assert_allclose(prob["fuel_flow_total"], 3 * prob["fuel_flow"], rtol=1e-14)
    np.testing.assert_allclose(prob["thrust_total"], 3 * prob["thrust"], rtol=1e-14)
    np.testing.assert_allclose(prob["oil_heat_total"], 3 * prob["oil_heat"], rtol=1e-14)
    np.testing.assert_allclose(prob["S_gen_installed"], 3 * prob["S_gen_total"], rtol=1e-14)
    np.testing.assert_allclose(prob["exhaust_exergy_installed"], 3 * prob["exhaust_exergy"],
                               rtol=1e-14)


# ------------------------------------------------------------------------------------------
# Thrust matching and limits
# ------------------------------------------------------------------------------------------
@pytest.mark.parametrize("cond", [SLS, MID, CRUISE])
def test_thrust_requirement_is_met_between_idle_and_max(cond):
    lim = run(**cond, thrust_req=1.0)
    Fi, Fm = lim["thrust_idle"][0], lim["thrust_max"][0]
    req = Fi + np.array([0.1, 0.3, 0.5, 0.7, 0.95]) * (Fm - Fi)
    v = run(**{k: np.full(5, x) for k, x in cond.items()}, thrust_req=req)
    # Away from the limits the smooth clip shifts the root by less than 0.1 N
    np.testing.assert_allclose(v["thrust"], req, atol=0.1)
    # shortfall and excess are smooth max(., 0) of width w: w^2 / (4 distance to the limit)
    w = P.thrust_smoothing
    assert np.all(v["thrust_shortfall"] <= w**2 / (4 * (Fm - req)) * 1.01)
    assert np.all(v["thrust_excess"] <= w**2 / (4 * (req - Fi)) * 1.01)
    assert np.all(np.diff(v["fuel_flow"]) > 0) and np.all(np.diff(v["T4"]) > 0)
    assert np.all((v["T4"] < P.T4_max) & (v["throttle"] > 0) & (v["throttle"] < 1))


def test_rated_thrust_and_lapse():
    v = run(T_amb=np.array([288.15, 248.526, 218.808]),
            P_amb=np.array([101325., 46563.3, 23842.3]),
            mach=np.array([0.0, 0.5, 0.8]), thrust_req=np.full(3, 1.0))
    assert v["thrust_max"][0] == pytest.approx(88964.0, rel=1e-6)  # 20,000 lbf SLS
    assert np.all(np.diff(v["thrust_max"]) < 0)  # lapse with altitude
    assert 0.3 < v["thrust_max"][2] / 88964.0 < 0.5
    assert 0.03 < v["thrust_idle"][0] / 88964.0 < 0.10  # ground idle 3-10 % of rated


def test_cruise_tsfc_in_range():
    # docs/model.md §5: cruise TSFC 0.65-0.8 lbm/(lbf h) at M0.8/35 kft, over 40-100 % of the
    # maximum cruise thrust.
    Fm = run(**CRUISE, thrust_req=1.0)["thrust_max"][0]
    frac = np.linspace(0.4, 0.99, 6)
    v = run(**{k: np.full(6, x) for k, x in CRUISE.items()}, thrust_req=frac * Fm)
    tsfc = v["TSFC"] * TSFC_US
    assert np.all((tsfc > 0.65) & (tsfc < 0.8)), tsfc


def test_shortfall_reported_when_requirement_exceeds_max():
    Fm = run(**CRUISE, thrust_req=1.0)["thrust_max"][0]
    req = Fm + np.array([-2e3, 0.0, 1e3, 1e4])
    v = run(**{k: np.full(4, x) for k, x in CRUISE.items()}, thrust_req=req)
    w = P.thrust_smoothing
    # shortfall is the smooth max(req - max, 0): >= 0, within w/2 of the exact value
    np.testing.assert_allclose(v["thrust_shortfall"], np.maximum(req - Fm, 0.0), atol=0.501 * w)
    assert np.all(v["thrust_shortfall"] >= 0)
    # delivered thrust never exceeds the maximum, and is the maximum when saturated
    assert np.all(v["thrust"] <= Fm + 1e-6)
    np.testing.assert_allclose(v["thrust"][2:], Fm, atol=w)
    assert np.all(v["T4"] <= P.T4_max * (1 + 1e-9))


def test_excess_reported_when_requirement_is_below_idle():
    Fi = run(**SLS, thrust_req=1.0)["thrust_idle"][0]
    v = run(**{k: np.full(3, x) for k, x in SLS.items()},
            thrust_req=np.array([-5e3, 0.0, Fi - 500]))
    np.testing.assert_allclose(v["thrust"], Fi, atol=P.thrust_smoothing)
    np.testing.assert_allclose(v["thrust_excess"], Fi - np.array([-5e3, 0.0, Fi - 500]),
                               atol=P.thrust_smoothing / 2)
    np.testing.assert_allclose(v["hpc_PR"], P.hpc_PR_idle, rtol=0.01)


@pytest.mark.parametrize("name, values", [("W_bleed_fan", [0.0, 0.5, 1.0, 2.0]),
                                          ("W_bleed_hpc", [0.0, 0.25, 0.5, 1.0]),
                                          ("P_offtake", [0.0, 1e5, 2e5, 4e5])])
@pytest.mark.parametrize("cond", [SLS, CRUISE])
def test_bleed_and_offtake_cost_fuel_at_constant_thrust(name, values, cond):
    n = len(values)
    req = 20e3 if cond is CRUISE else 50e3
    v = run(**{k: np.full(n, x) for k, x in cond.items()}, thrust_req=np.full(n, req),
            **{name: np.array(values)})
    np.testing.assert_allclose(v["thrust"], req, atol=0.1)
    assert np.all(np.diff(v["fuel_flow"]) > 0)
    assert np.all(np.diff(v["thrust_max"]) < 0)  # and they cost maximum thrust


def test_idle_fuel_rises_with_offtake():
    # idle is a minimum HP-spool operating point: taking power raises its fuel flow
    v = run(**{k: np.full(3, x) for k, x in CRUISE.items()}, thrust_req=np.zeros(3),
            P_offtake=np.array([0.0, 1e5, 2e5]))
    assert np.all(np.diff(v["fuel_flow"]) > 0)


def test_hot_fuel_saves_fuel():
    # heat put into the fuel by the fuel system comes back to the cycle
    v = run(**{k: np.full(2, x) for k, x in CRUISE.items()}, thrust_req=np.full(2, 20e3),
            T_fuel=np.array([290.0, 340.0]))
    cp = JP8().cp(315.0)[0]
    # energy balance: dWf/Wf ~ -cp dT / (eta LHV) to 5 % (second-order cycle effects)
    expected = -cp * 50.0 / (P.eta_burner * P.LHV)
    assert (v["fuel_flow"][1] / v["fuel_flow"][0] - 1) == pytest.approx(expected, rel=0.05)


# ------------------------------------------------------------------------------------------
# First and second law
# ------------------------------------------------------------------------------------------
def test_first_law_closes():
    # fuel energy + inlet air enthalpy = exhaust enthalpy (thermal + kinetic, as total
    # enthalpy) + bleed enthalpy + offtake + oil heat, to 1e-9 of the fuel energy
    # (sensible enthalpies from 298.15 K; residual tolerance of the solves ~1e-12).
    u = random_nodes(200)
    v = run(**u)
    hf = JP8().enthalpy(u["T_fuel"])[0]
    fuel = v["fuel_flow"] * (P.eta_burner * P.LHV + hf)
    inflow = v["W_air"] * _gas_h(v["Tt2"]) + fuel
    outflow = (v["W_exhaust"] * _gas_h(v["Tt6A"], v["FAR_exhaust"])
               + u["W_bleed_fan"] * _gas_h(v["Tt13"]) + u["W_bleed_hpc"] * _gas_h(v["Tt3"])
               + u["P_offtake"] + v["oil_heat"])
    assert np.max(np.abs(inflow - outflow) / (v["fuel_flow"] * P.LHV)) < 1e-9
    # and the exhaust's kinetic energy is part of it: jet velocity from the total enthalpy
    assert np.all(v["V9"] > 0)


def test_entropy_generation_is_positive_and_balances():
    u = random_nodes(300, seed=7)
    v = run(**u)
    names = [o for o in tf.OUTPUT_NAMES if o.startswith("S_gen_") and o != "S_gen_total"]
    for name in names:
        assert np.all(v[name] > 0), name
    total = sum(v[n] for n in names)
    np.testing.assert_allclose(v["S_gen_total"], total, rtol=1e-12)
    # entropy balance of the engine: sum of generation = net entropy outflow (1e-9)
    s0 = _gas_s(u["T_amb"], u["P_amb"])
    s9 = _gas_s(v["Tt6A"], v["Pt9"], v["FAR_exhaust"])
    out = (v["W_exhaust"] * s9 + u["W_bleed_fan"] * _gas_s(v["Tt13"], v["Pt13"])
           + u["W_bleed_hpc"] * _gas_s(v["Tt3"], v["Pt3"]))
    inn = v["W_air"] * s0 + v["fuel_flow"] * JP8().entropy(u["T_fuel"])[0]
    assert np.max(np.abs(out - inn - v["S_gen_total"]) / v["S_gen_total"]) < 1e-9
    # exhaust exergy is positive (hot jet) and below the fuel's (LHV) exergy rate
    assert np.all((v["exhaust_exergy"] > 0) & (v["exhaust_exergy"] < v["fuel_flow"] * P.LHV))


# ------------------------------------------------------------------------------------------
# Solver behaviour
# ------------------------------------------------------------------------------------------
def test_nodes_are_independent_and_warm_start_is_exact():
    # A node's answer does not depend on the other nodes nor on the starting point
    # (tolerance 1e-8: Newton residual tolerance 1e-10 times the conditioning).
    u = random_nodes(40, seed=3)
    cold = run(**u)
    one = run(**{k: x[[5]] for k, x in u.items()})
    for k in ("fuel_flow", "thrust", "thrust_max", "thrust_idle", "S_gen_mixer"):
        assert one[k][0] == pytest.approx(cold[k][5], rel=1e-8)
    warm = {}
    tf.evaluate_turbofan(u, DZ, warm=warm)
    u2 = dict(u, thrust_req=u["thrust_req"] * 1.02, mach=u["mach"] * 0.99)
    v_warm, d_warm = tf.evaluate_turbofan(u2, DZ, warm=warm)
    v_cold, d_cold = tf.evaluate_turbofan(u2, DZ)
    for k in ("fuel_flow", "thrust", "thrust_max", "Tt3"):
        np.testing.assert_allclose(v_warm[k], v_cold[k], rtol=1e-8)
        np.testing.assert_allclose(d_warm[k], d_cold[k], rtol=1e-6,
                                   atol=1e-10 * np.abs(d_cold[k]).max())
    # only thrust_req changed: the limits are reused, values unchanged
    u3 = dict(u2, thrust_req=u2["thrust_req"] * 0.97)
    v3, _ = tf.evaluate_turbofan(u3, DZ, warm=warm)
    np.testing.assert_array_equal(v3["thrust_max"], v_warm["thrust_max"])


def test_out_of_range_inputs_raise_analysis_error():
    with pytest.raises(om.AnalysisError, match=r"mach = 1.2 at node 0 is outside"):
        run(mach=1.2)
    with pytest.raises(tf.TurbofanAnalysisError, match=r"W_bleed_hpc = -1"):
        run(W_bleed_hpc=-1.0)


def test_non_convergence_raises_analysis_error():
    # a bleed larger than the bypass flow has no solution: the solve must say so, not hang
    with pytest.raises(om.AnalysisError, match="did not converge"):
        run(**CRUISE, thrust_req=20e3, W_bleed_fan=200.0)
    prob = _problem(1, maxiter=1)
    prob.set_val("thrust_req", 30e3)
    prob.set_val("mach", 0.6)
    with pytest.raises(om.AnalysisError, match="did not converge"):
        prob.run_model()


def test_without_limits_the_delivered_point_is_the_same():
    # limits=False skips the maximum and idle solves; the delivered point is the same
    # solution (1e-8: two Newton solves to 1e-10), shortfall from the delivered thrust.
    u = random_nodes(30, seed=11)
    full = run(**u)
    fast, _ = tf.evaluate_turbofan(u, DZ, derivatives=False, limits=False)
    for k in ("fuel_flow", "thrust", "T4", "Tt13", "S_gen_total"):
        np.testing.assert_allclose(fast[k], full[k], rtol=1e-8)
    short = np.maximum(u["thrust_req"] - full["thrust"], 0.0)
    np.testing.assert_allclose(fast["thrust_shortfall"], short,
                               atol=0.51 * P.thrust_smoothing / 50)
    assert "thrust_max" not in fast
    prob = _problem(3, limits=False)
    prob.set_val("T_amb", [288.15, 218.808, 248.526])
    prob.set_val("P_amb", [101325.0, 23842.3, 46563.3])
    prob.set_val("mach", [0.1, 0.8, 0.5])
    prob.set_val("thrust_req", [40e3, 40e3, 20e3])  # the second one above the maximum
    prob.set_val("P_offtake", [1e5, 1e5, 1e5])
    prob.run_model()
    assert prob["thrust_shortfall"][1] > 1e3
    data = prob.check_partials(method="cs", out_stream=None)
    assert_check_partials(data, atol=1e-6, rtol=1e-6)


def test_converges_over_the_envelope_cold_and_warm():
    # 0-13.5 km (ISA -15/+25 K below 11 km), Mach 0-0.9 (>= 0.4 above 9 km), thrust from
    # -20 kN to 120 kN, extraction up to 4 kg/s fan bleed, 0.6 kg/s HPC bleed and 250 kW per
    # engine (the HX design points need ~3.4 kg/s of fan air per engine), fuel 220-400 K:
    # every point converges from a cold start and from the solution of unrelated inputs.
    rng = np.random.default_rng(5)
    n = 600
    h = rng.uniform(0.0, 13500.0, n)
    T = np.clip(np.where(h < 11000.0, 288.15 - 0.0065 * h, 216.65)
                + rng.uniform(-15.0, 25.0, n) * (h < 11000.0), 190.0, 330.0)
    Pa = np.where(h < 11000.0, 101325.0 * ((288.15 - 0.0065 * h) / 288.15) ** 5.25588,
                  22632.06 * np.exp(-9.80665 / (287.053 * 216.65) * (h - 11000.0)))
    u = dict(T_amb=T, P_amb=Pa,
             mach=np.where(h > 9000.0, rng.uniform(0.4, 0.9, n), rng.uniform(0.0, 0.9, n)),
             thrust_req=rng.uniform(-20e3, 120e3, n), W_bleed_fan=rng.uniform(0, 4, n),
             W_bleed_hpc=rng.uniform(0, 0.6, n), P_offtake=rng.uniform(0, 2.5e5, n),
             T_fuel=rng.uniform(220.0, 400.0, n))
    v = run(**u)
    assert np.all(v["thrust_idle"] <= v["thrust_max"])
    assert np.all(v["T4"] <= P.T4_max * (1 + 1e-9))
    warm = {}
    tf.evaluate_turbofan(random_nodes(n, seed=99), DZ, warm=warm)
    v2, _ = tf.evaluate_turbofan(u, DZ, warm=warm)
    np.testing.assert_allclose(v2["fuel_flow"], v["fuel_flow"], rtol=1e-8)
