"""The engineering sizing physics (``physics = "engineering"``, docs/model.md §7.11).

Bulk-mean properties close the first law at the design duty; partials and totals against
complex step and finite differences; and the shipped engineering optima
(``cases/data/hx_sizes_global_engineering.json``) pass an independent rating: textbook
formulas evaluated here (enthalpy-based outlet temperatures, straight-fin efficiency, the
plates' conduction resistance, counter-flow effectiveness, a direct integration of the gas
momentum equation), every duty within 1 %, every side within its dP limit and every gas side
below choking.
"""

import json
from dataclasses import replace

import numpy as np
import openmdao.api as om
import pytest
from openmdao.utils.assert_utils import (
    assert_check_partials,
    assert_check_totals,
    assert_near_equal,
)
from scipy.integrate import solve_ivp
from scipy.optimize import brentq

from t2t_mdao.components.constants import MATERIALS, R_AIR
from t2t_mdao.components.hx.compressible import loss_coefficients
from t2t_mdao.components.hx.osf_correlations import manglik_bergles
from t2t_mdao.components.hx.sizing import HXSizing
from t2t_mdao.components.properties.fluids import get_fluid
from t2t_mdao.components.properties.media import get_medium
from t2t_mdao.config.data import SIZING_VARIABLES, cases_dir
from t2t_mdao.config.sizing_case import SizingSettings, load_sizing_case
from t2t_mdao.studies.hx_sizing import build_hx_sizing_problem, sizing_constraints
from t2t_mdao.studies.hx_transient import _design_from_record

ENGINEERING_CASE = cases_dir() / "hx_sizing_engineering.toml"
ENGINEERING_SIZES = cases_dir() / "data" / "hx_sizes_global_engineering.json"
SIGN = np.array([1.0, -1.0])  # the cold side heats, the hot side cools


GEOMETRY_MM = dict(s=[1.1, 1.6], h=[7.0, 4.0], l=[4.0, 3.0], t_f=[0.2, 0.15], t=[1.0, 2.0])


def _component_problem(hx_id, **hx_options):
    """HXSizing with the engineering physics (variable fin efficiency unless told otherwise)
    at ``hx_id``'s design point and the geometry ``GEOMETRY_MM``, L = 0.2 m, run."""
    points, _, _ = load_sizing_case(ENGINEERING_CASE)
    dp = points[hx_id]
    prob = om.Problem(reports=False)
    opts = dict(physics="engineering", fin_efficiency="variable", **hx_options)
    prob.model.add_subsystem("hx", HXSizing(fluids=dp.fluids, **opts), promotes=["*"])
    prob.setup(force_alloc_complex=True)
    for name, val in (("T_in", dp.T_in), ("mdot", dp.mdot), ("Q", dp.Q), ("P", dp.P)):
        prob.set_val(name, val)
    for name, val in GEOMETRY_MM.items():
        prob.set_val(name, val, units="mm")
    prob.set_val("L", 0.2)
    prob.run_model()
    return prob, dp


@pytest.mark.parametrize("hx_id", ["1", "4", "5", "6"])
def test_bulk_mean_properties_close_the_first_law_at_the_design_duty(hx_id):
    # mdot (h(T_out) - h(T_in)) = Q on both sides: exact (1e-10) for the liquids, whose c_p
    # is linear in T so that c_p at the mean is the mean c_p; within 5e-5 for air, whose
    # NASA-polynomial c_p is curved: c_p at the mean differs from the mean c_p by
    # c_p'' dT**2 / 24, about 2e-5 of it over the 24-40 K rises of HX 1 and 5
    prob, dp = _component_problem(hx_id)
    T_out = prob.get_val("T_out")
    assert np.allclose(prob.get_val("T_film"), 0.5 * (dp.T_in + T_out), rtol=1e-14)
    for side, fluid in enumerate(dp.fluids):
        medium = get_medium(fluid)
        heat = SIGN[side] * dp.mdot[side] * (medium.h(T_out[side])[0]
                                             - medium.h(dp.T_in[side])[0])
        assert heat == pytest.approx(dp.Q, rel=5e-5 if fluid == "air" else 1e-10)


@pytest.mark.parametrize("hx_id", ["1", "2", "4"])
def test_engineering_sizing_partials(hx_id):
    prob, _ = _component_problem(hx_id)
    data = prob.check_partials(method="cs", out_stream=None)
    assert_check_partials(data, atol=1e-9, rtol=1e-8)


