"""Exergy bookkeeping: the total-vehicle (Riggins) balance, subsystem sums, mission integrals.

Tolerances: identities of the bookkeeping to round-off (1e-14 relative); partials against
complex step (the components are linear or bilinear in their inputs: 1e-10); quadrature
exact for polynomials up to the rule's degree (round-off, 1e-12).
"""

import numpy as np
import pytest
from openmdao.utils.assert_utils import assert_check_partials, assert_near_equal

from t2t_mdao.components.constants import G0, T_STD
from t2t_mdao.components.exergy.balance import SubsystemExergyDestruction, VehicleExergyBalance
from t2t_mdao.components.mission_aggregates import MissionIntegral, segment_weights
from t2t_mdao.config.mission_case import load_mission_case
from t2t_mdao.mission.ode import phase_grids

from helpers import component_problem

NN = 5
FLIGHT = dict(W_fuel_engines=np.linspace(1.0, 3.0, NN), W_fuel_ipp=np.linspace(0.0, 0.02, NN),
              H_star=4.4e7, V=np.linspace(150, 240, NN), V_rate=np.linspace(-0.5, 0.5, NN),
              h_rate=np.linspace(-10, 15, NN), mass=np.linspace(1.2e5, 1.0e5, NN),
              T_amb=np.linspace(288.0, 217.0, NN), Xdot_des_PS=2e7, Xdot_des_AVS=1e7,
              Xdot_des_APTMS=3e5, Xdot_des_FTMS=1e5)


@pytest.mark.parametrize("acceleration_term", [False, True])
@pytest.mark.parametrize("dead_state", ["local", "fixed"])
def test_vehicle_balance_closes_and_partials(acceleration_term, dead_state):
    T0 = FLIGHT["T_amb"] if dead_state == "local" else T_STD
    prob = component_problem(
        VehicleExergyBalance(num_nodes=NN, acceleration_term=acceleration_term), T0=T0, **FLIGHT
    )
    m, V, mf = FLIGHT["mass"], FLIGHT["V"], FLIGHT["W_fuel_engines"] + FLIGHT["W_fuel_ipp"]
    power = m * G0 * FLIGHT["h_rate"] + (m * V * FLIGHT["V_rate"] if acceleration_term else 0.0)
    assert_near_equal(prob["P_mech"], power, 1e-14)
    assert_near_equal(prob["Xdot_fuel"], mf * (FLIGHT["H_star"] + 0.5 * V**2), 1e-14)
    # Riggins: fuel exergy in = mechanical power + T_amb S_gen (vehicle, wake, tanks)
    assert_near_equal(prob["Xdot_fuel"], prob["P_mech"] + FLIGHT["T_amb"] * prob["S_gen_vehicle"],
                      1e-14)
    # destruction against the dead state; subsystems + wake = total
    assert_near_equal(prob["Xdot_des_total"], T0 * prob["S_gen_vehicle"], 1e-14)
    assert_near_equal(prob["Xdot_des_total"],
                      prob["Xdot_des_subsystems"] + prob["Xdot_des_wake_unmodelled"], 1e-14)
    assert_check_partials(prob.check_partials(method="cs", out_stream=None), atol=1e-8, rtol=1e-10)


def test_level_cruise_destroys_all_fuel_exergy():
    # steady level flight puts no power into the vehicle: all the fuel exergy is destroyed
    prob = component_problem(VehicleExergyBalance(num_nodes=NN), **{**FLIGHT, "h_rate": 0.0,
                                                                       "V_rate": 0.0},
                             T0=FLIGHT["T_amb"])
    assert np.all(prob["P_mech"] == 0.0)
    assert_near_equal(prob["Xdot_des_total"], prob["Xdot_fuel"], 1e-14)


def test_subsystem_destruction_sums_its_sources():
    terms = {"Sgen_a": "a", "Sgen_b": "b", "Sgen_c": "c"}
    vals = {"Sgen_a": np.linspace(1.0, 2.0, NN), "Sgen_b": 3.0, "Sgen_c": np.linspace(0, 5, NN),
            "T0": np.linspace(220.0, 290.0, NN)}
    prob = component_problem(SubsystemExergyDestruction(num_nodes=NN, name="FTMS", terms=terms),
                             **vals)
    total = vals["Sgen_a"] + vals["Sgen_b"] + vals["Sgen_c"]
    assert_near_equal(prob["Sgen_FTMS"], total, 1e-14)
    assert_near_equal(prob["Xdot_des_FTMS"], vals["T0"] * total, 1e-14)
    assert_check_partials(prob.check_partials(method="cs", out_stream=None), atol=1e-10, rtol=1e-10)


@pytest.mark.parametrize("order", [3, 5, 7])
def test_segment_quadrature_is_exact_for_the_collocation_polynomials(order):
    # Gauss-Lobatto segments of order n interpolate with degree n - 1 (Simpson at order 3,
    # exact for cubics); the mission phases' grids use these weights
    case = load_mission_case({"case": {"name": "grid"},
                              "mission": {"order": order, "segment_length_s": 200.0}})
    grid = phase_grids(case)[2]
    seg = case.segments[2]
    w = segment_weights(grid.node_ptau, grid.segment_indices, seg.duration)
    t = 0.5 * (grid.node_ptau + 1.0) * seg.duration
    assert_near_equal(np.sum(w), seg.duration, 1e-12)
    for k in range(order):
        exact = seg.duration ** (k + 1) / (k + 1)
        assert_near_equal(np.dot(w, t**k), exact, 1e-12)


def test_mission_integral_sums_phases_in_the_integral_units():
    weights = [np.array([1.0, 4.0, 1.0]) / 6.0 * 10.0, np.array([0.5, 0.5]) * 20.0]
    comp = MissionIntegral(weights=weights, quantities={"X": ("W", "GJ", "a power"),
                                                        "m": ("kg/s", "kg", "a flow")})
    vals = {"X_0": [[1e9], [2e9], [3e9]], "X_1": [[3e9], [5e9]],
            "m_0": [[1.0], [1.0], [1.0]], "m_1": [[2.0], [2.0]]}
    prob = component_problem(comp, **vals)
    assert_near_equal(prob["X"], (10.0 * 2.0e9 + 20.0 * 4.0e9) / 1e9, 1e-14)
    assert_near_equal(prob["m"], 10.0 + 40.0, 1e-14)
    assert_check_partials(prob.check_partials(method="cs", out_stream=None), atol=1e-10, rtol=1e-10)
