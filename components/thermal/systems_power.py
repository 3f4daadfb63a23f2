"""What the thermal systems cost the vehicle: ram-air drag and pumping power of the exchangers."""

import numpy as np
import openmdao.api as om

from t2t_mdao.components.constants import R_AIR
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


PUMPING_MODES = ("pump", "overboard", "fan", "none")
#: Modes of a side whose air leaves overboard, its fan making up what the source lacks.
FAN_MODES = ("overboard", "fan")


class PumpingPower(om.ExplicitComponent):
    """Electrical power to push an exchanger's streams through its pressure drops.

    Per side, by ``sides``:

    * ``'pump'`` (a closed liquid loop): ``mdot dP / (rho eta)``;
    * ``'overboard'`` (cooling air dumped overboard, the original's incompressible fan): a
      fan supplies the pressure rise ``dp = smax(dP - (P_in - P_amb), 0)`` the inlet's
      pressure above ambient does not, at ``mdot dp / (rho eta)`` (smooth max, 100 Pa wide);
    * ``'fan'`` (the same fan, compressible: docs/model.md §7.11): the adiabatic work of
      the pressure ratio ``PR = 1 + dp / P_in``,
      ``mdot c_p T_in (PR**(R/c_p) - 1) / eta``, which tends to the incompressible form
      for small rises;
    * ``'none'`` (a stream whose pressure drop is accounted elsewhere, e.g. bleed air
      through the air cycle).

    A larger pressure drop therefore costs the engines shaft power (docs/model.md §10.2).

    Inputs
    ------
    mdot, dP, T_in, P_in : (nn, 2), kg/s, Pa, K, Pa
        ``P_in`` is the pressure the source delivers (before a fan).
    P_amb : (nn,), Pa (with an 'overboard' or 'fan' side)

    Outputs
    -------
    P_pumping : (nn,), W, electrical power of the fans and pumps
    fan_pressure_ratio : (nn,), the fan's ``PR`` (with an 'overboard' or 'fan' side; 1 where
        the source's pressure suffices)

    Options
    -------
    num_nodes : int
    fluids : (cold, hot)
    sides : (cold, hot) pumping modes, at most one of them a fan
    efficiency : float, fan/pump efficiency (electric to flow work)
    """

    _WIDTH = 100.0  # Pa, smoothing of the fan's max(0, .)

    def initialize(self):
        self.options.declare("num_nodes", types=int, desc="number of time nodes")
        self.options.declare("fluids", types=tuple, desc="(cold, hot) fluid names")
        self.options.declare("sides", default=("pump", "pump"), types=tuple,
                             desc="pumping mode of each side: pump, overboard, fan or none")
        self.options.declare("efficiency", default=0.7, types=float,
                             desc="fan/pump efficiency, electric to flow work")

    def setup(self):
        nn = self.options["num_nodes"]
        self._fluids = [get_fluid(f) for f in self.options["fluids"]]
        sides = self.options["sides"]
        for m in sides:
            if m not in PUMPING_MODES:
                raise ValueError(f"{self.msginfo}: pumping mode {m!r}; allowed {PUMPING_MODES}")
        fans = [j for j, m in enumerate(sides) if m in FAN_MODES]
        if len(fans) > 1:
            raise ValueError(f"{self.msginfo}: at most one side may have a fan, got {sides}")
        for j in fans:
            if sides[j] == "fan" and not self._fluids[j].is_gas:
                raise ValueError(f"{self.msginfo}: a fan side must carry a gas, side {j} "
                                 f"carries {self.options['fluids'][j]}")
        self._fan = fans[0] if fans else None
        for name, units, val, desc in (("mdot", "kg/s", 1.0, "mass flow"),
                                       ("dP", "Pa", 1e3, "pressure drop"),
                                       ("T_in", "K", 300.0, "inlet temperature"),
                                       ("P_in", "Pa", 1e5, "inlet pressure")):
            self.add_input(
                name, val=val * np.ones((nn, 2)), units=units, desc=f"{desc} of each side"
            )
        if self._fan is not None:
            add_shared_input(self, "P_amb", val=1e5 * np.ones(nn))
        self.add_output("P_pumping", val=np.zeros(nn), units="W", ref=1e3,
                        desc="electrical pumping power of the fans and pumps")
        active = [j for j, m in enumerate(sides) if m != "none"]
        self._active = active
        rows = np.repeat(np.arange(nn), len(active))
        cols = (2 * np.arange(nn)[:, None] + np.array(active)[None, :]).ravel()
        ar = np.arange(nn)
        if active:
            self.declare_partials("P_pumping", ["mdot", "dP", "T_in", "P_in"], rows=rows, cols=cols)
        if self._fan is not None:
            self.declare_partials("P_pumping", "P_amb", rows=ar, cols=ar)
            self.add_output("fan_pressure_ratio", val=np.ones(nn),
                            desc="pressure ratio of the cooling-air fan (1: not needed)")
            fan_cols = 2 * ar + self._fan
            self.declare_partials("fan_pressure_ratio", ["dP", "P_in"], rows=ar, cols=fan_cols)
            self.declare_partials("fan_pressure_ratio", "P_amb", rows=ar, cols=ar)

    def _fan_head(self, inputs, j):
        """The fan's pressure rise of side ``j`` and its derivatives (dP, P_in, P_amb)."""
        x = inputs["dP"][:, j] - (inputs["P_in"][:, j] - inputs["P_amb"])
        head, dhx, _ = hyperbolic_max(x, 0.0, self._WIDTH)  # smooth max(x, 0)
        return head, dhx, -dhx, dhx

    def _terms(self, inputs):
        """Per side: power and its derivatives (nn, 2); inactive sides are zero."""
        T, P, m, dP = inputs["T_in"], inputs["P_in"], inputs["mdot"], inputs["dP"]
        eta = self.options["efficiency"]
        zero = np.zeros_like(T)
        d = {k: zero.copy() for k in ("p", "mdot", "dP", "T_in", "P_in", "P_amb")}
        for j, mode in enumerate(self.options["sides"]):
            if mode == "none":
                continue
            if mode == "fan":
                self._adiabatic_fan(inputs, j, d)
                continue
            r, drT, drP = self._fluids[j].rho(T[:, j], P[:, j])
            head, dh_ddP, dh_dPin, dh_dPamb = dP[:, j], 1.0, 0.0, 0.0
            if mode == "overboard":
                head, dh_ddP, dh_dPin, dh_dPamb = self._fan_head(inputs, j)
            c = m[:, j] / (r * eta)
            p = c * head
            d["p"][:, j] = p
            d["mdot"][:, j] = head / (r * eta)
            d["dP"][:, j] = c * dh_ddP
            d["T_in"][:, j] = -p / r * drT
            d["P_in"][:, j] = -p / r * drP + c * dh_dPin
            d["P_amb"][:, j] = c * dh_dPamb
        return d

    def _adiabatic_fan(self, inputs, j, d):
        """``mdot c_p T (PR**k - 1) / eta``, ``k = R/c_p``, ``PR = 1 + head/P_in``."""
        T, P, m = inputs["T_in"][:, j], inputs["P_in"][:, j], inputs["mdot"][:, j]
        eta = self.options["efficiency"]
        head, dh_ddP, dh_dPin, dh_dPamb = self._fan_head(inputs, j)
        cp, dcp, _ = self._fluids[j].cp(T)
        k = R_AIR / cp
        PR = 1.0 + head / P
        g = PR**k
        w = cp * T * (g - 1.0) / eta  # specific electrical work, J/kg
        dw_dPR = cp * T * k * g / PR / eta
        dw_dcp = T * (g - 1.0 - k * g * np.log(PR)) / eta
        d["p"][:, j] = m * w
        d["mdot"][:, j] = w
        d["dP"][:, j] = m * dw_dPR * dh_ddP / P
        d["P_in"][:, j] = m * dw_dPR * (dh_dPin / P - head / P**2)
        d["P_amb"][:, j] = m * dw_dPR * dh_dPamb / P
        d["T_in"][:, j] = m * (cp * (g - 1.0) / eta + dw_dcp * dcp)

    def compute(self, inputs, outputs):
        outputs["P_pumping"] = np.sum(self._terms(inputs)["p"], axis=1)
        if self._fan is not None:
            head = self._fan_head(inputs, self._fan)[0]
            outputs["fan_pressure_ratio"] = 1.0 + head / inputs["P_in"][:, self._fan]

    def compute_partials(self, inputs, partials):
        if not self._active:
            return
        d = self._terms(inputs)
        a = self._active
        for name in ("mdot", "dP", "T_in", "P_in"):
            partials["P_pumping", name] = d[name][:, a].ravel()
        if self._fan is not None:
            partials["P_pumping", "P_amb"] = np.sum(d["P_amb"], axis=1)
            j = self._fan
            head, dh_ddP, dh_dPin, dh_dPamb = self._fan_head(inputs, j)
            P = inputs["P_in"][:, j]
            partials["fan_pressure_ratio", "dP"] = dh_ddP / P
            partials["fan_pressure_ratio", "P_in"] = dh_dPin / P - head / P**2
            partials["fan_pressure_ratio", "P_amb"] = dh_dPamb / P


