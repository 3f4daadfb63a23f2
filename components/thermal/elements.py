"""Generic thermal components shared by the APTMS and the FTMS.

One class per kind of physics, reused wherever the physics is the same:

* :class:`HxPort` - the connection point of one heat exchanger (packs inlet states for the
  exchanger model, unpacks its outlet temperatures and pressure drops);
* :class:`LiquidReservoir` - a well-mixed thermal mass in a liquid loop (the three PAO loops);
* :class:`HeatLoad` - a stream picking up heat loads (LCA, PTMSC/ICC, bearings, fuel loads);
* :class:`StreamMixer` - adiabatic mixing of two streams of one medium (mixing valves,
  exchanger bypasses);
* :class:`AirCooledMass` - a thermal mass cooled by a supply airflow (cockpit, ACA);
* :class:`AeroHeating` - heat through the canopy/skin from the boundary layer;
* :class:`RamAir` - total temperature and recovered pressure of ram air.

Energy is booked with enthalpies (``h(T)`` of :mod:`~t2t_mdao.components.properties.media`),
so every first-law balance
closes to round-off; every component that dissipates or mixes outputs its entropy generation
rate ``Sgen`` (W/K, >= 0) for the exergy analysis.
"""

import numpy as np
import openmdao.api as om

from t2t_mdao.components.constants import COLD, DEFAULT_RAM_RECOVERY, HOT
from t2t_mdao.components.properties.fluids import get_fluid
from t2t_mdao.components.properties.media import get_medium
from t2t_mdao.components.variables import SHARED_VARIABLES, add_shared_input, add_shared_output

#: Lower bound of the flows handed to an exchanger, kg/s (solver iterates only).
MDOT_MIN = 1.0e-4


def _nodes(comp):
    nn = comp.options["num_nodes"]
    return nn, np.arange(nn)


