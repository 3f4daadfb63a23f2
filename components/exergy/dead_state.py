"""The exergy dead state of the mission: local ambient (default) or fixed (docs/model.md §8.1)."""

import numpy as np
import openmdao.api as om

from t2t_mdao.components.constants import P_STD, T_STD
from t2t_mdao.components.variables import add_shared_input, add_shared_output


class DeadState(om.ExplicitComponent):
    """Exergy dead state: local ambient (default) or fixed 298.15 K / 101.325 kPa.

    Inputs
    ------
    T_amb, P_amb : (nn,), K, Pa

    Outputs
    -------
    T0, P0 : (nn,), K, Pa

    Options
    -------
    num_nodes : int
    mode : 'local_ambient' or 'fixed'
    """

    def initialize(self):
        self.options.declare("num_nodes", types=int, desc="number of time nodes")
        self.options.declare("mode", default="local_ambient", values=("local_ambient", "fixed"),
                             desc="dead-state definition")

    def setup(self):
        nn = self.options["num_nodes"]
        ar = np.arange(nn)
        add_shared_input(self, "T_amb", val=288.15 * np.ones(nn))
        add_shared_input(self, "P_amb", val=P_STD * np.ones(nn))
        add_shared_output(self, "T0", val=288.15 * np.ones(nn))
        self.add_output("P0", val=P_STD * np.ones(nn), units="Pa", desc="dead-state pressure")
        if self.options["mode"] == "local_ambient":
            self.declare_partials("T0", "T_amb", rows=ar, cols=ar, val=1.0)
            self.declare_partials("P0", "P_amb", rows=ar, cols=ar, val=1.0)

    def compute(self, inputs, outputs):
        if self.options["mode"] == "local_ambient":
            outputs["T0"] = inputs["T_amb"]
            outputs["P0"] = inputs["P_amb"]
        else:
            outputs["T0"] = T_STD
            outputs["P0"] = P_STD
