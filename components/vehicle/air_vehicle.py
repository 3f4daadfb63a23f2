"""Air vehicle subsystem (AVS): point-mass drag-polar vehicle (docs/model.md §4).

Per node: speed and dynamic pressure from Mach and the atmosphere, climb angle from the
prescribed altitude rate, lift coefficient from the weight, drag coefficient from a
``C_L, Mach -> C_D`` table, thrust required (drag plus climb, optionally plus acceleration)
and the drag exergy destruction rate ``T0 D V / T_amb``.

Segment 1 of the mission starts at Mach 0. Two smooth floors keep every term finite there:
the aerodynamic Mach is floored at ``mach_floor`` (default 0.05) by ``(M^4 + M_f^4)^(1/4)``
(0.02 % above M at M = 0.3, 0.0004 % at M = 0.8), and the lift coefficient is capped
smoothly at ``CL_max``: at speeds too low to fly the wing carries what it can and the
runway the rest, so drag stays the drag of a wing at ``CL_max``.
"""

import numpy as np
import openmdao.api as om

from t2t_mdao.components.constants import G0
from t2t_mdao.components.smooth import smooth_cap, smooth_floor
from t2t_mdao.components.variables import add_shared_input, add_shared_output

#: Exponent of the Mach floor ``(M^p + M_f^p)^(1/p)`` (0.02 % above M at M = 0.3).
MACH_FLOOR_P = 4.0
#: Exponent of the smooth cap of the lift coefficient at ``CL_max``.
CL_CAP_P = 8.0


class FlightCondition(om.ExplicitComponent):
    """True airspeed, dynamic pressure, climb angle and acceleration along the path.

    Inputs
    ------
    mach : (nn,), dimensionless
    mach_rate : (nn,), 1/s
    h_rate : (nn,), m/s, altitude rate
    sos : (nn,), m/s, speed of sound
    dsos_dh : (nn,), 1/s, altitude gradient of the speed of sound
    rho : (nn,), kg/m**3

    Outputs
    -------
    mach_aero : (nn,), dimensionless, Mach number with the smooth floor
    V : (nn,), m/s, true airspeed (with the Mach floor)
    q : (nn,), Pa, dynamic pressure
    gamma : (nn,), rad, flight-path (climb) angle, atan(h_rate / V)
    V_rate : (nn,), m/s**2, dV/dt = a dM/dt + M (da/dh) h_rate

    Options
    -------
    num_nodes : int
    mach_floor : float
    """

    def initialize(self):
        self.options.declare("num_nodes", types=int, desc="number of time nodes")
        self.options.declare("mach_floor", default=0.05, types=float,
                             desc="smooth lower bound of the aerodynamic Mach number")

    def setup(self):
        nn = self.options["num_nodes"]
        ar = np.arange(nn)
        # (name, start value[, units, description]): without units and description, a
        # shared variable of the flight condition (components/variables.py)
        for name, val, *own in (
            ("mach", 0.5),
            ("mach_rate", 0.0, "1/s", "rate of change of Mach"),
            ("h_rate", 0.0, "m/s", "altitude rate"),
            ("sos", 300.0, "m/s", "speed of sound"),
            ("dsos_dh", 0.0, "1/s", "altitude gradient of speed of sound"),
            ("rho", 1.0),
        ):
            if own:
                self.add_input(name, val=val * np.ones(nn), units=own[0], desc=own[1])
            else:
                add_shared_input(self, name, val=val * np.ones(nn))
        self.add_output("mach_aero", val=0.5 * np.ones(nn),
                        desc="aerodynamic Mach number (smoothly floored)")
        add_shared_output(self, "V", val=150.0 * np.ones(nn))
        self.add_output("q", val=1e4 * np.ones(nn), units="Pa", desc="dynamic pressure")
        self.add_output("gamma", val=np.zeros(nn), units="rad", desc="flight-path angle")
        self.add_output("V_rate", val=np.zeros(nn), units="m/s**2", desc="rate of change of V")
        self.declare_partials("mach_aero", "mach", rows=ar, cols=ar)
        self.declare_partials("V", ["mach", "sos"], rows=ar, cols=ar)
        self.declare_partials("q", ["mach", "sos", "rho"], rows=ar, cols=ar)
        self.declare_partials("gamma", ["mach", "sos", "h_rate"], rows=ar, cols=ar)
        self.declare_partials("V_rate", ["mach", "mach_rate", "sos", "dsos_dh", "h_rate"],
                              rows=ar, cols=ar)

    def compute(self, inputs, outputs):
        m_eff, _ = smooth_floor(inputs["mach"], self.options["mach_floor"], MACH_FLOOR_P)
        V = m_eff * inputs["sos"]
        outputs["mach_aero"] = m_eff
        outputs["V"] = V
        outputs["q"] = 0.5 * inputs["rho"] * V**2
        outputs["gamma"] = np.arctan(inputs["h_rate"] / V)  # V > 0 (Mach floor)
        outputs["V_rate"] = (inputs["sos"] * inputs["mach_rate"]
                             + inputs["mach"] * inputs["dsos_dh"] * inputs["h_rate"])

    def compute_partials(self, inputs, partials):
        m_eff, dm = smooth_floor(inputs["mach"], self.options["mach_floor"], MACH_FLOOR_P)
        a, rho, hr = inputs["sos"], inputs["rho"], inputs["h_rate"]
        V = m_eff * a
        partials["mach_aero", "mach"] = dm
        partials["V", "mach"] = dm * a
        partials["V", "sos"] = m_eff
        partials["q", "mach"] = rho * V * dm * a
        partials["q", "sos"] = rho * V * m_eff
        partials["q", "rho"] = 0.5 * V**2
        den = V**2 + hr**2
        dg_dV = -hr / den
        partials["gamma", "mach"] = dg_dV * dm * a
        partials["gamma", "sos"] = dg_dV * m_eff
        partials["gamma", "h_rate"] = V / den
        partials["V_rate", "mach"] = inputs["dsos_dh"] * hr
        partials["V_rate", "mach_rate"] = a
        partials["V_rate", "sos"] = inputs["mach_rate"]
        partials["V_rate", "dsos_dh"] = inputs["mach"] * hr
        partials["V_rate", "h_rate"] = inputs["mach"] * inputs["dsos_dh"]


