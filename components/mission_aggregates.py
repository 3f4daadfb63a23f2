"""Mission aggregates over every phase's timeseries: smooth maxima and time integrals.

A limit that must hold over the mission -- the fuel temperature below ~332 K, the IPP
turbine inlet temperature below 1,500 K -- becomes one differentiable number with the
Kreisselmeier-Steinhauser function over all nodes of all phases,

    KS(x) = x_max + ln(sum_i exp(rho (x_i - x_max))) / rho,

which lies between ``max x`` and ``max x + ln(N)/rho`` (N nodes): with ``rho`` in 1/unit of
``x``, the bound on the overestimate is stated in the quantity's own units. ``x_max`` is
taken on the real parts, so complex step passes through.

A mission total -- exergy destroyed, fuel exergy spent -- is the time integral of a rate,
taken with each collocation segment's own interpolating quadrature (:func:`segment_weights`:
Simpson's rule on the three nodes of a Gauss-Lobatto order-3 segment, the rule its
Hermite-Simpson collocation integrates a state with).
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


def segment_weights(node_ptau, segment_indices, duration):
    """Quadrature weights (s) of one phase's timeseries nodes.

    Each segment's rule integrates the polynomial through its nodes exactly (weights of
    the Lagrange basis); nodes shared by two segments carry both segments' weights.

    Parameters
    ----------
    node_ptau : (n,) array, node positions in phase tau (-1..1)
    segment_indices : (n_seg, 2) int array, [start, end) of each segment's nodes
    duration : float, phase duration, s
    """
    w = np.zeros(len(node_ptau))
    for start, end in segment_indices:
        tau = np.asarray(node_ptau[start:end], dtype=float)
        a, b = tau[0], tau[-1]
        x = (tau - a) / (b - a)  # 0..1 within the segment (well-conditioned Vandermonde)
        k = np.arange(len(x))
        moments = 1.0 / (k + 1.0)
        w_seg = np.linalg.solve(np.vander(x, increasing=True).T, moments)
        w[start:end] += w_seg * (b - a) * 0.5 * duration
    return w


class MissionIntegral(om.ExplicitComponent):
    """Time integrals of several rates over all phases of the mission.

    Options
    -------
    weights : list of (n_k,) arrays, quadrature weights of each phase's nodes, s
        (:func:`segment_weights`)
    quantities : dict, name -> (rate units, integral units, description); inputs
        ``<name>_<k>`` (phase k's timeseries), output ``<name>``

    Outputs
    -------
    <name> : scalar, integral units
    """

    def initialize(self):
        self.options.declare("weights", types=list, desc="quadrature weights of each phase, s")
        self.options.declare("quantities", types=dict,
                             desc="name -> (rate units, integral units, description)")

    def setup(self):
        weights = self.options["weights"]
        for name, (units, total_units, desc) in self.options["quantities"].items():
            self.add_output(name, val=0.0, units=total_units,
                            desc=f"mission integral of the {desc}")
            for k, w in enumerate(weights):
                n = len(w)
                self.add_input(f"{name}_{k}", val=np.zeros((n, 1)), units=units,
                               desc=f"{desc} over phase {k + 1}")
                # the rate's units times seconds, converted to the integral's units
                scale = om.convert_units(1.0, f"({units})*s", total_units)
                self.declare_partials(name, f"{name}_{k}", rows=np.zeros(n, dtype=int),
                                      cols=np.arange(n), val=np.asarray(w) * scale)

    def compute(self, inputs, outputs):
        weights = self.options["weights"]
        for name, (units, total_units, _) in self.options["quantities"].items():
            scale = om.convert_units(1.0, f"({units})*s", total_units)
            outputs[name] = scale * sum(np.dot(w, inputs[f"{name}_{k}"].ravel())
                                        for k, w in enumerate(weights))