class HxPort(om.ExplicitComponent):
    """Connection point of one two-stream heat exchanger (side 0 cold, side 1 hot).

    Inputs
    ------
    T_cold_in, T_hot_in : (nn,), K, inlet temperatures (from the subsystem)
    mdot_cold, mdot_hot : (nn,), kg/s
    P_cold_in, P_hot_in : (nn,), Pa
    T_out : (nn, 2), K, outlet temperatures [cold, hot] (from the exchanger model)
    dP : (nn, 2), Pa, pressure drops [cold, hot] (from the exchanger model; option)

    Outputs
    -------
    T_in, mdot, P_in : (nn, 2), K, kg/s, Pa, to the exchanger model
    T_cold_out, T_hot_out : (nn,), K, to the subsystem
    P_cold_out, P_hot_out : (nn,), Pa, outlet pressures (option with_dP)
    """

    def initialize(self):
        self.options.declare("num_nodes", types=int, desc="number of time nodes")
        self.options.declare("with_dP", types=bool, default=False,
                             desc="take the pressure drops and give the outlet pressures")
        self.options.declare("T_guess", default=(280.0, 320.0), desc="initial [cold, hot] K")

    def setup(self):
        nn, ar = _nodes(self)
        tc, th = self.options["T_guess"]
        guess = np.tile([tc, th], (nn, 1))
        for side, T0 in (("cold", tc), ("hot", th)):
            self.add_input(f"T_{side}_in", val=T0 * np.ones(nn), units="K",
                           desc=f"{side}-side inlet temperature")
            self.add_input(f"mdot_{side}", val=np.ones(nn), units="kg/s", desc=f"{side}-side flow")
            self.add_input(f"P_{side}_in", val=1e5 * np.ones(nn), units="Pa",
                           desc=f"{side}-side inlet pressure")
        self.add_input("T_out", val=guess, units="K", desc="outlet temperatures [cold, hot]")
        self.add_output("T_in", val=guess, units="K", desc="inlet temperatures [cold, hot]")
        # the lower bound keeps a solver iterate from handing the exchanger a reversed flow
        self.add_output("mdot", val=np.ones((nn, 2)), units="kg/s", lower=MDOT_MIN,
                        desc="flows [cold, hot]")
        self.add_output("P_in", val=1e5 * np.ones((nn, 2)), units="Pa",
                        desc="inlet pressures [cold, hot]")
        for side, idx, T0 in (("cold", COLD, tc), ("hot", HOT, th)):
            cols2 = 2 * ar + idx
            self.add_output(f"T_{side}_out", val=T0 * np.ones(nn), units="K",
                            desc=f"{side}-side outlet temperature")
            self.declare_partials("T_in", f"T_{side}_in", rows=cols2, cols=ar, val=1.0)
            self.declare_partials("mdot", f"mdot_{side}", rows=cols2, cols=ar, val=1.0)
            self.declare_partials("P_in", f"P_{side}_in", rows=cols2, cols=ar, val=1.0)
            self.declare_partials(f"T_{side}_out", "T_out", rows=ar, cols=cols2, val=1.0)
        if self.options["with_dP"]:
            self.add_input("dP", val=np.zeros((nn, 2)), units="Pa",
                           desc="pressure drops [cold, hot]")
            for side, idx in (("cold", COLD), ("hot", HOT)):
                self.add_output(f"P_{side}_out", val=1e5 * np.ones(nn), units="Pa",
                                desc=f"{side}-side outlet pressure")
                self.declare_partials(f"P_{side}_out", f"P_{side}_in", rows=ar, cols=ar, val=1.0)
                self.declare_partials(f"P_{side}_out", "dP", rows=ar, cols=2 * ar + idx, val=-1.0)

    def compute(self, inputs, outputs):
        for side, idx in (("cold", COLD), ("hot", HOT)):
            outputs["T_in"][:, idx] = inputs[f"T_{side}_in"]
            outputs["mdot"][:, idx] = inputs[f"mdot_{side}"]
            outputs["P_in"][:, idx] = inputs[f"P_{side}_in"]
            outputs[f"T_{side}_out"] = inputs["T_out"][:, idx]
            if self.options["with_dP"]:
                outputs[f"P_{side}_out"] = inputs[f"P_{side}_in"] - inputs["dP"][:, idx]


class LiquidReservoir(om.ExplicitComponent):
    """Well-mixed thermal mass of a liquid loop: ``(m c_p(T) + C_m) dT/dt = mdot (h_in - h(T))``.

    The outlet temperature is the state ``T``. Entropy generation of the mixing and storage,
    ``Sgen = mdot [(h_in - h)/T + s(T) - s_in] >= 0``.

    Inputs
    ------
    T : (nn,), K, reservoir temperature (state)
    mdot : (nn,), kg/s, loop flow
    T_in : (nn,), K, return temperature

    Outputs
    -------
    T_rate : (nn,), K/s
    Sgen : (nn,), W/K

    Options
    -------
    num_nodes, fluid ('pao' or 'jp8'), mass (kg of liquid), metal_heat_capacity (J/K),
    state_name (dymos tag)
    """

    def initialize(self):
        self.options.declare("num_nodes", types=int, desc="number of time nodes")
        self.options.declare("fluid", default="pao", values=("pao", "jp8"), desc="loop liquid")
        self.options.declare("mass", types=float, desc="liquid mass, kg")
        self.options.declare("metal_heat_capacity", types=float, default=0.0,
                             desc="heat capacity of the wetted metal, J/K")
        self.options.declare("state_name", types=str, default="T", desc="state name for dymos")

    def setup(self):
        nn, ar = _nodes(self)
        self._m = get_medium(self.options["fluid"])
        self.add_input("T", val=300.0 * np.ones(nn), units="K", desc="reservoir temperature")
        self.add_input("mdot", val=np.ones(nn), units="kg/s", desc="loop flow")
        self.add_input("T_in", val=300.0 * np.ones(nn), units="K", desc="return temperature")
        self.add_output("T_rate", val=np.zeros(nn), units="K/s", desc="reservoir temperature rate",
                        tags=[f"dymos.state_rate_source:{self.options['state_name']}",
                              "dymos.state_units:K"])
        self.add_output("Sgen", val=np.zeros(nn), units="W/K", desc="entropy generation rate")
        self.declare_partials(["T_rate", "Sgen"], ["T", "mdot", "T_in"], rows=ar, cols=ar)

    def _eval(self, inputs):
        m = self._m
        T, W, Ti = inputs["T"], inputs["mdot"], inputs["T_in"]
        h, cp = m.h(T)
        hi, cpi = m.h(Ti)
        s, _ = m.s0(T)
        si, _ = m.s0(Ti)
        C = self.options["mass"] * cp + self.options["metal_heat_capacity"]
        q = W * (hi - h)
        return T, W, Ti, h, cp, hi, cpi, s, si, C, q

    def compute(self, inputs, outputs):
        T, W, Ti, h, cp, hi, cpi, s, si, C, q = self._eval(inputs)
        outputs["T_rate"] = q / C
        outputs["Sgen"] = q / T + W * (s - si)

    def compute_partials(self, inputs, partials):
        T, W, Ti, h, cp, hi, cpi, s, si, C, q = self._eval(inputs)
        dC = self.options["mass"] * self._m.dcp(T)
        partials["T_rate", "T"] = (-W * cp * C - q * dC) / C**2
        partials["T_rate", "T_in"] = W * cpi / C
        partials["T_rate", "mdot"] = (hi - h) / C
        partials["Sgen", "T"] = -q / T**2
        partials["Sgen", "T_in"] = W * cpi * (1.0 / T - 1.0 / Ti)
        partials["Sgen", "mdot"] = (hi - h) / T + s - si


