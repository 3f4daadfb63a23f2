"""The interface both mission models of an exchanger share.

:class:`~t2t_mdao.components.hx.transient.TransientOSFHX` (multi-node, offset-strip fins) and
:class:`~t2t_mdao.components.hx.lumped.LumpedHX` (the original's lumped model) are
interchangeable in the mission (``[hx] model`` / ``[thermal] models``): both read the node
inputs of :data:`NODE_INPUTS` and the sizing outputs of :data:`STATIC_INPUTS` (or a subset,
:meth:`HXModel.static_inputs`), give the outputs ``T_out``, ``Q``, ``dP``, ``dP_P_in``,
``Sgen`` and ``Xdot_des`` per node, and implement :class:`HXModel`: their states, their
static inputs and their steady state for given inlet conditions (the start of a mission
and, with ``[thermal] hx_dynamics = "quasi_steady"``, every node's solution).

Side index 0 is the cold stream, 1 the hot stream, in every ``(..., 2)`` array.
"""

import numpy as np
import openmdao.api as om

from t2t_mdao.components.constants import DEFAULT_ETA_0, P_STD
from t2t_mdao.components.variables import SHARED_VARIABLES

#: Static inputs (sizing outputs): name -> (shape, units, default, description).
STATIC_INPUTS = {  # defaults: the globally sized HX 1 (PAO-air) at its design point
    "A_s": ((2,), "m**2", [57.0, 32.7], "heat-transfer area of each side"),
    "A_c": ((2,), "m**2", [0.0701, 0.0392], "free-flow area of each side"),
    "D_h": ((2,), "m", [1.52e-3, 1.48e-3], "hydraulic diameter of each side"),
    "alpha": ((2,), None, [0.0783, 0.0783], "fin aspect ratio s/h of each side"),
    "delta": ((2,), None, [0.0158, 0.0417], "fin ratio t_f/l of each side"),
    "gamma": ((2,), None, [0.120, 0.120], "fin ratio t_f/s of each side"),
    "eta_0": ((2,), None, [DEFAULT_ETA_0, DEFAULT_ETA_0], "overall surface efficiency"),
    "L": ((1,), "m", [0.308], "core length in the flow direction"),
    "m_metal": ((1,), "kg", [20.6], "metal mass of the core"),
    "m_fluid": ((2,), "kg", [0.0268, 9.39], "fluid hold-up of each side in the core"),
}
#: Static inputs of the variable fin efficiency (``fin_efficiency = "variable"``, docs/model.md
#: §7.5), read instead of ``eta_0``; defaults: the globally sized HX 1 as above.
FIN_STATIC_INPUTS = {
    "b": ((2,), "m", [10.7e-3, 10.7e-3], "plate gap of each side"),
    "t_f": ((2,), "m", [1.0e-4, 1.0e-4], "fin thickness of each side"),
    "phi_fin": ((2,), None, [0.928, 0.929], "fin share of the heat-transfer area of each side"),
}


#: Static inputs of the engineering pressure drop (``physics = "engineering"``, docs/model.md
#: §7.11): the porosity of each side sets its entrance and exit losses.
CORE_STATIC_INPUTS = {
    "sigma": ((2,), None, [0.80, 0.80], "porosity (free-flow to frontal area) of each side"),
}


def static_input_table(fin_efficiency="fixed", physics="original"):
    """The static inputs of a multi-node model: :data:`STATIC_INPUTS`, with the variable fin
    efficiency ``FIN_STATIC_INPUTS`` in place of ``eta_0``, and with the engineering
    physics ``CORE_STATIC_INPUTS``."""
    table = dict(STATIC_INPUTS)
    if fin_efficiency == "variable":
        table = {k: v for k, v in table.items() if k != "eta_0"}
        table.update(FIN_STATIC_INPUTS)
    if physics == "engineering":
        table.update(CORE_STATIC_INPUTS)
    return table


#: Per-node inputs: name -> (shape after num_nodes, units, default, description); ``T0`` is
#: the mission's shared dead-state temperature (units and description of the registry).
NODE_INPUTS = {
    "T_in": ((2,), "K", [284.45, 321.56], "inlet temperature of each side"),
    "mdot": ((2,), "kg/s", [5.1021, 1.8144], "mass flow of each side"),
    "P_in": ((2,), "Pa", [P_STD, P_STD], "inlet pressure of each side"),
    "T0": ((), SHARED_VARIABLES["T0"].units, 288.15, SHARED_VARIABLES["T0"].desc),
}
#: Start value of every temperature the models solve for, K.
T_GUESS = 300.0


