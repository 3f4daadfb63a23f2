"""A buildable plate-fin core: both sides' layers stacked in one block (docs/model.md §7.11).

The original's sizing (and ``physics = "original"``) gives each side the free-flow area its
own share of the transfer units needs, so the two sides need unrelated frontal areas: not a
stack that can be built. Here the core is a block of width ``W`` and flow length ``L`` whose
height repeats a cell of ``p_cold`` cold and ``p_hot`` hot layers (``layer_pattern``: 1:1
alternating, 2:1 ...) ``N`` times, each layer a fin of height ``h`` between parting plates of
thickness ``t``. With the stack's width-cells product ``X = N W``

    A_c,side = p_side X h s / (s + t_f)                (free-flow area of each side)
    UA = 1 / (1/(eta_0 h_film A_s)_cold + R_wall + 1/(eta_0 h_film A_s)_hot)
    R_wall = t_wall / (k_metal A_wall),  A_wall = 2 min(p_cold, p_hot) X L,  t_wall = mean t

(the minority side's layers are each flanked by two plates that face the other stream) and
``X`` is the one unknown: the overall conductance must equal the ``UA = Ntu C_min`` the design
duty demands. ``UA`` rises monotonically with ``X`` (a larger flow area trades film
coefficient for surface), so the root is unique; :class:`StackedCore` finds it by Newton on
``ln X``.
"""

import numpy as np
import openmdao.api as om
from scipy.optimize import brentq

from t2t_mdao.components.constants import DEFAULT_ETA_0, DEFAULT_MATERIAL, MATERIALS
from t2t_mdao.components.hx.geometry import (
    FIN_EFFICIENCY_MODES,
    add_film_side_inputs,
    declare_fin_efficiency_options,
    surface_efficiency,
)
from t2t_mdao.components.hx.osf_correlations import MB_J, blended_power_law

#: Cold and hot layers in one repeating cell of the stack by default: alternating.
DEFAULT_LAYER_PATTERN = (1, 1)


def _check_pattern(pattern):
    if len(pattern) != 2 or any(int(p) != p or p < 1 for p in pattern):
        raise ValueError(f"layer_pattern {pattern!r} must be two positive integers "
                         f"(cold, hot layers per cell)")
    return np.array(pattern, dtype=float)


class StackFlowAreas(om.ExplicitComponent):
    """Free-flow area of each side of a stacked core from its width-cells product.

    ``A_c = p X h s / (s + t_f)`` with ``X = exp(ln_X)``.

    Inputs
    ------
    ln_X : scalar, ln(m)
        Logarithm of the width-cells product ``X = N W`` (m).
    h, s, t_f : (2,), m
        Fin height, channel width and thickness of each side.

    Outputs
    -------
    A_c : (2,), m**2
    X : scalar, m

    Options
    -------
    layer_pattern : (int, int)
        Cold and hot layers per cell.
    """

    def initialize(self):
        self.options.declare("layer_pattern", default=DEFAULT_LAYER_PATTERN, types=tuple,
                             desc="cold and hot layers per repeating cell")

    def setup(self):
        self._p = _check_pattern(self.options["layer_pattern"])
        self.add_input("ln_X", val=np.log(0.5), desc="ln of the width-cells product X (m)")
        for name, val, desc in (("h", 9e-3, "fin height"), ("s", 1.8e-3, "fin channel width"),
                                ("t_f", 1e-4, "fin thickness")):
            self.add_input(name, val=val * np.ones(2), units="m", desc=desc)
        # positive lower bounds: the Newton step of StackedCore is cut back before any of
        # these would cross zero (their logarithms are taken downstream)
        self.add_output("A_c", val=0.01 * np.ones(2), units="m**2", lower=1e-12,
                        desc="free-flow area")
        self.add_output("X", val=0.5, units="m", lower=1e-12,
                        desc="width-cells product N W of the stack")
        ar = np.arange(2)
        self.declare_partials("A_c", "ln_X")
        self.declare_partials("A_c", ["h", "s", "t_f"], rows=ar, cols=ar)
        self.declare_partials("X", "ln_X")

    def areas(self, ln_X, h, s, t_f):
        """``(A_c, X)`` of the stack at ``ln_X``."""
        X = np.exp(ln_X)
        return self._p * X * h * s / (s + t_f), X

    def compute(self, inputs, outputs):
        outputs["A_c"], outputs["X"] = self.areas(inputs["ln_X"], inputs["h"], inputs["s"],
                                                  inputs["t_f"])

    def compute_partials(self, inputs, partials):
        s, tf, h = inputs["s"], inputs["t_f"], inputs["h"]
        X = np.exp(inputs["ln_X"])
        A = self._p * X * h * s / (s + tf)
        partials["A_c", "ln_X"] = A
        partials["A_c", "h"] = A / h
        partials["A_c", "s"] = A * (1.0 / s - 1.0 / (s + tf))
        partials["A_c", "t_f"] = -A / (s + tf)
        partials["X", "ln_X"] = X


