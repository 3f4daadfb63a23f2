"""Total-vehicle exergy balance (Riggins) and the exergy-destruction bookkeeping (docs/model.md §8).

For the vehicle flying the prescribed trajectory (Riggins, Camberos and Moorhouse),

    F_x u = mdot_f (H* + u^2 / 2) - T_amb (S_irr,vehicle + S_wake + S_tanks)

where ``F_x u`` is the mechanical power the net force puts into the vehicle's potential (and,
with the acceleration term of the flight equation, kinetic) energy: ``m g dh/dt
[+ m V dV/dt]``, the same physics as the thrust requirement of the air vehicle. Everything
the fuel's exergy does not turn into mechanical energy ends as entropy of the atmosphere at
its local temperature: the vehicle's total entropy generation (vehicle, wake and tanks) is
``S_gen,vehicle = (Xdot_fuel - P_mech) / T_amb``, and its exergy destruction against the dead
state ``T0`` (local ambient or fixed) is ``T0 S_gen,vehicle``, like every subsystem's
``T0 S_gen``. What the subsystem models do not account for is the wake and the unmodelled
losses.
"""

import numpy as np
import openmdao.api as om

from t2t_mdao.components.constants import G0
from t2t_mdao.components.variables import add_shared_input

#: Subsystems whose destruction rates are summed (promoted input names Xdot_des_<name>).
SUBSYSTEMS = ("PS", "AVS", "APTMS", "FTMS")


class SubsystemExergyDestruction(om.ExplicitComponent):
    """Entropy generation and exergy destruction of one subsystem: the sum of its parts.

    ``Sgen_<name> = sum_k Sgen_k`` and ``Xdot_des_<name> = T0 Sgen_<name>``.

    Inputs
    ------
    T0 : (nn,), K, dead-state temperature
    <term> : (nn,), W/K, for every name in ``terms``

    Outputs
    -------
    Sgen_<name> : (nn,), W/K
    Xdot_des_<name> : (nn,), W

    Options
    -------
    num_nodes : int
    name : str, the subsystem (output names)
    terms : dict, input name -> description of the entropy generation it carries
    """

    def initialize(self):
        self.options.declare("num_nodes", types=int, desc="number of time nodes")
        self.options.declare("name", types=str, desc="subsystem name")
        self.options.declare("terms", types=dict, desc="input name -> description (W/K)")

    def setup(self):
        nn, name = self.options["num_nodes"], self.options["name"]
        ar = np.arange(nn)
        add_shared_input(self, "T0", val=288.15 * np.ones(nn))
        for term, desc in self.options["terms"].items():
            self.add_input(term, val=np.zeros(nn), units="W/K", desc=desc)
        self.add_output(f"Sgen_{name}", val=np.zeros(nn), units="W/K", ref=1e3,
                        desc=f"entropy generation rate of the {name}")
        self.add_output(f"Xdot_des_{name}", val=np.zeros(nn), units="W", ref=1e6,
                        desc=f"exergy destruction rate of the {name}, T0 Sgen")
        terms = list(self.options["terms"])
        self.declare_partials(f"Sgen_{name}", terms, rows=ar, cols=ar, val=1.0)
        self.declare_partials(f"Xdot_des_{name}", terms + ["T0"], rows=ar, cols=ar)

    def compute(self, inputs, outputs):
        name = self.options["name"]
        s = sum((inputs[t] for t in self.options["terms"]), np.zeros(self.options["num_nodes"]))
        outputs[f"Sgen_{name}"] = s
        outputs[f"Xdot_des_{name}"] = inputs["T0"] * s

    def compute_partials(self, inputs, partials):
        name = self.options["name"]
        out = f"Xdot_des_{name}"
        s = sum((inputs[t] for t in self.options["terms"]), np.zeros(self.options["num_nodes"]))
        for t in self.options["terms"]:
            partials[out, t] = inputs["T0"]
        partials[out, "T0"] = s


