"""The original lumped exchanger (docs/model.md §7.9): closed form, entropy, interface,
derivatives."""

import numpy as np
import openmdao.api as om
import pytest
from openmdao.utils.assert_utils import assert_check_partials, assert_near_equal
from scipy.integrate import solve_ivp

from t2t_mdao.components.constants import MATERIALS, SIDES
from t2t_mdao.components.hx.interface import STATIC_INPUTS
from t2t_mdao.components.hx.lumped import LumpedHX, lumped_hx_states, lumped_hx_steady_state
from t2t_mdao.components.hx.transient import TransientOSFHX
from t2t_mdao.components.properties.fluids import get_fluid
from t2t_mdao.config.data import read_design_points

POINTS = read_design_points()
#: a sized core (HX 1 of the global sizing; the lumped model only reads areas, D_h, masses)
GEOM = {k: np.array(v[2], dtype=float) for k, v in STATIC_INPUTS.items()}
GEOM["m_hx"] = GEOM["m_metal"].copy()

CASES = [
    (("air", "pao"), (True, True), "hx_mass"),
    (("air", "pao"), (False, True), "holdup"),
    (("pao", "jp8"), (True, False), "hx_mass"),
    (("air", "air"), (False, False), "holdup"),
    (("jp8", "pao"), (True, True), "holdup"),
]


def _problem(nn, fluids, dynamic, capacitance):
    prob = om.Problem(reports=False)
    comp = LumpedHX(num_nodes=nn, fluids=fluids, dynamic=dynamic, fluid_capacitance=capacitance)
    prob.model.add_subsystem("hx", comp, promotes=["*"])
    prob.setup(force_alloc_complex=True)
    for name in comp.static_inputs():
        prob.set_val(name, GEOM[name])
    return prob, comp


def _random(prob, rng, nn, dynamic):
    prob.set_val("T_in", np.array([280.0, 330.0]) + rng.uniform(-5, 5, (nn, 2)))
    prob.set_val("mdot", np.array([4.0, 1.5]) * rng.uniform(0.6, 1.4, (nn, 2)))
    prob.set_val("P_in", np.array([1.2e5, 2.0e5]) * rng.uniform(0.9, 1.1, (nn, 2)))
    prob.set_val("T0", rng.uniform(270, 300, nn))
    prob.set_val("T_wall", rng.uniform(285, 325, (nn, 1)))
    for x in range(2):
        if dynamic[x]:
            prob.set_val(f"T_{SIDES[x]}", rng.uniform(283, 328, (nn, 1)))


@pytest.mark.parametrize("fluids,dynamic,capacitance", CASES)
def test_partials_against_complex_step(fluids, dynamic, capacitance):
    # analytic partials are exact: they agree with complex step to round-off (1e-8)
    nn = 4
    prob, _ = _problem(nn, fluids, dynamic, capacitance)
    _random(prob, np.random.default_rng(2), nn, dynamic)
    prob.run_model()
    assert_check_partials(prob.check_partials(method="cs", out_stream=None), atol=1e-8,
                          rtol=1e-8)


def _closed_form(dp):
    """docs/model.md §7.9 at steady state, written out independently of the model code."""
    hA, C = np.zeros(2), np.zeros(2)
    for x, (name, n) in enumerate(zip(dp.fluids, (0.4, 0.3))):
        f = get_fluid(name)
        cp, mu, k = f.cp(dp.T_in[x])[0], f.mu(dp.T_in[x])[0], f.k(dp.T_in[x])[0]
        Re = dp.mdot[x] * GEOM["D_h"][x] / (GEOM["A_c"][x] * mu)
        h = 0.023 * Re**0.8 * (cp * mu / k) ** n * k / GEOM["D_h"][x]
        hA[x], C[x] = h * GEOM["A_s"][x], dp.mdot[x] * cp
    # wall balance hA_1 (T_1o - T_w) + hA_2 (T_2o - T_w) = 0 with T_xo from each side
    a = C * hA / (C + hA)
    T_w = (a @ dp.T_in) / a.sum()
    return T_w, (C * dp.T_in + hA * T_w) / (C + hA), C