def _sized(hx_id, settings=None):
    """The engineering sizing problem of ``hx_id`` at its shipped global optimum."""
    points, bounds, default = load_sizing_case(ENGINEERING_CASE)
    settings = settings or default
    dp = points[hx_id]
    record = json.loads(ENGINEERING_SIZES.read_text())[hx_id]["global"]
    prob = build_hx_sizing_problem(dp, settings, bounds, name=f"hx_{hx_id}_rating")
    prob.setup(force_alloc_complex=True)
    design = _design_from_record(record["design"], bounds)
    for var in SIZING_VARIABLES:
        prob.set_val(var, design[var], units=bounds.units[var])
    prob.run_model()
    return prob, dp, record, settings


@pytest.mark.parametrize("hx_id", ["1", "2", "4"])
def test_engineering_sizing_totals_against_finite_differences(hx_id):
    # objective and constraints (mass, dP, outlet Mach) w.r.t. the 11 design variables; the
    # bulk-mean Newton solve is inside. Central differences of step 1e-6 (relative, in the
    # scaled design variables) are good to about 1e-6 here
    prob, _, _, _ = _sized(hx_id)
    data = prob.check_totals(method="fd", form="central", step=1e-6, step_calc="rel_avg",
                             out_stream=None)
    assert_check_totals(data, atol=1e-6, rtol=2e-5)


def _straight_fin_eta0(h, k_fin, t_f, b, phi_fin):
    m = np.sqrt(2.0 * h / (k_fin * t_f))
    x = 0.5 * m * b
    return 1.0 - phi_fin * (1.0 - np.tanh(x) / x)


def _counterflow_eps(ntu, cr):
    e = np.exp(-ntu * (1.0 - cr))
    return (1.0 - e) / (1.0 - cr * e) if abs(1.0 - cr) > 1e-9 else ntu / (1.0 + ntu)


def _gas_drop(p_in, T0_in, T0_out, G, phi, Kc, Ke, sigma, cp):
    """Entrance + core + exit of a gas side by direct integration of the momentum equation.

    ``dp + G**2 dv = -(phi/2) G**2 v dx`` (x from 0 to 1), ``v = R T / p`` with the static
    temperature from the local stagnation temperature (linear in x) and velocity.
    Returns (dP, outlet Mach number).
    """
    def T_static(p, T0):
        c = G**2 * R_AIR**2 / (2.0 * cp * p**2)
        return 2.0 * T0 / (1.0 + np.sqrt(1.0 + 4.0 * c * T0))

    def v(p, x):
        return R_AIR * T_static(p, T0_in + x * (T0_out - T0_in)) / p

    def rhs(x, y):
        p, hp, hx = y[0], 1e-4 * y[0], 1e-6
        dv_dp = (v(p + hp, x) - v(p - hp, x)) / (2.0 * hp)
        dv_dx = (v(p, x + hx) - v(p, x - hx)) / (2.0 * hx)
        return [-(G**2 * dv_dx + 0.5 * phi * G**2 * v(p, x)) / (1.0 + G**2 * dv_dp)]

    p1 = p_in - G**2 * R_AIR * T0_in / (2.0 * p_in) * (1.0 - sigma**2 + Kc)
    p2 = solve_ivp(rhs, (0.0, 1.0), [p1], rtol=1e-10, atol=1e-6).y[0, -1]
    T2 = T_static(p2, T0_out)
    p_out = p2 + G**2 * R_AIR * T2 / (2.0 * p2) * (1.0 - sigma**2 - Ke)
    gamma = cp / (cp - R_AIR)
    return p_in - p_out, G * np.sqrt(R_AIR * T2 / gamma) / p2


