"""Fuel accounting of the mission: tank mass and fuel used by consumer."""

import numpy as np
import openmdao.api as om

from t2t_mdao.components.variables import add_shared_input


class FuelConsumption(om.ExplicitComponent):
    """Rates of the fuel states: tank mass and the fuel used by the engines and the IPP.

    Inputs
    ------
    W_fuel_engines : (nn,), kg/s, installed engine fuel flow
    W_fuel_ipp : (nn,), kg/s, integrated power package fuel flow

    Outputs
    -------
    m_fuel_rate : (nn,), kg/s, d(m_fuel)/dt = -(engines + IPP)
    fuel_used_engine_rate, fuel_used_ipp_rate : (nn,), kg/s
    """

    def initialize(self):
        self.options.declare("num_nodes", types=int, desc="number of time nodes")

    def setup(self):
        nn = self.options["num_nodes"]
        ar = np.arange(nn)
        add_shared_input(self, "W_fuel_engines", val=np.ones(nn))
        add_shared_input(self, "W_fuel_ipp", val=np.zeros(nn))
        self.add_output("m_fuel_rate", val=-np.ones(nn), units="kg/s",
                        tags=["dymos.state_rate_source:m_fuel", "dymos.state_units:kg"],
                        desc="rate of change of the fuel in the tanks")
        self.add_output("fuel_used_engine_rate", val=np.ones(nn), units="kg/s",
                        tags=["dymos.state_rate_source:fuel_used_engine", "dymos.state_units:kg"],
                        desc="engine fuel burn rate")
        self.add_output("fuel_used_ipp_rate", val=np.zeros(nn), units="kg/s",
                        tags=["dymos.state_rate_source:fuel_used_ipp", "dymos.state_units:kg"],
                        desc="IPP fuel burn rate")
        for name in ("W_fuel_engines", "W_fuel_ipp"):
            self.declare_partials("m_fuel_rate", name, rows=ar, cols=ar, val=-1.0)
        self.declare_partials(
            "fuel_used_engine_rate", "W_fuel_engines", rows=ar, cols=ar, val=1.0
        )
        self.declare_partials("fuel_used_ipp_rate", "W_fuel_ipp", rows=ar, cols=ar, val=1.0)

    def compute(self, inputs, outputs):
        outputs["m_fuel_rate"] = -(inputs["W_fuel_engines"] + inputs["W_fuel_ipp"])
        outputs["fuel_used_engine_rate"] = inputs["W_fuel_engines"]
        outputs["fuel_used_ipp_rate"] = inputs["W_fuel_ipp"]
