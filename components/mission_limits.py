"""Smooth maximum of a quantity over the whole mission (every phase's timeseries).

A limit that must hold over the mission -- the fuel temperature below ~332 K, the IPP
turbine inlet temperature below 1,500 K -- becomes one differentiable number with the
Kreisselmeier-Steinhauser function over all nodes of all phases,

    KS(x) = x_max + ln(sum_i exp(rho (x_i - x_max))) / rho,

which lies between ``max x`` and ``max x + ln(N)/rho`` (N nodes): with ``rho`` in 1/unit of
``x``, the bound on the overestimate is stated in the quantity's own units. ``x_max`` is
taken on the real parts, so complex step passes through.
"""

import numpy as np
import openmdao.api as om


class MissionMaximum(om.ExplicitComponent):
    """KS maximum of one timeseries over several phases.

    Options
    -------
    sizes : list of int, nodes of each phase's timeseries (inputs ``x_0``, ``x_1``, ...)
    units : str, units of the quantity
    rho : float, KS sharpness, 1/units (overestimate <= ln(sum sizes)/rho)
    desc : str, what the quantity is

    Outputs
    -------
    max : scalar, units (smooth maximum)
    """

    def initialize(self):
        self.options.declare("sizes", types=list, desc="timeseries length of each phase")
        self.options.declare("units", types=str, default=None, allow_none=True,
                             desc="units of the quantity")
        self.options.declare("rho", types=float, default=20.0, lower=1e-6,
                             desc="KS sharpness, 1/units")
        self.options.declare("desc", types=str, default="", desc="the quantity")

    def setup(self):
        units, desc = self.options["units"], self.options["desc"]
        for k, n in enumerate(self.options["sizes"]):
            self.add_input(f"x_{k}", val=np.zeros((n, 1)), units=units,
                           desc=f"{desc} over phase {k + 1}")
            self.declare_partials("max", f"x_{k}", rows=np.zeros(n, dtype=int), cols=np.arange(n))
        self.add_output("max", val=0.0, units=units,
                        desc=f"smooth (KS) maximum of the {desc} over the mission")

    def _weights(self, inputs):
        rho = self.options["rho"]
        x = np.concatenate([inputs[f"x_{k}"].ravel() for k in range(len(self.options["sizes"]))])
        xm = np.max(np.real(x))
        e = np.exp(rho * (x - xm))
        s = np.sum(e)
        return xm + np.log(s) / rho, e / s

    def compute(self, inputs, outputs):
        outputs["max"] = self._weights(inputs)[0]

    def compute_partials(self, inputs, partials):
        w = self._weights(inputs)[1]
        start = 0
        for k, n in enumerate(self.options["sizes"]):
            partials["max", f"x_{k}"] = w[start:start + n]
            start += n
