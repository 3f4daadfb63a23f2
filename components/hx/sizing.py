"""Design-point sizing of a counter-flow offset-strip-fin heat exchanger (docs/model.md §7.4, §7.5).

Given the fin geometry of both sides and the core length, the design mass flows, inlet
temperatures and heat load, the chain below finds the free-flow area of each side at which
the exchanger delivers the design duty, then the pressure drops, areas, volumes and mass:

    FluidProperties (inlet T) -> MeanFilmTemperature -> FluidProperties (mu at film T)
    -> DesignPointNtu -> PlateFinGeometry -> FlowAreaSizing -> ManglikBerglesFactors
    -> CorePressureDrop, CoreMassAndArea

Every component is explicit; the only nonlinear solve (the flow area of each side) happens
inside :class:`FlowAreaSizing`, to machine precision, with derivatives from the
implicit-function theorem. Side index 0 is the cold stream, 1 the hot stream. That is the
original's algorithm (``physics = "original"``); ``physics = "engineering"`` replaces its
property evaluation, flow-area solve and pressure drop (see :class:`HXSizing`).

Deviations from the original listing, on purpose (see the spec's list of its defects):
the published Manglik-Bergles exponents are used; the effectiveness-Ntu inversion is exact
and smooth through C* = 1; both sides are solved to full precision; the fin efficiency
default is 0.8; SI units throughout. The per-side transfer units split the overall Ntu into
two equal thermal resistances by default (``ntu_split='equal_resistance'``:
``(eta_0 h A)_side = 2 Ntu C_min``, Shah & Sekulic 2003, sec. 9.2), so that the sized core
rated at its design point delivers the design duty; ``ntu_split='equal_ntu'`` applies the
spec's literal ``N = 2 Ntu / eta_0`` on each side with that side's own capacity rate, which
oversizes the C_max side.
"""

import numpy as np
import openmdao.api as om

from t2t_mdao.components.constants import (
    DEFAULT_ETA_0,
    DEFAULT_MATERIAL,
    MATERIALS,
    P_STD,
    PHYSICS,
)
from t2t_mdao.components.hx.compressible import CompressibleCorePressureDrop
from t2t_mdao.components.hx.geometry import (
    FIN_DIMENSIONS,
    FIN_EFFICIENCY_MODES,
    PlateFinGeometry,
    add_film_side_inputs,
    declare_fin_efficiency_options,
    surface_efficiency,
)
from t2t_mdao.components.hx.osf_correlations import MB_J, ManglikBerglesFactors, blended_power_law
from t2t_mdao.components.hx.stack import DEFAULT_LAYER_PATTERN, StackedCore
from t2t_mdao.components.properties.fluids import FluidProperties, get_fluid

#: Sign of the temperature change of each side along the flow: cold heats, hot cools.
SIDE_SIGN = np.array([1.0, -1.0])
NTU_SPLITS = ("equal_resistance", "equal_ntu")


class InfeasibleDutyError(om.AnalysisError):
    """The design heat load cannot be transferred: effectiveness outside (0, 1)."""


def counterflow_ntu(eps, c_ratio):
    """Ntu of a counter-flow exchanger from its effectiveness and capacity ratio.

    ``Ntu = ln(1 + a z) / a`` with ``a = 1 - C*`` and ``z = eps / (1 - eps)``; this is the
    textbook ``ln((eps - 1)/(C* eps - 1)) / (C* - 1)`` rewritten so that it is exact and
    smooth through ``C* = 1`` (where it tends to ``eps / (1 - eps)``): a 12-term series is
    used when ``|a z| < 1e-2``.

    Returns
    -------
    ntu, dntu_deps, dntu_dcratio : arrays
    """
    eps, c_ratio = np.asarray(eps), np.asarray(c_ratio)
    a = 1.0 - c_ratio
    z = eps / (1.0 - eps)
    dz = 1.0 / (1.0 - eps) ** 2
    az = a * z
    if np.all(np.abs(np.real(az)) < 1e-2):
        n = np.arange(1, 13)
        terms = (-1.0) ** (n + 1) * np.power.outer(az, n - 1) / n  # (az)**(n-1)/n
        g = z * terms.sum(axis=-1)
        dg_dz = 1.0 / (1.0 + az)
        dterms = (-1.0) ** (n[1:] + 1) * (n[1:] - 1) * np.power.outer(az, n[1:] - 2) / n[1:]
        dg_da = z * z * dterms.sum(axis=-1)
    else:
        g = np.log1p(az) / a
        dg_dz = 1.0 / (1.0 + az)
        dg_da = (az / (1.0 + az) - np.log1p(az)) / a**2
    return g, dg_dz * dz, -dg_da