@pytest.mark.parametrize("hx_id", list(POINTS))
def test_steady_state_equals_its_closed_form(hx_id):
    # (1) the quasi-steady variant (constant c_p, the closed form of docs/model.md §7.9) equals
    # the spec's equations written out here (1e-12: the same arithmetic in another order),
    # and the component reproduces it; (2) with outlet states the fluid balances carry the
    # real enthalpy flux: the steady state solves them (rates below 1e-9 of the rate scale
    # C dT / (c_p m_hx)), lies within 1 % of the temperature change of the constant-c_p
    # one (c_p varies linearly over the stream's range), and the first law closes on both
    # fluids (Q = mdot dh, 1e-10); (3) integrating the component's ODE (BDF, rtol 1e-10)
    # from 10 K away over 40 of its slowest time constants converges to it within 1e-6 K.
    dp = POINTS[hx_id]
    T_w, T_o, C = _closed_form(dp)
    qs = lumped_hx_steady_state(GEOM, dp.T_in, dp.mdot, dp.P, fluids=dp.fluids,
                                dynamic=(False, False), return_outputs=True)
    assert_near_equal(qs["T_wall"], [T_w], 1e-12)
    assert_near_equal(qs["outputs"]["T_out"], T_o, 1e-12)
    assert_near_equal(qs["outputs"]["Q"], C[0] * (T_o[0] - dp.T_in[0]), 1e-11)
    assert_near_equal(C[1] * (dp.T_in[1] - T_o[1]), qs["outputs"]["Q"], 1e-11)
    scale = np.max(C * abs(dp.T_in[1] - dp.T_in[0])) / (1000.0 * GEOM["m_hx"][0])
    prob2, _ = _problem(1, dp.fluids, (False, False), "hx_mass")
    prob2.set_val("T_in", dp.T_in.reshape(1, 2))
    prob2.set_val("mdot", dp.mdot.reshape(1, 2))
    prob2.set_val("T_wall", qs["T_wall"].reshape(1, 1))
    prob2.run_model()
    assert_near_equal(prob2["T_out"][0], T_o, 1e-12)
    assert abs(prob2["dT_wall_dt"][0, 0]) < 1e-9 * scale

    ss = lumped_hx_steady_state(GEOM, dp.T_in, dp.mdot, dp.P, fluids=dp.fluids,
                                return_outputs=True)
    assert np.all(np.abs(ss["outputs"]["T_out"] - T_o) < 0.01 * np.abs(dp.T_in - T_o))
    fl = [get_fluid(f) for f in dp.fluids]
    dh = [fl[x].enthalpy(dp.T_in[x])[0] - fl[x].enthalpy(ss["outputs"]["T_out"][x])[0]
          for x in range(2)]
    assert_near_equal(-dp.mdot[0] * dh[0], ss["outputs"]["Q"], 1e-10)
    assert_near_equal(dp.mdot[1] * dh[1], ss["outputs"]["Q"], 1e-10)

    prob, comp = _problem(1, dp.fluids, (True, True), "hx_mass")
    prob.set_val("T_in", dp.T_in.reshape(1, 2))
    prob.set_val("mdot", dp.mdot.reshape(1, 2))
    prob.set_val("P_in", dp.P.reshape(1, 2))
    names = list(comp.state_info())

    def rate(t, y):
        for i, s in enumerate(names):
            prob.set_val(s, y[i:i + 1].reshape(1, 1))
        prob.run_model()
        return np.array([prob.get_val(f"d{s}_dt")[0, 0] for s in names])

    y_ss = np.array([ss[s][0] for s in names])
    assert np.max(np.abs(rate(0.0, y_ss))) < 1e-9 * scale
    assert_near_equal(prob["Q"], [ss["outputs"]["Q"]], 1e-10)
    cps = np.array([get_fluid(f).cp(T)[0] for f, T in zip(dp.fluids, dp.T_in)])
    t_end = 40.0 * np.max(cps * GEOM["m_hx"][0] / C)  # 40 of the slowest fluid lag
    sol = solve_ivp(rate, (0.0, t_end), y_ss + np.array([10.0, -10.0, 10.0]), method="BDF",
                    rtol=1e-10, atol=1e-10)
    assert np.max(np.abs(sol.y[:, -1] - y_ss)) < 1e-6