class HXModel:
    """What a mission exchanger model declares (a mixin of its OpenMDAO system).

    The thermal builder (``t2t_mdao/mission/thermal.py``) uses only these methods and the
    names of this module: states become dymos states (or, quasi-steady, implicit outputs
    with zero rates), static inputs trajectory parameters fed by the pre-mission sizing.
    """

    def state_info(self):
        """The model's states: ``{name: {"rate_source", "shape", "units", "ref",
        "defect_ref"}}``, names local to the model."""
        raise NotImplementedError

    def static_inputs(self):
        """Names of the static (sizing) inputs the model reads, keys of
        :data:`STATIC_INPUTS` (or of the model's own additions)."""
        raise NotImplementedError

    def steady_state(self, geometry, T_in, mdot, P_in=None, T0=None, return_outputs=False):
        """The model's steady states for given inlet conditions.

        Parameters
        ----------
        geometry : dict
            Static inputs by name.
        T_in, mdot : (2,) or (m, 2) arrays
            Inlet temperatures (K) and mass flows (kg/s) of both sides, at one or ``m``
            operating points.
        P_in : (2,) or (m, 2) array, optional
            Inlet pressures, Pa (1 atm by default).
        T0 : float or (m,) array, optional
            Dead-state temperature, K, for models whose returned outputs need it.
        return_outputs : bool
            Also return the model's outputs at the steady state under ``"outputs"``.

        Returns
        -------
        dict
            ``{state name: value}`` (shapes of :meth:`state_info`, with a leading ``m``).
        """
        raise NotImplementedError


# ------------------------------------------------------------------------------------------
# Steady state: one mechanism for every model
# ------------------------------------------------------------------------------------------
class ZeroRates(om.ImplicitComponent):
    """States as implicit outputs whose residuals are the model's state rates.

    Closing ``state -> model -> rate -> residual`` in a Newton-solved group gives the steady
    state of every time node at once (``rate = 0``).

    Options
    -------
    num_nodes : int
    states : dict, ``{state name: {"rate_source", "shape", "units"}}`` (a state listing)
    lower, upper : float, bounds of every state (K), enforced by the line search
    """

    def initialize(self):
        self.options.declare("num_nodes", default=1, types=int, desc="number of time nodes")
        self.options.declare("states", types=dict, desc="state listing of the model")
        self.options.declare("lower", default=200.0, types=float, desc="state lower bound, K")
        self.options.declare("upper", default=1000.0, types=float, desc="state upper bound, K")

    def setup(self):
        nn = self.options["num_nodes"]
        for name, s in self.options["states"].items():
            shape = (nn,) + tuple(s["shape"])
            self.add_output(name, val=T_GUESS * np.ones(shape), units=s["units"], ref=100.0,
                            lower=self.options["lower"], upper=self.options["upper"],
                            desc=f"steady value of state {name}")
            self.add_input(s["rate_source"], val=np.zeros(shape), units=f"{s['units']}/s",
                           desc=f"rate of state {name} (driven to zero)")
            ar = np.arange(int(np.prod(shape)))
            self.declare_partials(name, s["rate_source"], rows=ar, cols=ar, val=1.0)

    def apply_nonlinear(self, inputs, outputs, residuals):
        for name, s in self.options["states"].items():
            residuals[name] = inputs[s["rate_source"]]


class SteadyExchanger(om.Group):
    """An exchanger model held at its steady state at every node.

    The model's states become implicit outputs (:class:`ZeroRates`: residual = rate), converged
    by the Newton solve of whatever group contains it: a mission phase's
    (``[thermal] hx_dynamics = "quasi_steady"``) or the exchanger's own steady-state solve
    (:class:`~t2t_mdao.components.hx.transient.TransientOSFHXSteady`). The model's outputs are
    unchanged, its storage terms vanish.

    Options
    -------
    model : HXModel
        The exchanger model instance (not set up).
    states : dict
        Its state listing (:meth:`HXModel.state_info`).
    num_nodes : int
    lower, upper : float
        Bounds of every state, K (the line search keeps iterates inside).
    """

    def initialize(self):
        self.options.declare("model", desc="the exchanger model instance", recordable=False)
        self.options.declare("states", types=dict, desc="the model's state listing")
        self.options.declare("num_nodes", types=int, desc="number of time nodes")
        self.options.declare("lower", default=200.0, types=float, desc="state lower bound, K")
        self.options.declare("upper", default=1000.0, types=float, desc="state upper bound, K")

    def setup(self):
        o = self.options
        self.add_subsystem("model", o["model"], promotes=["*"])
        self.add_subsystem("steady", ZeroRates(num_nodes=o["num_nodes"], states=o["states"],
                                               lower=o["lower"], upper=o["upper"]),
                           promotes=["*"])
