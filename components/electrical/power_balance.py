"""Robust electrical power subsystem (REPS): who supplies the electrical loads.

The electrical demand (REPS and HPEAS duty cycles plus the thermal subsystems' pumps, fans
and vapor-cycle compressor) is supplied by the engine-driven generators and, for a share
``ipp_share`` of the loads named in ``ipp_loads``, by the starter-generator on the IPP shaft
(the integrated power package's electrical role). Both generators have the same
efficiency; their losses are the generator heat ``Q_generator``, a fuel-cooled load of the
FTMS.
"""

import numpy as np
import openmdao.api as om

from t2t_mdao.components.smooth import softplus
from t2t_mdao.components.variables import SHARED_VARIABLES, add_shared_input, add_shared_output

#: The duty-cycle electrical loads (REPS and HPEAS tables).
DUTY_LOADS = ("P_elec", "P_actuator")

#: Width of the smooth cap at the IPP generator's rating, as a fraction of the rating.
RATING_WIDTH = 0.02


class ElectricalPowerBalance(om.ExplicitComponent):
    """Shaft power drawn from the engines and the IPP to supply the electrical demand.

    ``P_demand = sum(loads)``; the IPP generator supplies
    ``P_ipp_elec = smin(s sum(ipp_loads), rating)``, its share capped smoothly at its rating
    (``rating - softplus(rating - x, width)``, ``width = RATING_WIDTH rating``; no cap
    without a rating); ``P_ipp_load = P_ipp_elec / eta`` is its shaft load;
    ``P_offtake = (P_demand - P_ipp_elec) / (eta n_engines)`` per engine;
    ``Q_generator = P_demand (1/eta - 1)``.

    Inputs
    ------
    <load> : (nn,), W, one input per name in ``loads`` (default P_elec, P_actuator)

    Outputs
    -------
    P_demand : (nn,), W, electrical demand
    P_offtake : (nn,), W, HP-shaft power offtake per engine
    P_ipp_elec : (nn,), W, electrical power of the IPP starter-generator
    P_ipp_load : (nn,), W, shaft load of the IPP starter-generator
    Q_generator : (nn,), W, generator heat (total)

    Options
    -------
    num_nodes : int
    n_engines : int
    efficiency : float, generator efficiency (shaft to electric)
    ipp_share : float, share of the ``ipp_loads`` supplied by the IPP generator (0..1)
    ipp_rating : float or None, W, electrical rating of the IPP generator
    loads : tuple of str, names of the electrical-load inputs
    ipp_loads : tuple of str, the loads the IPP generator shares (default: the duty cycles)
    """

    def initialize(self):
        self.options.declare("num_nodes", types=int, desc="number of time nodes")
        self.options.declare("n_engines", default=4, types=int, desc="engines sharing the load")
        self.options.declare("efficiency", default=0.9, types=float, desc="generator efficiency")
        self.options.declare("ipp_share", default=0.0, types=float,
                             desc="share of the electrical demand supplied by the IPP")
        self.options.declare("ipp_rating", default=None, types=float, allow_none=True,
                             desc="electrical rating of the IPP generator, W (None: no cap)")
        self.options.declare("loads", default=DUTY_LOADS, types=tuple,
                             desc="names of the electrical-load inputs")
        self.options.declare("ipp_loads", default=DUTY_LOADS, types=tuple,
                             desc="loads of which the IPP generator supplies ipp_share")

    def setup(self):
        nn = self.options["num_nodes"]
        ar = np.arange(nn)
        loads = self.options["loads"]
        # loads and outputs coupled to other subsystems are shared variables
        # (components/variables.py): their units and descriptions are the registry's
        for name in loads:
            if name in SHARED_VARIABLES:
                add_shared_input(self, name, val=np.zeros(nn))
            else:
                self.add_input(name, val=np.zeros(nn), units="W", desc=f"electrical load {name}")
        descs = {"P_demand": "electrical demand", "P_offtake": None,
                 "P_ipp_elec": "electrical power of the IPP starter-generator",
                 "P_ipp_load": None, "Q_generator": None}
        for out, desc in descs.items():
            if desc is None:
                add_shared_output(self, out, val=np.zeros(nn), ref=1e5)
            else:
                self.add_output(out, val=np.zeros(nn), units="W", ref=1e5, desc=desc)
        eta = self.options["efficiency"]
        self.declare_partials("P_demand", loads, rows=ar, cols=ar, val=1.0)
        self.declare_partials("Q_generator", loads, rows=ar, cols=ar, val=1.0 / eta - 1.0)
        self.declare_partials("P_offtake", loads, rows=ar, cols=ar)
        # the loads the IPP generator shares
        self._shared = ([] if self.options["ipp_share"] == 0.0 else
                        [n for n in loads if n in self.options["ipp_loads"]])
        if self._shared:
            self.declare_partials(["P_ipp_elec", "P_ipp_load"], self._shared, rows=ar, cols=ar)

    def _ipp(self, inputs):
        """The IPP generator's power and d(power)/d(shared load)."""
        s, rating = self.options["ipp_share"], self.options["ipp_rating"]
        x = s * sum((inputs[n] for n in self._shared), 0.0 * inputs[self.options["loads"][0]])
        if rating is None:
            return x, s + 0.0 * x
        sp, dsp = softplus(rating - x, RATING_WIDTH * rating)
        return rating - sp, s * dsp

    def compute(self, inputs, outputs):
        eta, n = self.options["efficiency"], self.options["n_engines"]
        demand = sum(inputs[name] for name in self.options["loads"])
        P_ipp, _ = self._ipp(inputs)
        outputs["P_demand"] = demand
        outputs["P_ipp_elec"] = P_ipp
        outputs["P_ipp_load"] = P_ipp / eta
        outputs["P_offtake"] = (demand - P_ipp) / (eta * n)
        outputs["Q_generator"] = demand * (1.0 / eta - 1.0)

    def compute_partials(self, inputs, partials):
        eta, n = self.options["efficiency"], self.options["n_engines"]
        _, dP = self._ipp(inputs)
        for name in self.options["loads"]:
            d = dP if name in self._shared else 0.0
            partials["P_offtake", name] = (1.0 - d) / (eta * n) + 0.0 * dP
            if name in self._shared:
                partials["P_ipp_elec", name] = dP
                partials["P_ipp_load", name] = dP / eta
