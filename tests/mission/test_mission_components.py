"""Small mission components: segment ramps, generator offtake, fuel accounting, dead state."""

import numpy as np
import openmdao.api as om
from openmdao.utils.assert_utils import assert_check_partials, assert_near_equal

from t2t_mdao.components.electrical.power_balance import ElectricalPowerBalance
from t2t_mdao.components.exergy.dead_state import DeadState
from t2t_mdao.components.vehicle.fuel_consumption import FuelConsumption
from t2t_mdao.components.vehicle.segment_profile import SegmentProfile

from helpers import component_problem

NN = 5


def _run(comp, **values):
    prob = component_problem(comp, **values)
    assert_check_partials(prob.check_partials(method="cs", out_stream=None), atol=1e-10, rtol=1e-10)
    return prob


def test_segment_profile_ramps():
    t = np.linspace(0.0, 405.0, NN)
    sig = {"h": (304.8, 10668.0, "m", "altitude"), "mach": (0.8, 0.8, None, "Mach")}
    prob = _run(SegmentProfile(num_nodes=NN, duration=405.0, signals=sig), t_phase=t)
    assert_near_equal(prob["h"], 304.8 + (10668.0 - 304.8) * t / 405.0, 1e-14)
    assert_near_equal(prob["h_rate"], (10668.0 - 304.8) / 405.0 * np.ones(NN), 1e-14)
    assert_near_equal(prob["mach"], 0.8 * np.ones(NN), 1e-14)
    assert_near_equal(prob["mach_rate"], np.zeros(NN), 1e-14)


def test_electrical_power_balance():
    prob = _run(ElectricalPowerBalance(num_nodes=NN, n_engines=4, efficiency=0.9, ipp_share=0.3,
                                       loads=("P_elec", "P_actuator", "P_pump")),
                P_elec=np.linspace(2e5, 3e5, NN), P_actuator=4e4, P_pump=1e4)
    P = np.linspace(2e5, 3e5, NN) + 5e4
    assert_near_equal(prob["P_demand"], P, 1e-14)
    # shaft power in (engines + IPP) = electrical power out + generator heat
    assert_near_equal(4 * prob["P_offtake"] + prob["P_ipp_load"], P + prob["Q_generator"], 1e-14)
    # the IPP shares the duty-cycle loads only (P_pump stays on the engines)
    assert_near_equal(prob["P_ipp_load"], 0.3 * (P - 1e4) / 0.9, 1e-14)
    assert_near_equal(prob["Q_generator"], P * (1 / 0.9 - 1), 1e-14)
    # sharing every load (the case files' setting) moves P_pump to the IPP as well
    prob = _run(ElectricalPowerBalance(num_nodes=NN, n_engines=4, efficiency=0.9, ipp_share=0.3,
                                       loads=("P_elec", "P_actuator", "P_pump"),
                                       ipp_loads=("P_elec", "P_actuator", "P_pump")),
                P_elec=np.linspace(2e5, 3e5, NN), P_actuator=4e4, P_pump=1e4)
    assert_near_equal(prob["P_ipp_load"], 0.3 * P / 0.9, 1e-14)
    assert_near_equal(4 * prob["P_offtake"], 0.7 * P / 0.9, 1e-14)
    # a rated IPP generator: its share is capped smoothly at the rating, the engines take
    # the rest (a distance d below the rating the cap takes less than w exp(-d/w), w = 2 %
    # of the rating: 0.35 W at 50 kW below it)
    prob = _run(ElectricalPowerBalance(num_nodes=NN, n_engines=4, efficiency=0.9, ipp_share=1.0,
                                       ipp_rating=2.6e5, loads=("P_elec", "P_pump"),
                                       ipp_loads=("P_elec", "P_pump")),
                P_elec=np.array([5e4, 1.0e5, 2.0e5, 2.6e5, 5e5]), P_pump=1e4)
    P = np.array([6e4, 1.1e5, 2.1e5, 2.7e5, 5.1e5])
    assert_near_equal(prob["P_ipp_elec"][:3], P[:3], 2e-6)
    assert 2.5e5 < prob["P_ipp_elec"][3] < 2.6e5
    assert_near_equal(prob["P_ipp_elec"][4], 2.6e5, 1e-12)
    assert_near_equal(4 * 0.9 * prob["P_offtake"] + prob["P_ipp_elec"], P, 1e-14)


def test_fuel_consumption():
    prob = _run(FuelConsumption(num_nodes=NN), W_fuel_engines=np.linspace(1, 2, NN),
                W_fuel_ipp=0.05)
    assert_near_equal(prob["m_fuel_rate"], -(np.linspace(1, 2, NN) + 0.05), 1e-14)


def test_dead_state_modes():
    prob = _run(DeadState(num_nodes=NN), T_amb=230.0, P_amb=3e4)
    assert_near_equal(prob["T0"], 230.0 * np.ones(NN), 1e-14)
    prob = _run(DeadState(num_nodes=NN, mode="fixed"), T_amb=230.0, P_amb=3e4)
    assert_near_equal(prob["T0"], 298.15 * np.ones(NN), 1e-14)
    assert_near_equal(prob["P0"], 101325.0 * np.ones(NN), 1e-14)


