"""What the thermal systems cost the vehicle: ram-air drag and pumping power of the exchangers."""

import numpy as np
import openmdao.api as om

from t2t_mdao.components.properties.fluids import get_fluid
from t2t_mdao.components.smooth import hyperbolic_max, softplus
from t2t_mdao.components.variables import SHARED_VARIABLES, add_shared_input, add_shared_output


class SystemsDrag(om.ExplicitComponent):
    """Momentum drag of the air the thermal systems take on board.

    ``drag_systems = V sum(W_ram) + sum(F)``: captured ram air loses its flight momentum
    (the exit thrust of the dumped air is neglected, as for the HX 5 ram air of the FTMS);
    forces already computed elsewhere are added.

    Inputs
    ------
    V : (nn,), m/s
    <flow> : (nn,), kg/s, for each name in ``ram_flows``
    <force> : (nn,), N, for each name in ``forces``

    Outputs
    -------
    drag_systems : (nn,), N
    """

    def initialize(self):
        self.options.declare("num_nodes", types=int, desc="number of time nodes")
        self.options.declare("ram_flows", default=(), types=tuple, desc="ram-air flow inputs")
        self.options.declare("forces", default=(), types=tuple, desc="drag-force inputs")

    def setup(self):
        nn = self.options["num_nodes"]
        ar = np.arange(nn)
        add_shared_input(self, "V", val=200.0 * np.ones(nn))
        # flows and forces of other subsystems (W_cooling_air, F_ram_drag) are shared
        # variables (components/variables.py)
        for name in self.options["ram_flows"]:
            if name in SHARED_VARIABLES:
                add_shared_input(self, name, val=np.zeros(nn))
            else:
                self.add_input(name, val=np.zeros(nn), units="kg/s", desc=f"ram air {name}")
            self.declare_partials("drag_systems", name, rows=ar, cols=ar)
        for name in self.options["forces"]:
            if name in SHARED_VARIABLES:
                add_shared_input(self, name, val=np.zeros(nn))
            else:
                self.add_input(name, val=np.zeros(nn), units="N", desc=f"drag force {name}")
            self.declare_partials("drag_systems", name, rows=ar, cols=ar, val=1.0)
        add_shared_output(self, "drag_systems", val=np.zeros(nn), ref=1e3)
        if self.options["ram_flows"]:
            self.declare_partials("drag_systems", "V", rows=ar, cols=ar)

    def compute(self, inputs, outputs):
        W = sum((inputs[n] for n in self.options["ram_flows"]), 0.0)
        F = sum((inputs[n] for n in self.options["forces"]), 0.0)
        outputs["drag_systems"] = W * inputs["V"] + F

    def compute_partials(self, inputs, partials):
        flows = self.options["ram_flows"]
        if flows:
            partials["drag_systems", "V"] = sum(inputs[n] for n in flows)
        for n in flows:
            partials["drag_systems", n] = inputs["V"]


PUMPING_MODES = ("pump", "overboard", "none")


