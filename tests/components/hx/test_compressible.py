"""The compressible header-to-header pressure drop (components/hx/compressible.py).

Against physics: the exact Fanno solution of adiabatic friction flow in a constant-area duct,
the incompressible form in its low-Mach limit, the Borda-Carnot losses of a flat velocity
profile, and the sign of the heating (Rayleigh) effect; partials against complex step.
"""

import numpy as np
import openmdao.api as om
import pytest
from openmdao.utils.assert_utils import assert_check_partials
from scipy.integrate import solve_ivp
from scipy.optimize import brentq

from t2t_mdao.components.constants import R_AIR
from t2t_mdao.components.hx.compressible import (
    DEFAULT_PRESSURE_SEGMENTS,
    WEISBACH_CC,
    ChokedFlowError,
    CompressibleCorePressureDrop,
    contraction_coefficient,
    fanno_parameter,
    gas_core_march,
    loss_coefficients,
    momentum_coefficient,
)

GAMMA = 1.4
CP = GAMMA * R_AIR / (GAMMA - 1.0)


def fanno_pressure_ratio(m1, phi):
    """Exact Fanno flow: outlet Mach number and p2/p1 after a friction length ``4fL/D = phi``."""
    m2 = brentq(lambda m: fanno_parameter(m, GAMMA) - (fanno_parameter(m1, GAMMA) - phi),
                m1, 1.0 - 1e-12, xtol=1e-15)

    def p_over_pstar(m):
        return np.sqrt((GAMMA + 1.0) / (2.0 + (GAMMA - 1.0) * m**2)) / m

    return m2, p_over_pstar(m2) / p_over_pstar(m1)


def _duct(m1, p1=1.0e5, T0=300.0):
    """Mass velocity of a duct flow entering at Mach m1, static pressure p1, stagnation T0."""
    T1 = T0 / (1.0 + 0.5 * (GAMMA - 1.0) * m1**2)
    return p1 / (R_AIR * T1) * m1 * np.sqrt(GAMMA * R_AIR * T1)


def _march(p, T0_in, T0_out, G, phi, Kc=0.0, Ke=0.0, sigma=1.0, cp=CP,
           n=DEFAULT_PRESSURE_SEGMENTS):
    one = np.ones(1)
    dP, mach, _, _, choked = gas_core_march(p * one, T0_in * one, T0_out * one, G * one,
                                            phi * one, Kc * one, Ke * one, sigma * one,
                                            cp * one, n)
    return dP[0], mach[0], bool(choked[0])


@pytest.mark.parametrize("m1, m2", [(0.1, 0.3), (0.2, 0.5), (0.3, 0.7), (0.4, 0.8), (0.5, 0.7),
                                    (0.5, 0.9), (0.1, 0.5), (0.2, 0.7)])
def test_the_core_drop_is_the_exact_fanno_solution_within_half_a_percent(m1, m2):
    # sigma = 1 and no loss coefficients: a constant-area duct with friction, adiabatic
    # (T0 constant). The required tolerance is 0.5 % on the drop; the 12-segment march is
    # within 0.41 % of it for these cases, down to outlet pressures of a fifth of the inlet's
    # (its error falls as 1/n**2, see the next test). The outlet Mach number, steeper in
    # the pressure, is within 0.5 % down to p2/p1 = 0.3 and within 1.1 % below.
    phi = fanno_parameter(m1, GAMMA) - fanno_parameter(m2, GAMMA)
    m2_exact, p_ratio = fanno_pressure_ratio(m1, phi)
    p1 = 1.0e5
    dP, mach, choked = _march(p1, 300.0, 300.0, _duct(m1, p1), phi)
    assert not choked
    assert dP == pytest.approx(p1 * (1.0 - p_ratio), rel=5e-3)
    assert mach == pytest.approx(m2_exact, rel=5e-3 if p_ratio >= 0.3 else 1.1e-2)