class VehicleMass(om.ExplicitComponent):
    """Vehicle mass ``m = m_empty_payload + m_fuel + m_hx`` (spec section 3).

    Inputs
    ------
    m_fuel : (nn,), kg, fuel in the tanks (state)
    m_empty_payload : scalar, kg (static)
    m_hx : scalar, kg, total mass of the six heat exchangers (static)

    Outputs
    -------
    mass : (nn,), kg
    """

    def initialize(self):
        self.options.declare("num_nodes", types=int, desc="number of time nodes")

    def setup(self):
        nn = self.options["num_nodes"]
        ar = np.arange(nn)
        self.add_input("m_fuel", val=2e4 * np.ones(nn), units="kg", desc="fuel mass in the tanks")
        self.add_input("m_empty_payload", val=9e4, units="kg", desc="empty plus payload mass",
                       tags=["dymos.static_target"])
        self.add_input("m_hx", val=0.0, units="kg", desc="total heat-exchanger mass",
                       tags=["dymos.static_target"])
        self.add_output("mass", val=1e5 * np.ones(nn), units="kg", desc="vehicle mass")
        self.declare_partials("mass", "m_fuel", rows=ar, cols=ar, val=1.0)
        self.declare_partials("mass", ["m_empty_payload", "m_hx"], rows=ar,
                              cols=np.zeros(nn, dtype=int), val=1.0)

    def compute(self, inputs, outputs):
        outputs["mass"] = inputs["m_fuel"] + inputs["m_empty_payload"] + inputs["m_hx"]