class PumpingPower(om.ExplicitComponent):
    """Electrical power to push an exchanger's streams through its pressure drops.

    Per side, by ``sides``:

    * ``'pump'`` (a closed liquid loop): ``mdot dP / (rho eta)``;
    * ``'overboard'`` (cooling air dumped overboard): a fan supplies what the inlet's
      pressure above ambient does not, ``mdot smax(dP - (P_in - P_amb), 0) / (rho eta)``
      (smooth max, 100 Pa wide);
    * ``'none'`` (a stream whose pressure drop is accounted elsewhere, e.g. bleed air
      through the air cycle).

    A larger pressure drop therefore costs the engines shaft power (docs/model.md §10.2).

    Inputs
    ------
    mdot, dP, T_in, P_in : (nn, 2), kg/s, Pa, K, Pa
    P_amb : (nn,), Pa (with an 'overboard' side)

    Outputs
    -------
    P_pumping : (nn,), W, electrical power of the fans and pumps

    Options
    -------
    num_nodes : int
    fluids : (cold, hot)
    sides : (cold, hot) pumping modes
    efficiency : float, fan/pump efficiency (electric to flow work)
    """

    _WIDTH = 100.0  # Pa, smoothing of the fan's max(0, .)

    def initialize(self):
        self.options.declare("num_nodes", types=int, desc="number of time nodes")
        self.options.declare("fluids", types=tuple, desc="(cold, hot) fluid names")
        self.options.declare("sides", default=("pump", "pump"), types=tuple,
                             desc="pumping mode of each side: pump, overboard or none")
        self.options.declare("efficiency", default=0.7, types=float,
                             desc="fan/pump efficiency, electric to flow work")

    def setup(self):
        nn = self.options["num_nodes"]
        self._fluids = [get_fluid(f) for f in self.options["fluids"]]
        sides = self.options["sides"]
        for m in sides:
            if m not in PUMPING_MODES:
                raise ValueError(f"{self.msginfo}: pumping mode {m!r}; allowed {PUMPING_MODES}")
        for name, units, val, desc in (("mdot", "kg/s", 1.0, "mass flow"),
                                       ("dP", "Pa", 1e3, "pressure drop"),
                                       ("T_in", "K", 300.0, "inlet temperature"),
                                       ("P_in", "Pa", 1e5, "inlet pressure")):
            self.add_input(
                name, val=val * np.ones((nn, 2)), units=units, desc=f"{desc} of each side"
            )
        self._overboard = "overboard" in sides
        if self._overboard:
            add_shared_input(self, "P_amb", val=1e5 * np.ones(nn))
        self.add_output("P_pumping", val=np.zeros(nn), units="W", ref=1e3,
                        desc="electrical pumping power of the fans and pumps")
        active = [j for j, m in enumerate(sides) if m != "none"]
        self._active = active
        rows = np.repeat(np.arange(nn), len(active))
        cols = (2 * np.arange(nn)[:, None] + np.array(active)[None, :]).ravel()
        if active:
            self.declare_partials("P_pumping", ["mdot", "dP", "T_in", "P_in"], rows=rows, cols=cols)
            if self._overboard:
                self.declare_partials("P_pumping", "P_amb", rows=np.arange(nn), cols=np.arange(nn))

    def _terms(self, inputs):
        """Per side: power and its derivatives (nn, 2); inactive sides are zero."""
        T, P, m, dP = inputs["T_in"], inputs["P_in"], inputs["mdot"], inputs["dP"]
        eta = self.options["efficiency"]
        zero = np.zeros_like(T)
        d = {k: zero.copy() for k in ("p", "mdot", "dP", "T_in", "P_in", "P_amb")}
        for j, mode in enumerate(self.options["sides"]):
            if mode == "none":
                continue
            r, drT, drP = self._fluids[j].rho(T[:, j], P[:, j])
            head, dh_ddP, dh_dPin, dh_dPamb = dP[:, j], 1.0, 0.0, 0.0
            if mode == "overboard":
                x = dP[:, j] - (P[:, j] - inputs["P_amb"])
                root = np.sqrt(x * x + self._WIDTH**2)
                head = 0.5 * (x + root)
                dhx = 0.5 * (1.0 + x / root)
                dh_ddP, dh_dPin, dh_dPamb = dhx, -dhx, dhx
            c = m[:, j] / (r * eta)
            p = c * head
            d["p"][:, j] = p
            d["mdot"][:, j] = head / (r * eta)
            d["dP"][:, j] = c * dh_ddP
            d["T_in"][:, j] = -p / r * drT
            d["P_in"][:, j] = -p / r * drP + c * dh_dPin
            d["P_amb"][:, j] = c * dh_dPamb
        return d

    def compute(self, inputs, outputs):
        outputs["P_pumping"] = np.sum(self._terms(inputs)["p"], axis=1)

    def compute_partials(self, inputs, partials):
        if not self._active:
            return
        d = self._terms(inputs)
        a = self._active
        for name in ("mdot", "dP", "T_in", "P_in"):
            partials["P_pumping", name] = d[name][:, a].ravel()
        if self._overboard:
            partials["P_pumping", "P_amb"] = np.sum(d["P_amb"], axis=1)