def test_systems_drag_and_pumping_power():
    from t2t_mdao.components.thermal.systems_power import PumpingPower, SystemsDrag

    prob = _run(SystemsDrag(num_nodes=NN, ram_flows=("W_a",), forces=("F_b",)), V=230.0,
                W_a=np.linspace(1, 3, NN), F_b=500.0)
    assert_near_equal(prob["drag_systems"], 230.0 * np.linspace(1, 3, NN) + 500.0, 1e-14)
    # a closed PAO loop pays mdot dP/(rho eta); cooling air only what the ram pressure
    # above ambient does not cover (here the inlet is 20 kPa above ambient, dP is 30 kPa)
    prob = _run(PumpingPower(num_nodes=NN, fluids=("air", "pao"), sides=("overboard", "pump"),
                             efficiency=0.7),
                mdot=[[3.0, 1.8]] * NN, dP=[[3.0e4, 2.0e4]] * NN, T_in=[[280.0, 320.0]] * NN,
                P_in=[[7.0e4, 3.0e5]] * NN, P_amb=5.0e4)
    from t2t_mdao.components.properties.fluids import FLUIDS

    rho_air = FLUIDS["air"].rho(280.0, 7.0e4)[0]
    rho_pao = FLUIDS["pao"].rho(320.0)[0]
    expected = 3.0 * 1.0e4 / (rho_air * 0.7) + 1.8 * 2.0e4 / (rho_pao * 0.7)
    # the 100 Pa smoothing of the fan head adds (100/2)^2/10 kPa = 0.25 Pa here: 3e-5 relative
    assert_near_equal(prob["P_pumping"], expected * np.ones(NN), 5e-5)


def test_cooling_air_fan():
    from t2t_mdao.components.thermal.systems_power import CoolingAirFan

    # ram gives 60 kPa against 24 kPa ambient; the drop at inlet pressure P is C/P
    C = np.array([2.0e4 * 6.0e4, 5.0e4 * 6.0e4])  # 20 kPa and 50 kPa at 60 kPa inlet
    prob = _run(CoolingAirFan(num_nodes=2), P_port=[[6.0e4, 3.0e5], [6.0e4, 3.0e5]],
                dP_P_in=np.stack([C, [1e8, 1e8]], axis=1), P_amb=2.4e4)
    assert_near_equal(prob["P_hx"][:, 1], [3.0e5, 3.0e5], 1e-14)
    assert abs(prob["P_hx"][0, 0] - 6.0e4) < 1.0  # the ram pressure suffices
    P = prob["P_hx"][1, 0]  # the fan raises the inlet until the air leaves at ambient
    assert abs(P - C[1] / P - 2.4e4) < 1.0


def test_adiabatic_fan_power():
    """The engineering physics' fan: the adiabatic work of its pressure ratio, which tends
    to the incompressible ``mdot dp / (rho eta)`` for a small rise."""
    from t2t_mdao.components.constants import R_AIR
    from t2t_mdao.components.properties.fluids import FLUIDS
    from t2t_mdao.components.thermal.systems_power import PumpingPower

    T, P, P_amb, m, eta = 260.0, 4.0e4, 2.5e4, 3.0, 0.7
    dP = np.array([2.0e4, 4.0e4, 8.0e4])  # needs 5, 25 and 65 kPa from the fan
    prob = _run(PumpingPower(num_nodes=3, fluids=("air", "pao"), sides=("fan", "none"),
                             efficiency=eta),
                mdot=[[m, 1.0]] * 3, dP=np.stack([dP, np.zeros(3)], axis=1),
                T_in=[[T, 300.0]] * 3, P_in=[[P, 3.0e5]] * 3, P_amb=P_amb)
    air = FLUIDS["air"]
    cp = air.cp(T)[0]
    x = dP + P_amb - P
    head = 0.5 * (x + np.sqrt(x * x + 100.0**2))  # the fan's rise, smoothed over 100 Pa
    PR = 1.0 + head / P
    # exact adiabatic work of an ideal gas at constant c_p (the fluid's c_p at the inlet)
    expected = m * cp * T * (PR ** (R_AIR / cp) - 1.0) / eta
    assert_near_equal(prob["P_pumping"], expected, 1e-6)
    assert_near_equal(prob["fan_pressure_ratio"], PR, 1e-6)
    # a small rise (2 kPa at 40 kPa): the incompressible work at the inlet density times
    # the series of (1 + e)**k - 1 over k e, e = dp/P, k = R/c_p, to its e**2 term (the
    # next, ~e**3 / 10, is 1e-5 here)
    small = _run(PumpingPower(num_nodes=1, fluids=("air", "pao"), sides=("fan", "none"),
                              efficiency=eta),
                 mdot=[[m, 1.0]], dP=[[P - P_amb + 2000.0, 0.0]], T_in=[[T, 300.0]],
                 P_in=[[P, 3.0e5]], P_amb=P_amb)
    dp = 0.5 * (2000.0 + np.sqrt(2000.0**2 + 100.0**2))
    incompressible = m * dp / (air.rho(T, P)[0] * eta)
    k, e = R_AIR / cp, dp / P
    correction = 1.0 + (k - 1.0) * e / 2.0 + (k - 1.0) * (k - 2.0) * e**2 / 6.0
    assert_near_equal(small["P_pumping"], [incompressible * correction], 3e-5)
    # a liquid side cannot have a fan
    with np.testing.assert_raises(ValueError):
        component_problem(PumpingPower(num_nodes=1, fluids=("pao", "pao"), sides=("fan", "pump")))