class MeanFilmTemperature(om.ExplicitComponent):
    """Temperature at which viscosity is evaluated in the sizing (docs/model.md §7.4 step 1).

    ``T_out = T_in + sign Q / (mdot c_p)`` and ``T_film = (T_in + T_out) / 2``, with
    ``sign = +1`` on the cold side and ``-1`` on the hot. With ``c_p`` at the inlet (the
    original's form) ``T_out`` is approximate; with ``c_p`` at ``T_film`` (the engineering
    physics, solved together with the properties) it is the outlet temperature and
    ``T_film`` the bulk-mean temperature.

    Inputs
    ------
    T_in : (2,), K
    mdot : (2,), kg/s
    cp : (2,), J/(kg K)
    Q : scalar, W

    Outputs
    -------
    T_film, T_out : (2,), K
    """

    def setup(self):
        self.add_input("T_in", val=[280.0, 320.0], units="K", desc="inlet temperature of each side")
        self.add_input("mdot", val=[1.0, 1.0], units="kg/s", desc="mass flow of each side")
        self.add_input("cp", val=[1000.0, 1000.0], units="J/(kg*K)", desc="specific heat at inlet")
        self.add_input("Q", val=1.0e4, units="W", desc="design heat load")
        self.add_output("T_film", val=[290.0, 310.0], units="K",
                        desc="mean of inlet and outlet temperature")
        self.add_output("T_out", val=[300.0, 300.0], units="K",
                        desc="outlet temperature at the design duty")
        ar = np.arange(2)
        for out in ("T_film", "T_out"):
            self.declare_partials(out, "T_in", rows=ar, cols=ar, val=1.0)
            self.declare_partials(out, ["mdot", "cp"], rows=ar, cols=ar)
            self.declare_partials(out, "Q", rows=ar, cols=np.zeros(2, dtype=int))

    def compute(self, inputs, outputs):
        dT = SIDE_SIGN * inputs["Q"] / (inputs["mdot"] * inputs["cp"])
        outputs["T_out"] = inputs["T_in"] + dT
        outputs["T_film"] = inputs["T_in"] + 0.5 * dT

    def compute_partials(self, inputs, partials):
        dT = SIDE_SIGN * inputs["Q"] / (inputs["mdot"] * inputs["cp"])
        for out, w in (("T_out", 1.0), ("T_film", 0.5)):
            partials[out, "mdot"] = -w * dT / inputs["mdot"]
            partials[out, "cp"] = -w * dT / inputs["cp"]
            partials[out, "Q"] = w * dT / inputs["Q"]