@pytest.mark.parametrize("fluids,dynamic,capacitance", CASES)
def test_entropy_generation_non_negative_and_equal_to_the_balances(fluids, dynamic, capacitance):
    # 300 random states far from equilibrium: every part >= 0 (sign-definite form), and
    # equal to the explicit balances (storage C_cap/T dT/dt, flow mdot (s_o - s_in) with the
    # fluid's s(T) -- constant c_p for a quasi-steady side --, heat Q/T, friction) to 1e-8.
    nn = 300
    prob, comp = _problem(nn, fluids, dynamic, capacitance)
    _random(prob, np.random.default_rng(5), nn, dynamic)
    prob.run_model()
    assert np.all(prob["Sgen_parts"] >= 0.0) and np.all(prob["Sgen_nodes"] >= 0.0)
    assert_near_equal(prob["Xdot_des"], prob["T0"] * prob["Sgen"], 1e-14)
    T_in, mdot, P_in, T_o, dP = (prob[k] for k in ("T_in", "mdot", "P_in", "T_out", "dP"))
    T_w = prob["T_wall"][:, 0]
    fl = [get_fluid(f) for f in fluids]
    cp = np.stack([fl[x].cp(T_in[:, x])[0] for x in range(2)], axis=-1)
    # heat into the wall from each side (from the outputs: the wall rate and the duty)
    Q_hot = prob["Q"]
    Q_sum = prob["dT_wall_dt"][:, 0] * GEOM["m_metal"][0] * MATERIALS["aluminium"]["cp"]
    Q = np.stack([Q_sum - Q_hot, Q_hot], axis=-1)
    # flow term mdot (s(T_o) - s(T_in)) with the fluid's real s(T); a quasi-steady side's
    # closed form (constant c_p) stores nothing, a dynamic side stores c_p(T_in) M dT_o/dt
    s_fluid = Q / T_o + np.stack([mdot[:, x] * (fl[x].entropy(T_o[:, x])[0]
                                                - fl[x].entropy(T_in[:, x])[0])
                                  if dynamic[x] else -mdot[:, x] * cp[:, x]
                                  * np.log(T_in[:, x] / T_o[:, x]) for x in range(2)], axis=-1)
    for x in range(2):
        if dynamic[x]:
            M = GEOM["m_hx"][0] if capacitance == "hx_mass" else GEOM["m_fluid"][x]
            s_fluid[:, x] += cp[:, x] * M / T_o[:, x] * prob[f"dT_{SIDES[x]}_dt"][:, 0]
        if fl[x].is_gas:
            s_fluid[:, x] += mdot[:, x] * fl[x].rho(300.0, 1e5)[2] ** -1 / 300.0 * np.log(
                P_in[:, x] / (P_in[:, x] - dP[:, x]))
        else:
            s_fluid[:, x] += mdot[:, x] * dP[:, x] / (fl[x].rho(T_in[:, x])[0] * T_o[:, x])
    s_wall = (GEOM["m_metal"][0] * MATERIALS["aluminium"]["cp"] / T_w * prob["dT_wall_dt"][:, 0]
              - np.sum(Q / T_o, axis=1))
    assert_near_equal(prob["Sgen_parts"][:, :2], s_fluid, 1e-8)
    assert_near_equal(prob["Sgen_parts"][:, 2], s_wall, 1e-8)


def test_interface_matches_the_transient_model():
    # same per-node inputs, outputs (with n_axial = 1) and state naming as TransientOSFHX,
    # so a case can choose the model per exchanger
    nn = 2
    lumped = om.Problem(reports=False)
    lumped.model.add_subsystem("hx", LumpedHX(num_nodes=nn), promotes=["*"])
    lumped.setup()
    osf = om.Problem(reports=False)
    osf.model.add_subsystem("hx", TransientOSFHX(num_nodes=nn, n_axial=1), promotes=["*"])
    osf.setup()

    def io(prob, iotype):
        return {m["prom_name"]: m["shape"] for m in prob.model.get_io_metadata(
            iotypes=(iotype,), metadata_keys=["shape"], return_rel_names=False).values()
            if not m["prom_name"].startswith("_auto_ivc")}

    lin, lout = io(lumped, "input"), io(lumped, "output")
    oin, oout = io(osf, "input"), io(osf, "output")
    for name in ("T_in", "mdot", "P_in", "T0", "T_wall"):
        assert lin[name] == oin[name]
    for name in ("T_out", "Q", "dP", "Sgen", "Sgen_nodes", "Sgen_parts", "Sgen_dP", "Xdot_des",
                 "dT_wall_dt"):
        assert lout[name] == oout[name]
    states = lumped_hx_states(("air", "pao"))
    assert list(states) == ["T_wall", "T_cold", "T_hot"]
    for name, s in states.items():
        assert lin[s["targets"][0]] == (nn,) + s["shape"] and s["rate_source"] in lout
    assert set(LumpedHX().static_inputs()) <= set(STATIC_INPUTS) | {"m_hx"}


def test_lumped_runs_hotter_than_the_osf_model_at_the_design_point():
    # the original (docs/model.md §7.9): "this model lets temperatures run unrealistically
    # high": with Dittus-Boelter
    # on the laminar PAO side of HX 1 the duty is far below the design duty and the PAO
    # leaves hotter (qualitative check: more than 10 K hotter, duty below 60 %)
    dp = POINTS["1"]
    ss = lumped_hx_steady_state(GEOM, dp.T_in, dp.mdot, dp.P, fluids=dp.fluids,
                                return_outputs=True)["outputs"]
    assert ss["Q"] < 0.6 * dp.Q
    T_hot_design = dp.T_in[1] - dp.Q / (dp.mdot[1] * get_fluid("pao").cp(dp.T_in[1])[0])
    assert ss["T_out"][1] > T_hot_design + 10.0


def test_non_physical_flow_raises():
    prob, _ = _problem(1, ("air", "pao"), (True, True), "hx_mass")
    prob.set_val("mdot", np.array([[0.0, 1.0]]))
    with pytest.raises(om.AnalysisError, match="mass flows must be positive"):
        prob.run_model()