class HeatLoad(om.ExplicitComponent):
    """A stream picking up heat loads at constant pressure: ``h_out = h_in + sum(Q)/mdot``.

    The loads are dissipated electrical or mechanical power, so all the entropy the stream
    gains is generated: ``Sgen = mdot (s_out - s_in)``.

    Inputs
    ------
    mdot : (nn,), kg/s
    T_in : (nn,), K
    <load> : (nn,), W, one input per name in ``loads``

    Outputs
    -------
    T_out : (nn,), K
    Q_total : (nn,), W
    Sgen : (nn,), W/K

    Options
    -------
    num_nodes, medium ('pao', 'jp8', 'air'), loads (tuple of input names)
    """

    def initialize(self):
        self.options.declare("num_nodes", types=int, desc="number of time nodes")
        self.options.declare("medium", default="pao", desc="medium of the stream")
        self.options.declare("loads", types=tuple, default=("Q",), desc="names of the heat inputs")

    def setup(self):
        nn, ar = _nodes(self)
        self._m = get_medium(self.options["medium"])
        self.add_input("mdot", val=np.ones(nn), units="kg/s", desc="stream flow")
        self.add_input("T_in", val=300.0 * np.ones(nn), units="K", desc="inlet temperature")
        for name in self.options["loads"]:
            if name in SHARED_VARIABLES:  # a load from another subsystem (Q_bearing ...)
                add_shared_input(self, name, val=np.zeros(nn))
            else:
                self.add_input(name, val=np.zeros(nn), units="W", desc=f"heat load {name}")
        self.add_output("T_out", val=300.0 * np.ones(nn), units="K", desc="outlet temperature")
        self.add_output("Q_total", val=np.zeros(nn), units="W", desc="sum of the heat loads")
        self.add_output("Sgen", val=np.zeros(nn), units="W/K", desc="entropy generation rate")
        loads = list(self.options["loads"])
        self.declare_partials(["T_out", "Sgen"], ["mdot", "T_in"] + loads, rows=ar, cols=ar)
        self.declare_partials("Q_total", loads, rows=ar, cols=ar, val=1.0)

    def _eval(self, inputs):
        m = self._m
        W, Ti = inputs["mdot"], inputs["T_in"]
        Q = sum(inputs[n] for n in self.options["loads"])
        hi, cpi = m.h(Ti)
        To = m.T_from_h(hi + Q / W, Ti)
        _, cpo = m.h(To)
        so, _ = m.s0(To)
        si, _ = m.s0(Ti)
        return W, Ti, Q, cpi, To, cpo, so, si

    def compute(self, inputs, outputs):
        W, Ti, Q, cpi, To, cpo, so, si = self._eval(inputs)
        outputs["T_out"] = To
        outputs["Q_total"] = Q
        outputs["Sgen"] = W * (so - si)

    def compute_partials(self, inputs, partials):
        W, Ti, Q, cpi, To, cpo, so, si = self._eval(inputs)
        dT = {"T_in": cpi / cpo, "mdot": -Q / (W**2 * cpo)}
        dQ = 1.0 / (W * cpo)
        for n in self.options["loads"]:
            dT[n] = dQ
        for n, v in dT.items():
            partials["T_out", n] = v
            partials["Sgen", n] = W * cpo / To * v
        partials["Sgen", "T_in"] = W * (cpi / To - cpi / Ti)
        partials["Sgen", "mdot"] = (so - si) + W * cpo / To * dT["mdot"]