class LiftCoefficient(om.ExplicitComponent):
    """Lift coefficient ``C_L = m g cos(gamma) / (q S)``, capped smoothly at ``CL_max``.

    Inputs
    ------
    mass : (nn,), kg
    q : (nn,), Pa
    gamma : (nn,), rad
    S_ref : scalar, m**2 (static)

    Outputs
    -------
    CL : (nn,), dimensionless
    CL_required : (nn,), dimensionless, before the cap (above CL_max the runway carries the rest)

    Options
    -------
    num_nodes : int
    CL_max : float
    """

    def initialize(self):
        self.options.declare("num_nodes", types=int, desc="number of time nodes")
        self.options.declare("CL_max", default=1.0, types=float, desc="maximum lift coefficient")

    def setup(self):
        nn = self.options["num_nodes"]
        ar = np.arange(nn)
        self.add_input("mass", val=1e5 * np.ones(nn), units="kg", desc="vehicle mass")
        self.add_input("q", val=1e4 * np.ones(nn), units="Pa", desc="dynamic pressure")
        self.add_input("gamma", val=np.zeros(nn), units="rad", desc="flight-path angle")
        self.add_input("S_ref", val=478.0, units="m**2", desc="reference wing area",
                       tags=["dymos.static_target"])
        self.add_output("CL", val=0.2 * np.ones(nn), desc="lift coefficient (capped)")
        self.add_output(
            "CL_required", val=0.2 * np.ones(nn), desc="lift coefficient for 1 g flight"
        )
        for out in ("CL", "CL_required"):
            self.declare_partials(out, ["mass", "q", "gamma"], rows=ar, cols=ar)
            self.declare_partials(out, "S_ref", rows=ar, cols=np.zeros(nn, dtype=int))

    def _eval(self, inputs):
        m, q, g, S = inputs["mass"], inputs["q"], inputs["gamma"], inputs["S_ref"]
        cl = m * G0 * np.cos(g) / (q * S)
        cap = self.options["CL_max"]
        val, dval, _ = smooth_cap(cl, cap, CL_CAP_P)
        return cl, val, dval

    def compute(self, inputs, outputs):
        cl, val, _ = self._eval(inputs)
        outputs["CL_required"] = cl
        outputs["CL"] = val

    def compute_partials(self, inputs, partials):
        m, q, g, S = inputs["mass"], inputs["q"], inputs["gamma"], inputs["S_ref"]
        cl, _, dval = self._eval(inputs)
        d = {"mass": cl / m, "q": -cl / q, "gamma": -m * G0 * np.sin(g) / (q * S), "S_ref": -cl / S}
        for name, v in d.items():
            partials["CL_required", name] = v
            partials["CL", name] = dval * v


