"""Controllers: smooth saturation, PI with anti-windup, set-point schedules."""

import numpy as np
import pytest
from openmdao.utils.assert_utils import assert_check_partials, assert_near_equal

from t2t_mdao.components.smooth import smooth_clip, smooth_max, smooth_step, softplus
from t2t_mdao.components.thermal.controllers import PIController, SetPoints, SmoothSaturation
from t2t_mdao.components.thermal.parameters import PIParams

from helpers import component_problem as _problem

# complex step is exact to round-off: partials agree to ~1e-12 relative; 1e-9 leaves margin
# for the subtraction in the check itself.
TOL = 1e-9


def test_smooth_functions_bounds_and_slopes():
    x = np.linspace(-2.0, 3.0, 501)
    y, dy = smooth_clip(x, 0.0, 1.0, 0.01)
    assert np.all(y > 0.0) and np.all(y < 1.0 + 1e-15)
    mid = (x > 0.2) & (x < 0.8)
    # exp(-20) * 0.01 ~ 2e-11: identity away from the limits
    assert np.max(np.abs(y[mid] - x[mid])) < 1e-10
    # monotone up to round-off (lo + sp(x - lo) - sp(x - hi) cancels near hi)
    assert np.all(np.diff(y) >= -1e-15) and np.all((dy >= 0.0) & (dy <= 1.0))
    # the slope is continuous: finite differences of dy stay bounded by 1/(4 width)
    assert np.max(np.abs(np.diff(dy) / np.diff(x))) <= 1.0 / (4 * 0.01) + 1e-6
    # softplus never overflows and is exact for large arguments
    v, d = softplus(np.array([-1e5, 1e5]), 1.0)
    assert v[0] == 0.0 and v[1] == 1e5 and d[0] == 0.0 and d[1] == 1.0
    m, _ = smooth_max(np.array([0.0, 5.0, 20.0]), 10.0, 1.0)
    assert np.all(m >= np.maximum([0.0, 5.0, 20.0], 10.0))
    s, ds = smooth_step(np.array([-1e3, 0.0, 1e3]), 0.0, 10.0)
    assert_near_equal(s, [0.0, 0.5, 1.0], 1e-15)


def test_smooth_saturation_component():
    x = np.array([-1.0, 0.0, 0.3, 0.999, 1.5])
    prob = _problem(SmoothSaturation(num_nodes=5, lo=0.0, hi=1.0, width=0.02), x=x)
    assert_near_equal(prob["y"], smooth_clip(x, 0.0, 1.0, 0.02)[0], 1e-15)
    assert_check_partials(prob.check_partials(method="cs", out_stream=None), atol=TOL, rtol=TOL)


@pytest.mark.parametrize("direction", ["above", "below"])
def test_pi_controller_law_and_partials(direction):
    p = PIParams(Kp=0.1, Ki=0.01, T_track=20.0, bias=0.4, lo=0.0, hi=1.0, width=0.02,
                 increase_when=direction)
    y = np.array([290.0, 299.0, 300.0, 301.0, 320.0, 280.0])
    xi = np.array([0.0, 0.2, -0.1, 0.05, 3.0, -2.0])
    prob = _problem(PIController(num_nodes=6, params=p, units_y="K"), y=y, y_set=300.0, xi=xi)
    sgn = 1.0 if direction == "above" else -1.0
    e = sgn * (y - 300.0)
    raw = 0.4 + 0.1 * e + xi
    u, _ = smooth_clip(raw, 0.0, 1.0, 0.02)
    assert_near_equal(prob["error"], e, 1e-15)
    assert_near_equal(prob["u_raw"], raw, 1e-15)
    assert_near_equal(prob["u"], u, 1e-15)
    assert_near_equal(prob["xi_rate"], 0.01 * e + (u - raw) / 20.0, 1e-12)
    assert_check_partials(prob.check_partials(method="cs", out_stream=None), atol=TOL, rtol=TOL)