class SideConductance(om.ExplicitComponent):
    """Reynolds number, film coefficient, surface efficiency and ``eta_0 h A_s`` of each side.

    ``Re = mdot D_h / (A_c mu)``, Manglik-Bergles ``j(Re)``, ``h = j G c_p Pr^(-2/3)``,
    ``A_s = 4 L A_c / D_h``; ``eta_0`` fixed, or (``fin_efficiency='variable'``) the
    straight-fin ``eta_0 = 1 - phi_fin (1 - tanh(u)/u)``, ``u = (b/2) sqrt(2 h / (k_m t_f))``.

    Inputs
    ------
    mdot, mu, cp, k : (2,), kg/s, Pa s, J/(kg K), W/(m K)
    D_h, A_c : (2,), m, m**2
    alpha, delta, gamma : (2,), dimensionless
    L : scalar, m
    b, t_f, phi_fin : (2,), m, m, dimensionless (variable fin efficiency only)

    Outputs
    -------
    Re, h_film, eta_0 : (2,), -, W/(m**2 K), -
    eta_hA : (2,), W/K
    """

    def initialize(self):
        declare_fin_efficiency_options(self.options)

    def setup(self):
        self._variable = self.options["fin_efficiency"] == "variable"
        self._side_names = add_film_side_inputs(
            self, extra=[("A_c", "m**2", 0.01, "free-flow area")])
        for name, units, val, desc in (("Re", None, 1000.0, "Reynolds number"),
                                       ("h_film", "W/(m**2*K)", 100.0, "film coefficient"),
                                       ("eta_0", None, 0.8, "overall surface efficiency"),
                                       ("eta_hA", "W/K", 1000.0, "eta_0 h_film A_s")):
            self.add_output(name, val=val * np.ones(2), units=units, lower=1e-12, desc=desc)
        ar = np.arange(2)
        for out in ("Re", "h_film", "eta_0", "eta_hA"):
            for name in self._side_names + ["L"]:
                if self._depends(out, name):
                    cols = np.zeros(2, dtype=int) if name == "L" else ar
                    self.declare_partials(out, name, rows=ar, cols=cols)

    def _depends(self, out, name):
        if out == "Re":
            return name in ("mdot", "A_c", "D_h", "mu")
        if out == "eta_0" and not self._variable:
            return False
        if name == "L":
            return out == "eta_hA"
        if out == "h_film":
            return name not in ("b", "t_f", "phi_fin")
        return True

    def _evaluate(self, inputs):
        """Outputs and their log-derivatives ``{out: {input: d ln out / d ln input}}``."""
        lg = {n: np.log(inputs[n]) for n in self._side_names if n != "phi_fin"}
        lnRe = lg["mdot"] - lg["A_c"] + lg["D_h"] - lg["mu"]
        j, dlnj = blended_power_law([lnRe, lg["alpha"], lg["delta"], lg["gamma"]], MB_J)
        dlnRe = {"mdot": 1.0, "A_c": -1.0, "D_h": 1.0, "mu": -1.0}
        # ln h = ln j + ln mdot - ln A_c + (1/3) ln cp - (2/3) ln mu + (2/3) ln k
        dlnh = {n: dlnj[0] * v for n, v in dlnRe.items()}
        for name, v in (("mdot", 1.0), ("A_c", -1.0), ("cp", 1.0 / 3.0), ("mu", -2.0 / 3.0),
                        ("k", 2.0 / 3.0)):
            dlnh[name] = dlnh.get(name, 0.0) + v
        for i, name in enumerate(("alpha", "delta", "gamma"), start=1):
            dlnh[name] = dlnj[i]
        h = j * np.exp(lg["mdot"] - lg["A_c"] + lg["cp"] / 3.0 - 2.0 * lg["mu"] / 3.0
                       + 2.0 * lg["k"] / 3.0)
        dlneta = {}
        if self._variable:
            u = 0.5 * inputs["b"] * np.sqrt(2.0 * h / (self.options["k_metal"] * inputs["t_f"]))
            # E = d ln eta_0 / d ln u; dphi = d ln eta_0 / d phi (phi itself, not its log)
            eta0, E, dphi = surface_efficiency(u, inputs["phi_fin"])
            dlneta = {n: 0.5 * E * v for n, v in dlnh.items()}
            dlneta["b"] = E
            dlneta["t_f"] = -0.5 * E
        else:
            eta0 = self.options["eta_0"] * np.ones_like(h)
            dphi = None
        A_s = 4.0 * inputs["L"] * inputs["A_c"] / inputs["D_h"]
        dlnhA = {n: dlnh.get(n, 0.0) + dlneta.get(n, 0.0)
                 for n in set(dlnh) | set(dlneta)}
        dlnhA["A_c"] = dlnhA.get("A_c", 0.0) + 1.0
        dlnhA["D_h"] = dlnhA.get("D_h", 0.0) - 1.0
        dlnhA["L"] = 1.0
        values = {"Re": np.exp(lnRe), "h_film": h, "eta_0": eta0, "eta_hA": eta0 * h * A_s}
        logs = {"Re": dlnRe, "h_film": dlnh, "eta_0": dlneta, "eta_hA": dlnhA}
        return values, logs, dphi

    def compute(self, inputs, outputs):
        values, _, _ = self._evaluate(inputs)
        for name, val in values.items():
            outputs[name] = val

    def compute_partials(self, inputs, partials):
        values, logs, dphi = self._evaluate(inputs)
        for out, dlog in logs.items():
            for name in self._side_names + ["L"]:
                if not self._depends(out, name):
                    continue
                if name == "phi_fin":
                    d = values[out] * dphi if out in ("eta_0", "eta_hA") else 0.0 * dphi
                else:
                    x = inputs["L"][0] if name == "L" else inputs[name]
                    d = values[out] * dlog.get(name, 0.0) / x
                partials[out, name] = d * np.ones(2)


