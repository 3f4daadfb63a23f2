"""Robust electrical power subsystem (REPS): who supplies the electrical loads.

The electrical demand (REPS and HPEAS duty cycles plus the thermal subsystems' pumps, fans
and vapor-cycle compressor) is supplied by the engine-driven generators and, for a share
``ipp_share`` of the duty-cycle loads (``ipp_loads``), by the starter-generator on the IPP
shaft (the integrated power package's electrical role; the thermal systems' own variable
loads stay on the engines, so the IPP load stays within its rating). Both generators have
the same efficiency; their losses are the generator heat ``Q_generator``, a fuel-cooled
load of the FTMS.
"""

import numpy as np
import openmdao.api as om

#: The duty-cycle electrical loads (REPS and HPEAS tables).
DUTY_LOADS = ("P_elec", "P_actuator")


class ElectricalPowerBalance(om.ExplicitComponent):
    """Shaft power drawn from the engines and the IPP to supply the electrical demand.

    ``P_demand = sum(loads)``, ``P_ipp_load = s sum(ipp_loads) / eta`` (IPP generator),
    ``P_offtake = (P_demand - s sum(ipp_loads)) / (eta n_engines)`` per engine,
    ``Q_generator = P_demand (1/eta - 1)``.

    Inputs
    ------
    <load> : (nn,), W, one input per name in ``loads`` (default P_elec, P_actuator)

    Outputs
    -------
    P_demand : (nn,), W, electrical demand
    P_offtake : (nn,), W, HP-shaft power offtake per engine
    P_ipp_load : (nn,), W, shaft load of the IPP starter-generator
    Q_generator : (nn,), W, generator heat (total)

    Options
    -------
    num_nodes : int
    n_engines : int
    efficiency : float, generator efficiency (shaft to electric)
    ipp_share : float, share of the ``ipp_loads`` supplied by the IPP generator (0..1)
    loads : tuple of str, names of the electrical-load inputs
    ipp_loads : tuple of str, the loads the IPP generator shares (default: the duty cycles)
    """

    def initialize(self):
        self.options.declare("num_nodes", types=int, desc="number of time nodes")
        self.options.declare("n_engines", default=4, types=int, desc="engines sharing the load")
        self.options.declare("efficiency", default=0.9, types=float, desc="generator efficiency")
        self.options.declare("ipp_share", default=0.0, types=float,
                             desc="share of the electrical demand supplied by the IPP")
        self.options.declare("loads", default=DUTY_LOADS, types=tuple,
                             desc="names of the electrical-load inputs")
        self.options.declare("ipp_loads", default=DUTY_LOADS, types=tuple,
                             desc="loads of which the IPP generator supplies ipp_share")

    def _coefficients(self, load):
        """d(output)/d(load) of every output."""
        eta, n, s = (self.options[k] for k in ("efficiency", "n_engines", "ipp_share"))
        s = s if load in self.options["ipp_loads"] else 0.0
        return {"P_demand": 1.0, "P_offtake": (1.0 - s) / (eta * n), "P_ipp_load": s / eta,
                "Q_generator": 1.0 / eta - 1.0}

    def setup(self):
        nn = self.options["num_nodes"]
        ar = np.arange(nn)
        for name in self.options["loads"]:
            self.add_input(name, val=np.zeros(nn), units="W", desc=f"electrical load {name}")
        descs = {"P_demand": "electrical demand", "P_offtake": "HP-shaft power offtake per engine",
                 "P_ipp_load": "shaft load of the IPP starter-generator",
                 "Q_generator": "generator heat"}
        for out in descs:
            self.add_output(out, val=np.zeros(nn), units="W", ref=1e5, desc=descs[out])
        for name in self.options["loads"]:
            for out, c in self._coefficients(name).items():
                if c != 0.0:
                    self.declare_partials(out, name, rows=ar, cols=ar, val=c)

    def compute(self, inputs, outputs):
        for out in ("P_demand", "P_offtake", "P_ipp_load", "Q_generator"):
            outputs[out] = sum(self._coefficients(name)[out] * inputs[name]
                               for name in self.options["loads"])