@pytest.mark.parametrize("hx_id", ["1", "2", "3", "4", "5", "6"])
def test_the_engineering_optima_pass_an_independent_rating(hx_id):
    prob, dp, record, settings = _sized(hx_id)
    # the shipped record is what this model gives at that design
    assert prob.get_val("m_hx")[0] == pytest.approx(record["mass_kg"], rel=1e-9)
    units = {"A_c": "m**2", "A_s": "m**2", "D_h": "m", "b": "m", "t_f": "m", "L": "m"}
    g = {k: np.asarray(prob.get_val(k, units=units.get(k)), dtype=float) for k in
         ("A_c", "D_h", "A_s", "alpha", "delta", "gamma", "b", "t_f", "phi_fin", "sigma", "L")}
    # outlet temperatures from the enthalpy balance, properties at the bulk mean
    T_out = np.array([brentq(lambda T, i=i, f=f: SIGN[i] * dp.mdot[i] * (
        get_medium(f).h(T)[0] - get_medium(f).h(dp.T_in[i])[0]) - dp.Q, 150.0, 450.0,
        xtol=1e-12)
        for i, f in enumerate(dp.fluids)])
    T_m = 0.5 * (dp.T_in + T_out)
    props = {name: np.array([getattr(get_fluid(f), name)(T_m[i], dp.P[i])[0]
                             for i, f in enumerate(dp.fluids)])
             for name in ("rho", "cp", "k", "mu")}
    G = dp.mdot / g["A_c"]
    Re = G * g["D_h"] / props["mu"]
    f, j, _, _ = manglik_bergles(Re, g["alpha"], g["delta"], g["gamma"])
    Pr = props["cp"] * props["mu"] / props["k"]
    h = j * G * props["cp"] * Pr ** (-2.0 / 3.0)
    eta0 = _straight_fin_eta0(h, MATERIALS[settings.material]["k"], g["t_f"], g["b"],
                              g["phi_fin"])
    # one stack: each side's free-flow area is its layers' share of the block
    pattern = np.array(settings.layer_pattern)
    pitch_open = pattern * prob.get_val("h", units="m") * prob.get_val("s", units="m") / (
        prob.get_val("s", units="m") + g["t_f"])
    assert np.allclose(g["A_c"] / pitch_open, prob.get_val("X", units="m")[0], rtol=1e-12)
    # the films and the parting plates in series; the plates between the two streams are
    # two per layer of the minority side, of the stack's width and length
    k_plate = MATERIALS[settings.material]["k"]
    A_wall = 2.0 * min(settings.layer_pattern) * prob.get_val("X", units="m")[0] * g["L"][0]
    t_plate = np.mean(prob.get_val("t", units="m"))
    UA = 1.0 / (np.sum(1.0 / (eta0 * h * g["A_s"])) + t_plate / (k_plate * A_wall))
    C = dp.mdot * props["cp"]
    q_rated = _counterflow_eps(UA / C.min(), C.min() / C.max()) * C.min() * (
        dp.T_in[1] - dp.T_in[0])
    assert q_rated == pytest.approx(dp.Q, rel=1e-2)
    phi = 4.0 * f * g["L"][0] / g["D_h"]
    Kc, Ke, _, _ = loss_coefficients(g["sigma"], Re)
    for i, fluid in enumerate(dp.fluids):
        if get_fluid(fluid).is_gas:
            dP, mach = _gas_drop(dp.P[i], dp.T_in[i], T_out[i], G[i], phi[i], Kc[i], Ke[i],
                                 g["sigma"][i], props["cp"][i])
            # below choking with the design margin (the march is within 0.5 % of the
            # integration, so the limit holds to that tolerance)
            assert mach <= settings.mach_max * 1.005 < 1.0
        else:
            dP = G[i] ** 2 / (2.0 * props["rho"][i]) * (Kc[i] + phi[i] + Ke[i])
        assert dP == pytest.approx(prob.get_val("dP")[i], rel=5e-3)
        assert dP <= 30.0e3 * 1.005


def test_an_engineering_sizing_case_refuses_the_lumped_model_in_a_mission():
    # the original's lumped model has no pressure drop of its own to make compressible: a
    # mission that flies it (any exchanger) with an engineering sizing case is refused,
    # naming the field (the CLI's bad-input probes check the exit code and the message)
    from t2t_mdao.config.mission_case import _check_exchangers
    from t2t_mdao.errors import UserInputError

    data = {"hx": {"sizing_case": str(ENGINEERING_CASE), "sizes": "data/hx_sizes_global.json",
                   "sizing_method": "global", "model": "transient_osf"},
            "thermal": {"models": {"4": "original_lumped"}}}
    with pytest.raises(UserInputError, match="HX 4 .*hx_sizing.physics"):
        _check_exchangers(data, cases_dir(), "case: ")
    data["thermal"]["models"] = {}
    _check_exchangers(data, cases_dir(), "case: ")  # every exchanger multi-node: accepted


