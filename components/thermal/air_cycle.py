"""Turbomachinery of the APTMS: air-cycle compressor and cooling turbine, IPP combustor and
power turbine, the shared shaft.

All machines are quasi-steady (their gas residence times are milliseconds); the only state
is the shaft speed. Compressor and turbines use :class:`Turbomachine` with a constant
isentropic efficiency and the exact ideal-gas relations of the chosen medium (air with
``c_p(T)``; the IPP's hot gas with constant ``c_p``):

    s0(T_2s) = s0(T_1) +/- R ln(PR),   h_2 = h_1 + (h_2s - h_1)/eta   (compressor)
                                       h_2 = h_1 - eta (h_1 - h_2s)   (turbine)

Power is ``mdot |h_2 - h_1|``, entropy generation ``mdot (s_2 - s_1) >= 0``.
"""

import numpy as np
import openmdao.api as om

from t2t_mdao.components.constants import LHV_JP8
from t2t_mdao.components.properties.fluids import T_REF
from t2t_mdao.components.properties.media import get_medium
from t2t_mdao.components.smooth import smooth_max
from t2t_mdao.components.variables import SHARED_VARIABLES, add_shared_input


def _nodes(comp):
    nn = comp.options["num_nodes"]
    return nn, np.arange(nn)


class CompressorMap(om.ExplicitComponent):
    """Pressure ratio from shaft speed: ``PR = 1 + (PR_design - 1) (N/N_design)**2``.

    The speed-squared law of a radial compressor on a fixed flow line (the air-cycle flow is
    held by its flow-control valve).

    Inputs
    ------
    N : (nn,), rpm

    Outputs
    -------
    PR : (nn,), -
    """

    def initialize(self):
        self.options.declare("num_nodes", types=int, desc="number of time nodes")
        self.options.declare("PR_design", types=float, desc="pressure ratio at N_design")
        self.options.declare("N_design", types=float, desc="design speed, rpm")

    def setup(self):
        nn, ar = _nodes(self)
        self.add_input("N", val=self.options["N_design"] * np.ones(nn), units="rpm",
                       desc="shaft speed")
        self.add_output("PR", val=self.options["PR_design"] * np.ones(nn),
                        desc="compressor pressure ratio")
        self.declare_partials("PR", "N", rows=ar, cols=ar)

    def compute(self, inputs, outputs):
        o = self.options
        outputs["PR"] = 1.0 + (o["PR_design"] - 1.0) * (inputs["N"] / o["N_design"]) ** 2

    def compute_partials(self, inputs, partials):
        o = self.options
        partials["PR", "N"] = 2.0 * (o["PR_design"] - 1.0) * inputs["N"] / o["N_design"] ** 2