class StreamMixer(om.ExplicitComponent):
    """Adiabatic mixing of two streams of one medium: ``mdot h_out = mdot_1 h_1 + mdot_2 h_2``.

    For a gas the mixed stream leaves at ``P_out`` (each inlet is throttled to it); liquids
    ignore pressure. ``Sgen = mdot s_out - mdot_1 s_1 - mdot_2 s_2 >= 0`` (with
    ``P_out <= P_1, P_2``).

    Inputs
    ------
    mdot_1, mdot_2 : (nn,), kg/s
    T_1, T_2 : (nn,), K
    P_1, P_2, P_out : (nn,), Pa (gases only)

    Outputs
    -------
    mdot_out : (nn,), kg/s
    T_out : (nn,), K
    Sgen : (nn,), W/K
    """

    def initialize(self):
        self.options.declare("num_nodes", types=int, desc="number of time nodes")
        self.options.declare("medium", default="air", desc="medium of the streams")

    def setup(self):
        nn, ar = _nodes(self)
        self._m = get_medium(self.options["medium"])
        gas = self._m.is_gas
        ins = []
        for i in ("1", "2"):
            self.add_input(f"mdot_{i}", val=np.ones(nn), units="kg/s", desc=f"flow of stream {i}")
            self.add_input(f"T_{i}", val=300.0 * np.ones(nn), units="K",
                           desc=f"temperature of stream {i}")
            ins += [f"mdot_{i}", f"T_{i}"]
            if gas:
                self.add_input(f"P_{i}", val=1e5 * np.ones(nn), units="Pa",
                               desc=f"pressure of stream {i}")
        if gas:
            self.add_input("P_out", val=1e5 * np.ones(nn), units="Pa", desc="mixed-stream pressure")
        self.add_output("mdot_out", val=2.0 * np.ones(nn), units="kg/s", desc="mixed flow")
        self.add_output("T_out", val=300.0 * np.ones(nn), units="K", desc="mixed temperature")
        self.add_output("Sgen", val=np.zeros(nn), units="W/K", desc="entropy generation rate")
        self.declare_partials("mdot_out", ["mdot_1", "mdot_2"], rows=ar, cols=ar, val=1.0)
        self.declare_partials("T_out", ins, rows=ar, cols=ar)
        self.declare_partials("Sgen", ins + (["P_1", "P_2", "P_out"] if gas else []),
                              rows=ar, cols=ar)

    def _eval(self, inputs):
        m = self._m
        nn = self.options["num_nodes"]
        W1, W2 = inputs["mdot_1"], inputs["mdot_2"]
        T1, T2 = inputs["T_1"], inputs["T_2"]
        one = np.ones(nn)
        P1, P2, Po = ((inputs["P_1"], inputs["P_2"], inputs["P_out"]) if m.is_gas
                      else (one, one, one))
        h1, cp1 = m.h(T1)
        h2, cp2 = m.h(T2)
        W = W1 + W2
        ho = (W1 * h1 + W2 * h2) / W
        To = m.T_from_h(ho, (W1 * T1 + W2 * T2) / W)
        _, cpo = m.h(To)
        s1 = m.s(T1, P1)[0]
        s2 = m.s(T2, P2)[0]
        so = m.s(To, Po)[0]
        return W1, W2, T1, T2, P1, P2, Po, h1, h2, cp1, cp2, W, ho, To, cpo, s1, s2, so

    def compute(self, inputs, outputs):
        W1, W2, T1, T2, P1, P2, Po, h1, h2, cp1, cp2, W, ho, To, cpo, s1, s2, so = \
            self._eval(inputs)
        outputs["mdot_out"] = W
        outputs["T_out"] = To
        outputs["Sgen"] = W * so - W1 * s1 - W2 * s2

    def compute_partials(self, inputs, partials):
        W1, W2, T1, T2, P1, P2, Po, h1, h2, cp1, cp2, W, ho, To, cpo, s1, s2, so = \
            self._eval(inputs)
        partials["T_out", "T_1"] = W1 * cp1 / (W * cpo)
        partials["T_out", "T_2"] = W2 * cp2 / (W * cpo)
        partials["T_out", "mdot_1"] = (h1 - ho) / (W * cpo)
        partials["T_out", "mdot_2"] = (h2 - ho) / (W * cpo)
        partials["Sgen", "T_1"] = W1 * cp1 * (1.0 / To - 1.0 / T1)
        partials["Sgen", "T_2"] = W2 * cp2 * (1.0 / To - 1.0 / T2)
        partials["Sgen", "mdot_1"] = so - s1 + (h1 - ho) / To
        partials["Sgen", "mdot_2"] = so - s2 + (h2 - ho) / To
        if self._m.is_gas:
            R = self._m.R
            partials["Sgen", "P_1"] = W1 * R / P1
            partials["Sgen", "P_2"] = W2 * R / P2
            partials["Sgen", "P_out"] = -W * R / Po