def test_correlation_range_and_mach_constraints_are_declared_where_they_apply():
    points, bounds, settings = load_sizing_case(ENGINEERING_CASE)
    cons = sizing_constraints(points["4"], bounds, replace(settings, correlation_range="constrain"))
    assert set(cons) == {"dP", "alpha", "delta", "gamma", "Re"}  # PAO/JP-8: no gas side
    assert cons["Re"][:2] == (120.0, 1.0e4)
    cons = sizing_constraints(points["2"], bounds, settings)
    assert set(cons) == {"dP", "mach_out"} and cons["mach_out"][1:] == (0.5, None, [0, 1])
    assert list(sizing_constraints(points["1"], bounds, settings)["mach_out"][3]) == [0]
    prob = build_hx_sizing_problem(points["1"], settings, bounds)
    prob.setup()
    prob.final_setup()
    assert set(prob.model.get_constraints()) == {"dP", "mach_out"}


@pytest.mark.parametrize("pattern", [(1, 1), (2, 1)])
def test_the_stack_is_one_buildable_block_that_delivers_the_duty(pattern):
    prob, _ = _component_problem("1", layer_pattern=pattern, material="stainless_316")
    geom = GEOMETRY_MM
    # both sides' free-flow areas come from one block: p X h s / (s + t_f) on each side
    X = prob.get_val("X", units="m")[0]
    s, h, tf = (np.array(geom[k]) * 1e-3 for k in ("s", "h", "t_f"))
    assert np.allclose(prob.get_val("A_c", units="m**2"), np.array(pattern) * X * h * s / (s + tf),
                       rtol=1e-13)
    # and its frontal areas are those of one stack of p_c cold and p_h hot layers per cell
    pitch = np.array(pattern) * (h + tf + np.array(geom["t"]) * 1e-3)
    assert np.allclose(prob.get_val("A_frontal", units="m**2"), X * pitch, rtol=1e-13)
    # films and plates in series deliver the duty's conductance, to the Newton tolerance
    R = 1.0 / prob.get_val("eta_hA")
    UA = 1.0 / (np.sum(R) + prob.get_val("R_wall")[0])
    assert UA == pytest.approx(prob.get_val("NTU")[0] * prob.get_val("C").min(), rel=1e-11)
    # stainless plates: the wall is a resistance worth counting (t / (k A_wall))
    A_wall = 2.0 * min(pattern) * X * 0.2
    assert prob.get_val("R_wall")[0] == pytest.approx(1.5e-3 / (16.3 * A_wall), rel=1e-12)
    assert 0.005 < prob.get_val("R_wall")[0] * UA < 0.5
    assert_check_partials(prob.check_partials(method="cs", out_stream=None), atol=1e-9,
                          rtol=1e-8)


@pytest.mark.parametrize("hx_id", ["4", "6"])
def test_the_shipped_engineering_optima_are_todays_global_optima(hx_id, tmp_path):
    # cases/data/hx_sizes_global_engineering.json is what `t2t size-hx --case
    # cases/hx_sizing_engineering.toml --method global` gives today (the two quickest
    # exchangers here; the same check as tests/studies/test_hx_sizing_study.py's): mass and
    # design to 1e-6 relative, both SLSQP runs stopping at 1e-9
    from t2t_mdao.studies.hx_sizing import run_global

    points, bounds, settings = load_sizing_case(ENGINEERING_CASE)
    fresh = run_global(points[hx_id], bounds, settings, tmp_path / "g.sql")
    shipped = json.loads(ENGINEERING_SIZES.read_text())[hx_id]["global"]
    assert fresh["mass_kg"] == pytest.approx(shipped["mass_kg"], rel=1e-6)
    for key, value in shipped["design"].items():
        assert fresh["design"][key] == pytest.approx(value, rel=1e-6), key


def test_a_choked_start_is_left_by_the_local_optimizer(tmp_path):
    # at the bounds table's start point both air streams of HX 2 choke with the engineering
    # physics; the flagged outputs (mach_out > 1, dP > P_in, both with gradients) lead SLSQP
    # back to a feasible design: the global optimum, here
    from t2t_mdao.studies.hx_sizing import run_local

    points, bounds, settings = load_sizing_case(ENGINEERING_CASE)
    prob = build_hx_sizing_problem(points["2"], settings, bounds)
    prob.setup()
    for var in SIZING_VARIABLES:
        prob.set_val(var, bounds.start[var], units=bounds.units[var])
    prob.run_model()
    assert np.all(prob.get_val("mach_out") > 1.0)
    assert np.all(prob.get_val("dP") > points["2"].P)
    result = run_local(points["2"], bounds, settings, tmp_path / "l.sql")
    assert result["success"] and result["max_constraint_violation"] < 1e-9
    assert result["mach_out_cold"] <= settings.mach_max + 1e-6
    shipped = json.loads(ENGINEERING_SIZES.read_text())["2"]["global"]
    assert result["mass_kg"] == pytest.approx(shipped["mass_kg"], rel=1e-6)