class ThrustRequired(om.ExplicitComponent):
    """Drag and thrust required: ``D = C_D q S``, ``T_req = D + m g sin(gamma) [+ m dV/dt]``.

    Inputs
    ------
    CD : (nn,), dimensionless
    q, mass, gamma, V_rate : (nn,), Pa, kg, rad, m/s**2
    S_ref : scalar, m**2 (static)

    Outputs
    -------
    drag : (nn,), N, aerodynamic drag
    thrust_required : (nn,), N, installed (all engines)

    Options
    -------
    num_nodes : int
    acceleration_term : bool
        Include ``m dV/dt`` (the master flight equation's acceleration term).
    systems_drag : bool
        Add the input ``drag_systems`` (N): momentum drag of air the thermal systems take
        on board (ram air), which the engines must also overcome.
    """

    def initialize(self):
        self.options.declare("num_nodes", types=int, desc="number of time nodes")
        self.options.declare("acceleration_term", default=False, types=bool,
                             desc="add m dV/dt to the thrust requirement")
        self.options.declare("systems_drag", default=False, types=bool,
                             desc="add the drag of the thermal systems' ram air")

    def setup(self):
        nn = self.options["num_nodes"]
        ar = np.arange(nn)
        if self.options["systems_drag"]:
            add_shared_input(self, "drag_systems", val=np.zeros(nn))
            self.declare_partials("thrust_required", "drag_systems", rows=ar, cols=ar, val=1.0)
        self.add_input("CD", val=0.02 * np.ones(nn), desc="drag coefficient")
        self.add_input("q", val=1e4 * np.ones(nn), units="Pa", desc="dynamic pressure")
        self.add_input("mass", val=1e5 * np.ones(nn), units="kg", desc="vehicle mass")
        self.add_input("gamma", val=np.zeros(nn), units="rad", desc="flight-path angle")
        self.add_input("V_rate", val=np.zeros(nn), units="m/s**2", desc="rate of change of V")
        self.add_input("S_ref", val=478.0, units="m**2", desc="reference wing area",
                       tags=["dymos.static_target"])
        self.add_output("drag", val=1e5 * np.ones(nn), units="N", desc="aerodynamic drag")
        add_shared_output(self, "thrust_required", val=1e5 * np.ones(nn))
        zc = np.zeros(nn, dtype=int)
        self.declare_partials("drag", ["CD", "q"], rows=ar, cols=ar)
        self.declare_partials("drag", "S_ref", rows=ar, cols=zc)
        vars_ = ["CD", "q", "mass", "gamma"] + (
            ["V_rate"] if self.options["acceleration_term"] else []
        )
        self.declare_partials("thrust_required", vars_, rows=ar, cols=ar)
        self.declare_partials("thrust_required", "S_ref", rows=ar, cols=zc)

    def compute(self, inputs, outputs):
        D = inputs["CD"] * inputs["q"] * inputs["S_ref"]
        outputs["drag"] = D
        T = D + inputs["mass"] * G0 * np.sin(inputs["gamma"])
        if self.options["acceleration_term"]:
            T = T + inputs["mass"] * inputs["V_rate"]
        if self.options["systems_drag"]:
            T = T + inputs["drag_systems"]
        outputs["thrust_required"] = T

    def compute_partials(self, inputs, partials):
        CD, q, S, m, g = (inputs[n] for n in ("CD", "q", "S_ref", "mass", "gamma"))
        partials["drag", "CD"] = q * S
        partials["drag", "q"] = CD * S
        partials["drag", "S_ref"] = CD * q
        partials["thrust_required", "CD"] = q * S
        partials["thrust_required", "q"] = CD * S
        partials["thrust_required", "S_ref"] = CD * q
        dm = G0 * np.sin(g)
        if self.options["acceleration_term"]:
            dm = dm + inputs["V_rate"]
            partials["thrust_required", "V_rate"] = m
        partials["thrust_required", "mass"] = dm
        partials["thrust_required", "gamma"] = m * G0 * np.cos(g)


class DragExergyDestruction(om.ExplicitComponent):
    """Exergy destroyed by drag: ``Xdot = T0 D V / T_amb`` (spec section 3).

    Inputs
    ------
    drag, V, T_amb, T0 : (nn,), N, m/s, K, K

    Outputs
    -------
    Xdot_des : (nn,), W
    """

    def initialize(self):
        self.options.declare("num_nodes", types=int, desc="number of time nodes")

    def setup(self):
        nn = self.options["num_nodes"]
        ar = np.arange(nn)
        self.add_input("drag", val=np.ones(nn), units="N", desc="aerodynamic drag")
        add_shared_input(self, "V", val=np.ones(nn))
        add_shared_input(self, "T_amb", val=288.15 * np.ones(nn))
        add_shared_input(self, "T0", val=288.15 * np.ones(nn))
        self.add_output("Xdot_des", val=np.ones(nn), units="W",
                        desc="exergy destruction rate of the drag")
        self.declare_partials("Xdot_des", ["drag", "V", "T_amb", "T0"], rows=ar, cols=ar)

    def compute(self, inputs, outputs):
        outputs["Xdot_des"] = inputs["T0"] * inputs["drag"] * inputs["V"] / inputs["T_amb"]

    def compute_partials(self, inputs, partials):
        D, V, Ta, T0 = (inputs[n] for n in ("drag", "V", "T_amb", "T0"))
        partials["Xdot_des", "drag"] = T0 * V / Ta
        partials["Xdot_des", "V"] = T0 * D / Ta
        partials["Xdot_des", "T0"] = D * V / Ta
        partials["Xdot_des", "T_amb"] = -T0 * D * V / Ta**2


