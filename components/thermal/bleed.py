"""Bleed-air conditioning between the engine's HPC port and the APTMS (precooler + PRSOV).

The HPC-exit air of this engine reaches 30 bar and 780 K at low altitude and high speed;
an aircraft takes it through a pressure-regulating shut-off valve (PRSOV) and a precooler
before its environmental or power systems, which regulate it to a few bar and ~450 K. Here
both are smooth limits:

    P_b = smin(Pt3, P_max),   T_b = smin(Tt3, T_max)

(``smin(x, c) = x / (1 + (x/c)^p)^(1/p)``, p = 12: within 0.02 % of ``min`` more than 25 %
away from the limit). The precooler's heat goes overboard with its fan air. Entropy
generation of throttling and precooling, with the heat rejected at the ambient temperature:

    Sgen = W (s(T_b, P_b) - s(Tt3, Pt3)) + Q_pre / T_amb >= 0,   Q_pre = W (h(Tt3) - h(T_b)).
"""

import numpy as np
import openmdao.api as om

from t2t_mdao.components.properties.fluids import get_fluid
from t2t_mdao.components.smooth import smooth_cap
from t2t_mdao.components.variables import add_shared_input, add_shared_output

#: Exponent of the smooth caps at the precooler and PRSOV limits.
CAP_P = 12.0


class BleedConditioning(om.ExplicitComponent):
    """Regulated bleed state delivered to the APTMS (module docstring).

    Inputs
    ------
    T_hpc_exit, P_hpc_exit : (nn,), K, Pa, HPC bleed port state
    W_bleed : (nn,), kg/s, total bleed flow
    T_amb : (nn,), K

    Outputs
    -------
    T_bleed, P_bleed : (nn,), K, Pa, conditioned bleed state
    Q_precooler : (nn,), W, heat removed by the precooler
    Sgen_bleed : (nn,), W/K, entropy generation of throttling and precooling

    Options
    -------
    num_nodes : int
    T_max, P_max : float, K, Pa, regulation limits
    """

    def initialize(self):
        self.options.declare("num_nodes", types=int, desc="number of time nodes")
        self.options.declare("T_max", default=450.0, types=float, desc="precooler outlet limit, K")
        self.options.declare(
            "P_max", default=3.5e5, types=float, desc="PRSOV regulated pressure, Pa"
        )

    def setup(self):
        nn = self.options["num_nodes"]
        ar = np.arange(nn)
        # all inputs and the conditioned bleed state are shared variables
        # (components/variables.py)
        for name, val in (("T_hpc_exit", 600.0), ("P_hpc_exit", 1e6), ("W_bleed", 1.0),
                          ("T_amb", 288.0)):
            add_shared_input(self, name, val=val * np.ones(nn))
        add_shared_output(self, "T_bleed", val=np.ones(nn))
        add_shared_output(self, "P_bleed", val=np.ones(nn))
        for name, units, desc in (
            ("Q_precooler", "W", "precooler heat"),
            ("Sgen_bleed", "W/K", "entropy generation of bleed conditioning"),
        ):
            self.add_output(name, val=np.ones(nn), units=units, desc=desc)
        self.declare_partials("T_bleed", "T_hpc_exit", rows=ar, cols=ar)
        self.declare_partials("P_bleed", "P_hpc_exit", rows=ar, cols=ar)
        self.declare_partials("Q_precooler", ["T_hpc_exit", "W_bleed"], rows=ar, cols=ar)
        self.declare_partials("Sgen_bleed", ["T_hpc_exit", "P_hpc_exit", "W_bleed", "T_amb"],
                              rows=ar, cols=ar)

    def _eval(self, inputs):
        air = get_fluid("air")
        T3, P3, W, Ta = (inputs[n] for n in ("T_hpc_exit", "P_hpc_exit", "W_bleed", "T_amb"))
        Tb, dTb, _ = smooth_cap(T3, self.options["T_max"], CAP_P)
        Pb, dPb, _ = smooth_cap(P3, self.options["P_max"], CAP_P)
        h3, cp3 = air.enthalpy(T3)
        hb, cpb = air.enthalpy(Tb)
        s3, ds3T, ds3P = air.entropy(T3, P3)
        sb, dsbT, dsbP = air.entropy(Tb, Pb)
        Q = W * (h3 - hb)
        S = W * (sb - s3) + Q / Ta
        d = {"Tb": dTb, "Pb": dPb,
             "Q_T": W * (cp3 - cpb * dTb), "Q_W": h3 - hb,
             "S_T": W * (dsbT * dTb - ds3T) + W * (cp3 - cpb * dTb) / Ta,
             "S_P": W * (dsbP * dPb - ds3P), "S_W": (sb - s3) + (h3 - hb) / Ta,
             "S_Ta": -Q / Ta**2}
        return Tb, Pb, Q, S, d

    def compute(self, inputs, outputs):
        Tb, Pb, Q, S, _ = self._eval(inputs)
        outputs["T_bleed"], outputs["P_bleed"] = Tb, Pb
        outputs["Q_precooler"], outputs["Sgen_bleed"] = Q, S

    def compute_partials(self, inputs, partials):
        *_, d = self._eval(inputs)
        partials["T_bleed", "T_hpc_exit"] = d["Tb"]
        partials["P_bleed", "P_hpc_exit"] = d["Pb"]
        partials["Q_precooler", "T_hpc_exit"] = d["Q_T"]
        partials["Q_precooler", "W_bleed"] = d["Q_W"]
        partials["Sgen_bleed", "T_hpc_exit"] = d["S_T"]
        partials["Sgen_bleed", "P_hpc_exit"] = d["S_P"]
        partials["Sgen_bleed", "W_bleed"] = d["S_W"]
        partials["Sgen_bleed", "T_amb"] = d["S_Ta"]