class AirCooledMass(om.ExplicitComponent):
    """Thermal mass cooled by a supply airflow (cockpit, air-cooled avionics).

    ``C dT/dt = Q_load + Q_ext - mdot (h(T_exit) - h(T_sup))``, exit air
    ``T_exit = T_sup + eps (T - T_sup)``. ``Q_load`` is dissipated power (entropy generated);
    ``Q_ext`` (option) is heat from outside at ``T_ext`` (the cockpit's aero-heating at the
    recovery temperature). ``Sgen = C T'/T + mdot (s_exit - s_sup) - Q_ext/T_ext >= 0``.

    Inputs
    ------
    T : (nn,), K, temperature of the mass (state; also the cabin/exit temperature for eps=1)
    mdot, T_sup : (nn,), kg/s, K, supply air
    Q_load : (nn,), W
    Q_ext, T_ext : (nn,), W, K (option has_external)

    Outputs
    -------
    T_rate : (nn,), K/s
    T_exit : (nn,), K
    Q_removed : (nn,), W, heat carried away by the air
    Sgen : (nn,), W/K

    Options
    -------
    num_nodes, heat_capacity (J/K), effectiveness, has_external, state_name
    """

    def initialize(self):
        self.options.declare("num_nodes", types=int, desc="number of time nodes")
        self.options.declare("heat_capacity", types=float, desc="heat capacity of the mass, J/K")
        self.options.declare("effectiveness", types=float, default=1.0,
                             desc="air-side effectiveness (exit-air approach to T)")
        self.options.declare("has_external", types=bool, default=False,
                             desc="take an external heat flow Q_ext from T_ext")
        self.options.declare("state_name", types=str, default="T", desc="state name for dymos")

    def setup(self):
        nn, ar = _nodes(self)
        self._m = get_medium("air")
        self.add_input("T", val=300.0 * np.ones(nn), units="K", desc="temperature of the mass")
        self.add_input("mdot", val=0.3 * np.ones(nn), units="kg/s", desc="supply air flow")
        self.add_input("T_sup", val=260.0 * np.ones(nn), units="K", desc="supply air temperature")
        self.add_input("Q_load", val=np.zeros(nn), units="W", desc="dissipated heat load")
        ins = ["T", "mdot", "T_sup", "Q_load"]
        if self.options["has_external"]:
            self.add_input("Q_ext", val=np.zeros(nn), units="W", desc="external heat flow")
            self.add_input("T_ext", val=300.0 * np.ones(nn), units="K",
                           desc="temperature of the external heat source")
            ins += ["Q_ext"]
        self.add_output("T_rate", val=np.zeros(nn), units="K/s", desc="temperature rate",
                        tags=[f"dymos.state_rate_source:{self.options['state_name']}",
                              "dymos.state_units:K"])
        self.add_output("T_exit", val=300.0 * np.ones(nn), units="K", desc="exit-air temperature")
        self.add_output("Q_removed", val=np.zeros(nn), units="W", desc="heat removed by the air")
        self.add_output("Sgen", val=np.zeros(nn), units="W/K", desc="entropy generation rate")
        self.declare_partials("T_exit", ["T", "T_sup"], rows=ar, cols=ar)
        self.declare_partials("Q_removed", ["T", "T_sup", "mdot"], rows=ar, cols=ar)
        self.declare_partials("T_rate", ins, rows=ar, cols=ar)
        self.declare_partials("Sgen", ins + (["T_ext"] if self.options["has_external"] else []),
                              rows=ar, cols=ar)

    def _eval(self, inputs):
        m, eps = self._m, self.options["effectiveness"]
        T, W, Ts, QL = inputs["T"], inputs["mdot"], inputs["T_sup"], inputs["Q_load"]
        if self.options["has_external"]:
            Qx, Tx = inputs["Q_ext"], inputs["T_ext"]
        else:
            Qx, Tx = 0.0 * T, 1.0 + 0.0 * T
        Te = Ts + eps * (T - Ts)
        he, cpe = m.h(Te)
        hs, cps = m.h(Ts)
        se, _ = m.s0(Te)
        ss, _ = m.s0(Ts)
        Qr = W * (he - hs)
        net = QL + Qx - Qr
        return T, W, Ts, QL, Qx, Tx, Te, he, cpe, hs, cps, se, ss, Qr, net

    def compute(self, inputs, outputs):
        T, W, Ts, QL, Qx, Tx, Te, he, cpe, hs, cps, se, ss, Qr, net = self._eval(inputs)
        outputs["T_exit"] = Te
        outputs["Q_removed"] = Qr
        outputs["T_rate"] = net / self.options["heat_capacity"]
        outputs["Sgen"] = net / T + W * (se - ss) - Qx / Tx

    def compute_partials(self, inputs, partials):
        T, W, Ts, QL, Qx, Tx, Te, he, cpe, hs, cps, se, ss, Qr, net = self._eval(inputs)
        eps, C = self.options["effectiveness"], self.options["heat_capacity"]
        dQr = {"T": W * cpe * eps, "T_sup": W * (cpe * (1.0 - eps) - cps), "mdot": he - hs}
        dTe = {"T": eps, "T_sup": 1.0 - eps}
        partials["T_exit", "T"] = eps + 0.0 * T
        partials["T_exit", "T_sup"] = (1.0 - eps) + 0.0 * T
        for n, v in dQr.items():
            partials["Q_removed", n] = v
            partials["T_rate", n] = -v / C
        partials["T_rate", "Q_load"] = 1.0 / C + 0.0 * T
        partials["Sgen", "T"] = -net / T**2 - dQr["T"] / T + W * cpe / Te * dTe["T"]
        partials["Sgen", "T_sup"] = (-dQr["T_sup"] / T
                                     + W * (cpe / Te * dTe["T_sup"] - cps / Ts))
        partials["Sgen", "mdot"] = -dQr["mdot"] / T + se - ss
        partials["Sgen", "Q_load"] = 1.0 / T
        if self.options["has_external"]:
            partials["T_rate", "Q_ext"] = 1.0 / C + 0.0 * T
            partials["Sgen", "Q_ext"] = 1.0 / T - 1.0 / Tx
            partials["Sgen", "T_ext"] = Qx / Tx**2