class Turbomachine(om.ExplicitComponent):
    """Compressor or turbine of constant isentropic efficiency (module docstring).

    Inputs
    ------
    T_in, P_in, mdot : (nn,), K, Pa, kg/s
    PR : (nn,), - (compressor)
    P_out : (nn,), Pa, exit (back) pressure (turbine)

    Outputs
    -------
    T_out : (nn,), K
    P_out : (nn,), Pa (compressor)
    power : (nn,), W, absorbed (compressor) or delivered (turbine), >= 0
    Sgen : (nn,), W/K

    Options
    -------
    num_nodes : int
    kind : 'compressor' or 'turbine'
    medium : 'air' or 'combustion_gas'
    cp_gas : float, J/(kg K), c_p of the combustion gas
    efficiency : float, isentropic efficiency
    """

    def initialize(self):
        self.options.declare("num_nodes", types=int, desc="number of time nodes")
        self.options.declare("kind", values=("compressor", "turbine"), desc="machine")
        self.options.declare("medium", default="air", values=("air", "combustion_gas"),
                             desc="working gas")
        self.options.declare("cp_gas", types=float, default=1150.0,
                             desc="c_p of the combustion gas, J/(kg K)")
        self.options.declare("efficiency", types=float, desc="isentropic efficiency")
        self.options.declare("PR_floor_width", types=float, default=0.005,
                             desc="turbine: PR is floored smoothly at 1 over this width")

    def setup(self):
        nn, ar = _nodes(self)
        o = self.options
        self._m = (get_medium("combustion_gas", cp=o["cp_gas"]) if o["medium"] == "combustion_gas"
                   else get_medium("air"))
        comp = o["kind"] == "compressor"
        self.add_input("T_in", val=300.0 * np.ones(nn), units="K", desc="inlet total temperature")
        self.add_input("P_in", val=2e5 * np.ones(nn), units="Pa", desc="inlet total pressure")
        self.add_input("mdot", val=np.ones(nn), units="kg/s", desc="mass flow")
        if comp:
            self.add_input("PR", val=2.0 * np.ones(nn), desc="pressure ratio")
            self.add_output("P_out", val=4e5 * np.ones(nn), units="Pa", desc="exit total pressure")
            self.declare_partials("P_out", ["P_in", "PR"], rows=ar, cols=ar)
            ins = ["T_in", "PR"]
        else:
            self.add_input("P_out", val=1e5 * np.ones(nn), units="Pa", desc="exit pressure")
            ins = ["T_in", "P_in", "P_out"]
        self.add_output("T_out", val=300.0 * np.ones(nn), units="K", desc="exit total temperature")
        self.add_output("power", val=np.zeros(nn), units="W",
                        desc="shaft power absorbed" if comp else "shaft power delivered")
        self.add_output("Sgen", val=np.zeros(nn), units="W/K", desc="entropy generation rate")
        self.declare_partials("T_out", ins, rows=ar, cols=ar)
        self.declare_partials(["power", "Sgen"], ins + ["mdot"], rows=ar, cols=ar)

    def _eval(self, inputs):
        m, eta = self._m, self.options["efficiency"]
        T1, W = inputs["T_in"], inputs["mdot"]
        h1, cp1 = m.h(T1)
        s1, _ = m.s0(T1)
        if self.options["kind"] == "compressor":
            PR = inputs["PR"]
            dPR = {"PR": 1.0 + 0.0 * PR}
            sign = 1.0
        else:
            raw = inputs["P_in"] / inputs["P_out"]
            PR, sig = smooth_max(raw, 1.0, self.options["PR_floor_width"])
            dPR = {"P_in": sig / inputs["P_out"], "P_out": -sig * raw / inputs["P_out"]}
            sign = -1.0
        k = m.R * np.log(PR)
        T2s = m.T_from_s0(s1 + sign * k, T1 * PR ** (sign * m.R / cp1))
        h2s, cp2s = m.h(T2s)
        if sign > 0:
            h2 = h1 + (h2s - h1) / eta
        else:
            h2 = h1 - eta * (h1 - h2s)
        T2 = m.T_from_h(h2, T2s)
        _, cp2 = m.h(T2)
        s2, _ = m.s0(T2)
        return T1, W, h1, cp1, s1, PR, dPR, sign, k, T2s, h2s, cp2s, h2, T2, cp2, s2

    def compute(self, inputs, outputs):
        T1, W, h1, cp1, s1, PR, dPR, sign, k, T2s, h2s, cp2s, h2, T2, cp2, s2 = \
            self._eval(inputs)
        outputs["T_out"] = T2
        outputs["power"] = sign * W * (h2 - h1)
        outputs["Sgen"] = W * (s2 - s1 - sign * k)
        if sign > 0:
            outputs["P_out"] = inputs["P_in"] * PR

    def compute_partials(self, inputs, partials):
        m, eta = self._m, self.options["efficiency"]
        T1, W, h1, cp1, s1, PR, dPR, sign, k, T2s, h2s, cp2s, h2, T2, cp2, s2 = \
            self._eval(inputs)
        # isentropic exit temperature: s0(T2s) = s0(T1) + sign R ln PR
        dT2s_dT1 = (cp1 / T1) / (cp2s / T2s)
        dT2s_dPR = sign * (m.R / PR) / (cp2s / T2s)
        if sign > 0:
            dh2_dT1 = cp1 + (cp2s * dT2s_dT1 - cp1) / eta
            dh2_dPR = cp2s * dT2s_dPR / eta
        else:
            dh2_dT1 = cp1 * (1.0 - eta) + eta * cp2s * dT2s_dT1
            dh2_dPR = eta * cp2s * dT2s_dPR
        partials["T_out", "T_in"] = dh2_dT1 / cp2
        partials["power", "T_in"] = sign * W * (dh2_dT1 - cp1)
        partials["Sgen", "T_in"] = W * (cp2 / T2 * dh2_dT1 / cp2 - cp1 / T1)
        partials["power", "mdot"] = sign * (h2 - h1)
        partials["Sgen", "mdot"] = s2 - s1 - sign * k
        for name, d in dPR.items():
            partials["T_out", name] = dh2_dPR / cp2 * d
            partials["power", name] = sign * W * dh2_dPR * d
            partials["Sgen", name] = W * (dh2_dPR / T2 - sign * m.R / PR) * d
        if sign > 0:
            partials["P_out", "P_in"] = PR
            partials["P_out", "PR"] = inputs["P_in"]