class CoolingAirFanBalance(om.ImplicitComponent):
    """Inlet pressure of an exchanger's cooling air, boosted by its fan, for a pressure drop
    that depends on it (the compressible drop of docs/model.md §7.11).

    The air leaves overboard at ambient pressure, so it must enter at least at
    ``P_amb + dP(P_hx)``; where the source (ram recovery or fan bleed) gives more, a valve
    throttles it to the flow the controller sets. The exchanger's inlet pressure is the root
    of

        R = P_hx - smax(P_source, P_amb + dP(P_hx)) = 0          (100 Pa wide),

    converged with the rest of the mission phase (its Newton solve; the closed form of
    :class:`CoolingAirFan` holds only for the original's drop at the inlet density). Side 1
    passes its source pressure through.

    Inputs
    ------
    P_port : (nn, 2), Pa, inlet pressures from the source (side 0 the cooling air)
    dP : (nn, 2), Pa, the exchanger's pressure drops
    P_amb : (nn,), Pa

    Outputs
    -------
    P_hx : (nn, 2), Pa, inlet pressures of the exchanger
    """

    _WIDTH = 100.0

    def initialize(self):
        self.options.declare("num_nodes", types=int, desc="number of time nodes")

    def setup(self):
        nn = self.options["num_nodes"]
        self.add_input("P_port", val=1e5 * np.ones((nn, 2)), units="Pa",
                       desc="source inlet pressures")
        self.add_input("dP", val=1e4 * np.ones((nn, 2)), units="Pa",
                       desc="exchanger pressure drops")
        add_shared_input(self, "P_amb", val=1e5 * np.ones(nn))
        self.add_output("P_hx", val=1.5e5 * np.ones((nn, 2)), units="Pa", ref=1e5, res_ref=1e5,
                        lower=1.0e3, desc="exchanger inlet pressures (cooling air boosted by "
                                          "its fan)")
        ar = np.arange(nn)
        a2 = np.arange(2 * nn)
        self.declare_partials("P_hx", "P_hx", rows=a2, cols=a2, val=1.0)
        self.declare_partials("P_hx", "P_port", rows=a2, cols=a2)
        self.declare_partials("P_hx", "dP", rows=2 * ar, cols=2 * ar)
        self.declare_partials("P_hx", "P_amb", rows=2 * ar, cols=ar)

    def _need(self, inputs):
        return hyperbolic_max(inputs["P_port"][:, 0], inputs["P_amb"] + inputs["dP"][:, 0],
                              self._WIDTH)

    def apply_nonlinear(self, inputs, outputs, residuals):
        res = outputs["P_hx"] - inputs["P_port"]
        res[:, 0] = outputs["P_hx"][:, 0] - self._need(inputs)[0]
        residuals["P_hx"] = res

    def guess_nonlinear(self, inputs, outputs, residuals):
        # an inlet pressure at or below the exit's has no flow: start such nodes at the drop
        # the present iterate gives (the phase's seeds are physical otherwise)
        P = outputs["P_hx"]
        bad = np.real(P[:, 0]) <= np.real(inputs["P_amb"])
        if np.any(bad):
            P[bad, 0] = np.real(self._need(inputs)[0])[bad]
        P[:, 1] = inputs["P_port"][:, 1]

    def linearize(self, inputs, outputs, partials):
        _, da, db = self._need(inputs)
        d_port = -np.ones_like(inputs["P_port"])
        d_port[:, 0] = -da
        partials["P_hx", "P_port"] = d_port.ravel()
        partials["P_hx", "dP"] = -db
        partials["P_hx", "P_amb"] = -db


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