def drag_polar_component(num_nodes, mach, cl, cd, method="akima"):
    """``C_D(Mach, C_L)`` table as a smooth ``om.MetaModelStructuredComp``.

    Parameters
    ----------
    num_nodes : int
    mach, cl : 1-D arrays, the table's grid
    cd : (len(mach), len(cl)) array
    method : str
        Interpolation method (``'akima'``: C1-smooth, with analytic derivatives).
    """
    comp = om.MetaModelStructuredComp(method=method, vec_size=num_nodes, extrapolate=True)
    comp.add_input("mach", val=0.5 * np.ones(num_nodes), training_data=mach,
                   desc="aerodynamic Mach number")
    comp.add_input("CL", val=0.2 * np.ones(num_nodes), training_data=cl, desc="lift coefficient")
    comp.add_output("CD", val=0.02 * np.ones(num_nodes), training_data=cd, desc="drag coefficient")
    return comp


class AirVehicle(om.Group):
    """The AVS at every node: flight condition, mass, lift, drag polar, thrust required, exergy.

    Promoted inputs: mach, mach_rate, h_rate, sos, dsos_dh, rho, T_amb, T0, m_fuel,
    m_empty_payload, m_hx, S_ref (and drag_systems with ``systems_drag``). Promoted outputs:
    V, q, gamma, V_rate, mass, CL, CL_required, CD, drag, thrust_required, Xdot_des_AVS.

    Options
    -------
    num_nodes : int
    polar : dict with keys mach, cl, cd (the table)
    CL_max, mach_floor : float
    acceleration_term, systems_drag : bool
    """

    def initialize(self):
        self.options.declare("num_nodes", types=int, desc="number of time nodes")
        self.options.declare("polar", types=dict, desc="drag table {'mach', 'cl', 'cd'}")
        self.options.declare("CL_max", default=1.0, types=float, desc="maximum lift coefficient")
        self.options.declare("mach_floor", default=0.05, types=float, desc="aerodynamic Mach floor")
        self.options.declare("acceleration_term", default=False, types=bool,
                             desc="add m dV/dt to the thrust requirement")
        self.options.declare("systems_drag", default=False, types=bool,
                             desc="add the thermal systems' ram-air drag (input drag_systems)")

    def setup(self):
        nn = self.options["num_nodes"]
        polar = self.options["polar"]
        self.add_subsystem("flight", FlightCondition(num_nodes=nn,
                                                     mach_floor=self.options["mach_floor"]),
                           promotes=["*"])
        self.add_subsystem("weight", VehicleMass(num_nodes=nn), promotes=["*"])
        self.add_subsystem("lift", LiftCoefficient(num_nodes=nn, CL_max=self.options["CL_max"]),
                           promotes=["*"])
        self.add_subsystem(
            "polar",
            drag_polar_component(nn, polar["mach"], polar["cl"], polar["cd"]),
            promotes_inputs=[("mach", "mach_aero"), "CL"],
            promotes_outputs=["CD"],
        )
        self.add_subsystem("thrust", ThrustRequired(
            num_nodes=nn, acceleration_term=self.options["acceleration_term"],
            systems_drag=self.options["systems_drag"]), promotes=["*"])
        self.add_subsystem("exergy", DragExergyDestruction(num_nodes=nn),
                           promotes_inputs=["*"], promotes_outputs=[("Xdot_des", "Xdot_des_AVS")])