class OverallConductance(om.ExplicitComponent):
    """Overall conductance of the stack: both films and the parting plates in series.

    ``UA = 1 / (sum 1/eta_hA + R_wall)``, ``R_wall = t_wall / (k_metal A_wall)``,
    ``A_wall = 2 min(p) X L``, ``t_wall = (t_cold + t_hot) / 2``.

    Inputs
    ------
    eta_hA : (2,), W/K
    X : scalar, m
    L : scalar, m
    t : (2,), m

    Outputs
    -------
    UA : scalar, W/K
    R_wall : scalar, K/W

    Options
    -------
    layer_pattern : (int, int)
    k_metal : float, W/(m K)
    """

    def initialize(self):
        self.options.declare("layer_pattern", default=DEFAULT_LAYER_PATTERN, types=tuple,
                             desc="cold and hot layers per repeating cell")
        self.options.declare("k_metal", default=MATERIALS[DEFAULT_MATERIAL]["k"], types=float,
                             desc="plate conductivity, W/(m K)")

    def setup(self):
        self._wall_layers = 2.0 * float(np.min(_check_pattern(self.options["layer_pattern"])))
        self.add_input("eta_hA", val=1000.0 * np.ones(2), units="W/K",
                       desc="eta_0 h_film A_s of each side")
        self.add_input("X", val=0.5, units="m", desc="width-cells product of the stack")
        self.add_input("L", val=0.5, units="m", desc="core length")
        self.add_input("t", val=1e-3 * np.ones(2), units="m", desc="parting-plate thickness")
        self.add_output("UA", val=500.0, units="W/K", lower=1e-12, desc="overall conductance")
        self.add_output("R_wall", val=1e-5, units="K/W", lower=1e-20,
                        desc="conduction resistance of the plates")
        self.declare_partials("UA", ["eta_hA", "X", "L", "t"])
        self.declare_partials("R_wall", ["X", "L", "t"])

    def _wall(self, inputs):
        A_w = self._wall_layers * inputs["X"] * inputs["L"]
        return 0.5 * np.sum(inputs["t"]) / (self.options["k_metal"] * A_w)

    def conductance(self, inputs):
        """``(UA, R_wall)`` from a mapping of this component's inputs."""
        R_w = self._wall(inputs)
        return 1.0 / (np.sum(1.0 / inputs["eta_hA"]) + R_w), R_w

    def compute(self, inputs, outputs):
        outputs["UA"], outputs["R_wall"] = self.conductance(inputs)

    def compute_partials(self, inputs, partials):
        R_w = self._wall(inputs)
        UA = 1.0 / (np.sum(1.0 / inputs["eta_hA"]) + R_w)
        dR = {"X": -R_w / inputs["X"], "L": -R_w / inputs["L"],
              "t": R_w / np.sum(inputs["t"]) * np.ones(2)}
        partials["UA", "eta_hA"] = UA**2 / inputs["eta_hA"] ** 2
        for name, d in dR.items():
            partials["R_wall", name] = d
            partials["UA", name] = -UA**2 * d


