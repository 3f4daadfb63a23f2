"""The OpenMDAO component of the propulsion subsystem.

:class:`Turbofan`, an ExplicitComponent that evaluates the engine at every time node by
:func:`evaluate_turbofan`, declares the sparse (node-diagonal) partials from the tables of
:mod:`t2t_mdao.components.propulsion.turbofan.variables` and adds the installed totals.
"""

from pathlib import Path

import numpy as np
import openmdao.api as om

from t2t_mdao.components.propulsion.turbofan.design import design_turbofan
from t2t_mdao.components.propulsion.turbofan.parameters import (
    TurbofanParameters,
    load_engine_parameters,
)
from t2t_mdao.components.propulsion.turbofan.solve import evaluate_turbofan
from t2t_mdao.components.propulsion.turbofan.variables import (
    DEPENDS,
    INPUT_NAMES,
    INPUTS,
    LIMIT_OUTPUTS,
    NO_THRUST_REQ,
    OUTPUTS,
    TOTALS,
)


class Turbofan(om.ExplicitComponent):
    """Propulsion subsystem: the turbofan at every time node (quasi-steady throttle).

    Each node is solved three times (maximum thrust, idle, and the thrust requirement
    clipped smoothly between them) by the vectorized matching solves of
    :func:`evaluate_turbofan`; partials are exact (implicit-function theorem) and computed
    with the values in ``compute`` (``compute_partials`` reuses them).

    Inputs (vector of ``num_nodes``; flows and power per engine)
    ------------------------------------------------------------
    T_amb (K), P_amb (Pa), mach (-): ambient static state and flight Mach number;
    thrust_req (N): net thrust required from one engine;
    W_bleed_fan (kg/s): fan (bypass) bleed, taken at the fan-exit state (Tt13, Pt13);
    W_bleed_hpc (kg/s): HPC bleed, taken at the HPC-exit state (Tt3, Pt3);
    P_offtake (W): HP-shaft power offtake; T_fuel (K): fuel temperature at the combustor.

    Outputs (vector of ``num_nodes``)
    ---------------------------------
    Every name of :data:`OUTPUTS` (per engine: fuel flow, delivered/maximum/idle thrust,
    shortfall and excess, T4 and throttle, TSFC, pressure ratios and flows, station total
    temperatures and pressures 2, 13, 16, 3, 4, 45, 5, 6A, 9, shaft powers, oil heat, entropy
    generation rate of every component, exhaust exergy) and the installed totals of
    :data:`TOTALS` (``n_engines`` times the per-engine value).

    Options
    -------
    num_nodes : int
        Number of time nodes.
    n_engines : int
        Engines installed (4).
    params : TurbofanParameters, dict, str or None
        Cycle parameters: defaults, a mapping of overrides, or a TOML file with an
        ``[engine]`` table.
    maxiter : int
        Newton iterations per matching solve.
    limits : bool
        Also solve the maximum and idle points (True). False skips the outputs
        ``thrust_max``, ``thrust_idle``, ``throttle``, ``thrust_excess`` (and their totals)
        and is about three times faster; ``thrust_shortfall`` then comes from the delivered
        point (see :func:`evaluate_turbofan`).

    Raises
    ------
    TurbofanAnalysisError (om.AnalysisError)
        Inputs outside the model's range, or no converged cycle.
    """

    def initialize(self):
        self.options.declare("num_nodes", default=1, types=int, desc="number of time nodes")
        self.options.declare("n_engines", default=4, types=int, desc="number of engines")
        self.options.declare("params", default=None,
                             types=(TurbofanParameters, dict, str, Path, type(None)),
                             desc="cycle parameters (defaults, overrides or a TOML file)")
        self.options.declare("maxiter", default=40, types=int,
                             desc="Newton iterations per matching solve")
        self.options.declare("limits", default=True, types=bool,
                             desc="also solve the maximum and idle points (outputs thrust_max, "
                                  "thrust_idle, throttle, thrust_excess); False is ~3x faster")

    def setup(self):
        nn = self.options["num_nodes"]
        params = load_engine_parameters(self.options["params"])
        self.design = design_turbofan(params)
        for name, units, default, desc in INPUTS:
            self.add_input(name, val=default * np.ones(nn), units=units, desc=desc)
        ar = np.arange(nn)
        lim = self.options["limits"]
        self._outputs_list = [o for o in OUTPUTS if lim or o[0] not in LIMIT_OUTPUTS]
        self._totals = [t for t in TOTALS if lim or t[1] not in LIMIT_OUTPUTS]
        for name, units, desc in self._outputs_list:
            self.add_output(name, val=np.ones(nn), units=units, desc=desc)
        ne = self.options["n_engines"]
        for name, src in self._totals:
            units = dict((o[0], o[1]) for o in OUTPUTS)[src]
            self.add_output(name, val=np.ones(nn), units=units,
                            desc=f"{src} of the {ne} installed engines")
        self._pairs = []
        of_by_input = {inp: [] for inp in INPUT_NAMES}
        for name in [o[0] for o in self._outputs_list] + [t[0] for t in self._totals]:
            for j, inp in enumerate(INPUT_NAMES):
                if inp == "thrust_req" and name in NO_THRUST_REQ:
                    continue
                if name in DEPENDS and inp not in DEPENDS[name]:
                    continue
                of_by_input[inp].append(name)
                self._pairs.append((name, inp, j))
        # one declaration per input for all the outputs that depend on it (diagonal in the
        # nodes): OpenMDAO checks a sparsity pattern once per call, and the engine of every
        # phase's ODE declares some 400 of them
        for inp, names in of_by_input.items():
            if names:
                self.declare_partials(names, inp, rows=ar, cols=ar)
        self._warm = {}
        self._cache = None

    def _run(self, inputs):
        u = {k: inputs[k] for k in INPUT_NAMES}
        key = tuple(np.asarray(u[k]).tobytes() for k in INPUT_NAMES)
        if self._cache is not None and self._cache[0] == key:
            return self._cache[1], self._cache[2]
        vals, parts = evaluate_turbofan(u, self.design, derivatives=True, warm=self._warm,
                                        maxiter=self.options["maxiter"],
                                        limits=self.options["limits"])
        if not np.iscomplexobj(u["T_amb"]) and not any(np.iscomplexobj(v) for v in u.values()):
            self._cache = (key, vals, parts)
        return vals, parts

    def compute(self, inputs, outputs):
        vals, _ = self._run(inputs)
        ne = self.options["n_engines"]
        for name, _, _ in self._outputs_list:
            outputs[name] = vals[name]
        for name, src in self._totals:
            outputs[name] = ne * vals[src]

    def compute_partials(self, inputs, partials):
        _, parts = self._run(inputs)
        ne = float(self.options["n_engines"])
        src = dict(TOTALS)
        for name, inp, j in self._pairs:
            d = parts[src.get(name, name)][j]
            partials[name, inp] = ne * d if name in src else d