class DesignPointNtu(om.ExplicitComponent):
    """Capacity rates, effectiveness and transfer units demanded by the design duty.

    ``C = mdot c_p``, ``C* = C_min / C_max``, ``eps = Q / (C_min (T_hot,in - T_cold,in))``,
    counter-flow ``Ntu(eps, C*)`` (see :func:`counterflow_ntu`) and the transfer units each
    side must provide, ``ntu_side = (eta_0 h A)_side / C_side``:

    * ``equal_resistance`` (default): ``2 Ntu C_min / C_side``; the overall UA then equals
      ``Ntu C_min`` exactly.
    * ``equal_ntu``: ``2 Ntu`` on both sides (the original's literal rule).

    An effectiveness outside (0, 1) raises :class:`InfeasibleDutyError`.

    Inputs
    ------
    T_in, mdot, cp : (2,), K, kg/s, J/(kg K)
    Q : scalar, W

    Outputs
    -------
    C : (2,), W/K
    c_ratio, eps, NTU : scalar, dimensionless
    ntu_side : (2,), dimensionless
    UA_required : scalar, W/K
        ``Ntu C_min``: the overall conductance the duty demands.
    """

    def initialize(self):
        self.options.declare("ntu_split", default="equal_resistance", values=NTU_SPLITS,
                             desc="how the overall Ntu is split between the sides")

    def setup(self):
        self.add_input("T_in", val=[280.0, 320.0], units="K", desc="inlet temperature of each side")
        self.add_input("mdot", val=[1.0, 1.0], units="kg/s", desc="mass flow of each side")
        self.add_input("cp", val=[1000.0, 1000.0], units="J/(kg*K)", desc="specific heat at inlet")
        self.add_input("Q", val=1.0e4, units="W", desc="design heat load")
        self.add_output("C", val=[1000.0, 1000.0], units="W/K", desc="capacity rate of each side")
        self.add_output("c_ratio", val=0.5, desc="capacity ratio C_min/C_max")
        self.add_output("eps", val=0.5, desc="required effectiveness")
        self.add_output("NTU", val=1.0, desc="required overall number of transfer units")
        self.add_output("ntu_side", val=[2.0, 2.0],
                        desc="required (eta_0 h A)/C of each side")
        self.add_output("UA_required", val=1000.0, units="W/K",
                        desc="overall conductance the duty demands, Ntu C_min")
        ar = np.arange(2)
        self.declare_partials("C", ["mdot", "cp"], rows=ar, cols=ar)
        for out in ("c_ratio", "eps", "NTU"):
            self.declare_partials(out, ["mdot", "cp"])
        for out in ("eps", "NTU"):
            self.declare_partials(out, ["T_in", "Q"])
        self.declare_partials("ntu_side", ["mdot", "cp", "T_in"])
        self.declare_partials("ntu_side", "Q")
        self.declare_partials("UA_required", ["mdot", "cp", "T_in", "Q"])

    def _evaluate(self, inputs):
        C = inputs["mdot"] * inputs["cp"]
        i_min = 0 if np.real(C[0]) <= np.real(C[1]) else 1
        i_max = 1 - i_min
        c_min, c_max = C[i_min], C[i_max]
        dT = inputs["T_in"][1] - inputs["T_in"][0]
        Q = inputs["Q"][0]
        eps = Q / (c_min * dT)
        if not (0.0 < np.real(eps) < 1.0):
            raise InfeasibleDutyError(
                f"design duty Q = {np.real(Q):.6g} W is impossible: effectiveness "
                f"{np.real(eps):.4g} must lie in (0, 1); with C_min = {np.real(c_min):.6g} W/K "
                f"and T_hot,in - T_cold,in = {np.real(dT):.6g} K, Q must lie in "
                f"(0, {np.real(c_min * dT):.6g}) W")
        r = c_min / c_max
        ntu, dntu_deps, dntu_dr = counterflow_ntu(eps, r)
        return C, i_min, i_max, dT, Q, eps, r, ntu, dntu_deps, dntu_dr

    def compute(self, inputs, outputs):
        C, i_min, i_max, dT, Q, eps, r, ntu, _, _ = self._evaluate(inputs)
        outputs["C"] = C
        outputs["c_ratio"] = r
        outputs["eps"] = eps
        outputs["NTU"] = ntu
        outputs["ntu_side"] = 2.0 * ntu * self._side_factor(C, i_min)
        outputs["UA_required"] = ntu * C[i_min]

    def _side_factor(self, C, i_min):
        if self.options["ntu_split"] == "equal_ntu":
            return np.ones(2, dtype=C.dtype)
        return C[i_min] / C

    def compute_partials(self, inputs, partials):
        C, i_min, i_max, dT, Q, eps, r, ntu, dntu_deps, dntu_dr = self._evaluate(inputs)
        mdot, cp = inputs["mdot"], inputs["cp"]
        dtype = C.dtype
        # derivatives with respect to C (2,), T_in (2,), Q
        deps_dC = np.zeros(2, dtype=dtype)
        deps_dC[i_min] = -eps / C[i_min]
        dr_dC = np.zeros(2, dtype=dtype)
        dr_dC[i_min] = 1.0 / C[i_max]
        dr_dC[i_max] = -r / C[i_max]
        deps_dT = np.array([eps / dT, -eps / dT])
        deps_dQ = eps / Q
        dntu_dC = dntu_deps * deps_dC + dntu_dr * dr_dC
        partials["C", "mdot"] = cp
        partials["C", "cp"] = mdot
        for out, dC in (("c_ratio", dr_dC), ("eps", deps_dC), ("NTU", dntu_dC)):
            partials[out, "mdot"] = dC * cp
            partials[out, "cp"] = dC * mdot
        partials["eps", "T_in"] = deps_dT
        partials["eps", "Q"] = deps_dQ
        partials["NTU", "T_in"] = dntu_deps * deps_dT
        partials["NTU", "Q"] = dntu_deps * deps_dQ
        fac = self._side_factor(C, i_min)
        # d fac_i / d C_k
        dfac = np.zeros((2, 2), dtype=dtype)
        if self.options["ntu_split"] == "equal_resistance":
            for i in range(2):
                dfac[i, i_min] += 1.0 / C[i]
                dfac[i, i] -= C[i_min] / C[i] ** 2
        dside_dC = 2.0 * (np.outer(fac, dntu_dC) + ntu * dfac)
        partials["ntu_side", "mdot"] = dside_dC * cp
        partials["ntu_side", "cp"] = dside_dC * mdot
        partials["ntu_side", "T_in"] = 2.0 * np.outer(fac, dntu_deps * deps_dT)
        partials["ntu_side", "Q"] = 2.0 * fac * dntu_deps * deps_dQ
        dUA_dC = C[i_min] * dntu_dC
        dUA_dC[i_min] += ntu
        partials["UA_required", "mdot"] = dUA_dC * cp
        partials["UA_required", "cp"] = dUA_dC * mdot
        partials["UA_required", "T_in"] = C[i_min] * dntu_deps * deps_dT
        partials["UA_required", "Q"] = C[i_min] * dntu_deps * deps_dQ