class StackBalance(om.ImplicitComponent):
    """The stack's width-cells product at which the core delivers the design duty.

    Residual ``ln UA - ln UA_required`` in the unknown ``ln_X``.

    Inputs
    ------
    UA, UA_required : scalar, W/K

    Outputs
    -------
    ln_X : scalar, ln(m)
    """

    def setup(self):
        self.add_input("UA", val=500.0, units="W/K", desc="overall conductance of the stack")
        self.add_input("UA_required", val=500.0, units="W/K",
                       desc="conductance the design duty demands, Ntu C_min")
        self.add_output("ln_X", val=np.log(0.5), lower=-20.0, upper=10.0,
                        desc="ln of the width-cells product X (m)")
        self.declare_partials("ln_X", ["UA", "UA_required"])

    def apply_nonlinear(self, inputs, outputs, residuals):
        residuals["ln_X"] = np.log(inputs["UA"]) - np.log(inputs["UA_required"])

    def linearize(self, inputs, outputs, partials):
        partials["ln_X", "UA"] = 1.0 / inputs["UA"]
        partials["ln_X", "UA_required"] = -1.0 / inputs["UA_required"]


class DutyMargin(om.ExplicitComponent):
    """How far a given stack's conductance exceeds what a duty demands.

    ``duty_margin = ln UA - ln UA_required``: zero when the core delivers exactly the duty,
    positive when it delivers more (a counter-flow core's effectiveness rises monotonically
    with ``UA``). The residual of :class:`StackBalance` as an output, for a core whose
    width-cells product is fixed elsewhere (a further operating condition rated on the core
    that its design point sized, docs/model.md §7.11).

    Inputs
    ------
    UA, UA_required : scalar, W/K

    Outputs
    -------
    duty_margin : scalar, dimensionless
    """

    def setup(self):
        self.add_input("UA", val=500.0, units="W/K", desc="overall conductance of the stack")
        self.add_input("UA_required", val=500.0, units="W/K",
                       desc="conductance the duty demands, Ntu C_min")
        self.add_output("duty_margin", val=0.0,
                        desc="ln(UA / UA_required): >= 0 where the core delivers the duty")
        self.declare_partials("duty_margin", ["UA", "UA_required"])

    def compute(self, inputs, outputs):
        outputs["duty_margin"] = np.log(inputs["UA"]) - np.log(inputs["UA_required"])

    def compute_partials(self, inputs, partials):
        partials["duty_margin", "UA"] = 1.0 / inputs["UA"]
        partials["duty_margin", "UA_required"] = -1.0 / inputs["UA_required"]


