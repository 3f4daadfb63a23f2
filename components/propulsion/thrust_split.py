"""The installed thrust required, split equally over the engines (docs/model.md §5.6)."""

import numpy as np
import openmdao.api as om

from t2t_mdao.components.variables import add_shared_input, add_shared_output


class ThrustSplit(om.ExplicitComponent):
    """Thrust required of each engine: ``thrust_req = thrust_required / n_engines``.

    Inputs
    ------
    thrust_required : (nn,), N, installed
    Outputs
    -------
    thrust_req : (nn,), N, per engine
    """

    def initialize(self):
        self.options.declare("num_nodes", types=int, desc="number of time nodes")
        self.options.declare("n_engines", default=4, types=int, desc="installed engines")

    def setup(self):
        nn = self.options["num_nodes"]
        ar = np.arange(nn)
        add_shared_input(self, "thrust_required", val=np.ones(nn))
        add_shared_output(self, "thrust_req", val=np.ones(nn))
        self.declare_partials("thrust_req", "thrust_required", rows=ar, cols=ar,
                              val=1.0 / self.options["n_engines"])

    def compute(self, inputs, outputs):
        outputs["thrust_req"] = inputs["thrust_required"] / self.options["n_engines"]