class FlowAreaSizing(om.ExplicitComponent):
    """Free-flow area of each side at which it provides its required transfer units.

    Solves, per side, for the Reynolds number at which

        eta_0 * j(Re) * (4 L / D_h) * Pr**(-2/3) = ntu_side

    (``(eta_0 h A) / C`` written with ``St = j Pr^(-2/3)`` and ``A / A_c = 4 L / D_h``), then
    ``A_c = mdot D_h / (mu Re)``. The left side falls monotonically with Re, so the root is
    unique; it is found by a bracketed Newton iteration on ``ln Re`` to 1e-13 relative on
    both sides (the original's fixed-point iteration on A_c is replaced, and the original's
    stop when *either* side converged is not reproduced). Partials follow from the
    implicit-function theorem.

    With ``fin_efficiency='variable'`` the overall surface efficiency follows the film
    coefficient (docs/model.md §7.5): ``h = j G c_p Pr^(-2/3)``, ``m = sqrt(2 h / (k_m t_f))``,
    ``eta_f = tanh(m b/2) / (m b/2)``, ``eta_0 = 1 - phi_fin (1 - eta_f)``.

    Inputs
    ------
    mdot, mu, cp, k : (2,), kg/s, Pa s, J/(kg K), W/(m K)
    D_h : (2,), m
    alpha, delta, gamma : (2,), dimensionless
    ntu_side : (2,), dimensionless
    L : scalar, m
    b, t_f : (2,), m (variable fin efficiency only)
    phi_fin : (2,), dimensionless (variable fin efficiency only)

    Outputs
    -------
    Re : (2,), dimensionless
    A_c : (2,), m**2
    h_film : (2,), W/(m**2 K)
    eta_0 : (2,), dimensionless

    Options
    -------
    fin_efficiency : 'fixed' or 'variable'
    eta_0 : float, overall surface efficiency when fixed
    k_metal : float, W/(m K), fin conductivity when variable
    """

    _TOL = 1e-13
    _MAXITER = 100

    def initialize(self):
        declare_fin_efficiency_options(self.options)

    def setup(self):
        self._variable = self.options["fin_efficiency"] == "variable"
        self._side_names = add_film_side_inputs(
            self, extra=[("ntu_side", None, 2.0, "required (eta_0 h A)/C")])
        self.add_output("Re", val=[1000.0, 1000.0], desc="design Reynolds number")
        self.add_output("A_c", val=[0.01, 0.01], units="m**2", desc="free-flow area")
        self.add_output("h_film", val=[100.0, 100.0], units="W/(m**2*K)",
                        desc="film heat-transfer coefficient")
        self.add_output("eta_0", val=[0.8, 0.8], desc="overall surface efficiency")
        ar = np.arange(2)
        outputs = ("Re", "A_c", "h_film") + (("eta_0",) if self._variable else ())
        # the Reynolds number (and so h and eta_0) does not depend on the mass flow
        self._pairs = {(out, name) for out in outputs for name in self._side_names + ["L"]
                       if not (name == "mdot" and out != "A_c")}
        for out, name in sorted(self._pairs):
            cols = np.zeros(2, dtype=int) if name == "L" else ar
            self.declare_partials(out, name, rows=ar, cols=cols)

    # ---- residual in x = ln Re -------------------------------------------------------------
    def _logs(self, inputs):
        lg = {n: np.log(inputs[n]) for n in self._side_names if n != "phi_fin"}
        lg["L"] = np.log(inputs["L"][0]) * np.ones(2)
        lg["Pr"] = lg["cp"] + lg["mu"] - lg["k"]
        # ln of the required eta_0 * j
        lg["target"] = lg["ntu_side"] + lg["D_h"] + (2.0 / 3.0) * lg["Pr"] - np.log(4.0) - lg["L"]
        return lg

    def _residual(self, x, lg, phi):
        """F(x) = ln j + ln eta_0 - ln target, with dF/dx and the pieces the partials need."""
        j, dlnj = blended_power_law([x, lg["alpha"], lg["delta"], lg["gamma"]], MB_J)
        lnj = np.log(j)
        # ln h = ln j + x + (2/3) ln k + (1/3)(ln cp + ln mu) - ln D_h
        lnh = lnj + x + (2.0 / 3.0) * lg["k"] + (lg["cp"] + lg["mu"]) / 3.0 - lg["D_h"]
        if self._variable:
            lnu = lg["b"] - np.log(2.0) + 0.5 * (np.log(2.0) + lnh - np.log(self.options["k_metal"])
                                                 - lg["t_f"])
            eta0, E, dlneta0_dphi = surface_efficiency(np.exp(lnu), phi)
        else:
            eta0 = self.options["eta_0"] * np.ones_like(x)
            E = 0.0 * x
            dlneta0_dphi = 0.0 * x
        F = lnj + np.log(eta0) - lg["target"]
        dF_dx = dlnj[0] + 0.5 * E * (dlnj[0] + 1.0)
        return F, dF_dx, dict(j=j, dlnj=dlnj, lnh=lnh, eta0=eta0, E=E, dlneta0_dphi=dlneta0_dphi)

    def _solve(self, inputs):
        lg = self._logs(inputs)
        phi = inputs["phi_fin"] if self._variable else None
        # start from the leading power law of j with eta_0 = 0.8
        c0, a, *_ = MB_J
        x = (np.log(c0) + a[1] * lg["alpha"] + a[2] * lg["delta"] + a[3] * lg["gamma"]
             + np.log(0.8) - lg["target"]) / (-a[0])
        lo, hi = np.real(x) - 40.0, np.real(x) + 40.0
        converged = False
        for _ in range(self._MAXITER):
            F, dF, _ = self._residual(x, lg, phi)
            Fr = np.real(F)
            lo = np.where(Fr > 0, np.maximum(lo, np.real(x)), lo)
            hi = np.where(Fr < 0, np.minimum(hi, np.real(x)), hi)
            step = -F / dF
            x_new = x + step
            out = (np.real(x_new) <= lo) | (np.real(x_new) >= hi)
            x_new = np.where(out, 0.5 * (lo + hi), x_new)
            done = np.all(np.abs(x_new - x) < self._TOL * np.maximum(1.0, np.abs(np.real(x))))
            x = x_new
            if done:
                converged = True
                break
        if not converged or not np.all(np.isfinite(x)):
            raise om.AnalysisError(
                f"{self.msginfo}: flow-area solve did not converge (ln Re = {np.real(x)})")
        # Polish with plain Newton steps: a converged bracketed step may have been a
        # bisection, which carries no complex-step perturbation; two Newton steps restore it.
        for _ in range(2):
            F, dF, aux = self._residual(x, lg, phi)
            x = x - F / dF
        F, dF, aux = self._residual(x, lg, phi)
        return x, lg, phi, F, dF, aux

    def compute(self, inputs, outputs):
        x, lg, phi, F, dF, aux = self._solve(inputs)
        Re = np.exp(x)
        outputs["Re"] = Re
        outputs["A_c"] = inputs["mdot"] * inputs["D_h"] / (inputs["mu"] * Re)
        outputs["h_film"] = np.exp(aux["lnh"])
        outputs["eta_0"] = aux["eta0"]

    def compute_partials(self, inputs, partials):
        x, lg, phi, F, dF, aux = self._solve(inputs)
        dlnj, E = aux["dlnj"], aux["E"]
        half_E = 0.5 * E
        # direct derivatives of F with respect to ln(input) (phi: plain derivative)
        dF_dlog = {
            "alpha": dlnj[1] * (1 + half_E), "delta": dlnj[2] * (1 + half_E),
            "gamma": dlnj[3] * (1 + half_E),
            "ntu_side": -np.ones(2), "D_h": -1.0 - half_E,
            "cp": -2.0 / 3.0 + half_E / 3.0, "mu": -2.0 / 3.0 + half_E / 3.0,
            "k": 2.0 / 3.0 + half_E * 2.0 / 3.0, "L": np.ones(2), "mdot": 0.0 * x,
        }
        if self._variable:
            dF_dlog.update({"b": E, "t_f": -half_E})
        dx = {n: -v / dF for n, v in dF_dlog.items()}  # d x / d ln(input)
        if self._variable:
            dx["phi_fin"] = -aux["dlneta0_dphi"] / dF
        # direct log-derivatives of ln h (besides x through ln j + x)
        dlnh_direct = {"alpha": dlnj[1], "delta": dlnj[2], "gamma": dlnj[3],
                       "k": 2.0 / 3.0, "cp": 1.0 / 3.0, "mu": 1.0 / 3.0, "D_h": -1.0}
        Re = np.exp(x)
        A_c = inputs["mdot"] * inputs["D_h"] / (inputs["mu"] * Re)
        h = np.exp(aux["lnh"])
        eta0 = aux["eta0"]
        dlnA_direct = {"mdot": 1.0, "D_h": 1.0, "mu": -1.0}
        for name, dxn in dx.items():
            # convert d/d ln(p) into d/dp (phi_fin is not logged)
            scale = (
                1.0
                if name == "phi_fin"
                else 1.0 / (inputs["L"][0] if name == "L" else inputs[name])
            )
            dlnh = (dlnj[0] + 1.0) * dxn + dlnh_direct.get(name, 0.0)
            d_eta = {"Re": Re * dxn, "A_c": A_c * (dlnA_direct.get(name, 0.0) - dxn),
                     "h_film": h * dlnh}
            if self._variable:
                dlnu = 0.5 * dlnh + {"b": 1.0, "t_f": -0.5}.get(name, 0.0)
                d_eta["eta_0"] = eta0 * (E * dlnu)
                if name == "phi_fin":
                    d_eta["eta_0"] = eta0 * (E * dlnu + aux["dlneta0_dphi"])
            for out, val in d_eta.items():
                if (out, name) in self._pairs:
                    partials[out, name] = val * scale