def test_the_march_error_falls_as_the_square_of_the_segment_length():
    m1, m2 = 0.3, 0.7
    phi = fanno_parameter(m1, GAMMA) - fanno_parameter(m2, GAMMA)
    exact = 1.0e5 * (1.0 - fanno_pressure_ratio(m1, phi)[1])
    err = [abs(_march(1.0e5, 300.0, 300.0, _duct(m1), phi, n=n)[0] / exact - 1.0)
           for n in (6, 12, 24)]
    # second order: halving the segments divides the error by about 4 (3.4 and 3.7 here,
    # tending to 4 as the segments shrink)
    assert 3.2 < err[0] / err[1] < 4.5 and 3.2 < err[1] / err[2] < 4.5


def test_the_fanno_parameter_matches_a_direct_integration_of_the_momentum_equation():
    # independent of the closed forms: integrate dp (1 + G**2 dv/dp) = -(phi/2) G**2 v dx with
    # the static temperature from T0 and the local velocity, to 1e-10
    m1, m2 = 0.2, 0.6
    phi = fanno_parameter(m1, GAMMA) - fanno_parameter(m2, GAMMA)
    G, T0, p1 = _duct(m1), 300.0, 1.0e5

    def v(p):
        c = G**2 * R_AIR**2 / (2.0 * CP * p**2)
        return R_AIR * 2.0 * T0 / (1.0 + np.sqrt(1.0 + 4.0 * c * T0)) / p

    def rhs(_, y):
        h = 1e-3
        dv = (v(y[0] + h) - v(y[0] - h)) / (2.0 * h)
        return [-0.5 * phi * G**2 * v(y[0]) / (1.0 + G**2 * dv)]

    sol = solve_ivp(rhs, (0.0, 1.0), [p1], rtol=1e-11, atol=1e-8)
    assert sol.y[0, -1] / p1 == pytest.approx(fanno_pressure_ratio(m1, phi)[1], rel=1e-7)


def test_at_low_mach_the_drop_is_the_incompressible_form_within_0p1_percent():
    # M ~ 0.01, dP/p ~ 1e-4: the density change is negligible, so entrance + friction +
    # exit must equal G**2/(2 rho) (Kc + 4fL/D_h + Ke) at the inlet density
    p, T = 1.0e5, 300.0
    rho = p / (R_AIR * T)
    G, phi, sigma = 3.0, 6.0, 0.6
    Kc, Ke, _, _ = loss_coefficients(np.array([sigma]), np.array([5.0e3]))
    dP, mach, _ = _march(p, T, T, G, phi, Kc[0], Ke[0], sigma)
    assert mach < 0.02
    assert dP == pytest.approx(G**2 / (2.0 * rho) * (Kc[0] + phi + Ke[0]), rel=1e-3)


def test_heating_the_gas_raises_the_drop_and_cooling_lowers_it():
    # at the same inlet state, heat added lowers the density along the core (more
    # acceleration, more friction per unit length): Rayleigh's effect
    G, phi = _duct(0.2), 4.0
    adiabatic = _march(1.0e5, 300.0, 300.0, G, phi)[0]
    assert _march(1.0e5, 300.0, 340.0, G, phi)[0] > 1.05 * adiabatic
    assert _march(1.0e5, 300.0, 260.0, G, phi)[0] < 0.95 * adiabatic


def test_beyond_the_fanno_limit_the_flow_is_choked():
    m1 = 0.3
    phi = 1.2 * fanno_parameter(m1, GAMMA)
    dP, mach, choked = _march(1.0e5, 300.0, 300.0, _duct(m1), phi)
    assert choked and mach > 1.0 and dP > 1.0e5


def test_loss_coefficients_are_the_borda_carnot_losses_for_a_flat_profile():
    sigma = np.linspace(0.0, 1.0, 11)
    Kc, Ke, _, _ = loss_coefficients(sigma, 1.0e5 * np.ones(11))
    cc, _ = contraction_coefficient(sigma)
    assert np.allclose(Ke, (1.0 - sigma) ** 2, atol=1e-14)
    assert np.allclose(Kc, (1.0 / cc - 1.0) ** 2, atol=1e-14)
    # sigma -> 0: Kirchhoff's free-streamline jet, Kc = (1/0.611 - 1)**2 = 0.405 (the value of
    # the Kays & London charts at Re = infinity)
    assert Kc[0] == pytest.approx(0.405, abs=2e-3)
    assert Kc[-1] == pytest.approx(0.0, abs=1e-3)