class IPPCombustor(om.ExplicitComponent):
    """IPP combustor: bleed air plus fuel to hot gas at the turbine inlet temperature (TIT).

    First law (enthalpies from ``T_REF``; the fuel's sensible enthalpy, ~0.1 % of its
    heating value, is neglected): ``mdot_a h_a(T_in) + mdot_f eta_b LHV = mdot_g h_g(TIT)``,
    ``mdot_g = mdot_a + mdot_f``; total pressure falls by ``dP_frac``. Entropy generation with
    the fuel's exergy taken as its LHV (docs/model.md §8 default) and the unburnt fraction lost to
    the dead state:
    ``Sgen = mdot_g s_g(TIT, P_out) - mdot_a s_a(T_in, P_in) + mdot_f LHV (1 - eta_b)/T0``.

    Inputs
    ------
    mdot_air, T_in, P_in : (nn,), kg/s, K, Pa
    mdot_fuel : (nn,), kg/s
    T0 : (nn,), K, dead-state temperature

    Outputs
    -------
    TIT : (nn,), K
    P_out : (nn,), Pa
    mdot_gas : (nn,), kg/s
    Q_fuel : (nn,), W, fuel power mdot_f LHV
    Sgen : (nn,), W/K
    """

    def initialize(self):
        self.options.declare("num_nodes", types=int, desc="number of time nodes")
        self.options.declare("eta_burner", types=float, default=0.99, desc="combustion efficiency")
        self.options.declare("dP_frac", types=float, default=0.05, desc="total-pressure loss")
        self.options.declare("cp_gas", types=float, default=1150.0, desc="hot-gas c_p, J/(kg K)")
        self.options.declare("LHV", types=float, default=LHV_JP8, desc="fuel LHV, J/kg")

    def setup(self):
        nn, ar = _nodes(self)
        o = self.options
        self._a = get_medium("air")
        self._g = get_medium("combustion_gas", cp=o["cp_gas"])
        self.add_input("mdot_air", val=np.ones(nn), units="kg/s", desc="combustor air flow")
        self.add_input("T_in", val=400.0 * np.ones(nn), units="K", desc="air inlet temperature")
        self.add_input("P_in", val=3e5 * np.ones(nn), units="Pa", desc="air inlet pressure")
        self.add_input("mdot_fuel", val=0.03 * np.ones(nn), units="kg/s", desc="fuel flow")
        add_shared_input(self, "T0", val=288.15 * np.ones(nn))
        self.add_output(
            "TIT", val=1200.0 * np.ones(nn), units="K", desc="turbine inlet temperature"
        )
        self.add_output("P_out", val=3e5 * np.ones(nn), units="Pa", desc="exit total pressure")
        self.add_output("mdot_gas", val=np.ones(nn), units="kg/s", desc="hot-gas flow")
        self.add_output("Q_fuel", val=np.zeros(nn), units="W", desc="fuel power (LHV)")
        self.add_output("Sgen", val=np.zeros(nn), units="W/K", desc="entropy generation rate")
        self.declare_partials("TIT", ["mdot_air", "T_in", "mdot_fuel"], rows=ar, cols=ar)
        self.declare_partials("P_out", "P_in", rows=ar, cols=ar, val=1.0 - o["dP_frac"])
        self.declare_partials("mdot_gas", ["mdot_air", "mdot_fuel"], rows=ar, cols=ar, val=1.0)
        self.declare_partials("Q_fuel", "mdot_fuel", rows=ar, cols=ar, val=o["LHV"])
        self.declare_partials("Sgen", ["mdot_air", "T_in", "P_in", "mdot_fuel", "T0"],
                              rows=ar, cols=ar)

    def _eval(self, inputs):
        o = self.options
        Wa, Ti, Pi, Wf, T0 = (inputs[n] for n in ("mdot_air", "T_in", "P_in", "mdot_fuel", "T0"))
        ha, cpa = self._a.h(Ti)
        sa = self._a.s(Ti, Pi)[0]
        Wg = Wa + Wf
        hg = (Wa * ha + Wf * o["eta_burner"] * o["LHV"]) / Wg
        cpg = o["cp_gas"]
        TIT = T_REF + hg / cpg
        Po = Pi * (1.0 - o["dP_frac"])
        sg = self._g.s(TIT, Po)[0]
        return Wa, Ti, Pi, Wf, T0, ha, cpa, sa, Wg, hg, cpg, TIT, Po, sg

    def compute(self, inputs, outputs):
        o = self.options
        Wa, Ti, Pi, Wf, T0, ha, cpa, sa, Wg, hg, cpg, TIT, Po, sg = self._eval(inputs)
        outputs["TIT"] = TIT
        outputs["P_out"] = Po
        outputs["mdot_gas"] = Wg
        outputs["Q_fuel"] = Wf * o["LHV"]
        outputs["Sgen"] = Wg * sg - Wa * sa + Wf * o["LHV"] * (1.0 - o["eta_burner"]) / T0

    def compute_partials(self, inputs, partials):
        o = self.options
        Wa, Ti, Pi, Wf, T0, ha, cpa, sa, Wg, hg, cpg, TIT, Po, sg = self._eval(inputs)
        loss = o["LHV"] * (1.0 - o["eta_burner"])
        dT = {"mdot_air": (ha - hg) / (Wg * cpg), "mdot_fuel": (o["eta_burner"] * o["LHV"] - hg)
              / (Wg * cpg), "T_in": Wa * cpa / (Wg * cpg)}
        for n, v in dT.items():
            partials["TIT", n] = v
        dsg = Wg * cpg / TIT
        partials["Sgen", "mdot_air"] = sg + dsg * dT["mdot_air"] - sa
        partials["Sgen", "mdot_fuel"] = sg + dsg * dT["mdot_fuel"] + loss / T0
        partials["Sgen", "T_in"] = dsg * dT["T_in"] - Wa * cpa / Ti
        partials["Sgen", "P_in"] = -Wf * self._g.R / Pi
        partials["Sgen", "T0"] = -Wf * loss / T0**2