class VehicleExergyBalance(om.ExplicitComponent):
    """Fuel exergy flow, mechanical power and total exergy destruction of the vehicle.

    Inputs
    ------
    W_fuel_engines, W_fuel_ipp : (nn,), kg/s
    H_star : (nn,), J/kg, fuel flow exergy
    V, V_rate, h_rate : (nn,), m/s, m/s**2, m/s
    mass : (nn,), kg
    T_amb, T0 : (nn,), K, ambient and dead-state temperatures
    Xdot_des_<sub> : (nn,), W, for sub in PS, AVS, APTMS, FTMS

    Outputs
    -------
    Xdot_fuel : (nn,), W, mdot_f (H* + V^2/2)
    P_mech : (nn,), W, m (g dh/dt [+ V dV/dt])
    S_gen_vehicle : (nn,), W/K, (Xdot_fuel - P_mech) / T_amb
    Xdot_des_total : (nn,), W, T0 S_gen_vehicle
    Xdot_des_subsystems : (nn,), W, sum of the subsystem rates
    Xdot_des_wake_unmodelled : (nn,), W, total - subsystems

    Options
    -------
    num_nodes : int
    acceleration_term : bool, count m V dV/dt in the mechanical power (as in the thrust
        requirement)
    """

    def initialize(self):
        self.options.declare("num_nodes", types=int, desc="number of time nodes")
        self.options.declare("acceleration_term", default=False, types=bool,
                             desc="count m V dV/dt in the mechanical power")

    def setup(self):
        nn = self.options["num_nodes"]
        ar = np.arange(nn)
        # (name, start value[, units, description]): without units and description, a
        # shared variable (components/variables.py)
        ins = [("W_fuel_engines", 1.0), ("W_fuel_ipp", 0.0),
               ("H_star", 4.32e7, "J/kg", "fuel flow exergy"), ("V", 200.0),
               ("V_rate", 0.0, "m/s**2", "rate of change of airspeed"),
               ("h_rate", 0.0, "m/s", "altitude rate"), ("mass", 1e5, "kg", "vehicle mass"),
               ("T_amb", 288.15), ("T0", 288.15)]
        ins += [(f"Xdot_des_{s}", 0.0, "W", f"exergy destruction rate of the {s}")
                for s in SUBSYSTEMS]
        for name, val, *own in ins:
            if own:
                self.add_input(name, val=val * np.ones(nn), units=own[0], desc=own[1])
            else:
                add_shared_input(self, name, val=val * np.ones(nn))
        for name, units, ref, desc in (
                ("Xdot_fuel", "W", 1e7, "fuel exergy flow mdot (H* + V^2/2)"),
                ("P_mech", "W", 1e7, "mechanical power m (g dh/dt [+ V dV/dt])"),
                ("S_gen_vehicle", "W/K", 1e5, "total entropy generation rate (vehicle + wake)"),
                ("Xdot_des_total", "W", 1e7, "total exergy destruction rate (vehicle + wake)"),
                ("Xdot_des_subsystems", "W", 1e7, "sum of the subsystem destruction rates"),
                ("Xdot_des_wake_unmodelled", "W", 1e7, "wake and unmodelled destruction rate")):
            self.add_output(name, val=np.ones(nn), units=units, ref=ref, desc=desc)
        self._fuel = ["W_fuel_engines", "W_fuel_ipp", "H_star", "V"]
        self._mech = ["mass", "h_rate"] + (["V", "V_rate"] if self.options["acceleration_term"]
                                           else [])
        both = sorted(set(self._fuel + self._mech))
        subs = [f"Xdot_des_{s}" for s in SUBSYSTEMS]
        self.declare_partials("Xdot_fuel", self._fuel, rows=ar, cols=ar)
        self.declare_partials("P_mech", self._mech, rows=ar, cols=ar)
        self.declare_partials("S_gen_vehicle", both + ["T_amb"], rows=ar, cols=ar)
        for out in ("Xdot_des_total", "Xdot_des_wake_unmodelled"):
            self.declare_partials(out, both + ["T_amb", "T0"], rows=ar, cols=ar)
        self.declare_partials("Xdot_des_subsystems", subs, rows=ar, cols=ar, val=1.0)
        self.declare_partials("Xdot_des_wake_unmodelled", subs, rows=ar, cols=ar, val=-1.0)

    def _terms(self, inputs):
        mf = inputs["W_fuel_engines"] + inputs["W_fuel_ipp"]
        H, V = inputs["H_star"], inputs["V"]
        m, hr = inputs["mass"], inputs["h_rate"]
        xf = mf * (H + 0.5 * V**2)
        spec = G0 * hr
        d_mech = {"mass": spec, "h_rate": m * G0}
        if self.options["acceleration_term"]:
            spec = spec + V * inputs["V_rate"]
            d_mech = {"mass": spec, "h_rate": m * G0, "V": m * inputs["V_rate"], "V_rate": m * V}
        d_fuel = {"W_fuel_engines": H + 0.5 * V**2, "W_fuel_ipp": H + 0.5 * V**2,
                  "H_star": mf, "V": mf * V}
        return xf, m * spec, d_fuel, d_mech

    def compute(self, inputs, outputs):
        xf, pm, _, _ = self._terms(inputs)
        Ta, T0 = inputs["T_amb"], inputs["T0"]
        subs = sum(inputs[f"Xdot_des_{s}"] for s in SUBSYSTEMS)
        outputs["Xdot_fuel"] = xf
        outputs["P_mech"] = pm
        outputs["S_gen_vehicle"] = (xf - pm) / Ta
        outputs["Xdot_des_total"] = T0 / Ta * (xf - pm)
        outputs["Xdot_des_subsystems"] = subs
        outputs["Xdot_des_wake_unmodelled"] = T0 / Ta * (xf - pm) - subs

    def compute_partials(self, inputs, partials):
        xf, pm, d_fuel, d_mech = self._terms(inputs)
        Ta, T0 = inputs["T_amb"], inputs["T0"]
        for k, v in d_fuel.items():
            partials["Xdot_fuel", k] = v
        for k, v in d_mech.items():
            partials["P_mech", k] = v
        for k in set(d_fuel) | set(d_mech):
            d = d_fuel.get(k, 0.0) - d_mech.get(k, 0.0)
            partials["S_gen_vehicle", k] = d / Ta
            partials["Xdot_des_total", k] = T0 / Ta * d
            partials["Xdot_des_wake_unmodelled", k] = T0 / Ta * d
        partials["S_gen_vehicle", "T_amb"] = -(xf - pm) / Ta**2
        for out in ("Xdot_des_total", "Xdot_des_wake_unmodelled"):
            partials[out, "T_amb"] = -T0 * (xf - pm) / Ta**2
            partials[out, "T0"] = (xf - pm) / Ta