class StackedCore(om.Group):
    """The stacked core's flow areas, film coefficients and conductance, solved for the duty.

    Promoted inputs: the side properties and geometry of :class:`SideConductance`, ``h``,
    ``s``, ``t_f``, ``t``, ``L`` and ``UA_required``. Promoted outputs: ``A_c``, ``Re``,
    ``h_film``, ``eta_0``, ``eta_hA``, ``UA``, ``R_wall``, ``X``, ``ln_X``. Solved by Newton
    on ``ln_X`` to 1e-12 (``UA`` is close to a power of ``X``: a handful of iterations; the
    step is bounded to ``-20 <= ln_X <= 10``).

    With ``rating=True`` the core is given instead: ``ln_X`` is a promoted input, nothing is
    solved, and the output ``duty_margin`` (:class:`DutyMargin`) says whether the core
    delivers the duty.

    Options
    -------
    layer_pattern, fin_efficiency, eta_0, k_metal : as for the components
    rating : bool
        Rate a given core (``ln_X`` an input) instead of sizing it for the duty.
    """

    def initialize(self):
        self.options.declare("layer_pattern", default=DEFAULT_LAYER_PATTERN, types=tuple,
                             desc="cold and hot layers per repeating cell")
        self.options.declare("fin_efficiency", default="variable", values=FIN_EFFICIENCY_MODES,
                             desc="fixed eta_0 or straight-fin efficiency from h")
        self.options.declare("eta_0", default=DEFAULT_ETA_0, types=float,
                             desc="overall surface efficiency (fixed mode)")
        self.options.declare("k_metal", default=MATERIALS[DEFAULT_MATERIAL]["k"], types=float,
                             desc="fin and plate conductivity, W/(m K)")
        self.options.declare("rating", default=False, types=bool,
                             desc="rate a given core (ln_X an input) instead of sizing it")

    def setup(self):
        opt = self.options
        pattern = tuple(opt["layer_pattern"])
        self.add_subsystem("areas", StackFlowAreas(layer_pattern=pattern),
                           promotes_inputs=["ln_X", "h", "s", "t_f"],
                           promotes_outputs=["A_c", "X"])
        side = SideConductance(fin_efficiency=opt["fin_efficiency"], eta_0=float(opt["eta_0"]),
                               k_metal=float(opt["k_metal"]))
        self.add_subsystem("films", side, promotes=["*"])
        self.add_subsystem("overall", OverallConductance(layer_pattern=pattern,
                                                         k_metal=float(opt["k_metal"])),
                           promotes=["*"])
        if opt["rating"]:
            self.add_subsystem("margin", DutyMargin(), promotes=["*"])
            return
        self.add_subsystem("balance", StackBalance(), promotes=["*"])
        # the explicit chain is re-run before every Newton step (solve_subsystems), so that
        # the step acts on ln_X alone and the flow areas stay positive
        newton = self.nonlinear_solver = om.NewtonSolver(
            solve_subsystems=True, max_sub_solves=1000, maxiter=40, atol=1e-12, rtol=1e-12,
            iprint=-1, err_on_non_converge=True)
        newton.options["stall_limit"] = 3
        newton.linesearch = om.BoundsEnforceLS(bound_enforcement="scalar")
        self.linear_solver = om.DirectSolver()

    def guess_nonlinear(self, inputs, outputs, residuals):
        """Start Newton at the root: ``ln UA(ln X) = ln UA_required`` solved as a scalar.

        ``UA`` rises monotonically with ``X``, so a bracketed root search over the bounds of
        ``ln_X`` (with the components' own functions) finds it; Newton then only confirms it
        (and carries a complex-step perturbation, if any, to it). A rated core
        (``rating=True``) has nothing to solve.
        """
        if self.options["rating"]:
            return

        def real(name):
            return np.real(np.asarray(inputs[name]))

        films = self.films
        side = {name: real(f"films.{name}") for name in films._side_names}
        side["L"] = real("films.L")
        wall = {"L": real("overall.L"), "t": real("overall.t")}
        target = np.log(real("balance.UA_required")[0])

        def residual(ln_X):
            side["A_c"], X = self.areas.areas(ln_X, real("areas.h"), real("areas.s"),
                                              real("areas.t_f"))
            values, _, _ = films._evaluate(side)
            UA, _ = self.overall.conductance(dict(wall, eta_hA=values["eta_hA"], X=X))
            return np.log(UA) - target

        lo, hi = -20.0, 10.0
        if not residual(lo) < 0.0 < residual(hi):
            return  # no root inside the bounds: Newton reports the failure
        outputs["ln_X"] = brentq(residual, lo, hi, xtol=1e-14, rtol=1e-14)