class CorePressureDrop(om.ExplicitComponent):
    """Core frictional pressure drop of each side, ``dP = 2 f L G**2 / (rho D_h)``.

    This is ``f (4 L / D_h) G**2 / (2 rho)`` with the mass velocity ``G = mdot / A_c``
    (entrance, exit and acceleration losses neglected, as in the original model).

    Inputs
    ------
    mdot : (num_nodes, 2) or (2,), kg/s
    rho : same shape as mdot, kg/m**3
    f : same shape as mdot, dimensionless
    A_c, D_h : (2,), m**2, m (static geometry)
    L : scalar, m

    Outputs
    -------
    dP : same shape as mdot, Pa

    Options
    -------
    num_nodes : int or None
        Number of time nodes; None for the static design point.
    """

    def initialize(self):
        self.options.declare("num_nodes", default=None, types=(int, type(None)),
                             desc="number of time nodes (None: static design point)")

    def setup(self):
        nn = self.options["num_nodes"]
        shape = (2,) if nn is None else (nn, 2)
        nodes = 1 if nn is None else nn
        self.add_input("mdot", val=np.ones(shape), units="kg/s", desc="mass flow of each side")
        self.add_input("rho", val=np.ones(shape), units="kg/m**3", desc="fluid density")
        self.add_input("f", val=0.05 * np.ones(shape), desc="Fanning friction factor")
        self.add_input("A_c", val=[0.01, 0.01], units="m**2", desc="free-flow area")
        self.add_input("D_h", val=[2e-3, 2e-3], units="m", desc="hydraulic diameter")
        self.add_input("L", val=0.5, units="m", desc="core length")
        self.add_output("dP", val=np.ones(shape) * 1e3, units="Pa", ref=1e4,
                        desc="core pressure drop")
        ar = np.arange(nodes * 2)
        cs = np.tile(np.arange(2), nodes)
        self.declare_partials("dP", ["mdot", "rho", "f"], rows=ar, cols=ar)
        self.declare_partials("dP", ["A_c", "D_h"], rows=ar, cols=cs)
        self.declare_partials("dP", "L", rows=ar, cols=np.zeros(nodes * 2, dtype=int))

    def _dp(self, inputs):
        shape = inputs["mdot"].shape
        G = inputs["mdot"] / inputs["A_c"]
        return 2.0 * inputs["f"] * inputs["L"] * G**2 / (inputs["rho"] * inputs["D_h"]), shape

    def compute(self, inputs, outputs):
        outputs["dP"] = self._dp(inputs)[0]

    def compute_partials(self, inputs, partials):
        dP, _ = self._dp(inputs)
        partials["dP", "mdot"] = (2.0 * dP / inputs["mdot"]).ravel()
        partials["dP", "rho"] = (-dP / inputs["rho"]).ravel()
        partials["dP", "f"] = (dP / inputs["f"]).ravel()
        partials["dP", "A_c"] = (-2.0 * dP / inputs["A_c"]).ravel()
        partials["dP", "D_h"] = (-dP / inputs["D_h"]).ravel()
        partials["dP", "L"] = (dP / inputs["L"]).ravel()