def test_cooling_air_sized_at_its_flight_condition():
    # cases/hx_sizing_flight.toml: HX 1, 2, 3 and 5's cooling air enters at the ram pressure
    # recovered at 20,000 ft and Mach 0.75 times the fan's 1.15 and must leave at the ambient
    # pressure there; the standard atmosphere against its closed form (troposphere,
    # geopotential altitude): 1e-4 (dymos' 1976 tables interpolate)
    from t2t_mdao.components.constants import FT, P_STD

    points, bounds, _ = load_sizing_case(cases_dir() / "hx_sizing_flight.toml")
    h = 20000.0 * FT
    H = 6356766.0 * h / (6356766.0 + h)
    P_amb = P_STD * (1.0 - 2.25577e-5 * H) ** 5.25588
    P_ram = P_amb * (1.0 + 0.9 * ((1.0 + 0.2 * 0.75**2) ** 3.5 - 1.0))
    for hx_id in ("1", "2", "3", "5"):
        dp = points[hx_id]
        assert_near_equal(dp.P[0], 1.15 * P_ram, 1e-4)
        assert_near_equal(dp.P_exit[0], P_amb, 1e-4)
        assert np.isnan(dp.P_exit[1])
        assert dp.P[1] == P_STD  # the bleed air and PAO sides keep gas_pressure_Pa
        # the drop left between the fan and the exit, or the window's 30 kPa if smaller
        upper = sizing_constraints(dp, bounds, SizingSettings(physics="engineering"))["dP"][1]
        assert_near_equal(upper, [min(30.0e3, dp.P[0] - dp.P_exit[0]), 30.0e3], 1e-12)
    for hx_id in ("4", "6"):
        assert np.all(np.isnan(points[hx_id].P_exit)) and np.all(points[hx_id].P == P_STD)


def _flight_optimum(prob, hx_id, bounds):
    """Set the shipped flight-condition optimum of ``hx_id`` on a sizing problem."""
    design = json.loads((cases_dir() / "data" / "hx_sizes_global_flight.json").read_text())
    record = design[hx_id]["global"]["design"]
    for name, val in _design_from_record(record, bounds).items():
        prob.set_val(name, val, units=bounds.units[name])


def test_duty_margin_partials():
    from t2t_mdao.components.hx.stack import DutyMargin

    prob = om.Problem(reports=False)
    prob.model.add_subsystem("margin", DutyMargin(), promotes=["*"])
    prob.setup(force_alloc_complex=True)
    prob.set_val("UA", 812.0)
    prob.set_val("UA_required", 640.0)
    prob.run_model()
    assert_near_equal(prob.get_val("duty_margin"), np.log(812.0 / 640.0), 1e-14)
    assert_check_partials(prob.check_partials(method="cs", out_stream=None), atol=1e-12,
                          rtol=1e-12)


def test_a_further_condition_is_rated_on_the_core_the_design_point_sized():
    # the design point itself as a further condition: the rated core is the sized one, so
    # its duty margin is zero and every output equals the sizing's (round-off: the rating
    # runs the same components on the same inputs); a condition at half the pressures and
    # 80 % of the duty with colder air has a positive margin and a larger drop (the same
    # mass flow at half the density); totals against central differences (1e-5: the
    # central-difference truncation at step 1e-6 of these smooth functions)
    points, bounds, settings = load_sizing_case(cases_dir() / "hx_sizing_flight.toml")
    dp = points["1"]
    half = replace(dp, condition="half", P=dp.P * 0.5, P_exit=dp.P_exit * 0.5, Q=0.8 * dp.Q,
                   T_in=dp.T_in - np.array([30.0, 0.0]))
    prob = build_hx_sizing_problem(replace(dp, conditions=(replace(dp, condition="same"),
                                                             half)), settings, bounds)
    prob.setup()
    _flight_optimum(prob, "1", bounds)
    prob.run_model()
    assert_near_equal(prob.get_val("at_same.duty_margin"), 0.0, 1e-12)
    for name in ("dP", "mach_out", "m_hx", "Re", "T_out"):
        assert_near_equal(prob.get_val(f"at_same.{name}"), prob.get_val(name), 1e-12)
    assert prob.get_val("at_half.duty_margin")[0] > 0.0
    assert prob.get_val("at_half.dP")[0] > prob.get_val("dP")[0]
    totals = prob.check_totals(of=["m_hx", "at_half.dP", "at_half.duty_margin",
                                   "at_half.mach_out"],
                               wrt=list(SIZING_VARIABLES), method="fd", form="central",
                               step=1e-6, step_calc="rel_avg", out_stream=None)
    assert_check_totals(totals, atol=1e-6, rtol=1e-5)