class ShaftDynamics(om.ExplicitComponent):
    """Speed of the IPP/air-cycle shaft: ``J w dw/dt = sum(drivers) - sum(loads) - P_loss``.

    ``w = N pi/30``; bearing and windage loss ``P_loss = P_loss_design (N/N_design)**2``.
    ``J`` is an *effective* inertia (see :class:`~.thermal_parameters.IppParams`). The speed
    in the denominator is floored smoothly at 1,000 rpm (never reached in operation).

    Inputs
    ------
    N : (nn,), rpm, shaft speed (state)
    <driver> : (nn,), W, one per name in ``drivers`` (turbine powers)
    <load> : (nn,), W, one per name in ``loads`` (compressor, generator)

    Outputs
    -------
    N_rate : (nn,), rpm/s
    P_net : (nn,), W, net accelerating power
    P_loss : (nn,), W
    """

    def initialize(self):
        self.options.declare("num_nodes", types=int, desc="number of time nodes")
        self.options.declare("J", types=float, desc="effective polar inertia, kg m**2")
        self.options.declare("P_loss_design", types=float, default=0.0, desc="loss at N_design, W")
        self.options.declare("N_design", types=float, desc="design speed, rpm")
        self.options.declare("drivers", types=tuple, desc="names of the driving powers")
        self.options.declare("loads", types=tuple, desc="names of the absorbed powers")
        self.options.declare("state_name", types=str, default="N", desc="state name for dymos")

    def setup(self):
        nn, ar = _nodes(self)
        o = self.options
        self.add_input("N", val=o["N_design"] * np.ones(nn), units="rpm", desc="shaft speed")
        for n in o["drivers"] + o["loads"]:
            if n in SHARED_VARIABLES:  # e.g. the IPP generator's load P_ipp_load
                add_shared_input(self, n, val=np.zeros(nn))
            else:
                self.add_input(n, val=np.zeros(nn), units="W", desc=f"shaft power {n}")
        self.add_output("N_rate", val=np.zeros(nn), units="rpm/s", desc="shaft acceleration",
                        tags=[f"dymos.state_rate_source:{o['state_name']}",
                              "dymos.state_units:rpm"])
        self.add_output("P_net", val=np.zeros(nn), units="W", desc="net accelerating power")
        self.add_output("P_loss", val=np.zeros(nn), units="W", desc="bearing and windage loss")
        self.declare_partials(["N_rate", "P_net"], ["N"] + list(o["drivers"] + o["loads"]),
                              rows=ar, cols=ar)
        self.declare_partials("P_loss", "N", rows=ar, cols=ar)
        self._c = (30.0 / np.pi) ** 2

    def _eval(self, inputs):
        o = self.options
        N = inputs["N"]
        Pl = o["P_loss_design"] * (N / o["N_design"]) ** 2
        dPl = 2.0 * o["P_loss_design"] * N / o["N_design"] ** 2
        Pn = sum(inputs[n] for n in o["drivers"]) - sum(inputs[n] for n in o["loads"]) - Pl
        Ne, dNe = smooth_max(N, 1000.0, 100.0)
        return N, Pl, dPl, Pn, Ne, dNe

    def compute(self, inputs, outputs):
        N, Pl, dPl, Pn, Ne, dNe = self._eval(inputs)
        outputs["P_loss"] = Pl
        outputs["P_net"] = Pn
        outputs["N_rate"] = self._c * Pn / (self.options["J"] * Ne)

    def compute_partials(self, inputs, partials):
        o = self.options
        N, Pl, dPl, Pn, Ne, dNe = self._eval(inputs)
        g = self._c / (o["J"] * Ne)
        for n in o["drivers"]:
            partials["N_rate", n] = g
            partials["P_net", n] = 1.0 + 0.0 * N
        for n in o["loads"]:
            partials["N_rate", n] = -g
            partials["P_net", n] = -1.0 + 0.0 * N
        partials["P_loss", "N"] = dPl
        partials["P_net", "N"] = -dPl
        partials["N_rate", "N"] = -g * dPl - self._c * Pn * dNe / (o["J"] * Ne**2)