class AeroHeating(om.ExplicitComponent):
    """Aerodynamic heating of the cockpit through the canopy and skin.

    ``Q = U A (T_rec - T)``, ``1/U = 1/h_ext + R_wall``, recovery temperature
    ``T_rec = T_amb + r V**2 / (2 c_p)``, external film coefficient from the turbulent
    flat-plate correlation ``Nu_x = 0.0296 Re_x**0.8 Pr**(1/3)`` (Incropera, eq. 7.36) at the
    running length ``x`` with ``Re_x = rho V x / mu``, air properties at ``T_amb``: the heat
    grows with airspeed and air density. At altitude ``T_rec`` is below the cockpit
    temperature and the canopy *loses* heat. The speed is floored smoothly,
    ``V_e = sqrt(V**2 + V_floor**2)`` (natural convection on the ground; finite slope at V = 0).

    Inputs
    ------
    V : (nn,), m/s; rho : (nn,), kg/m**3; T_amb : (nn,), K; T : (nn,), K, cockpit temperature

    Outputs
    -------
    Q_aero : (nn,), W, heat into the cockpit
    T_rec : (nn,), K, recovery temperature

    Options
    -------
    num_nodes, area, wall_resistance, length, recovery_factor, V_floor
    """

    def initialize(self):
        self.options.declare("num_nodes", types=int, desc="number of time nodes")
        self.options.declare("area", types=float, desc="canopy/skin area, m**2")
        self.options.declare("wall_resistance", types=float, desc="wall resistance, m**2 K/W")
        self.options.declare("length", types=float, desc="flat-plate running length, m")
        self.options.declare("recovery_factor", types=float, default=0.89, desc="recovery factor")
        self.options.declare("V_floor", types=float, default=10.0, desc="speed floor, m/s")

    def setup(self):
        nn, ar = _nodes(self)
        self._air = get_fluid("air")
        add_shared_input(self, "V", val=200.0 * np.ones(nn))
        add_shared_input(self, "rho", val=1.0 * np.ones(nn))
        add_shared_input(self, "T_amb", val=288.15 * np.ones(nn))
        self.add_input("T", val=298.0 * np.ones(nn), units="K", desc="cockpit temperature")
        self.add_output("Q_aero", val=np.zeros(nn), units="W", desc="aero-heating into the cockpit")
        self.add_output("T_rec", val=300.0 * np.ones(nn), units="K", desc="recovery temperature")
        self.declare_partials("Q_aero", ["V", "rho", "T_amb", "T"], rows=ar, cols=ar)
        self.declare_partials("T_rec", ["V", "T_amb"], rows=ar, cols=ar)

    def _eval(self, inputs):
        o, air = self.options, self._air
        V, rho, Ta, T = inputs["V"], inputs["rho"], inputs["T_amb"], inputs["T"]
        cp, dcp, _ = air.cp(Ta)
        mu, dmu, _ = air.mu(Ta)
        k, dk, _ = air.k(Ta)
        Ve2 = V**2 + o["V_floor"] ** 2
        x = o["length"]
        Re = rho * np.sqrt(Ve2) * x / mu
        Pr = cp * mu / k
        h = 0.0296 * k / x * Re**0.8 * Pr ** (1.0 / 3.0)
        U = 1.0 / (1.0 / h + o["wall_resistance"])
        r = o["recovery_factor"]
        Tr = Ta + r * V**2 / (2.0 * cp)
        dlnh = {"V": 0.8 * V / Ve2, "rho": 0.8 / rho,
                "T_amb": (2.0 / 3.0) * dk / k + (1.0 / 3.0 - 0.8) * dmu / mu + dcp / (3.0 * cp)}
        dTr = {"V": r * V / cp, "T_amb": 1.0 - r * V**2 * dcp / (2.0 * cp**2)}
        return T, h, U, Tr, dlnh, dTr

    def compute(self, inputs, outputs):
        T, h, U, Tr, _, _ = self._eval(inputs)
        outputs["Q_aero"] = U * self.options["area"] * (Tr - T)
        outputs["T_rec"] = Tr

    def compute_partials(self, inputs, partials):
        T, h, U, Tr, dlnh, dTr = self._eval(inputs)
        A = self.options["area"]
        dU = U**2 / h  # dU/d(ln h)
        for n in ("V", "rho", "T_amb"):
            partials["Q_aero", n] = A * ((Tr - T) * dU * dlnh[n] + U * dTr.get(n, 0.0))
        partials["Q_aero", "T"] = -U * A
        partials["T_rec", "V"] = dTr["V"]
        partials["T_rec", "T_amb"] = dTr["T_amb"]