def test_the_conditions_of_a_sizing_case_are_its_constraints(tmp_path):
    # a case with a conditions table: every condition's duty margin, drop (up to its exit
    # pressure after the fan) and outlet Mach number are constraints of the sizing
    table = tmp_path / "conditions.csv"
    table.write_text(
        "condition,id,T_cold_K,mdot_cold_kg_s,P_cold_Pa,P_exit_cold_Pa,T_hot_K,"
        "mdot_hot_kg_s,P_hot_Pa,P_exit_hot_Pa,Q_W\n"
        "cruise,1,250.0,3.0,30000.0,24000.0,330.0,1.8144,300000.0,,100000.0\n")
    case = {"hx_sizing": {"physics": "engineering",
                          "design_points": str(cases_dir() / "data" / "hx_design_points.csv"),
                          "bounds": str(cases_dir() / "data" / "hx_bounds.csv"),
                          "conditions": {"table": str(table), "fan_pressure_ratio": 1.3}}}
    points, bounds, settings = load_sizing_case(case)
    (cruise,) = points["1"].conditions
    assert cruise.condition == "cruise" and cruise.fluids == points["1"].fluids
    assert_near_equal(cruise.P, [1.3 * 30000.0, 300000.0], 1e-15)  # the fan on the cold side
    assert_near_equal(cruise.P_exit[0], 24000.0, 1e-15)
    assert all(not points[i].conditions for i in ("2", "3", "4", "5", "6"))
    cons = sizing_constraints(points["1"], bounds, settings)
    assert cons["at_cruise.duty_margin"][:2] == (0.0, None)
    assert_near_equal(cons["at_cruise.dP"][1], [1.3 * 30000.0 - 24000.0, 30.0e3], 1e-12)
    assert cons["at_cruise.mach_out"][1] == settings.mach_max


def test_a_design_point_names_its_own_flight_condition(tmp_path):
    # the design-point table's optional altitude_ft and mach columns: HX 5's cooling air at
    # 35,000 ft and Mach 0.8, the other exchangers at the case's 20,000 ft and Mach 0.75;
    # the ram pressure against the 1976 atmosphere's closed form above the tropopause
    # (isothermal layer): 5e-4 (dymos' tables interpolate; 2.9e-4 off at 35,000 ft)
    from t2t_mdao.components.constants import FT

    lines = (cases_dir() / "data" / "hx_design_points.csv").read_text().splitlines()
    rows = [lines[0] + ",altitude_ft,mach"] + [
        line + (",35000,0.8" if line.startswith("5,") else ",,") for line in lines[1:]]
    table = tmp_path / "points.csv"
    table.write_text("\n".join(rows) + "\n")
    case = {"hx_sizing": {"physics": "engineering", "design_points": str(table),
                          "bounds": str(cases_dir() / "data" / "hx_bounds.csv"),
                          "flight_condition": {"cooling_air_hx": ["1", "5"],
                                               "fan_pressure_ratio": 1.2}}}
    points, _, _ = load_sizing_case(case)
    shipped, _, _ = load_sizing_case(cases_dir() / "hx_sizing_flight.toml")
    assert points["5"].flight == (35000.0, 0.8) and points["1"].flight is None
    h = 35000.0 * FT
    H = 6356766.0 * h / (6356766.0 + h)
    P_amb = 22632.06 * np.exp(-9.80665 * (H - 11000.0) / (287.053 * 216.65))
    P_ram = P_amb * (1.0 + 0.9 * ((1.0 + 0.2 * 0.8**2) ** 3.5 - 1.0))
    assert_near_equal(points["5"].P[0], 1.2 * P_ram, 5e-4)
    assert_near_equal(points["5"].P_exit[0], P_amb, 5e-4)
    # HX 1 at the section's condition: the shipped flight case's pressures with fan 1.2
    assert_near_equal(points["1"].P[0], shipped["1"].P[0] * 1.2 / 1.15, 1e-12)
    assert_near_equal(points["1"].P_exit[0], shipped["1"].P_exit[0], 1e-12)