class CoreMassAndArea(om.ExplicitComponent):
    """Heat-transfer areas, volumes, fluid hold-up and mass of the core (docs/model.md §7.4 step 7).

    Per side, the frontal area of its passages and plates is ``A_c / sigma``; then

    * heat-transfer area ``A_s = 4 L A_c / D_h`` (= beta L A_c / sigma),
    * core volume ``V_core = L sum(A_c / sigma)``,
    * metal volume ``V_metal = L sum(A_c (1 - sigma) / sigma)``, metal mass ``rho_m V_metal``,
    * fluid hold-up ``m_fluid = rho A_c L`` per side,
    * exchanger mass ``m_hx`` = metal mass (plus the hold-up if ``include_fluid_holdup``).

    The spec's printed area formula ``beta (L A_c/sigma (1 - sigma) + A_c)`` adds a volume to
    an area; the consistent form above is the one its own definition of D_h implies.

    Inputs
    ------
    A_c, sigma, D_h, rho : (2,), m**2, -, m, kg/m**3
    L : scalar, m

    Outputs
    -------
    A_s : (2,), m**2
    A_frontal : (2,), m**2
    m_fluid : (2,), kg
    V_core, V_metal : scalar, m**3
    m_metal, m_hx : scalar, kg

    Options
    -------
    material : str, key of ``MATERIALS``
    include_fluid_holdup : bool
    """

    def initialize(self):
        self.options.declare("material", default=DEFAULT_MATERIAL, values=tuple(MATERIALS),
                             desc="core material")
        self.options.declare("include_fluid_holdup", default=False, types=bool,
                             desc="count the fluid held in the core in m_hx")

    def setup(self):
        self.add_input("A_c", val=[0.01, 0.01], units="m**2", desc="free-flow area")
        self.add_input("sigma", val=[0.5, 0.5], desc="porosity")
        self.add_input("D_h", val=[2e-3, 2e-3], units="m", desc="hydraulic diameter")
        self.add_input("rho", val=[1.0, 800.0], units="kg/m**3", desc="fluid density")
        self.add_input("L", val=0.5, units="m", desc="core length")
        self.add_output("A_s", val=[1.0, 1.0], units="m**2", desc="heat-transfer area of each side")
        self.add_output("A_frontal", val=[0.02, 0.02], units="m**2",
                        desc="frontal area of each side's passages and plates")
        self.add_output("m_fluid", val=[0.1, 0.1], units="kg", desc="fluid hold-up of each side")
        self.add_output("V_core", val=0.01, units="m**3", desc="core volume")
        self.add_output("V_metal", val=0.005, units="m**3", desc="metal volume")
        self.add_output("m_metal", val=10.0, units="kg", desc="metal mass")
        self.add_output("m_hx", val=10.0, units="kg", desc="exchanger mass")
        ar = np.arange(2)
        z = np.zeros(2, dtype=int)
        self.declare_partials("A_s", ["A_c", "D_h"], rows=ar, cols=ar)
        self.declare_partials("A_s", "L", rows=ar, cols=z)
        self.declare_partials("A_frontal", ["A_c", "sigma"], rows=ar, cols=ar)
        self.declare_partials("m_fluid", ["A_c", "rho"], rows=ar, cols=ar)
        self.declare_partials("m_fluid", "L", rows=ar, cols=z)
        for out in ("V_core", "V_metal", "m_metal", "m_hx"):
            self.declare_partials(out, ["A_c", "sigma", "L"])
        if self.options["include_fluid_holdup"]:
            self.declare_partials("m_hx", "rho")

    def compute(self, inputs, outputs):
        A_c, sigma, L = inputs["A_c"], inputs["sigma"], inputs["L"]
        rho_m = MATERIALS[self.options["material"]]["rho"]
        outputs["A_s"] = 4.0 * L * A_c / inputs["D_h"]
        outputs["A_frontal"] = A_c / sigma
        outputs["m_fluid"] = inputs["rho"] * A_c * L
        outputs["V_core"] = L * np.sum(A_c / sigma)
        outputs["V_metal"] = L * np.sum(A_c * (1.0 - sigma) / sigma)
        outputs["m_metal"] = rho_m * outputs["V_metal"]
        outputs["m_hx"] = outputs["m_metal"]
        if self.options["include_fluid_holdup"]:
            outputs["m_hx"] += np.sum(outputs["m_fluid"])

    def compute_partials(self, inputs, partials):
        A_c, sigma, L, D_h, rho = (inputs[n] for n in ("A_c", "sigma", "L", "D_h", "rho"))
        rho_m = MATERIALS[self.options["material"]]["rho"]
        partials["A_s", "A_c"] = 4.0 * L / D_h
        partials["A_s", "D_h"] = -4.0 * L * A_c / D_h**2
        partials["A_s", "L"] = 4.0 * A_c / D_h
        partials["A_frontal", "A_c"] = 1.0 / sigma
        partials["A_frontal", "sigma"] = -A_c / sigma**2
        partials["m_fluid", "A_c"] = rho * L
        partials["m_fluid", "rho"] = A_c * L
        partials["m_fluid", "L"] = rho * A_c
        partials["V_core", "A_c"] = L / sigma
        partials["V_core", "sigma"] = -L * A_c / sigma**2
        partials["V_core", "L"] = np.sum(A_c / sigma)
        dVm = {"A_c": L * (1.0 - sigma) / sigma, "sigma": -L * A_c / sigma**2,
               "L": np.sum(A_c * (1.0 - sigma) / sigma)}
        for name, val in dVm.items():
            partials["V_metal", name] = val
            partials["m_metal", name] = rho_m * val
            partials["m_hx", name] = rho_m * val
        if self.options["include_fluid_holdup"]:
            partials["m_hx", "A_c"] = partials["m_hx", "A_c"] + rho * L
            partials["m_hx", "L"] = partials["m_hx", "L"] + np.sum(rho * A_c)
            partials["m_hx", "rho"] = A_c * L


