"""Controllers of the thermal subsystems: PI with smooth saturation and anti-windup, set points.

dymos-friendly: the integral of a PI controller is a mission *state* (``xi``), the controller
component computes its rate; the saturation is a smooth clip (no kink for Newton or for the
collocation), and anti-windup is by back-calculation, so that a saturated controller's
integral settles instead of growing:

    e      = y - y_set          (increase_when='above': e.g. a cooling valve)
             y_set - y          (increase_when='below': e.g. fuel flow for shaft speed)
    u_raw  = bias + Kff ff + Kp e + xi     (ff: an optional measured disturbance)
    u      = smooth_clip(u_raw, lo, hi)
    dxi/dt = Ki e + (u - u_raw) / T_track

At equilibrium inside the limits ``u = u_raw`` (to ``width exp(-distance/width)``) and so
``e = 0``; against a limit, ``u_raw - u = Ki e T_track`` stays bounded. The integral's own
time constant is ``T_track`` when saturated; the closed-loop time constants depend on the
plant (see :mod:`~t2t_mdao.components.thermal.parameters`).
"""

import numpy as np
import openmdao.api as om

from t2t_mdao.components.smooth import smooth_clip, smooth_step


class SmoothSaturation(om.ExplicitComponent):
    """Smooth clipping ``y = lo + sp(x - lo) - sp(x - hi)`` of a signal (see :func:`smooth_clip`).

    Inputs
    ------
    x : (nn,), units option

    Outputs
    -------
    y : (nn,), units option, strictly inside (lo, hi)

    Options
    -------
    num_nodes, lo, hi, width, units
    """

    def initialize(self):
        self.options.declare("num_nodes", types=int, desc="number of time nodes")
        self.options.declare("lo", types=float, desc="lower limit")
        self.options.declare("hi", types=float, desc="upper limit")
        self.options.declare("width", types=float, default=0.01, desc="rounding width")
        self.options.declare("units", default=None, allow_none=True, desc="units of x and y")

    def setup(self):
        nn = self.options["num_nodes"]
        ar = np.arange(nn)
        u = self.options["units"]
        mid = 0.5 * (self.options["lo"] + self.options["hi"])
        self.add_input("x", val=mid * np.ones(nn), units=u, desc="unlimited signal")
        self.add_output("y", val=mid * np.ones(nn), units=u, desc="smoothly limited signal")
        self.declare_partials("y", "x", rows=ar, cols=ar)

    def _eval(self, x):
        o = self.options
        return smooth_clip(x, o["lo"], o["hi"], o["width"])

    def compute(self, inputs, outputs):
        outputs["y"] = self._eval(inputs["x"])[0]

    def compute_partials(self, inputs, partials):
        partials["y", "x"] = self._eval(inputs["x"])[1]