def test_pi_controller_feed_forward():
    # load anticipation: u_raw gains Kff ff, the rest of the law is unchanged
    p = PIParams(Kp=2e-6, Ki=1e-7, T_track=20.0, bias=0.0, Kff=3.5e-8, lo=0.0, hi=0.08,
                 width=5e-4, increase_when="below")
    N = np.array([48000.0, 50000.0, 50500.0, 52000.0])
    P = np.array([2e5, 5e5, 8e5, 2.5e6])
    xi = np.array([0.01, 0.0, -0.005, 0.02])
    prob = _problem(PIController(num_nodes=4, params=p, units_y="rpm", units_u="kg/s",
                                 units_ff="W"), y=N, y_set=50000.0, xi=xi, ff=P)
    raw = 3.5e-8 * P + 2e-6 * (50000.0 - N) + xi
    assert_near_equal(prob["u_raw"], raw, 1e-14)
    assert_near_equal(prob["u"], smooth_clip(raw, 0.0, 0.08, 5e-4)[0], 1e-14)
    assert_check_partials(prob.check_partials(method="cs", out_stream=None), atol=TOL, rtol=TOL)
    # only the IPP's controller has a feed-forward signal
    from t2t_mdao.components.thermal.parameters import ThermalParameters
    with pytest.raises(ValueError, match=r"aca\.controller\.Kff = 1.0: only aptms\.ipp"):
        ThermalParameters.from_dict({"aptms": {"aca": {"controller": {"Kff": 1.0}}}})


def _simulate(params, y_set, t_end=3000.0, dt=1.0, gain=40.0, tau=100.0, disturbance=None,
              y0=None):
    """First-order plant ``tau dy/dt = gain u - (y - 280) + d(t)`` under the PI (RK4).

    The controller is evaluated through the OpenMDAO component; returns t, y, u, xi.
    """
    prob = _problem(PIController(num_nodes=1, params=params, units_y="K"))

    def rhs(t, x):
        prob.set_val("y", x[0])
        prob.set_val("y_set", y_set(t))
        prob.set_val("xi", x[1])
        prob.run_model()
        u = prob.get_val("u")[0]
        d = disturbance(t) if disturbance else 0.0
        return np.array([(gain * u - (x[0] - 280.0) + d) / tau, prob.get_val("xi_rate")[0]]), u

    n = int(t_end / dt)
    # start at equilibrium: y0 held by u = (y0 - 280)/gain
    y0 = 280.0 + gain * params.bias if y0 is None else y0
    x = np.array([y0, (y0 - 280.0) / gain - params.bias])
    out = np.zeros((n + 1, 4))
    for i in range(n + 1):
        t = i * dt
        k1, u = rhs(t, x)
        out[i] = t, x[0], u, x[1]
        k2, _ = rhs(t + dt / 2, x + dt / 2 * k1)
        k3, _ = rhs(t + dt / 2, x + dt / 2 * k2)
        k4, _ = rhs(t + dt, x + dt * k3)
        x = x + dt / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
    return out.T


def test_pi_tracks_set_point_and_rejects_a_disturbance():
    # a heater (increase_when='below'): plant 280 K + 40 K per unit command
    p = PIParams(Kp=0.05, Ki=5e-4, T_track=30.0, bias=0.5, lo=0.0, hi=1.0, width=0.01,
                 increase_when="below")
    sched = lambda t: 295.0 + 5.0 * smooth_step(t, 800.0, 30.0)[0]
    dist = lambda t: -5.0 * smooth_step(t, 1700.0, 30.0)[0]
    t, y, u, xi = _simulate(p, sched, t_end=3000.0, disturbance=dist, y0=295.0)
    # closed-loop poles at -1/100 and -1/50 1/s: started at equilibrium, settled within
    # 0.05 K 750 s after the set-point step (e^-7.5 of a 5 K step) and after the disturbance
    assert abs(y[t == 400.0][0] - 295.0) < 1e-6
    assert abs(y[t == 1550.0][0] - 300.0) < 0.05
    assert abs(y[-1] - 300.0) < 0.01
    assert np.all((u > 0.0) & (u < 1.0))