class BulkMeanProperties(om.Group):
    """Outlet temperatures and properties at the bulk-mean temperature, solved together.

    ``c_p`` sets the outlet temperature at the design duty
    (:class:`MeanFilmTemperature`), which sets the bulk-mean temperature, at which every
    property is evaluated: a small cycle, solved by Newton to 1e-12 (two or three
    iterations: the dependence is weak). The solve starts from ``c_p`` at the inlet
    temperatures (``guess_nonlinear``).

    Promoted inputs ``T_in``, ``mdot``, ``Q``, ``P``; outputs ``T_film`` (the bulk mean),
    ``T_out``, ``rho``, ``cp``, ``k``, ``mu``.

    Options
    -------
    fluids : (cold, hot) fluid names
    """

    def initialize(self):
        self.options.declare("fluids", types=(tuple, list), desc="(cold, hot) fluid names")

    def setup(self):
        self.add_subsystem("film_T", MeanFilmTemperature(),
                           promotes_inputs=["T_in", "mdot", "cp", "Q"],
                           promotes_outputs=["T_film", "T_out"])
        self.add_subsystem("props", FluidProperties(num_nodes=None,
                                                    fluids=tuple(self.options["fluids"]),
                                                    properties=("rho", "cp", "k", "mu")),
                           promotes_inputs=[("T", "T_film"), "P"],
                           promotes_outputs=["rho", "cp", "k", "mu"])
        newton = self.nonlinear_solver = om.NewtonSolver(
            solve_subsystems=False, maxiter=20, atol=1e-12, rtol=1e-12, iprint=-1,
            err_on_non_converge=True)
        newton.options["stall_limit"] = 3
        self.linear_solver = om.DirectSolver()

    def guess_nonlinear(self, inputs, outputs, residuals):
        T_in = np.real(inputs["film_T.T_in"])
        outputs["cp"] = [get_fluid(name).cp(T)[0]
                         for name, T in zip(self.options["fluids"], T_in)]