class PIController(om.ExplicitComponent):
    """PI controller with smooth saturation and back-calculation anti-windup (module docstring).

    Inputs
    ------
    y : (nn,), units_y, measurement
    y_set : (nn,), units_y, set point
    xi : (nn,), units_u, integral state
    ff : (nn,), units_ff, feed-forward signal (only when ``params.Kff != 0``)

    Outputs
    -------
    u : (nn,), units_u, limited command
    u_raw : (nn,), units_u, command before the limits
    error : (nn,), units_y, signed error e (positive: the command rises)
    xi_rate : (nn,), units_u/s, rate of the integral state

    Options
    -------
    num_nodes : int
    params : PIParams
    units_y, units_u, units_ff : str or None
    state_name : str
        Name of the integral state (used in the dymos tags of ``xi_rate``).
    """

    def initialize(self):
        self.options.declare("num_nodes", types=int, desc="number of time nodes")
        self.options.declare("params", desc="PIParams of the controller")
        self.options.declare("units_y", default=None, allow_none=True, desc="measurement units")
        self.options.declare("units_u", default=None, allow_none=True, desc="command units")
        self.options.declare("units_ff", default=None, allow_none=True,
                             desc="feed-forward signal units")
        self.options.declare("state_name", default="xi", types=str, desc="integral state name")

    def setup(self):
        nn = self.options["num_nodes"]
        p = self.options["params"]
        uy, uu = self.options["units_y"], self.options["units_u"]
        rate_units = "1/s" if uu is None else f"({uu})/s"
        ar = np.arange(nn)
        self.add_input("y", val=np.zeros(nn), units=uy, desc="measurement")
        self.add_input("y_set", val=np.zeros(nn), units=uy, desc="set point")
        # a dimensionless integral is declared "unitless", as dymos declares its state
        self.add_input("xi", val=np.zeros(nn), units=uu or "unitless", desc="integral state")
        self._inputs = ["y", "y_set", "xi"]
        if p.Kff != 0.0:
            self.add_input("ff", val=np.zeros(nn), units=self.options["units_ff"],
                           desc="feed-forward signal")
            self._inputs.append("ff")
        self.add_output("u", val=p.bias * np.ones(nn), units=uu, desc="limited command")
        self.add_output("u_raw", val=p.bias * np.ones(nn), units=uu, desc="unlimited command")
        self.add_output("error", val=np.zeros(nn), units=uy, desc="signed control error")
        sname = self.options["state_name"]
        self.add_output("xi_rate", val=np.zeros(nn), units=rate_units,
                        desc="rate of the integral state",
                        tags=[f"dymos.state_rate_source:{sname}",
                              f"dymos.state_units:{uu or 'unitless'}"])
        self.declare_partials(["u", "u_raw", "xi_rate"], self._inputs, rows=ar, cols=ar)
        sgn = 1.0 if p.increase_when == "above" else -1.0
        self._sgn = sgn
        self.declare_partials("error", "y", rows=ar, cols=ar, val=sgn)
        self.declare_partials("error", "y_set", rows=ar, cols=ar, val=-sgn)

    def _eval(self, inputs):
        p = self.options["params"]
        e = self._sgn * (inputs["y"] - inputs["y_set"])
        u_raw = p.bias + p.Kp * e + inputs["xi"]
        if p.Kff != 0.0:
            u_raw = u_raw + p.Kff * inputs["ff"]
        u, du = smooth_clip(u_raw, p.lo, p.hi, p.width)
        rate = p.Ki * e + (u - u_raw) / p.T_track
        return e, u_raw, u, du, rate

    def compute(self, inputs, outputs):
        e, u_raw, u, _, rate = self._eval(inputs)
        outputs["error"] = e
        outputs["u_raw"] = u_raw
        outputs["u"] = u
        outputs["xi_rate"] = rate

    def compute_partials(self, inputs, partials):
        p = self.options["params"]
        _, _, _, du, _ = self._eval(inputs)
        s = self._sgn
        # (input, d error, d u_raw)
        for name, de, draw in (("y", s, p.Kp * s), ("y_set", -s, -p.Kp * s), ("xi", 0.0, 1.0),
                               ("ff", 0.0, p.Kff)):
            if name not in self._inputs:
                continue
            partials["u_raw", name] = draw + 0.0 * du
            partials["u", name] = du * draw
            partials["xi_rate", name] = p.Ki * de + (du - 1.0) * draw / p.T_track


class SetPoints(om.ExplicitComponent):
    """Set points as functions of mission time: constant, or a smooth (tanh) step.

    ``y(t) = y0 + (y1 - y0) 0.5 (1 + tanh((t - t_step)/width))``: C-infinity, so the
    controllers and the collocation never see a jump (docs/numerics.md 3).

    Inputs
    ------
    time : (nn,), s, mission time

    Outputs
    -------
    <name> : (nn,), in the signal's units

    Options
    -------
    num_nodes : int
    signals : dict
        ``{name: (y0, y1, t_step, width, units, desc)}``; ``y1 = y0`` for a constant.
    """

    def initialize(self):
        self.options.declare("num_nodes", types=int, desc="number of time nodes")
        self.options.declare(
            "signals", types=dict, desc="{name: (y0, y1, t_step, width, units, desc)}"
        )

    def setup(self):
        nn = self.options["num_nodes"]
        ar = np.arange(nn)
        self.add_input("time", val=np.zeros(nn), units="s", desc="mission time")
        for name, (y0, y1, _, _, units, desc) in self.options["signals"].items():
            self.add_output(name, val=y0 * np.ones(nn), units=units, desc=desc)
            if y1 != y0:
                self.declare_partials(name, "time", rows=ar, cols=ar)

    def compute(self, inputs, outputs):
        for name, (y0, y1, ts, w, _, _) in self.options["signals"].items():
            st, _ = smooth_step(inputs["time"], ts, w)
            outputs[name] = y0 + (y1 - y0) * st

    def compute_partials(self, inputs, partials):
        for name, (y0, y1, ts, w, _, _) in self.options["signals"].items():
            if y1 != y0:
                _, dst = smooth_step(inputs["time"], ts, w)
                partials[name, "time"] = (y1 - y0) * dst