def ram_total_pressure(P_amb, mach, recovery):
    """Pressure an inlet recovers: ``P_amb (1 + eta_r ((1 + 0.2 M**2)**3.5 - 1))``, the share
    ``eta_r`` of the isentropic dynamic-pressure rise at Mach ``M`` (Pa, as ``P_amb``)."""
    return P_amb * (1.0 + recovery * ((1.0 + 0.2 * mach**2) ** 3.5 - 1.0))


class RamAir(om.ExplicitComponent):
    """Ram air: ``T_t = T_amb (1 + 0.2 M**2)``, ``P = P_amb (1 + eta_r ((1 + 0.2 M**2)**3.5 - 1))``.

    Inputs
    ------
    T_amb, P_amb, mach : (nn,), K, Pa, -

    Outputs
    -------
    T_ram, P_ram : (nn,), K, Pa

    Options
    -------
    num_nodes, recovery (fraction of the isentropic dynamic-pressure rise recovered)
    """

    def initialize(self):
        self.options.declare("num_nodes", types=int, desc="number of time nodes")
        self.options.declare("recovery", types=float, default=DEFAULT_RAM_RECOVERY,
                             desc="ram pressure recovery")

    def setup(self):
        nn, ar = _nodes(self)
        add_shared_input(self, "T_amb", val=288.15 * np.ones(nn))
        add_shared_input(self, "P_amb", val=101325.0 * np.ones(nn))
        add_shared_input(self, "mach", val=0.5 * np.ones(nn))
        add_shared_output(self, "T_ram", val=300.0 * np.ones(nn))
        add_shared_output(self, "P_ram", val=1.1e5 * np.ones(nn))
        self.declare_partials("T_ram", ["T_amb", "mach"], rows=ar, cols=ar)
        self.declare_partials("P_ram", ["P_amb", "mach"], rows=ar, cols=ar)

    def compute(self, inputs, outputs):
        eta = self.options["recovery"]
        th = 1.0 + 0.2 * inputs["mach"] ** 2
        outputs["T_ram"] = inputs["T_amb"] * th
        outputs["P_ram"] = ram_total_pressure(inputs["P_amb"], inputs["mach"], eta)

    def compute_partials(self, inputs, partials):
        eta = self.options["recovery"]
        M = inputs["mach"]
        th = 1.0 + 0.2 * M**2
        partials["T_ram", "T_amb"] = th
        partials["T_ram", "mach"] = inputs["T_amb"] * 0.4 * M
        partials["P_ram", "P_amb"] = 1.0 + eta * (th**3.5 - 1.0)
        partials["P_ram", "mach"] = inputs["P_amb"] * eta * 3.5 * th**2.5 * 0.4 * M
