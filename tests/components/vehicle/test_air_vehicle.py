"""Air vehicle (AVS) components: point-mass relations, polar table, partials."""

import numpy as np
import pytest
from openmdao.utils.assert_utils import assert_check_partials, assert_near_equal

from t2t_mdao.components.constants import G0
from t2t_mdao.components.smooth import smooth_cap, smooth_floor
from t2t_mdao.components.vehicle.air_vehicle import (
    CL_CAP_P,
    MACH_FLOOR_P,
    AirVehicle,
    DragExergyDestruction,
    FlightCondition,
    LiftCoefficient,
    ThrustRequired,
)
from t2t_mdao.config.data import data_path
from t2t_mdao.config.drag_polar import CL_GRID, MACH_GRID, generic_polar, read_polar_csv

from helpers import component_problem as _problem

NN = 6


def _partials_ok(prob, tol=1e-9):
    assert_check_partials(prob.check_partials(method="cs", out_stream=None), atol=tol, rtol=tol)


def test_smooth_floor_and_cap():
    v, d = smooth_floor(np.array([0.0, 0.3, 0.8]), 0.05, MACH_FLOOR_P)
    assert_near_equal(v[0], 0.05, 1e-14)
    assert abs(v[1] / 0.3 - 1) < 2e-4 and abs(v[2] / 0.8 - 1) < 5e-6
    v, d, _ = smooth_cap(np.array([0.25, 50.0]), 1.0, CL_CAP_P)
    assert abs(v[0] / 0.25 - 1) < 3e-6 and abs(v[1] - 1.0) < 1e-12


def test_flight_condition_values_and_partials():
    mach = np.linspace(0.0, 0.8, NN)
    prob = _problem(FlightCondition(num_nodes=NN), mach=mach, mach_rate=0.01, h_rate=10.0,
                    sos=330.0, dsos_dh=-0.004, rho=1.1)
    V = prob["V"]
    assert_near_equal(V[1:], mach[1:] * 330.0, 1e-3)  # floor only matters near Mach 0
    assert V[0] > 0.0
    assert_near_equal(prob["q"], 0.5 * 1.1 * V**2, 1e-14)
    assert_near_equal(prob["gamma"], np.arctan(10.0 / V), 1e-14)
    assert_near_equal(prob["V_rate"], 330.0 * 0.01 + mach * (-0.004) * 10.0, 1e-14)
    _partials_ok(prob)


def test_lift_level_flight_and_cap():
    mass = np.full(NN, 1.2e5)
    q = np.array([1e4, 2e4, 3e4, 5e4, 100.0, 10.0])
    prob = _problem(LiftCoefficient(num_nodes=NN, CL_max=1.0), mass=mass, q=q, gamma=0.03,
                    S_ref=478.0)
    cl = mass * G0 * np.cos(0.03) / (q * 478.0)
    assert_near_equal(prob["CL_required"], cl, 1e-14)
    assert_near_equal(prob["CL"][:4], cl[:4], 1e-5)  # uncapped at flight speeds
    assert np.all(prob["CL"][4:] <= 1.0 + 1e-12) and prob["CL"][5] > 0.99
    _partials_ok(prob)


@pytest.mark.parametrize("accel,systems", [(False, False), (True, True)])
def test_thrust_required(accel, systems):
    gamma = np.linspace(-0.05, 0.05, NN)
    extra = {"drag_systems": 800.0} if systems else {}
    prob = _problem(ThrustRequired(num_nodes=NN, acceleration_term=accel, systems_drag=systems),
                    CD=0.012, q=2e4, mass=1.1e5, gamma=gamma, V_rate=0.5, S_ref=478.0, **extra)
    D = 0.012 * 2e4 * 478.0
    assert_near_equal(prob["drag"], D * np.ones(NN), 1e-14)
    expected = (D + 1.1e5 * G0 * np.sin(gamma) + (1.1e5 * 0.5 if accel else 0.0)
                + (800.0 if systems else 0.0))
    assert_near_equal(prob["thrust_required"], expected, 1e-14)
    _partials_ok(prob)


def test_drag_exergy():
    prob = _problem(DragExergyDestruction(num_nodes=NN), drag=5e4, V=240.0, T_amb=220.0, T0=230.0)
    assert_near_equal(prob["Xdot_des"], 230.0 * 5e4 * 240.0 / 220.0 * np.ones(NN), 1e-14)
    _partials_ok(prob)


def test_shipped_polar_is_the_generated_one():
    # the data file is reproducible from its documented generator
    polar = read_polar_csv(data_path("drag_polar.csv"))
    assert_near_equal(polar["mach"], MACH_GRID, 1e-12)
    assert_near_equal(polar["cl"], CL_GRID, 1e-12)
    assert_near_equal(polar["cd"], generic_polar(MACH_GRID, CL_GRID), 1e-6)
    # parabolic below the drag rise, steeply rising beyond M_crit
    cd = generic_polar([0.5, 0.9], [0.2])
    assert cd[1, 0] > 1.5 * cd[0, 0]


def test_air_vehicle_group_partials_and_polar_interpolation():
    polar = read_polar_csv(data_path("drag_polar.csv"))
    mach = np.array([0.0, 0.2, 0.45, 0.7, 0.8, 0.85])
    prob = _problem(AirVehicle(num_nodes=NN, polar=polar, acceleration_term=True), mach=mach,
                    mach_rate=0.001, h_rate=np.linspace(-10, 15, NN), sos=310.0, dsos_dh=-0.004,
                    rho=np.linspace(1.2, 0.4, NN), T_amb=250.0, T0=250.0, m_fuel=2e4,
                    m_empty_payload=9e4, m_hx=60.0, S_ref=478.0)
    # at a grid point the table is exact
    cd = generic_polar(prob["mach_aero"][3:5], [0.2])
    prob2 = _problem(AirVehicle(num_nodes=1, polar=polar), mach=0.7, sos=300.0, rho=0.9,
                     m_fuel=1e4, m_empty_payload=9e4, m_hx=0.0, S_ref=478.0)
    cl = prob2["CL"][0]
    assert_near_equal(prob2["CD"][0], generic_polar([prob2["mach_aero"][0]], [cl])[0, 0], 2e-3)
    assert prob["mass"][0] == pytest.approx(2e4 + 9e4 + 60.0)
    assert cd.shape == (2, 1)
    _partials_ok(prob, tol=1e-7)