class CoolingAirFan(om.ExplicitComponent):
    """Inlet pressure of an exchanger's overboard cooling-air side, boosted by its fan.

    The air leaves overboard at the ambient pressure, so it must enter at least at
    ``P_amb + dP``; where the source (ram recovery or fan bleed) gives less, the fan makes up
    the difference. With the gas density of the exchanger at its inlet pressure, the drop
    is ``dP = C / P_hx`` with ``C = dP P_in`` independent of the inlet pressure (the
    exchanger's ``dP_P_in`` output), so the fan's exit pressure is the root of
    ``P_hx = P_amb + C / P_hx``:

        P_hx = smax(P_source, (P_amb + sqrt(P_amb^2 + 4 C)) / 2)     (100 Pa wide)

    which involves no iteration with the exchanger.

    Inputs
    ------
    P_port : (nn, 2), Pa, inlet pressures from the source (side 0 the cooling air)
    dP_P_in : (nn, 2), Pa**2, the exchanger's pressure drop times inlet pressure
    P_amb : (nn,), Pa

    Outputs
    -------
    P_hx : (nn, 2), Pa, inlet pressures of the exchanger (side 1 passed through)
    """

    _WIDTH = 100.0

    def initialize(self):
        self.options.declare("num_nodes", types=int, desc="number of time nodes")

    def setup(self):
        nn = self.options["num_nodes"]
        self.add_input(
            "P_port", val=1e5 * np.ones((nn, 2)), units="Pa", desc="source inlet pressures"
        )
        self.add_input("dP_P_in", val=1e8 * np.ones((nn, 2)), units="Pa**2",
                       desc="exchanger pressure drops times inlet pressures")
        add_shared_input(self, "P_amb", val=1e5 * np.ones(nn))
        self.add_output("P_hx", val=1e5 * np.ones((nn, 2)), units="Pa", ref=1e5,
                        desc="exchanger inlet pressures (cooling air boosted by its fan)")
        ar = np.arange(nn)
        self.declare_partials("P_hx", "P_port", rows=np.arange(2 * nn), cols=np.arange(2 * nn))
        self.declare_partials("P_hx", "dP_P_in", rows=2 * ar, cols=2 * ar)
        self.declare_partials("P_hx", "P_amb", rows=2 * ar, cols=ar)

    def _eval(self, inputs):
        Pa = inputs["P_amb"]
        # C >= 0 physically; a solver iterate may not be: floor it smoothly (1e6 Pa**2 wide,
        # i.e. a 10 Pa drop at 100 kPa)
        C, dC = softplus(inputs["dP_P_in"][:, 0], 1.0e6)
        root = np.sqrt(Pa * Pa + 4.0 * C)
        need = 0.5 * (Pa + root)
        val, da, db = hyperbolic_max(inputs["P_port"][:, 0], need, self._WIDTH)
        return val, da, db, 0.5 * (1.0 + Pa / root), dC / root

    def compute(self, inputs, outputs):
        P = inputs["P_port"].copy()
        P[:, 0] = self._eval(inputs)[0]
        outputs["P_hx"] = P

    def compute_partials(self, inputs, partials):
        _, da, db, dneed_dPa, dneed_dC = self._eval(inputs)
        d_port = np.ones_like(inputs["P_port"])
        d_port[:, 0] = da
        partials["P_hx", "P_port"] = d_port.ravel()
        partials["P_hx", "dP_P_in"] = db * dneed_dC
        partials["P_hx", "P_amb"] = db * dneed_dPa