def test_pi_saturates_smoothly_without_windup():
    p = PIParams(Kp=0.05, Ki=5e-4, T_track=30.0, bias=0.5, lo=0.0, hi=1.0, width=0.01,
                 increase_when="below")
    # the set point is out of reach (max 320 K) for 1,000 s, then back to 300 K
    sched = lambda t: 300.0 + 40.0 * (smooth_step(t, 200.0, 20.0)[0]
                                      - smooth_step(t, 1200.0, 20.0)[0])
    t, y, u, xi = _simulate(p, sched, t_end=2400.0)
    sat = (t > 700.0) & (t < 1150.0)
    # saturated, strictly inside the limits and smooth
    assert np.all(u[sat] > 0.98) and np.all(u[sat] < 1.0)
    # back-calculation keeps the integral at its bounded equilibrium: raw - u = Ki e T_track
    e = sched(1100.0) - y[t == 1100.0][0]
    assert abs(xi[t == 1100.0][0] - (1.0 + p.Ki * e * p.T_track - p.bias - p.Kp * e)) < 0.05
    assert np.ptp(xi[sat]) < 0.05
    # recovery: back within 0.2 K of the set point 400 s after it becomes reachable
    assert np.all(np.abs(y[t > 1700.0] - 300.0) < 0.2)
    # without anti-windup (T_track huge) the integral winds up and holds the heater on long
    # after the set point came back: still more than 1 K off at the same time
    pw = PIParams(**{**p.to_dict(), "T_track": 1e9})
    tw, yw, uw, xiw = _simulate(pw, sched, t_end=2400.0)
    assert xiw[tw == 1150.0][0] > 5.0 * xi[t == 1150.0][0]
    assert abs(yw[tw == 1700.0][0] - 300.0) > 1.0


def test_set_points_schedule():
    t = np.array([0.0, 900.0, 1000.0, 1100.0, 5000.0])
    comp = SetPoints(num_nodes=5, signals={"a": (305.0, 300.0, 1000.0, 60.0, "K", "step"),
                                           "b": (295.0, 295.0, 0.0, 1.0, "K", "constant")})
    prob = _problem(comp, time=t)
    assert_near_equal(prob["a"][[0, 2, 4]], [305.0, 302.5, 300.0], 1e-12)
    assert 300.0 < prob["a"][3] < 302.5 < prob["a"][1] < 305.0
    assert_near_equal(prob["b"], 295.0 * np.ones(5), 1e-15)
    assert_check_partials(prob.check_partials(method="cs", out_stream=None), atol=TOL, rtol=TOL)


def test_parameters_override_and_validation():
    from t2t_mdao.components.thermal.parameters import ThermalParameters
    p = ThermalParameters.from_dict({"aptms": {"ipp": {"P_load": 2.0e5,
                                                       "controller": {"Kp": 1e-6}},
                                               "aca": {"T_set_after": 298}}})
    assert p.aptms.ipp.P_load == 2.0e5 and p.aptms.ipp.controller.Kp == 1e-6
    assert p.aptms.aca.T_set_after == 298.0 and isinstance(p.aptms.aca.T_set_after, float)
    assert p.ftms == ThermalParameters().ftms
    with pytest.raises(ValueError, match=r"aptms\.ipp\.P_lod is not a parameter"):
        ThermalParameters.from_dict({"aptms": {"ipp": {"P_lod": 1.0}}})
    with pytest.raises(ValueError, match=r"controller.*hi"):
        ThermalParameters.from_dict({"ftms": {"vcs": {"controller": {"hi": -1.0}}}})
    with pytest.raises(ValueError, match="must be a number"):
        ThermalParameters.from_dict({"ftms": {"fuel": {"W_pump": "14"}}})
    assert ThermalParameters.from_dict(p.to_dict()) == p