def test_fan_balance_reproduces_the_closed_form():
    """With the original's drop at the inlet density, ``dP = C / P_hx``, the fan balance
    converges (in a Newton solve, as in the mission's phases) to the closed form of
    CoolingAirFan; its partials are exact."""
    from t2t_mdao.components.thermal.systems_power import CoolingAirFan, CoolingAirFanBalance

    C = np.array([2.0e4 * 6.0e4, 5.0e4 * 6.0e4])
    port = [[6.0e4, 3.0e5], [6.0e4, 3.0e5]]
    closed = _run(CoolingAirFan(num_nodes=2), P_port=port,
                  dP_P_in=np.stack([C, [1e8, 1e8]], axis=1), P_amb=2.4e4)
    prob = om.Problem(reports=False)
    model = prob.model
    model.add_subsystem("fan", CoolingAirFanBalance(num_nodes=2), promotes=["*"])
    model.add_subsystem("drop", om.ExecComp("dP = C / P_hx", dP={"shape": (2, 2), "units": "Pa"},
                                            C={"shape": (2, 2), "units": "Pa**2"},
                                            P_hx={"shape": (2, 2), "units": "Pa"}),
                        promotes=["*"])
    model.nonlinear_solver = om.NewtonSolver(solve_subsystems=False, maxiter=30, atol=1e-9,
                                             rtol=1e-14, iprint=-1)
    model.linear_solver = om.DirectSolver()
    prob.setup(force_alloc_complex=True)
    prob.set_val("C", np.stack([C, [1e8, 1e8]], axis=1))
    prob.set_val("P_port", port)
    prob.set_val("P_amb", 2.4e4)
    prob.run_model()
    # both smooth their max over 100 Pa, the closed form on the inlet pressure, the balance
    # on the exit pressure: they differ by a fraction of a pascal (3e-7 of 60 kPa)
    assert_near_equal(prob["P_hx"], closed["P_hx"], 5e-6)
    data = prob.check_partials(method="cs", out_stream=None, includes=["fan"])
    assert_check_partials(data, atol=1e-10, rtol=1e-10)


def test_bleed_conditioning():
    from t2t_mdao.components.properties.fluids import FLUIDS
    from t2t_mdao.components.thermal.bleed import BleedConditioning

    # HPC exit at 30 bar / 780 K (low altitude) and 8 bar / 520 K: regulated to the limits
    prob = _run(BleedConditioning(num_nodes=2, T_max=450.0, P_max=3.5e5),
                T_hpc_exit=[780.0, 520.0], P_hpc_exit=[3.0e6, 8.0e5], W_bleed=[1.5, 1.2],
                T_amb=[288.0, 220.0])
    assert np.all(prob["T_bleed"] <= 450.0) and np.all(prob["T_bleed"] > 440.0)
    assert np.all(prob["P_bleed"] <= 3.5e5) and np.all(prob["P_bleed"] > 3.3e5)
    # the precooler heat is the enthalpy drop; throttling and cooling to ambient generate entropy
    air = FLUIDS["air"]
    dh = air.enthalpy(np.array([780.0, 520.0]))[0] - air.enthalpy(prob["T_bleed"])[0]
    assert_near_equal(prob["Q_precooler"], np.array([1.5, 1.2]) * dh, 1e-12)
    assert np.all(prob["Sgen_bleed"] > 0.0)


def test_mission_maximum():
    from t2t_mdao.components.mission_aggregates import MissionMaximum

    rng = np.random.default_rng(3)
    x = [300.0 + 20.0 * rng.random((n, 1)) for n in (7, 4, 9)]
    prob = om.Problem(reports=False)
    prob.model.add_subsystem("ks", MissionMaximum(sizes=[7, 4, 9], units="K", rho=20.0),
                             promotes=["*"])
    prob.setup(force_alloc_complex=True)
    for k, v in enumerate(x):
        prob.set_val(f"x_{k}", v)
    prob.run_model()
    top = max(float(v.max()) for v in x)
    # KS bound: max <= KS <= max + ln(N)/rho
    assert top <= prob["max"] <= top + np.log(20) / 20.0
    assert_check_partials(prob.check_partials(method="cs", out_stream=None), atol=1e-12,
                          rtol=1e-10)