class HXSizing(om.Group):
    """Design-point sizing of one offset-strip-fin counter-flow exchanger.

    Promoted inputs: ``T_in``, ``mdot``, ``P`` (2,) and ``Q`` (the design point); ``s``,
    ``h``, ``l``, ``t_f``, ``t`` (2,) and ``L`` (the geometry, m). Promoted outputs include
    ``dP``, ``m_hx``, ``A_c``, ``A_s``, ``Re``, ``eps``, ``NTU`` and the geometry ratios;
    with ``physics='engineering'`` also ``T_out``, ``mach_out``, ``K_c``, ``K_e``, ``UA``,
    ``R_wall`` and the stack's width-cells product ``X``.

    ``physics='original'``: properties at the inlet, viscosity at the mean film temperature,
    each side's flow area sized on its own, core friction at the inlet density
    (docs/model.md §7.4). ``physics='engineering'`` (docs/model.md §7.11): the properties at
    the bulk-mean temperature, solved together with the outlet temperatures by a Newton
    solver on the small ``bulk`` group; one buildable stack of both sides' layers with the
    plates' conduction resistance (:class:`~t2t_mdao.components.hx.stack.StackedCore`); the
    header-to-header pressure drop of
    :class:`~t2t_mdao.components.hx.compressible.CompressibleCorePressureDrop`.

    Options
    -------
    fluids : (cold, hot) fluid names
    physics : 'original' or 'engineering'
    fin_efficiency : 'fixed' or 'variable'
    eta_0 : float
    material : str
    ntu_split : 'equal_resistance' or 'equal_ntu'
        How the original physics splits the transfer units (the engineering physics sizes
        one stack, whose split follows from its geometry).
    include_fluid_holdup : bool
    layer_pattern : (int, int)
        Cold and hot layers per repeating cell of the engineering physics' stack.
    rating : bool
        Engineering physics only: rate a given stack instead of sizing one. The stack's
        ``ln_X`` is then a promoted input (the core another condition sized) and the output
        ``duty_margin`` (``ln UA/UA_required``, >= 0 where the core delivers ``Q``) replaces
        the solve for ``ln_X``; pressure drops, Mach numbers and mass are those of the given
        core, with the properties and outlet temperatures of the duty ``Q``.
    """

    def initialize(self):
        self.options.declare("fluids", types=(tuple, list), desc="(cold, hot) fluid names")
        self.options.declare("physics", default="original", values=PHYSICS,
                             desc="the original's sizing or the engineering physics")
        self.options.declare("fin_efficiency", default="fixed", values=FIN_EFFICIENCY_MODES,
                             desc="fixed eta_0 or straight-fin efficiency")
        self.options.declare("eta_0", default=DEFAULT_ETA_0, types=float,
                             desc="overall surface efficiency when fixed")
        self.options.declare("material", default=DEFAULT_MATERIAL, values=tuple(MATERIALS),
                             desc="core material")
        self.options.declare("ntu_split", default="equal_resistance", values=NTU_SPLITS,
                             desc="split of the overall Ntu between the sides")
        self.options.declare("include_fluid_holdup", default=False, types=bool,
                             desc="count the fluid hold-up in m_hx")
        self.options.declare("layer_pattern", default=DEFAULT_LAYER_PATTERN, types=tuple,
                             desc="cold and hot layers per cell of the stack (engineering)")
        self.options.declare("rating", default=False, types=bool,
                             desc="rate a given stack (ln_X an input; engineering physics)")

    def setup(self):
        opt = self.options
        fluids = tuple(opt["fluids"])
        variable = opt["fin_efficiency"] == "variable"
        engineering = opt["physics"] == "engineering"
        if opt["rating"] and not engineering:
            raise ValueError("HXSizing(rating=True) needs physics='engineering': the "
                             "original's sides are sized on their own, with no common core")
        if engineering:
            self.add_subsystem("bulk", BulkMeanProperties(fluids=fluids), promotes=["*"])
        else:
            self.add_subsystem("props_in", FluidProperties(num_nodes=None, fluids=fluids,
                                                           properties=("rho", "cp", "k")),
                               promotes_inputs=[("T", "T_in"), "P"],
                               promotes_outputs=["rho", "cp", "k"])
            self.add_subsystem("film_T", MeanFilmTemperature(),
                               promotes_inputs=["T_in", "mdot", "cp", "Q"],
                               promotes_outputs=["T_film"])
            self.add_subsystem("props_film", FluidProperties(num_nodes=None, fluids=fluids,
                                                             properties=("mu",)),
                               promotes_inputs=[("T", "T_film"), "P"], promotes_outputs=["mu"])
        self.add_subsystem("ntu", DesignPointNtu(ntu_split=opt["ntu_split"]),
                           promotes_inputs=["T_in", "mdot", "cp", "Q"], promotes_outputs=["*"])
        self.add_subsystem("geometry", PlateFinGeometry(),
                           promotes_inputs=list(FIN_DIMENSIONS), promotes_outputs=["*"])
        k_metal = MATERIALS[opt["material"]]["k"]
        if engineering:
            self.add_subsystem("stack", StackedCore(
                layer_pattern=tuple(opt["layer_pattern"]), fin_efficiency=opt["fin_efficiency"],
                eta_0=float(opt["eta_0"]), k_metal=k_metal, rating=opt["rating"]),
                promotes=["*"])
        else:
            flow_in = ["mdot", "mu", "cp", "k", "D_h", "alpha", "delta", "gamma", "ntu_side",
                       "L"]
            if variable:
                flow_in += ["b", "t_f", "phi_fin"]
            self.add_subsystem("flow_area", FlowAreaSizing(
                fin_efficiency=opt["fin_efficiency"], eta_0=float(opt["eta_0"]),
                k_metal=k_metal), promotes_inputs=flow_in, promotes_outputs=["*"])
        self.add_subsystem("factors", ManglikBerglesFactors(num_nodes=None),
                           promotes_inputs=["Re", "alpha", "delta", "gamma"],
                           promotes_outputs=["f", "j"])
        if engineering:
            gas = tuple(bool(get_fluid(name).is_gas) for name in fluids)
            self.add_subsystem("pressure_drop", CompressibleCorePressureDrop(
                num_nodes=None, gas_sides=gas, on_choke="flag"),
                promotes_inputs=["mdot", ("P_in", "P"), "T_in", "T_out", "cp", "rho", "f", "Re",
                                 "A_c", "D_h", "sigma", "L"],
                promotes_outputs=["dP", "mach_out", "K_c", "K_e"])
        else:
            self.add_subsystem("pressure_drop", CorePressureDrop(num_nodes=None),
                               promotes_inputs=["mdot", "rho", "f", "A_c", "D_h", "L"],
                               promotes_outputs=["dP"])
        self.add_subsystem("core", CoreMassAndArea(
            material=opt["material"], include_fluid_holdup=opt["include_fluid_holdup"]),
            promotes_inputs=["A_c", "sigma", "D_h", "rho", "L"], promotes_outputs=["*"])
        self.set_input_defaults("P", val=P_STD * np.ones(2), units="Pa")
        self.set_input_defaults("T_in", val=[280.0, 320.0], units="K")
        self.set_input_defaults("mdot", val=[1.0, 1.0], units="kg/s")
        self.set_input_defaults("Q", val=1.0e4, units="W")
        self.set_input_defaults("L", val=0.5, units="m")
        for name, val in zip(FIN_DIMENSIONS, (1.8, 9.0, 5.0, 0.5, 18.0)):
            self.set_input_defaults(name, val=val * np.ones(2), units="mm")