def test_the_contraction_fit_follows_weisbach_and_is_monotone():
    s, cc = (np.array(v) for v in WEISBACH_CC)
    assert np.max(np.abs(contraction_coefficient(s)[0] - cc)) < 6e-4
    fine = np.linspace(0.0, 1.0, 1001)
    assert np.all(contraction_coefficient(fine)[1] > 0.0)


def test_the_momentum_coefficient_blends_laminar_to_flat():
    kd, _ = momentum_coefficient(np.array([100.0, 2.0e3, 4.0e3, 1.0e4, 1.0e6]))
    assert kd[0] == kd[1] == pytest.approx(1.2)
    assert 1.0 < kd[2] < 1.2
    assert kd[3] == kd[4] == pytest.approx(1.0)
    # laminar flow gives the larger entrance loss and the smaller exit loss
    Kc, Ke, _, _ = loss_coefficients(np.array([0.5, 0.5]), np.array([1.0e3, 1.0e5]))
    assert Kc[0] > Kc[1] and Ke[0] < Ke[1]


def _problem(num_nodes, gas_sides, on_choke="raise"):
    prob = om.Problem(reports=False)
    prob.model.add_subsystem("dp", CompressibleCorePressureDrop(
        num_nodes=num_nodes, gas_sides=gas_sides, on_choke=on_choke), promotes=["*"])
    prob.setup(force_alloc_complex=True)
    shape = (2,) if num_nodes is None else (num_nodes, 2)
    rng = np.random.default_rng(1)
    jitter = 1.0 + 0.05 * rng.random(shape)
    prob.set_val("mdot", np.ones(shape) * [2.0, 1.5] * jitter)
    prob.set_val("P_in", np.ones(shape) * [8.0e4, 3.0e5])
    prob.set_val("T_in", np.ones(shape) * [280.0, 330.0] * jitter)
    prob.set_val("T_out", np.ones(shape) * [310.0, 300.0])
    prob.set_val("cp", np.ones(shape) * [1006.0, 1010.0 if gas_sides[1] else 2200.0])
    prob.set_val("rho", np.ones(shape) * [1.0, 780.0])
    prob.set_val("f", np.ones(shape) * [0.03, 0.1])
    prob.set_val("Re", np.ones(shape) * [3.0e3, 80.0] * jitter)
    prob.set_val("A_c", [0.06, 0.03 if gas_sides[1] else 0.01])
    prob.set_val("D_h", [2e-3, 1.5e-3])
    prob.set_val("sigma", [0.7, 0.6])
    prob.set_val("L", 0.3)
    return prob


@pytest.mark.parametrize("num_nodes", [None, 3])
@pytest.mark.parametrize("gas_sides", [(True, False), (True, True)])
def test_partials_against_complex_step(num_nodes, gas_sides):
    prob = _problem(num_nodes, gas_sides)
    prob.run_model()
    assert np.all(prob.get_val("dP") > 0.0)
    data = prob.check_partials(method="cs", out_stream=None)
    # analytic forward derivatives of the march: agreement to round-off
    assert_check_partials(data, atol=1e-8, rtol=1e-8)


def test_a_choked_side_raises_or_is_flagged_with_partials():
    prob = _problem(None, (True, False))
    prob.set_val("mdot", [40.0, 1.5])
    with pytest.raises(ChokedFlowError, match="side 0 chokes"):
        prob.run_model()
    prob = _problem(None, (True, False), on_choke="flag")
    prob.set_val("mdot", [40.0, 1.5])
    prob.run_model()
    assert prob.get_val("mach_out")[0] > 1.0
    assert prob.get_val("dP")[0] > prob.get_val("P_in")[0]
    assert_check_partials(prob.check_partials(method="cs", out_stream=None), atol=1e-8,
                          rtol=1e-8)
