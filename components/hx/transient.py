"""Transient multi-node counter-flow offset-strip-fin heat exchanger (docs/model.md §7.6, §8.4).

Discretization
--------------
The core of length ``L`` is cut into ``n_axial`` equal axial nodes numbered ``k = 0 ... n-1``
from the **hot inlet** end: the hot stream (side 1) flows ``k = 0 -> n-1``, the cold stream
(side 0) flows ``k = n-1 -> 0``. Node ``k`` holds one wall (metal) temperature ``T_wall[k]``
(``m_metal/n`` of metal) and one cell of each fluid (``m_fluid/n`` of hold-up, ``A_s/n`` of
surface). Each fluid cell is an *upwind* control volume whose temperature is its outlet
temperature; its inlet is the outlet of the upstream cell (or the side's inlet).

Heat from fluid to wall in a cell, with ``G = eta_0 h A_s / n`` and ``C = mdot c_p``:

* quasi-steady fluid (explicit upwind march along the chain given the wall temperatures):
  ``T = T_w + (T_up - T_w) exp(-G/C)``, ``Q = mdot (h(T_up) - h(T))``: the exact solution
  of a fluid crossing a wall of uniform temperature, so the steady state converges at
  second order in ``1/n`` (first-order well-mixed cells give 3 % error at 20 nodes for
  Ntu = 3; these give 0.2 %);
* dynamic fluid (a state): ``(m_f/n) c_p dT/dt = mdot (h(T_up) - h(T)) - Q`` with
  ``Q = C (exp(G/C) - 1) (T - T_w)``, the well-mixed cell whose steady state is the same
  exponential solution.

The cell exponent ``G/C`` is smoothly saturated at 16 (``N (1 + (N/16)**8)**(-1/8)``,
identity to 1e-5 below 5) so that a nearly stagnant stream stays well conditioned.
Wall: ``(m_metal/n) c_metal dT_w/dt = Q_cold + Q_hot`` (no axial conduction).
Enthalpies are exact differences of the fluid's own ``h(T)``, so the discrete energy
balance closes to round-off, in transients too.

Film coefficients are evaluated with the properties at each cell's inlet temperature
(the local fluid temperature known when the cell is reached in the march), the operating
mass flow and the chosen correlation (:mod:`~t2t_mdao.components.hx.film_correlations`). The
friction
factor of the pressure drop is always Manglik-Bergles (the core geometry), at each cell's
temperature, with the density at the cell's upstream pressure.

Entropy generation (docs/model.md §8), per node: each fluid cell is a control volume bounded at its
own temperature ``T``; the wall control volume contains the metal and the two films:

* fluid: ``(m_f/n) c_p/T dT/dt - mdot (s(T_up, P_up) - s(T, P)) + Q/T`` (storage, flow,
  heat) plus ``mdot v dP/T`` for liquids, which with the node energy balance is exactly
  ``mdot Phi(T_up, T) + mdot R ln(P_up/P)`` (gas) or ``+ mdot (P_up - P)/(rho T)``
  (liquid), ``Phi = (h_up - h)/T - (s_up - s) >= 0`` (Gibbs inequality);
* wall: ``(m_w/n) c_w/T_w dT_w/dt - sum_x Q_x/T_x = sum_x Q_x (T_x - T_w)/(T_x T_w)``,
  and ``Q_x`` has the sign of ``T_x - T_w`` in both cell types.

Every term is a product of non-negative factors for *any* state, so ``Sgen >= 0`` at every
node and time, in transients too; the terms are computed in that sign-definite form (the
storage terms substituted with the node energy balances, exactly) and
:mod:`~t2t_mdao.components.hx.thermo` evaluates ``Phi`` without cancellation.
``Xdot_des = T0 Sgen``.

Fluid treatment: by default liquids are dynamic (states) and gases quasi-steady (option
``dynamic``). At the six sized design points and 10 nodes the air cells' time constants are
5e-5 to 5e-4 s (below 0.2 % of the wall's 0.1-0.36 s), the PAO and JP-8 cells' 0.03-0.4 s
with a heat capacity comparable to the wall's.

Use in dymos
------------
:func:`transient_hx_states` (or :meth:`TransientOSFHX.state_info`) lists the states with
their rate outputs, targets, shapes and suggested scaling, for adding them to a phase under
names of the caller's choice. :func:`transient_hx_steady_state` returns the model's own
equilibrium for given inlet conditions; it accepts arrays of operating points, which gives
the quasi-steady trajectory of a phase's input history. Every state is stiff against
~20-100 s segments, so start from the equilibrium *and* use the quasi-steady trajectory as
the guess at every node: a guess off that manifold has rates ~error/tau, which the
GaussLobatto midpoint interpolation ``(x0 + x1)/2 + h/8 (f0 - f1)`` multiplies by h/(8 tau)
(10-100) and sends out of the property range before Newton even starts.

Side index 0 is the cold stream, 1 the hot stream, in every ``(..., 2)`` array.
"""

import warnings

import numpy as np
import openmdao.api as om

from t2t_mdao.components.constants import (
    DEFAULT_MATERIAL,
    MATERIALS,
    P_STD,
    PHYSICS,
    R_AIR,
    SIDES,
)
from t2t_mdao.components.hx.compressible import CompressibleCorePressureDrop
from t2t_mdao.components.hx.film_correlations import CORRELATIONS, film_coefficient, side_properties
from t2t_mdao.components.hx.geometry import FIN_EFFICIENCY_MODES, surface_efficiency
from t2t_mdao.components.hx.interface import (
    FIN_STATIC_INPUTS,
    NODE_INPUTS,
    STATIC_INPUTS,
    T_GUESS,
    HXModel,
    SteadyExchanger,
    static_input_table,
)
from t2t_mdao.components.hx.osf_correlations import MB_F, blended_power_law
from t2t_mdao.components.hx.sparse_partials import PartialValues, SparsePartials
from t2t_mdao.components.hx.thermo import (
    cp_polynomials,
    cp_value,
    enthalpy_difference,
    mixing_entropy,
    resolve_fluid,
)
from t2t_mdao.components.smooth import softplus

#: Saturation of the cell exponent G/C (see the module docstring).
N_SAT, N_SAT_POWER = 16.0, 8
#: Default number of axial nodes.
DEFAULT_N_AXIAL = 10



def default_dynamic(fluids):
    """Default fluid treatment per side: liquids dynamic (states), gases quasi-steady.

    At the six sized design points the air cells have time constants of 0.4-1.3 ms (0.1-0.3 %
    of the wall's 0.1-0.5 s), while PAO and JP-8 hold 2-10 kg in the core with 0.16-1.2 s,
    as slow as the wall and with as much heat capacity (see ``hx_time_constants`` in
    :mod:`t2t_mdao.studies.hx_transient`).
    """
    return tuple(not resolve_fluid(f).is_gas for f in fluids)


def resolve_dynamic(fluids, dynamic):
    """Validate the ``dynamic`` option: None (default by fluid) or two booleans."""
    if dynamic is None:
        return default_dynamic(fluids)
    dyn = tuple(bool(d) for d in dynamic)
    if len(dyn) != 2:
        raise ValueError(f"dynamic must give one flag per side (cold, hot), got {dynamic!r}")
    return dyn


def state_names(dynamic):
    """Local state names of the transient model, wall first."""
    return ["T_wall"] + [f"T_{SIDES[x]}" for x in range(2) if dynamic[x]]


def transient_hx_states(n_axial=DEFAULT_N_AXIAL, fluids=("air", "pao"), dynamic=None):
    """States of :class:`TransientOSFHX` for adding them to a dymos phase.

    Returns
    -------
    dict
        ``{local state name: {"rate_source", "targets", "shape", "units", "ref",
        "defect_ref", "desc"}}``; ``rate_source`` and ``targets`` are relative to the
        model (prefix them with its path in the ODE). ``T_wall`` is the wall temperature per
        axial node, ``T_cold`` / ``T_hot`` the cell temperatures of dynamic sides, all in
        axial order from the hot inlet end.
    """
    dyn = resolve_dynamic(fluids, dynamic)
    out = {}
    for name in state_names(dyn):
        what = "wall" if name == "T_wall" else f"{name[2:]} fluid"
        out[name] = {"rate_source": f"d{name}_dt", "targets": [name], "shape": (n_axial,),
                     "units": "K", "ref": 100.0, "defect_ref": 1.0,
                     "desc": f"{what} temperature per axial node (k = 0 at the hot inlet)"}
    return out


def _saturate(N):
    """Smooth saturation of the cell exponent and its derivative."""
    r = (N / N_SAT) ** N_SAT_POWER
    base = 1.0 + r
    return N * base ** (-1.0 / N_SAT_POWER), base ** (-1.0 / N_SAT_POWER - 1.0)


class _Indexing:
    """Flat index arrays of the (time node, axial node, side) layout of the model."""

    def __init__(self, nn, n):
        self.nn, self.n = nn, n
        #: axial position of flow cell j of side x (cold flows from k = n-1 to 0)
        self.pos = np.stack([np.arange(n)[::-1], np.arange(n)])
        t = np.arange(nn)[:, None, None]
        x = np.arange(2)[None, None, :]
        P = self.pos.T[None, :, :]
        #: index in (nn, n, 2) arrays of flow cell (t, j, x)
        self.cell = (t * n + P) * 2 + x
        #: index in (nn, n) arrays (wall, states) of the node of flow cell (t, j, x)
        self.node = t * n + P + 0 * x
        #: index in (nn, 2) arrays of (t, x), broadcast over cells
        self.side = (t * 2 + x) + 0 * P
        #: index in (nn,) arrays
        self.time = t + 0 * P + 0 * x
        #: index in (2,) static arrays
        self.static = x + 0 * t + 0 * P

    def flow(self, a):
        """(nn, n, 2) axial-order array (or (nn, n) node array) -> (nn, n, 2) flow order."""
        if a.ndim == 2:
            return a[:, self.pos.T]
        return a[:, self.pos.T, np.arange(2)]

    def axial(self, f):
        """(nn, n, 2) flow-order array -> axial order (the map is an involution)."""
        return f[:, self.pos.T, np.arange(2)]

    def upwind(self, f, inlet):
        """Upwind (cell inlet) values in flow order: ``inlet`` for j = 0, else cell j-1."""
        return np.concatenate([inlet[:, None, :], f[:, :-1, :]], axis=1)


class _HXBase(om.ExplicitComponent):
    """Options and index helpers shared by the transient exchanger components."""

    def initialize(self):
        self.options.declare("num_nodes", default=1, types=int, desc="number of time nodes")
        self.options.declare("n_axial", default=DEFAULT_N_AXIAL, types=int, lower=1,
                             desc="number of axial nodes")
        self.options.declare("fluids", default=("air", "pao"), types=(tuple, list),
                             desc="(cold, hot) fluid names or Fluid instances")
        self.options.declare("dynamic", default=None, types=(tuple, list, type(None)),
                             desc="per side: fluid temperatures as states (True) or "
                                  "quasi-steady (False); None: liquids dynamic, gases not")
        self.options.declare("state_tags", default=True, types=bool,
                             desc="tag the state rates for dymos' state discovery (off when "
                                  "several exchangers share an ODE: their names would collide)")
        self.options.declare("check_range", default=True, types=bool,
                             desc="raise AnalysisError outside the property fits' range")

    def _common_setup(self):
        nn, n = self.options["num_nodes"], self.options["n_axial"]
        self._fl = [resolve_fluid(f) for f in self.options["fluids"]]
        if len(self._fl) != 2:
            raise ValueError("fluids must name the (cold, hot) fluids")
        self._dyn = np.array(resolve_dynamic(self._fl, self.options["dynamic"]))
        self._cp_coefs = cp_polynomials(self._fl)  # both sides at once: (n_coef, 2)
        self.ix = _Indexing(nn, n)
        self.sp = SparsePartials()
        return nn, n

    def _state_tags(self, state):
        if not self.options["state_tags"]:
            return []
        return [f"dymos.state_rate_source:{state}", "dymos.state_units:K"]

    def _add_node_input(self, name):
        shape, units, val, desc = NODE_INPUTS[name]
        nn = self.options["num_nodes"]
        self.add_input(name, val=np.broadcast_to(val, (nn,) + shape).copy(), units=units,
                       desc=desc)

    def _add_static_input(self, name):
        shape, units, val, desc = {**STATIC_INPUTS, **FIN_STATIC_INPUTS}[name]
        self.add_input(name, val=np.array(val, dtype=float).reshape(shape), units=units,
                       desc=desc, tags=["dymos.static_target"])

    def _add_field_input(self, name, units, desc, val=T_GUESS):
        nn, n = self.options["num_nodes"], self.options["n_axial"]
        self.add_input(name, val=val * np.ones((nn, n, 2)), units=units, desc=desc)

    def _check_T(self, T, what):
        if self.options["check_range"]:
            for x, fl in enumerate(self._fl):
                fl.check_range(T[..., x], what=f"{what} ({SIDES[x]} side)")

    def _check_mdot(self, mdot):
        m = np.real(mdot)
        if np.any(~np.isfinite(m)) or np.any(m <= 0.0):
            raise om.AnalysisError(f"{self.msginfo}: mass flows must be positive and finite, "
                                   f"got min {np.nanmin(m):.6g} kg/s")

    def _enthalpy_difference(self, Ta, Tb):
        """``h(Ta) - h(Tb)`` of both sides (last axis)."""
        return enthalpy_difference(self._cp_coefs, Ta, Tb)

    def _cp(self, T):
        """``c_p`` and ``d c_p / dT`` of both sides (last axis)."""
        return cp_value(self._cp_coefs, T)


class HXNodeHeatTransfer(_HXBase):
    """Cell temperatures and heat flows of both streams: node heat transfer + upwind march.

    Quasi-steady sides are marched cell by cell along their flow direction given the wall
    temperatures; dynamic sides take their cell temperatures from the states (module
    docstring). Film coefficients at each cell's inlet temperature and the operating flow.

    Inputs
    ------
    T_in, mdot : (num_nodes, 2), K, kg/s
    T_wall : (num_nodes, n_axial), K (state)
    T_cold, T_hot : (num_nodes, n_axial), K (states; dynamic sides only)
    A_s, A_c, D_h, alpha, delta, gamma, eta_0 : (2,), static (m**2, m**2, m, -, -, -, -)
        (``eta_0`` with the fixed fin efficiency only)
    b, t_f, phi_fin : (2,), static (m, m, -), with the variable fin efficiency only
    L : scalar, m, static (Gnielinski only)

    Outputs
    -------
    T_fluid : (num_nodes, n_axial, 2), K
        Cell temperature of each stream at each axial node.
    Q_wall : (num_nodes, n_axial, 2), W
        Heat flow from each stream into the wall at each node (negative on the cold side).

    Options
    -------
    num_nodes, n_axial, fluids, dynamic, check_range : see :class:`TransientOSFHX`
    correlation : 'manglik_bergles' or 'gnielinski'
    fin_efficiency : 'fixed' or 'variable'
        ``eta_0`` of the sizing, or the straight-fin efficiency from each cell's film
        coefficient (docs/model.md §7.5): ``eta_0 = 1 - phi_fin (1 - tanh(u)/u)``,
        ``u = (b/2) sqrt(2 h / (k_m t_f))``.
    k_metal : float, W/(m K), the fins' conductivity (variable fin efficiency)
    """

    def initialize(self):
        super().initialize()
        self.options.declare("correlation", default="manglik_bergles", values=CORRELATIONS,
                             desc="film-coefficient correlation")
        self.options.declare("fin_efficiency", default="fixed", values=FIN_EFFICIENCY_MODES,
                             desc="eta_0 of the sizing, or the straight-fin efficiency of "
                                  "each cell's film coefficient")
        self.options.declare("k_metal", default=MATERIALS[DEFAULT_MATERIAL]["k"], types=float,
                             desc="fin conductivity, W/(m K) (variable fin efficiency)")

    def setup(self):
        nn, n = self._common_setup()
        ix = self.ix
        self._gn = self.options["correlation"] == "gnielinski"
        self._variable = self.options["fin_efficiency"] == "variable"
        # Gnielinski depends on alpha (laminar floor) and D_h/L, Manglik-Bergles on all ratios
        self._statics = ["A_s", "A_c", "D_h", "alpha"] + (
            list(FIN_STATIC_INPUTS) if self._variable else ["eta_0"]) + (
            ["L"] if self._gn else ["delta", "gamma"])
        for name in ("T_in", "mdot"):
            self._add_node_input(name)
        self.add_input("T_wall", val=T_GUESS * np.ones((nn, n)), units="K",
                       desc="wall temperature per axial node")
        for x in range(2):
            if self._dyn[x]:
                self.add_input(f"T_{SIDES[x]}", val=T_GUESS * np.ones((nn, n)), units="K",
                               desc=f"{SIDES[x]} fluid temperature per axial node (state)")
        for name in self._statics:
            self._add_static_input(name)
        self.add_output("T_fluid", val=T_GUESS * np.ones((nn, n, 2)), units="K", ref=100.0,
                        desc="cell temperature of each stream per axial node")
        self.add_output("Q_wall", val=np.zeros((nn, n, 2)), units="W", ref=1e3,
                        desc="heat flow from each stream into the wall per axial node")
        sp = self.sp
        qs = ~self._dyn
        # triangular dependence on the walls of upstream cells (quasi-steady sides)
        jt, it = np.tril_indices(n)
        for x in range(2):
            tri_rows = ix.cell[:, jt, x]
            tri_cols = ix.node[:, it, x]
            diag_rows, diag_cols = ix.cell[:, :, x], ix.node[:, :, x]
            if qs[x]:
                for out in ("T_fluid", "Q_wall"):
                    sp.add(out, "T_wall", f"tri{x}", tri_rows, tri_cols)
                    sp.add(out, "T_in", f"in{x}", ix.cell[:, :, x], ix.side[:, :, x])
                    sp.add(out, "mdot", f"m{x}", ix.cell[:, :, x], ix.side[:, :, x])
                    for name in self._statics:
                        cols = 0 * ix.static[:, :, x] if name == "L" else ix.static[:, :, x]
                        sp.add(out, name, f"s{x}", ix.cell[:, :, x], cols)
            else:
                state = f"T_{SIDES[x]}"
                sp.add("T_fluid", state, "id", diag_rows, diag_cols)
                sp.add("Q_wall", state, "self", diag_rows, diag_cols)
                if n > 1:
                    sp.add("Q_wall", state, "up", ix.cell[:, 1:, x], ix.node[:, :-1, x])
                sp.add("Q_wall", "T_wall", f"diag{x}", diag_rows, diag_cols)
                sp.add("Q_wall", "T_in", f"in{x}", ix.cell[:, :1, x], ix.side[:, :1, x])
                sp.add("Q_wall", "mdot", f"m{x}", ix.cell[:, :, x], ix.side[:, :, x])
                for name in self._statics:
                    cols = 0 * ix.static[:, :, x] if name == "L" else ix.static[:, :, x]
                    sp.add("Q_wall", name, f"s{x}", ix.cell[:, :, x], cols)
        sp.declare(self)

    # -------------------------------------------------------------------------------------
    def _march(self, inputs, derivs):
        nn, n = self.ix.nn, self.ix.n
        ix, dyn = self.ix, self._dyn
        qs = ~dyn
        Tin, mdot = inputs["T_in"], inputs["mdot"]
        self._check_mdot(mdot)
        self._check_T(Tin, "inlet temperature")
        Twr = np.real(inputs["T_wall"])
        if not np.all(np.isfinite(Twr)) or np.any(Twr <= 0.0):
            raise om.AnalysisError(f"{self.msginfo}: wall temperatures must be positive and "
                                   f"finite, got min {np.nanmin(Twr):.6g} K")
        TwF = ix.flow(inputs["T_wall"])
        dtype = np.result_type(Tin, TwF, inputs["A_s"])
        TsF = np.full((nn, n, 2), T_GUESS, dtype=dtype)
        for x in range(2):
            if dyn[x]:
                TsF[:, :, x] = inputs[f"T_{SIDES[x]}"][:, ix.pos[x]]
        if self.options["check_range"]:
            for x in np.flatnonzero(dyn):
                self._fl[x].check_range(TsF[:, :, x], what=f"{SIDES[x]} state temperature")
        st = {name: inputs[name] for name in self._statics}
        L = st["L"][0] if self._gn else 1.0
        T = np.empty((nn, n, 2), dtype=dtype)
        Q = np.empty((nn, n, 2), dtype=dtype)
        D = None
        if derivs:
            # the derivatives with respect to the inlet temperature, the flow and the statics
            # along one last axis (``names``), so that each cell's chain rule is one array
            # operation for all of them
            names = ["T_in", "mdot"] + self._statics
            i_in, i_mdot = names.index("T_in"), names.index("mdot")
            DT = np.zeros((nn, n, 2, len(names)), dtype=dtype)
            DQ = np.zeros_like(DT)
            D = {"TW": np.zeros((nn, n, 2, n), dtype=dtype),
                 "QW": np.zeros((nn, n, 2, n), dtype=dtype),
                 "Qself": np.zeros((nn, n, 2), dtype=dtype),
                 "Qup": np.zeros((nn, n, 2), dtype=dtype)}
            qs_k = qs[:, None]
        for j in range(n):
            Tu = Tin if j == 0 else T[:, j - 1]
            if j > 0:
                self._check_T(Tu, "cell temperature")
            Tw = TwF[:, j]
            h, _, dlnh = film_coefficient(self.options["correlation"], self._fl, Tu, mdot,
                                          st["A_c"], st["D_h"], st["alpha"],
                                          st.get("delta", 1.0), st.get("gamma", 1.0), L)
            cpu, dcpu = self._cp(Tu)
            C = mdot * cpu
            if self._variable:
                u = 0.5 * st["b"] * np.sqrt(2.0 * h / (self.options["k_metal"] * st["t_f"]))
                eta0, E_fin, dlneta_dphi = surface_efficiency(u, st["phi_fin"])
                w_h = 1.0 + 0.5 * E_fin  # d ln(eta_0 h) / d ln h
            else:
                eta0, w_h = st["eta_0"], 1.0
            N = eta0 * st["A_s"] * h / (n * C)
            Neff, dNeff = _saturate(N)
            E = np.exp(-Neff)
            X = np.expm1(Neff)
            T_qs = Tw + (Tu - Tw) * E
            Tj = np.where(qs, T_qs, TsF[:, j])
            dH = self._enthalpy_difference(Tu, Tj)
            Q_qs = mdot * dH
            dTw = Tj - Tw
            Q_dyn = C * X * dTw
            T[:, j] = Tj
            Q[:, j] = np.where(qs, Q_qs, Q_dyn)
            if not derivs:
                continue
            # d ln N / d(Tu) (plain) and d ln N / d(input) of every name (none for T_in)
            dlnN = {"T_in": 0.0, "mdot": (w_h * dlnh["mdot"] - 1.0) / mdot,
                    "A_s": 1.0 / st["A_s"]}
            if self._variable:
                dlnN.update({"b": E_fin / st["b"], "t_f": -0.5 * E_fin / st["t_f"],
                             "phi_fin": dlneta_dphi})
            else:
                dlnN["eta_0"] = 1.0 / st["eta_0"]
            for name in ("A_c", "D_h", "alpha") + (() if self._gn else ("delta", "gamma")):
                dlnN[name] = w_h * dlnh[name] / st[name]
            if self._gn:
                dlnN["L"] = w_h * dlnh["L"] / L
            NdN = dNeff * N
            dNe_Tu = NdN * (w_h * dlnh["T"] - dcpu / cpu)  # d Neff / d Tu
            dNe = NdN[..., None] * np.stack([np.broadcast_to(dlnN[k], (nn, 2)) for k in names],
                                            axis=-1)  # d Neff / d(names)
            # --- quasi-steady cell ---
            a = E - (Tu - Tw) * E * dNe_Tu  # dT/dTu
            bw = 1.0 - E  # dT/dTw
            qu, qT = mdot * cpu, -mdot * self._cp(Tj)[0]  # dQ/dTu (direct), dQ/dT
            # --- dynamic cell ---
            dQ_dTu_dyn = (mdot * dcpu * X + C * (X + 1.0) * dNe_Tu) * dTw
            if j == 0:
                dTu = np.zeros((nn, 2, len(names)), dtype=dtype)
                dTu[..., i_in] = 1.0
                dTuW = np.zeros((nn, 2, n), dtype=dtype)
            else:
                dTu = DT[:, j - 1] * qs_k
                dTuW = D["TW"][:, j - 1] * qs[:, None]
            # chain (meaningful on quasi-steady sides; dynamic sides masked below)
            dTj = a[..., None] * dTu - ((Tu - Tw) * E)[..., None] * dNe
            dTjW = a[:, :, None] * dTuW
            dTjW[:, :, j] += bw
            dQj = qu[..., None] * dTu + qT[..., None] * dTj
            dQj[..., i_mdot] += dH
            dQjW = (qu[:, :, None] * dTuW + qT[:, :, None] * dTjW)
            # dynamic-side values
            dQd = (C * (X + 1.0) * dTw)[..., None] * dNe
            dQd[..., i_mdot] += cpu * X * dTw
            if j == 0:
                dQd[..., i_in] = dQ_dTu_dyn
            DT[:, j] = np.where(qs_k, dTj, 0.0)
            DQ[:, j] = np.where(qs_k, dQj, dQd)
            D["TW"][:, j] = dTjW * qs[:, None]
            D["QW"][:, j] = dQjW * qs[:, None]
            D["QW"][:, j, :, j] += np.where(dyn, -C * X, 0.0)
            D["Qself"][:, j] = C * X
            D["Qup"][:, j] = dQ_dTu_dyn
        if derivs:
            D["T"] = {k: DT[..., i] for i, k in enumerate(names)}
            D["Q"] = {k: DQ[..., i] for i, k in enumerate(names)}
        return T, Q, D

    def compute(self, inputs, outputs):
        T, Q, _ = self._march(inputs, derivs=False)
        outputs["T_fluid"] = self.ix.axial(T)
        outputs["Q_wall"] = self.ix.axial(Q)

    def compute_partials(self, inputs, partials):
        _, _, D = self._march(inputs, derivs=True)
        n = self.ix.n
        jt, it = np.tril_indices(n)
        vals = PartialValues()
        for x in range(2):
            if not self._dyn[x]:
                for out, key in (("T_fluid", "T"), ("Q_wall", "Q")):
                    vals.put(out, "T_wall", f"tri{x}", D[key + "W"][:, jt, x, it])
                    vals.put(out, "T_in", f"in{x}", D[key]["T_in"][:, :, x])
                    vals.put(out, "mdot", f"m{x}", D[key]["mdot"][:, :, x])
                    for name in self._statics:
                        vals.put(out, name, f"s{x}", D[key][name][:, :, x])
            else:
                state = f"T_{SIDES[x]}"
                vals.put("T_fluid", state, "id", 1.0)
                vals.put("Q_wall", state, "self", D["Qself"][:, :, x])
                if n > 1:
                    vals.put("Q_wall", state, "up", D["Qup"][:, 1:, x])
                vals.put("Q_wall", "T_wall", f"diag{x}", D["QW"][:, np.arange(n), x, np.arange(n)])
                vals.put("Q_wall", "T_in", f"in{x}", D["Q"]["T_in"][:, :1, x])
                vals.put("Q_wall", "mdot", f"m{x}", D["Q"]["mdot"][:, :, x])
                for name in self._statics:
                    vals.put("Q_wall", name, f"s{x}", D["Q"][name][:, :, x])
        self.sp.assemble(partials, vals)


class HXStorageRates(_HXBase):
    """Rates of the wall and dynamic-fluid temperatures from the node energy balances.

    * wall: ``dT_wall/dt = n (Q_cold + Q_hot) / (m_metal c_metal)``
    * dynamic fluid x: ``dT_x/dt = n (mdot (h(T_up) - h(T)) - Q_x) / (m_fluid,x c_p(T))``

    Inputs
    ------
    T_fluid, Q_wall : (num_nodes, n_axial, 2), K, W
    T_in, mdot : (num_nodes, 2), K, kg/s
    m_metal : scalar, kg; m_fluid : (2,), kg (static; read by dynamic sides only)

    Outputs
    -------
    dT_wall_dt : (num_nodes, n_axial), K/s
    dT_cold_dt, dT_hot_dt : (num_nodes, n_axial), K/s (dynamic sides only)

    Options
    -------
    material : key of ``MATERIALS`` (wall specific heat)
    """

    def initialize(self):
        super().initialize()
        self.options.declare("material", default=DEFAULT_MATERIAL, values=tuple(MATERIALS),
                             desc="core material")

    def setup(self):
        nn, n = self._common_setup()
        ix, sp = self.ix, self.sp
        self._cw = MATERIALS[self.options["material"]]["cp"]
        self._add_field_input("T_fluid", "K", "cell temperature of each stream")
        self._add_field_input("Q_wall", "W", "heat flow from each stream into the wall", 0.0)
        for name in ("T_in", "mdot"):
            self._add_node_input(name)
        for name in ("m_metal", "m_fluid"):  # m_fluid is unused without dynamic sides
            self._add_static_input(name)
        self.add_output("dT_wall_dt", val=np.zeros((nn, n)), units="K/s",
                        desc="rate of the wall temperature per axial node",
                        tags=self._state_tags("T_wall"))
        for x in range(2):
            sp.add("dT_wall_dt", "Q_wall", f"q{x}", ix.node[:, :, x], ix.cell[:, :, x])
        sp.add("dT_wall_dt", "m_metal", "m", ix.node[:, :, 0], 0 * ix.node[:, :, 0])
        for x in range(2):
            if not self._dyn[x]:
                continue
            side = SIDES[x]
            out = f"dT_{side}_dt"
            self.add_output(out, val=np.zeros((nn, n)), units="K/s",
                            desc=f"rate of the {side} fluid temperature per axial node",
                            tags=self._state_tags(f"T_{side}"))
            rows = ix.node[:, :, x]
            sp.add(out, "T_fluid", "self", rows, ix.cell[:, :, x])
            if n > 1:
                sp.add(out, "T_fluid", "up", rows[:, 1:], ix.cell[:, :-1, x])
            sp.add(out, "T_in", "in", rows[:, :1], ix.side[:, :1, x])
            sp.add(out, "mdot", "m", rows, ix.side[:, :, x])
            sp.add(out, "Q_wall", "q", rows, ix.cell[:, :, x])
            sp.add(out, "m_fluid", "mf", rows, ix.static[:, :, x])
        sp.declare(self)

    def _eval(self, inputs):
        ix, n = self.ix, self.ix.n
        mdot = inputs["mdot"]
        TF = ix.flow(inputs["T_fluid"])
        QF = ix.flow(inputs["Q_wall"])
        Tu = ix.upwind(TF, inputs["T_in"])
        dH = self._enthalpy_difference(Tu, TF)
        cpu = self._cp(Tu)[0]
        cp, dcp = self._cp(TF)
        mf = inputs["m_fluid"]
        cap = mf * cp / n
        rate = (mdot[:, None, :] * dH - QF) / cap
        return TF, QF, Tu, dH, cpu, cp, dcp, cap, mf, rate

    def compute(self, inputs, outputs):
        n = self.ix.n
        Qw = inputs["Q_wall"]
        outputs["dT_wall_dt"] = n * (Qw[..., 0] + Qw[..., 1]) / (inputs["m_metal"][0] * self._cw)
        if np.any(self._dyn):
            *_, rate = self._eval(inputs)
            rate_ax = self.ix.axial(rate)
            for x in range(2):
                if self._dyn[x]:
                    outputs[f"dT_{SIDES[x]}_dt"] = rate_ax[:, :, x]

    def compute_partials(self, inputs, partials):
        n = self.ix.n
        vals = PartialValues()
        mm = inputs["m_metal"][0]
        Qw = inputs["Q_wall"]
        for x in range(2):
            vals.put("dT_wall_dt", "Q_wall", f"q{x}", n / (mm * self._cw))
        rate_w = n * (Qw[..., 0] + Qw[..., 1]) / (mm * self._cw)
        vals.put("dT_wall_dt", "m_metal", "m", -rate_w[:, self.ix.pos[0]] / mm)
        if np.any(self._dyn):
            TF, QF, Tu, dH, cpu, cp, dcp, cap, mf, rate = self._eval(inputs)
            mdot = inputs["mdot"][:, None, :]
            d_self = -mdot * cp / cap - rate * dcp / cp
            d_up = mdot * cpu / cap
            for x in range(2):
                if not self._dyn[x]:
                    continue
                out = f"dT_{SIDES[x]}_dt"
                vals.put(out, "T_fluid", "self", d_self[:, :, x])
                if n > 1:
                    vals.put(out, "T_fluid", "up", d_up[:, 1:, x])
                vals.put(out, "T_in", "in", d_up[:, :1, x])
                vals.put(out, "mdot", "m", dH[:, :, x] / cap[:, :, x])
                vals.put(out, "Q_wall", "q", -1.0 / cap[:, :, x])
                vals.put(out, "m_fluid", "mf", -rate[:, :, x] / mf[x])
        self.sp.assemble(partials, vals)


class HXOperatingPressureDrop(_HXBase):
    """Pressure along each stream at the operating Reynolds number of every cell.

    Per cell (flow order): ``Re = mdot D_h / (A_c mu(T))``, Manglik-Bergles Fanning ``f(Re)``,
    ``dP = 2 f (L/n) G**2 / (rho D_h)`` with ``G = mdot/A_c``, ``P = P_up - dP``. The density
    of a gas is taken at the stream's inlet pressure, ``rho(T, P_in)`` (option
    ``gas_density='inlet'``, the default: the incompressible flow of docs/model.md §7.6, well
    defined for any pressure drop, which the cooling-air fans make up), or at the cell's
    upstream pressure (``'local'``: an explicit compressible march, which raises an
    AnalysisError when the drop exceeds the inlet pressure).

    Inputs
    ------
    T_fluid : (num_nodes, n_axial, 2), K
    mdot, P_in : (num_nodes, 2), kg/s, Pa
    A_c, D_h, alpha, delta, gamma : (2,); L : scalar, m (static)

    Outputs
    -------
    P_fluid : (num_nodes, n_axial, 2), Pa
        Pressure at each cell's outlet.
    Re : (num_nodes, n_axial, 2)
        Operating Reynolds number of each cell.
    """

    def initialize(self):
        super().initialize()
        self.options.declare("gas_density", default="inlet", values=("inlet", "local"),
                             desc="gas density at the inlet pressure or the cell's upstream one")

    def setup(self):
        nn, n = self._common_setup()
        ix, sp = self.ix, self.sp
        self._statics = ["A_c", "D_h", "alpha", "delta", "gamma", "L"]
        self._add_field_input("T_fluid", "K", "cell temperature of each stream")
        for name in ("mdot", "P_in"):
            self._add_node_input(name)
        for name in self._statics:
            self._add_static_input(name)
        self.add_output("P_fluid", val=P_STD * np.ones((nn, n, 2)), units="Pa", ref=1e5,
                        desc="pressure at each cell outlet")
        self.add_output("Re", val=np.ones((nn, n, 2)) * 1e3, ref=1e3,
                        desc="operating Reynolds number of each cell")
        jt, it = np.tril_indices(n)
        for x in range(2):
            sp.add("P_fluid", "T_fluid", f"tri{x}", ix.cell[:, jt, x], ix.cell[:, it, x])
            for name in ("mdot", "P_in"):
                sp.add("P_fluid", name, f"{x}", ix.cell[:, :, x], ix.side[:, :, x])
            for name in self._statics:
                cols = 0 * ix.static[:, :, x] if name == "L" else ix.static[:, :, x]
                sp.add("P_fluid", name, f"{x}", ix.cell[:, :, x], cols)
            sp.add("Re", "T_fluid", f"{x}", ix.cell[:, :, x], ix.cell[:, :, x])
            sp.add("Re", "mdot", f"{x}", ix.cell[:, :, x], ix.side[:, :, x])
            for name in ("A_c", "D_h"):
                sp.add("Re", name, f"{x}", ix.cell[:, :, x], ix.static[:, :, x])
        sp.declare(self)

    def _march(self, inputs, derivs):
        ix, nn, n = self.ix, self.ix.nn, self.ix.n
        mdot, Pin = inputs["mdot"], inputs["P_in"]
        self._check_mdot(mdot)
        TF = ix.flow(inputs["T_fluid"])
        self._check_T(TF, "cell temperature")
        st = {k: inputs[k] for k in self._statics}
        L = st["L"][0]
        props = side_properties(self._fl, TF, names=("mu",))
        mu, dmu, _ = props["mu"]
        Re = mdot[:, None, :] * st["D_h"] / (st["A_c"] * mu)
        f, dlnf = blended_power_law([np.log(Re), np.log(st["alpha"]), np.log(st["delta"]),
                                     np.log(st["gamma"])], MB_F)
        G2 = (mdot / st["A_c"]) ** 2
        K = 2.0 * f * (L / n) * G2[:, None, :] / st["D_h"]
        dtype = K.dtype
        P = np.empty((nn, n, 2), dtype=dtype)
        D = None
        if derivs:
            names = ["mdot", "P_in"] + self._statics
            D = {"PT": np.zeros((nn, n, 2, n), dtype=dtype),
                 "P": {k: np.zeros((nn, n, 2), dtype=dtype) for k in names}}
        local = self.options["gas_density"] == "local"
        for j in range(n):
            Pu = Pin if j == 0 else P[:, j - 1]
            Prho = Pu if local else Pin
            rho = np.empty((nn, 2), dtype=dtype)
            drT = np.empty_like(rho)
            drP = np.empty_like(rho)
            for x, fl in enumerate(self._fl):
                rho[:, x], drT[:, x], drP[:, x] = fl.rho(TF[:, j, x], Prho[:, x])
            dP = K[:, j] / rho
            P[:, j] = Pu - dP
            if not np.all(np.isfinite(P[:, j])) or (local and np.any(np.real(P[:, j]) <= 0.0)):
                raise om.AnalysisError(f"{self.msginfo}: pressure drop exceeds the inlet "
                                       f"pressure (non-physical flow)")
            if not derivs:
                continue
            # dP_j/dP_up through the density (local), or a direct P_in dependence (inlet)
            a = 1.0 + dP * drP / rho if local else 1.0 + 0.0 * dP
            if j == 0:
                up = {k: np.zeros((nn, 2), dtype=dtype) for k in D["P"]}
                up["P_in"] = np.ones((nn, 2), dtype=dtype)
                upT = np.zeros((nn, 2, n), dtype=dtype)
            else:
                up = {k: v[:, j - 1] for k, v in D["P"].items()}
                upT = D["PT"][:, j - 1]
            D["PT"][:, j] = a[:, :, None] * upT
            D["PT"][:, j, :, j] += -dP * (dlnf[0][:, j] * (-dmu[:, j] / mu[:, j]) - drT / rho)
            lnf = dlnf[0][:, j]
            direct = {"mdot": dP * (lnf + 2.0) / mdot,
                      "P_in": 0.0 if local else -dP * drP / rho,
                      "A_c": dP * (-lnf - 2.0) / st["A_c"], "D_h": dP * (lnf - 1.0) / st["D_h"],
                      "L": dP / L}
            for i, name in enumerate(("alpha", "delta", "gamma"), start=1):
                direct[name] = dP * dlnf[i][:, j] / st[name]
            for k in D["P"]:
                D["P"][k][:, j] = a * up[k] - direct[k]
        return P, Re, mu, dmu, D

    def compute(self, inputs, outputs):
        P, Re, *_ = self._march(inputs, derivs=False)
        outputs["P_fluid"] = self.ix.axial(P)
        outputs["Re"] = self.ix.axial(Re)

    def compute_partials(self, inputs, partials):
        P, Re, mu, dmu, D = self._march(inputs, derivs=True)
        jt, it = np.tril_indices(self.ix.n)
        vals = PartialValues()
        for x in range(2):
            vals.put("P_fluid", "T_fluid", f"tri{x}", D["PT"][:, jt, x, it])
            for name in D["P"]:
                vals.put("P_fluid", name, f"{x}", D["P"][name][:, :, x])
            vals.put("Re", "T_fluid", f"{x}", -Re[:, :, x] * dmu[:, :, x] / mu[:, :, x])
            vals.put("Re", "mdot", f"{x}", Re[:, :, x] / inputs["mdot"][:, None, x])
            vals.put("Re", "A_c", f"{x}", -Re[:, :, x] / inputs["A_c"][x])
            vals.put("Re", "D_h", f"{x}", Re[:, :, x] / inputs["D_h"][x])
        self.sp.assemble(partials, vals)


class HXCoreMeans(_HXBase):
    """What the header-to-header pressure drop of the engineering physics needs of each
    stream's cells (docs/model.md §7.11): the core-outlet temperature (the stream's last
    cell), ``c_p`` and density at the mean cell temperature (the density at the inlet
    pressure: liquid sides), and the cell-mean Fanning friction factor and Reynolds number.

    The cell-mean ``f`` makes the compressible march's total friction ``4 f L / D_h`` equal
    to the sum of the cells' ``4 f_j (L/n) / D_h``.

    Inputs
    ------
    T_fluid, Re : (num_nodes, n_axial, 2), K, dimensionless
    P_in : (num_nodes, 2), Pa
    alpha, delta, gamma : (2,), static

    Outputs
    -------
    core_T_out, core_cp, core_rho, core_f, core_Re : (num_nodes, 2)
        K, J/(kg K), kg/m**3, dimensionless, dimensionless
    """

    def setup(self):
        nn, n = self._common_setup()
        ix, sp = self.ix, self.sp
        self._add_field_input("T_fluid", "K", "cell temperature of each stream")
        self.add_input("Re", val=1e3 * np.ones((nn, n, 2)),
                       desc="operating Reynolds number of each cell")
        self._add_node_input("P_in")
        for name in ("alpha", "delta", "gamma"):
            self._add_static_input(name)
        for name, units, val, desc in (
                ("core_T_out", "K", T_GUESS, "core-outlet temperature of each stream"),
                ("core_cp", "J/(kg*K)", 1.0e3, "specific heat at the mean cell temperature"),
                ("core_rho", "kg/m**3", 1.0, "density at the mean cell temperature and the "
                                             "inlet pressure"),
                ("core_f", None, 0.05, "cell-mean Fanning friction factor"),
                ("core_Re", None, 1.0e3, "cell-mean Reynolds number")):
            self.add_output(name, val=val * np.ones((nn, 2)), units=units, desc=desc)
        side, cell = ix.side, ix.cell
        sp.add("core_T_out", "T_fluid", "last", side[:, 0, :], cell[:, -1, :])
        for out in ("core_cp", "core_rho"):
            sp.add(out, "T_fluid", "mean", side, cell)
        ar = np.arange(2 * nn)
        sp.add("core_rho", "P_in", "in", ar, ar)
        for out in ("core_f", "core_Re"):
            sp.add(out, "Re", "mean", side, cell)
        for name in ("alpha", "delta", "gamma"):
            sp.add("core_f", name, "s", ar, ar % 2)
        sp.declare(self)

    def _eval(self, inputs):
        ix = self.ix
        T = inputs["T_fluid"]
        Tm = np.mean(T, axis=1)
        cp, dcp = self._cp(Tm)
        rho = np.empty_like(Tm)
        drT = np.empty_like(Tm)
        drP = np.empty_like(Tm)
        for x, fl in enumerate(self._fl):
            rho[:, x], drT[:, x], drP[:, x] = fl.rho(Tm[:, x], inputs["P_in"][:, x])
        Re = inputs["Re"]
        st = [np.log(inputs[k]) for k in ("alpha", "delta", "gamma")]
        f, dlnf = blended_power_law([np.log(Re)] + st, MB_F)
        T_last = T.ravel()[ix.cell[:, -1, :]]
        return dict(T_last=T_last, cp=cp, dcp=dcp, rho=rho, drT=drT, drP=drP, Re=Re, f=f,
                    dlnf=dlnf)

    def compute(self, inputs, outputs):
        ev = self._eval(inputs)
        outputs["core_T_out"] = ev["T_last"]
        outputs["core_cp"] = ev["cp"]
        outputs["core_rho"] = ev["rho"]
        outputs["core_f"] = np.mean(ev["f"], axis=1)
        outputs["core_Re"] = np.mean(ev["Re"], axis=1)

    def compute_partials(self, inputs, partials):
        ev = self._eval(inputs)
        n = self.ix.n
        vals = PartialValues()
        # mean-cell derivatives (the same value for each cell of a side), in the axial
        # order of the field inputs; ix.cell maps flow cells to them, any order of cells
        # gives the same mean
        per_cell = lambda a: np.broadcast_to(a[:, None, :] / n, (a.shape[0], n, 2))  # noqa: E731
        vals.put("core_T_out", "T_fluid", "last", 1.0)
        vals.put("core_cp", "T_fluid", "mean", per_cell(ev["dcp"]))
        vals.put("core_rho", "T_fluid", "mean", per_cell(ev["drT"]))
        vals.put("core_rho", "P_in", "in", ev["drP"].ravel())
        Re, f, dlnf = ev["Re"], ev["f"], ev["dlnf"]
        # the inputs are in axial order: the flow order of the cells does not change a mean
        vals.put("core_f", "Re", "mean", self.ix.flow(f * dlnf[0] / Re) / n)
        vals.put("core_Re", "Re", "mean", 1.0 / n)
        for i, name in enumerate(("alpha", "delta", "gamma"), start=1):
            vals.put("core_f", name, "s", (np.mean(f * dlnf[i], axis=1)
                                           / inputs[name]).ravel())
        self.sp.assemble(partials, vals)


class HXHeaderPressures(_HXBase):
    """Cell pressures that end at the header-to-header drop of the engineering physics.

    The friction march (:class:`HXOperatingPressureDrop`) gives the shape of the pressure
    along each stream, ``D_j = P_in - P_friction_j``; the compressible header-to-header
    drop ``dP_core`` (entrance, core, exit: :class:`~t2t_mdao.components.hx.compressible.
    CompressibleCorePressureDrop`) its end:

        P_fluid_j = P_in - D_j dP_core / D_n.

    The last cell's pressure is then the outlet header's, so the friction entropy of the
    cells, ``mdot R ln(P_up / P)``, sums to the stream's ``mdot R ln(P_in / P_out)``. The
    outlet pressure is floored smoothly at 1 kPa (a choked iterate's drop exceeds the inlet
    pressure, see ``on_choke = "flag"``; a converged mission never is: its domain limits
    stop a run whose outlet Mach number reaches one).

    Inputs
    ------
    P_friction : (num_nodes, n_axial, 2), Pa
    P_in, dP_core : (num_nodes, 2), Pa

    Outputs
    -------
    P_fluid : (num_nodes, n_axial, 2), Pa
    """

    def setup(self):
        nn, n = self._common_setup()
        ix, sp = self.ix, self.sp
        self._add_field_input("P_friction", "Pa", "pressure at each cell outlet from the "
                                                  "friction march", P_STD)
        self._add_node_input("P_in")
        self.add_input("dP_core", val=np.zeros((nn, 2)), units="Pa",
                       desc="header-to-header pressure drop of each side")
        self.add_output("P_fluid", val=P_STD * np.ones((nn, n, 2)), units="Pa", ref=1e5,
                        desc="pressure at each cell outlet")
        sp.add("P_fluid", "P_friction", "self", ix.cell, ix.cell)
        sp.add("P_fluid", "P_friction", "last", ix.cell, ix.cell[:, -1:, :] + 0 * ix.cell)
        for name in ("P_in", "dP_core"):
            sp.add("P_fluid", name, "side", ix.cell, ix.side)
        sp.declare(self)

    def _eval(self, inputs):
        ix = self.ix
        Pin = inputs["P_in"][:, None, :]
        D = Pin - ix.flow(inputs["P_friction"])
        Dn = D[:, -1:, :]
        if np.any(np.real(Dn) <= 0.0):
            raise om.AnalysisError(f"{self.msginfo}: no friction pressure drop along a stream")
        P_out = Pin - inputs["dP_core"][:, None, :]
        sp, dsp = softplus(P_out - HXOutletMach.P_FLOOR, HXOutletMach.P_WIDTH)
        # the drop to the floored outlet pressure, and its derivative by the unfloored one
        return Pin, D, Dn, Pin - HXOutletMach.P_FLOOR - sp, dsp

    def compute(self, inputs, outputs):
        Pin, D, Dn, dP, _ = self._eval(inputs)
        outputs["P_fluid"] = self.ix.axial(Pin - D * dP / Dn)

    def compute_partials(self, inputs, partials):
        Pin, D, Dn, dP, dsp = self._eval(inputs)
        r = dP / Dn
        vals = PartialValues()
        vals.put("P_fluid", "P_friction", "self", np.broadcast_to(r, D.shape))
        vals.put("P_fluid", "P_friction", "last", -D * dP / Dn**2)
        # dP = P_in - P_floor - sp(P_in - dP_core - P_floor): d/dP_in = 1 - dsp, d/ddP_core = dsp
        vals.put("P_fluid", "P_in", "side", 1.0 - r + D * dP / Dn**2 - D / Dn * (1.0 - dsp))
        vals.put("P_fluid", "dP_core", "side", -D / Dn * dsp)
        self.sp.assemble(partials, vals)


class HXOutletMach(_HXBase):
    """Mach number at each gas side's core outlet: the choking margin in the mission.

    ``M = G sqrt(R T_out / gamma) / P_out`` with ``G = mdot / A_c``, ``gamma = c_p/(c_p - R)``
    at the outlet temperature and ``P_out = P_in - dP``; 1 means the side cannot pass its
    flow (docs/model.md §7.11). The outlet temperature stands for the static one (below
    Mach 0.5 they differ by less than 5 %); ``P_out`` is floored smoothly at 1 kPa, so that
    an incompressible drop beyond the inlet pressure (the default gas density, §7.8) gives a
    large, finite number rather than none. Liquid sides report 0.

    Inputs
    ------
    mdot, T_out, P_in, dP : (num_nodes, 2), kg/s, K, Pa, Pa
    A_c : (2,), m**2, static

    Outputs
    -------
    mach_out : (num_nodes, 2), dimensionless
    """

    #: Smooth floor of the outlet pressure, Pa, and its width.
    P_FLOOR, P_WIDTH = 1.0e3, 100.0

    def setup(self):
        nn, _ = self._common_setup()
        self._add_node_input("mdot")
        self._add_node_input("P_in")
        self.add_input("T_out", val=T_GUESS * np.ones((nn, 2)), units="K",
                       desc="outlet temperature of each side")
        self.add_input("dP", val=np.zeros((nn, 2)), units="Pa", desc="pressure drop of each side")
        self._add_static_input("A_c")
        self.add_output("mach_out", val=np.zeros((nn, 2)),
                        desc="Mach number at the core outlet of each gas side (0: liquid)")
        gas = np.array([f.is_gas for f in self._fl])
        rows = np.arange(nn * 2).reshape(nn, 2)[:, gas].ravel()
        self._rows = rows
        if rows.size:
            for name in ("mdot", "P_in", "T_out", "dP"):
                self.declare_partials("mach_out", name, rows=rows, cols=rows)
            self.declare_partials("mach_out", "A_c", rows=rows, cols=rows % 2)

    def _evaluate(self, inputs):
        gas = self._rows
        flat = {n: inputs[n].ravel()[gas] for n in ("mdot", "P_in", "T_out", "dP")}
        A_c = inputs["A_c"][gas % 2]
        T = flat["T_out"]
        cp = np.empty_like(T)
        dcp = np.empty_like(T)
        for x in range(2):
            on = gas % 2 == x
            if np.any(on):
                cp[on], dcp[on], _ = self._fl[x].cp(T[on])
        p_free = flat["P_in"] - flat["dP"] - self.P_FLOOR
        sp, dsp = softplus(p_free, self.P_WIDTH)
        P_out = self.P_FLOOR + sp
        mach = flat["mdot"] / A_c * np.sqrt(R_AIR * T * (cp - R_AIR) / cp) / P_out
        dlnM_dT = 0.5 / T + 0.5 * dcp * (1.0 / (cp - R_AIR) - 1.0 / cp)
        return mach, {"mdot": mach / flat["mdot"], "A_c": -mach / A_c,
                      "T_out": mach * dlnM_dT, "P_in": -mach * dsp / P_out,
                      "dP": mach * dsp / P_out}

    def compute(self, inputs, outputs):
        out = np.zeros(outputs["mach_out"].size, dtype=outputs["mach_out"].dtype)
        if self._rows.size:
            out[self._rows] = self._evaluate(inputs)[0]
        outputs["mach_out"] = out.reshape(outputs["mach_out"].shape)

    def compute_partials(self, inputs, partials):
        if self._rows.size:
            for name, val in self._evaluate(inputs)[1].items():
                partials["mach_out", name] = val


class HXOutletsAndDuty(_HXBase):
    """Outlet temperatures, duty and pressure drops from the node fields.

    ``T_out`` is the last cell of each stream (cold at node 0, hot at node n-1),
    ``Q = sum_k Q_wall[k, hot]`` the heat leaving the hot stream through its film (the
    duty hot -> cold; equal to both streams' enthalpy changes at steady state) and
    ``dP = P_in - P_out``.

    Inputs
    ------
    T_fluid, Q_wall, P_fluid : (num_nodes, n_axial, 2), K, W, Pa
    P_in : (num_nodes, 2), Pa

    Outputs
    -------
    T_out : (num_nodes, 2), K
    Q : (num_nodes,), W
    dP : (num_nodes, 2), Pa
    dP_P_in : (num_nodes, 2), Pa**2
        ``dP P_in``: with the gas density at the inlet pressure (the default), a gas side's
        pressure drop is inversely proportional to its inlet pressure, so this product does
        not depend on it; a fan upstream can then find its exit pressure in closed form
        (:class:`~t2t_mdao.components.thermal.systems_power.CoolingAirFan`).
    """

    def setup(self):
        nn, n = self._common_setup()
        ix = self.ix
        self._add_field_input("T_fluid", "K", "cell temperature of each stream")
        self._add_field_input("Q_wall", "W", "heat flow from each stream into the wall", 0.0)
        self._add_field_input("P_fluid", "Pa", "pressure at each cell outlet", P_STD)
        self._add_node_input("P_in")
        self.add_output("dP_P_in", val=np.zeros((nn, 2)), units="Pa**2", ref=1e9,
                        desc="pressure drop times inlet pressure of each side")
        self.add_output("T_out", val=T_GUESS * np.ones((nn, 2)), units="K", ref=100.0,
                        desc="outlet temperature of each side")
        self.add_output("Q", val=np.zeros(nn), units="W", ref=1e4, desc="duty hot -> cold")
        self.add_output("dP", val=np.zeros((nn, 2)), units="Pa", ref=1e4,
                        desc="pressure drop of each side")
        last = ix.cell[:, -1, :]
        side = ix.side[:, 0, :]
        self.declare_partials("T_out", "T_fluid", rows=side.ravel(), cols=last.ravel(), val=1.0)
        self.declare_partials("dP", "P_fluid", rows=side.ravel(), cols=last.ravel(), val=-1.0)
        ar = np.arange(nn * 2)
        self.declare_partials("dP", "P_in", rows=ar, cols=ar, val=1.0)
        self.declare_partials("dP_P_in", "P_fluid", rows=side.ravel(), cols=last.ravel())
        self.declare_partials("dP_P_in", "P_in", rows=ar, cols=ar)
        self.declare_partials("Q", "Q_wall", rows=ix.time[:, :, 1].ravel(),
                              cols=ix.cell[:, :, 1].ravel(), val=1.0)

    def compute(self, inputs, outputs):
        last = self.ix.cell[:, -1, :]
        outputs["T_out"] = inputs["T_fluid"].ravel()[last]
        outputs["dP"] = inputs["P_in"] - inputs["P_fluid"].ravel()[last]
        outputs["dP_P_in"] = outputs["dP"] * inputs["P_in"]
        outputs["Q"] = np.sum(inputs["Q_wall"][:, :, 1], axis=1)

    def compute_partials(self, inputs, partials):
        last = self.ix.cell[:, -1, :]
        Pin = inputs["P_in"]
        dP = Pin - inputs["P_fluid"].ravel()[last]
        partials["dP_P_in", "P_fluid"] = -Pin.ravel()
        partials["dP_P_in", "P_in"] = (dP + Pin).ravel()


class HXEntropyGeneration(_HXBase):
    """Entropy generation and exergy destruction per node and in total (docs/model.md §8).

    Per cell of stream x (flow order, inlet ``T_up, P_up``; module docstring):

    * fluid, thermal: ``mdot Phi(T_up, T)`` (storage, flow and heat terms of the fluid's
      entropy balance, combined with its energy balance);
    * fluid, friction: ``mdot R ln(P_up/P)`` (gas) or ``mdot (P_up - P)/(rho T)`` (liquid);
    * wall (metal and films): ``Q_x (T_x - T_w)/(T_x T_w)``.

    Inputs
    ------
    T_fluid, P_fluid, Q_wall : (num_nodes, n_axial, 2), K, Pa, W
    T_in, P_in, mdot : (num_nodes, 2), K, Pa, kg/s
    T_wall : (num_nodes, n_axial), K
    T0 : (num_nodes,), K

    Outputs
    -------
    Sgen_nodes : (num_nodes, n_axial), W/K
        Entropy generation of each axial node (both fluid cells and the wall).
    Sgen : (num_nodes,), W/K
    Sgen_parts : (num_nodes, 3), W/K
        Cold fluid, hot fluid, wall (heat transfer across the films).
    Sgen_dP : (num_nodes, 2), W/K
        Friction (pressure-drop) part of each fluid's generation.
    Xdot_des : (num_nodes,), W
        Exergy destruction rate ``T0 Sgen``.
    Xdot_des_nodes : (num_nodes, n_axial), W
        Exergy destruction rate of each axial node.
    """

    def setup(self):
        nn, n = self._common_setup()
        ix, sp = self.ix, self.sp
        gas = np.array([f.is_gas for f in self._fl])
        self._R = np.array([1.0 / (300.0 * f.rho(300.0, P_STD)[2]) if g else 0.0
                            for f, g in zip(self._fl, gas)])
        self._gas = gas
        self._add_field_input("T_fluid", "K", "cell temperature of each stream")
        self._add_field_input("P_fluid", "Pa", "pressure at each cell outlet", P_STD)
        self._add_field_input("Q_wall", "W", "heat flow from each stream into the wall", 0.0)
        for name in ("T_in", "P_in", "mdot", "T0"):
            self._add_node_input(name)
        self.add_input("T_wall", val=T_GUESS * np.ones((nn, n)), units="K",
                       desc="wall temperature per axial node")
        self.add_output("Sgen_nodes", val=np.zeros((nn, n)), units="W/K",
                        desc="entropy generation rate of each axial node")
        self.add_output("Sgen", val=np.zeros(nn), units="W/K", desc="entropy generation rate")
        self.add_output("Sgen_parts", val=np.zeros((nn, 3)), units="W/K",
                        desc="entropy generation of the cold fluid, hot fluid and wall")
        self.add_output("Sgen_dP", val=np.zeros((nn, 2)), units="W/K",
                        desc="pressure-drop part of the entropy generation of each fluid")
        self.add_output("Xdot_des", val=np.zeros(nn), units="W",
                        desc="exergy destruction rate T0 Sgen")
        self.add_output("Xdot_des_nodes", val=np.zeros((nn, n)), units="W",
                        desc="exergy destruction rate of each axial node T0 Sgen_nodes")
        # the term kinds each output receives
        for x in range(2):
            for out, rows in (("Sgen_nodes", ix.node[:, :, x]), ("Sgen", ix.time[:, :, x]),
                              ("Xdot_des", ix.time[:, :, x]),
                              ("Xdot_des_nodes", ix.node[:, :, x])):
                self._add_cell_terms(out, rows, x, ("fl", "fr", "w"))
            self._add_cell_terms("Sgen_parts", ix.time[:, :, x] * 3 + x, x, ("fl", "fr"),
                                 tag="f")
            self._add_cell_terms("Sgen_parts", ix.time[:, :, x] * 3 + 2, x, ("w",), tag="w")
            self._add_cell_terms("Sgen_dP", ix.side[:, :, x], x, ("fr",))
        sp.add("Xdot_des", "T0", "t", np.arange(nn), np.arange(nn))
        sp.add("Xdot_des_nodes", "T0", "t", np.arange(nn * n), np.repeat(np.arange(nn), n))
        sp.declare(self)

    def _add_cell_terms(self, out, rows, x, kinds, tag=""):
        ix, sp = self.ix, self.sp
        n = ix.n
        pre = f"{tag}{x}"
        deps = set()
        for kind in kinds:
            deps |= self._deps(kind, x)
        for wrt, kind in sorted(deps):
            if kind == "self":
                cols = {"T_fluid": ix.cell, "P_fluid": ix.cell, "Q_wall": ix.cell,
                        "T_wall": ix.node}[wrt][:, :, x]
                sp.add(out, wrt, f"{pre}self", rows, cols)
            elif kind == "up":
                if n > 1:
                    sp.add(out, wrt, f"{pre}up", rows[:, 1:], ix.cell[:, :-1, x])
            elif kind == "in":
                sp.add(out, wrt, f"{pre}in", rows[:, :1], ix.side[:, :1, x])
            elif kind == "m":
                sp.add(out, wrt, f"{pre}m", rows, ix.side[:, :, x])

    def _deps(self, kind, x):
        """(input, kind) pairs a cell term depends on ('in': the inlet of the first cell)."""
        if kind == "fl":
            return {("T_fluid", "self"), ("T_fluid", "up"), ("T_in", "in"), ("mdot", "m")}
        if kind == "fr":
            liquid = {("T_fluid", "self")} if not self._gas[x] else set()
            return {("P_fluid", "self"), ("P_fluid", "up"), ("P_in", "in"), ("mdot", "m")} | liquid
        return {("T_fluid", "self"), ("Q_wall", "self"), ("T_wall", "self")}

    def _terms(self, inputs):
        """Cell terms (flow order) and their derivatives."""
        ix = self.ix
        TF = ix.flow(inputs["T_fluid"])
        PF = ix.flow(inputs["P_fluid"])
        QF = ix.flow(inputs["Q_wall"])
        TwF = ix.flow(inputs["T_wall"])
        self._check_T(TF, "cell temperature")
        Tu = ix.upwind(TF, inputs["T_in"])
        Pu = ix.upwind(PF, inputs["P_in"])
        m = inputs["mdot"][:, None, :]
        phi, phi_u, phi_T = mixing_entropy(self._cp_coefs, Tu, TF)
        t = {}
        # fluid thermal
        t["fl"] = {"val": m * phi, ("T_fluid", "self"): m * phi_T, ("T_fluid", "up"): m * phi_u,
                   ("mdot", "m"): phi + 0.0 * m}
        # friction
        gas = self._gas
        rho = np.empty_like(TF)
        drT = np.empty_like(TF)
        for x, fl in enumerate(self._fl):
            rho[..., x], drT[..., x], _ = fl.rho(TF[..., x], PF[..., x])
        R = self._R
        dPc = Pu - PF
        # gas: R ln(P_up/P), with P floored smoothly at 5 % of P_up (softplus, 200 Pa wide:
        # exponentially exact away from the floor) so that a solver iterate with a pressure
        # drop beyond the inlet pressure stays finite; at any physical state the floor is
        # inactive (the cooling-air fans keep P above ambient)
        floor = 0.05 * Pu
        sp, sig = softplus(PF - floor, 200.0)
        PFe, dPFe_dPF, dPFe_dfloor = floor + sp, sig, 1.0 - sig
        lnr = -np.log1p((PFe - Pu) / Pu)  # ln(P_up/P) without cancellation
        fr_gas = R * lnr
        vT = 1.0 / (rho * TF)
        fr_liq = dPc * vT
        t["fr"] = {"val": m * np.where(gas, fr_gas, fr_liq),
                   ("mdot", "m"): np.where(gas, fr_gas, fr_liq) + 0.0 * m,
                   ("P_fluid", "up"): m * np.where(gas, R * (1.0 / Pu - 0.05 * dPFe_dfloor / PFe),
                                                    vT),
                   ("P_fluid", "self"): m * np.where(gas, -R * dPFe_dPF / PFe, -vT),
                   ("T_fluid", "self"): m * np.where(gas, 0.0, -fr_liq * (drT / rho + 1.0 / TF))}
        # wall / films
        inv = (TF - TwF) / (TF * TwF)
        t["w"] = {"val": QF * inv, ("Q_wall", "self"): inv, ("T_fluid", "self"): QF / TF**2,
                  ("T_wall", "self"): -QF / TwF**2}
        return t

    def compute(self, inputs, outputs):
        t = self._terms(inputs)
        ix = self.ix
        fl, fr, w = t["fl"]["val"], t["fr"]["val"], t["w"]["val"]
        cell = fl + fr + w
        nodes = ix.axial(cell)
        outputs["Sgen_nodes"] = nodes[..., 0] + nodes[..., 1]
        outputs["Sgen"] = np.sum(outputs["Sgen_nodes"], axis=1)
        parts = np.stack([np.sum(fl[..., 0] + fr[..., 0], axis=1),
                          np.sum(fl[..., 1] + fr[..., 1], axis=1),
                          np.sum(w[..., 0] + w[..., 1], axis=1)], axis=-1)
        outputs["Sgen_parts"] = parts
        outputs["Sgen_dP"] = np.sum(fr, axis=1)
        outputs["Xdot_des"] = inputs["T0"] * outputs["Sgen"]
        outputs["Xdot_des_nodes"] = inputs["T0"][:, None] * outputs["Sgen_nodes"]

    def compute_partials(self, inputs, partials):
        t = self._terms(inputs)
        n = self.ix.n
        T0 = inputs["T0"][:, None]
        vals = PartialValues()

        def put(out, x, kinds, tag="", scale=1.0):
            pre = f"{tag}{x}"
            acc = {}
            for kind in kinds:
                deps = self._deps(kind, x)
                for key, v in t[kind].items():
                    if key == "val" or key not in deps:
                        continue
                    acc[key] = acc.get(key, 0.0) + v[..., x]
            for (wrt, k), v in acc.items():
                v = v * scale
                if k == "self":
                    vals.put(out, wrt, f"{pre}self", v)
                elif k == "m":
                    vals.put(out, wrt, f"{pre}m", v)
                elif k == "up":
                    # upwind dependence: cells 1.. on the fluid field, cell 0 on the inlet
                    if n > 1:
                        vals.put(out, wrt, f"{pre}up", v[:, 1:])
                    vals.put(out, {"T_fluid": "T_in", "P_fluid": "P_in"}[wrt], f"{pre}in",
                             v[:, :1])

        for x in range(2):
            put("Sgen_nodes", x, ("fl", "fr", "w"))
            put("Sgen", x, ("fl", "fr", "w"))
            put("Xdot_des", x, ("fl", "fr", "w"), scale=T0)
            put("Xdot_des_nodes", x, ("fl", "fr", "w"), scale=T0)
            put("Sgen_parts", x, ("fl", "fr"), tag="f")
            put("Sgen_parts", x, ("w",), tag="w")
            put("Sgen_dP", x, ("fr",))
        tot = sum(np.sum(t[k]["val"], axis=(1, 2)) for k in ("fl", "fr", "w"))
        vals.put("Xdot_des", "T0", "t", tot)
        nodes = self.ix.axial(sum(t[k]["val"] for k in ("fl", "fr", "w")))
        vals.put("Xdot_des_nodes", "T0", "t", (nodes[..., 0] + nodes[..., 1]).ravel())
        self.sp.assemble(partials, vals)


class TransientOSFHX(HXModel, om.Group):
    """Transient multi-node counter-flow offset-strip-fin exchanger for dymos ODEs.

    Chain: :class:`HXNodeHeatTransfer` (film coefficients, node heat transfer, upwind march)
    -> :class:`HXStorageRates` (state rates), :class:`HXOperatingPressureDrop`,
    :class:`HXOutletsAndDuty`, :class:`HXEntropyGeneration`. All explicit.

    Promoted inputs
    ---------------
    per time node: ``T_in`` (nn, 2) K, ``mdot`` (nn, 2) kg/s, ``P_in`` (nn, 2) Pa,
    ``T0`` (nn,) K; states: ``T_wall`` (nn, n_axial) K and ``T_cold`` / ``T_hot``
    (nn, n_axial) K for dynamic sides; static (tagged ``dymos.static_target``, named as the
    :class:`~hx_sizing.HXSizing` outputs): ``A_s``, ``A_c``, ``D_h``, ``alpha``, ``delta``,
    ``gamma``, ``eta_0``, ``m_fluid`` (2,), ``L``, ``m_metal`` (scalar).

    Promoted outputs
    ----------------
    ``T_out`` (nn, 2) K, ``Q`` (nn,) W, ``dP`` (nn, 2) Pa, ``Sgen`` (nn,) W/K,
    ``Sgen_nodes`` (nn, n_axial) W/K, ``Sgen_parts`` (nn, 3) W/K, ``Sgen_dP`` (nn, 2) W/K,
    ``Xdot_des`` (nn,) W, ``Xdot_des_nodes`` (nn, n_axial) W, rates ``dT_wall_dt`` and
    ``dT_<side>_dt`` (nn, n_axial) K/s
    (tagged ``dymos.state_rate_source``), and the node fields ``T_fluid``, ``Q_wall``,
    ``P_fluid``, ``Re`` (nn, n_axial, 2).

    Options
    -------
    num_nodes : int
    n_axial : int (>= 1), default 10
    fluids : (cold, hot) fluid names or Fluid instances
    correlation : 'manglik_bergles' (default) or 'gnielinski'
    dynamic : None or (bool, bool); None: liquids dynamic, gases quasi-steady
    material : key of ``MATERIALS``
    fin_efficiency : 'fixed' (the sizing's ``eta_0``) or 'variable' (the straight-fin
        efficiency of each cell's film coefficient; static inputs ``b``, ``t_f``,
        ``phi_fin`` instead of ``eta_0``)
    check_range : bool
    physics : 'original' (default) or 'engineering'
        The pressure drop of each stream: the original's core friction at the inlet density
        (:class:`HXOperatingPressureDrop`, option ``gas_density``), or the header-to-header
        drop of docs/model.md §7.11 (entrance and exit losses, a compressible core on gas
        sides, the static input ``sigma``; :class:`HXCoreMeans`,
        :class:`~t2t_mdao.components.hx.compressible.CompressibleCorePressureDrop`,
        :class:`HXHeaderPressures`), which raises ``ChokedFlowError`` where a gas side
        chokes (``on_choke = "raise"``; ``"flag"``: an outlet Mach number above one) and
        reports the outlet Mach number of the march. Also outputs ``K_c``, ``K_e`` and
        ``dP_core``.
    on_choke : 'raise' (default) or 'flag', engineering physics (see ``physics``)
    """

    def initialize(self):
        self.options.declare("num_nodes", default=1, types=int, desc="number of time nodes")
        self.options.declare("n_axial", default=DEFAULT_N_AXIAL, types=int, lower=1,
                             desc="number of axial nodes")
        self.options.declare("fluids", default=("air", "pao"), types=(tuple, list),
                             desc="(cold, hot) fluid names or Fluid instances")
        self.options.declare("correlation", default="manglik_bergles", values=CORRELATIONS,
                             desc="film-coefficient correlation")
        self.options.declare("dynamic", default=None, types=(tuple, list, type(None)),
                             desc="per side: fluid temperatures as states or quasi-steady")
        self.options.declare("gas_density", default="inlet", values=("inlet", "local"),
                             desc="gas density of the pressure drop: at the inlet pressure "
                                  "(incompressible, docs/model.md §7.6) or marched (compressible)")
        self.options.declare("state_tags", default=True, types=bool,
                             desc="tag the state rates for dymos' state discovery")
        self.options.declare("material", default=DEFAULT_MATERIAL, values=tuple(MATERIALS),
                             desc="core material")
        self.options.declare("fin_efficiency", default="fixed", values=FIN_EFFICIENCY_MODES,
                             desc="eta_0 of the sizing, or the straight-fin efficiency of "
                                  "each cell's film coefficient")
        self.options.declare("check_range", default=True, types=bool,
                             desc="raise AnalysisError outside the property fits' range")
        self.options.declare("on_choke", default="raise", values=("raise", "flag"),
                             desc="engineering physics: a choked gas side raises "
                                  "ChokedFlowError, or is flagged by mach_out > 1 (a mission's "
                                  "Newton iterates through it; its domain limits catch it)")
        self.options.declare("physics", default="original", values=PHYSICS,
                             desc="pressure drop: the original's core friction, or the "
                                  "engineering header-to-header drop (compressible on gas "
                                  "sides, docs/model.md §7.11)")

    def _common(self):
        o = self.options
        return dict(num_nodes=o["num_nodes"], n_axial=o["n_axial"], fluids=tuple(o["fluids"]),
                    dynamic=resolve_dynamic(o["fluids"], o["dynamic"]),
                    check_range=o["check_range"], state_tags=o["state_tags"])

    def state_info(self):
        """States of this model (see :func:`transient_hx_states`)."""
        o = self.options
        return transient_hx_states(o["n_axial"], o["fluids"], o["dynamic"])

    def static_inputs(self):
        """Names of the static (sizing) inputs this model reads."""
        o = self.options
        return list(static_input_table(o["fin_efficiency"], o["physics"]))

    def steady_state(self, geometry, T_in, mdot, P_in=None, T0=None, return_outputs=False):
        """Steady states for this model's options (see :func:`transient_hx_steady_state`)."""
        o = self.options
        return transient_hx_steady_state(geometry, T_in, mdot, P_in, T0, n_axial=o["n_axial"],
                                         fluids=o["fluids"], correlation=o["correlation"],
                                         dynamic=o["dynamic"], material=o["material"],
                                         fin_efficiency=o["fin_efficiency"],
                                         physics=o["physics"], return_outputs=return_outputs)

    def setup(self):
        c = self._common()
        o = self.options
        self.add_subsystem("heat", HXNodeHeatTransfer(
            correlation=o["correlation"], fin_efficiency=o["fin_efficiency"],
            k_metal=MATERIALS[o["material"]]["k"], **c), promotes=["*"])
        self.add_subsystem("storage", HXStorageRates(material=self.options["material"], **c),
                           promotes=["*"])
        if o["physics"] == "original":
            self.add_subsystem("pressure", HXOperatingPressureDrop(
                gas_density=o["gas_density"], **c), promotes=["*"])
            self.add_subsystem("outlets", HXOutletsAndDuty(**c), promotes=["*"])
            self.add_subsystem("mach", HXOutletMach(**c), promotes=["*"])
        else:
            # the friction march gives the cells' pressure profile and Reynolds numbers; the
            # compressible header-to-header drop its end and the outlet Mach number
            self.add_subsystem("pressure", HXOperatingPressureDrop(gas_density="inlet", **c),
                               promotes_inputs=["*"],
                               promotes_outputs=[("P_fluid", "P_friction"), "Re"])
            self.add_subsystem("core_means", HXCoreMeans(**c), promotes=["*"])
            self.add_subsystem("core_dP", CompressibleCorePressureDrop(
                num_nodes=c["num_nodes"], gas_sides=tuple(resolve_fluid(f).is_gas
                                                          for f in c["fluids"]),
                on_choke=o["on_choke"]),
                promotes_inputs=["mdot", "P_in", "T_in", "A_c", "D_h", "sigma", "L",
                                 ("T_out", "core_T_out"), ("cp", "core_cp"),
                                 ("rho", "core_rho"), ("f", "core_f"), ("Re", "core_Re")],
                promotes_outputs=[("dP", "dP_core"), "mach_out", "K_c", "K_e"])
            self.add_subsystem("headers", HXHeaderPressures(**c), promotes=["*"])
            self.add_subsystem("outlets", HXOutletsAndDuty(**c), promotes=["*"])
        self.add_subsystem("entropy", HXEntropyGeneration(**c), promotes=["*"])
        nn = c["num_nodes"]
        for name, (shape, units, val, _) in NODE_INPUTS.items():
            self.set_input_defaults(name, np.broadcast_to(val, (nn,) + shape).copy(),
                                    units=units)
        for name, (shape, units, val, _) in static_input_table(o["fin_efficiency"],
                                                               o["physics"]).items():
            self.set_input_defaults(name, np.array(val, dtype=float).reshape(shape),
                                    units=units)
        self.set_input_defaults("T_wall", T_GUESS * np.ones((nn, c["n_axial"])), units="K")


# ------------------------------------------------------------------------------------------
# Steady state (consistent initial states)
# ------------------------------------------------------------------------------------------
class TransientOSFHXSteady(om.Group):
    """Steady state of :class:`TransientOSFHX` at ``num_nodes`` operating points.

    The model held at its steady state (:class:`~t2t_mdao.components.hx.interface.
    SteadyExchanger`, bounds on the states at the fluids' property range), solved by Newton
    with a sparse direct solver. Same promoted inputs and outputs as the model;
    the states become outputs. Options as :class:`TransientOSFHX`.
    """

    def initialize(self):
        self.options.declare("num_nodes", default=1, types=int, desc="number of operating points")
        self.options.declare("hx_options", default={}, types=dict,
                             desc="options of TransientOSFHX (besides num_nodes)")

    def setup(self):
        nn = self.options["num_nodes"]
        o = dict(self.options["hx_options"])
        hx = TransientOSFHX(num_nodes=nn, **o)
        fl = [resolve_fluid(f) for f in o.get("fluids", ("air", "pao"))]
        states = transient_hx_states(o.get("n_axial", DEFAULT_N_AXIAL), fl, o.get("dynamic"))
        self.add_subsystem("steady", SteadyExchanger(model=hx, states=states, num_nodes=nn,
                                                     lower=float(max(f.T_min for f in fl)),
                                                     upper=float(min(f.T_max for f in fl))),
                           promotes=["*"])
        # Newton converges quadratically in 3-6 iterations; stiff cells (exp(G/C) up to 1e7)
        # leave a round-off floor of 1e-8 to 1e-6 on the residual norm, so no absolute
        # tolerance fits every case: iterate to the floor (bounded) and let the caller check
        # the node energy balances (transient_hx_steady_state does).
        # the engineering pressure drop chokes on outputs not yet computed (a first residual
        # of defaults): one pass through the model before the first residual
        sub = o.get("physics", "original") == "engineering"
        newton = om.NewtonSolver(solve_subsystems=sub, max_sub_solves=0, maxiter=12,
                                 atol=1e-12, rtol=1e-15, iprint=-1, err_on_non_converge=False)
        newton.linesearch = om.BoundsEnforceLS()
        self.nonlinear_solver = newton
        self.linear_solver = om.DirectSolver(assemble_jac=True)


#: Set-up steady-state problems by their options (the fluid objects themselves in the key,
#: held by it: a key cannot match another fluid), at most 33.
_STEADY_CACHE = {}


def _steady_problem(m, n_axial, fluids, correlation, dynamic, material, fin_efficiency,
                    physics):
    key = (m, n_axial, tuple(resolve_fluid(f) for f in fluids), correlation, dynamic, material,
           fin_efficiency, physics)
    prob = _STEADY_CACHE.get(key)
    if prob is None:
        opts = dict(n_axial=n_axial, fluids=tuple(fluids), correlation=correlation,
                    dynamic=dynamic, material=material, fin_efficiency=fin_efficiency,
                    physics=physics)
        prob = om.Problem(reports=False)
        prob.model.add_subsystem("ss", TransientOSFHXSteady(num_nodes=m, hx_options=opts),
                                 promotes=["*"])
        prob.setup()
        prob.final_setup()
        if len(_STEADY_CACHE) > 32:
            _STEADY_CACHE.clear()
        _STEADY_CACHE[key] = prob
    return prob


def transient_hx_steady_state(geometry, T_in, mdot, P_in=None, T0=None,
                              n_axial=DEFAULT_N_AXIAL, fluids=("air", "pao"),
                              correlation="manglik_bergles", dynamic=None,
                              material=DEFAULT_MATERIAL, fin_efficiency="fixed",
                              physics="original", return_outputs=False):
    """Steady state of :class:`TransientOSFHX` for given inlet conditions and geometry.

    Solves ``rates = 0`` for every state with :class:`TransientOSFHXSteady` (Newton on the
    model itself), so the values are the model's own equilibrium: start dymos phases from
    them (docs/numerics.md section 3: fast states must start at equilibrium). With arrays of
    operating points it returns the quasi-steady trajectory, the right initial *guess* at every node
    of a phase (see :func:`t2t_mdao.studies.hx_transient.build_single_hx_problem`).

    Parameters
    ----------
    geometry : dict
        Static inputs by name (``STATIC_INPUTS``, and ``FIN_STATIC_INPUTS`` with the variable
        fin efficiency; e.g. the HXSizing outputs, SI units); omitted names take their
        defaults (HX 1 of the global sizing).
    T_in, mdot : (2,) or (m, 2) arrays, K and kg/s
    P_in : (2,) or (m, 2) array, Pa (1 atm by default); T0 : float or (m,), K
    n_axial, fluids, correlation, dynamic, material, fin_efficiency, physics : model options

    Returns
    -------
    dict
        ``{state name: (n_axial,) or (m, n_axial) array}``; with ``return_outputs`` also
        ``"outputs"``: T_out, Q, dP, Sgen, Sgen_nodes, Sgen_parts, Sgen_dP, Xdot_des,
        T_fluid, Q_wall, P_fluid, Re and ``max_rate`` (K/s) at the steady state.

    Raises
    ------
    om.AnalysisError
        If the Newton solve fails (non-physical inputs or no steady state in range).
    """
    T_in = np.asarray(T_in, dtype=float)
    single = T_in.ndim == 1
    T_in = np.atleast_2d(T_in)
    m = T_in.shape[0]
    mdot = np.broadcast_to(np.asarray(mdot, dtype=float), (m, 2))
    P_in = np.broadcast_to(np.full(2, P_STD) if P_in is None else np.asarray(P_in, float), (m, 2))
    T0 = np.broadcast_to(288.15 if T0 is None else np.asarray(T0, float), (m,))
    dyn = resolve_dynamic(fluids, dynamic)
    prob = _steady_problem(m, n_axial, fluids, correlation, dyn, material, fin_efficiency,
                           physics)
    for name, (shape, units, default, _) in static_input_table(fin_efficiency,
                                                               physics).items():
        val = geometry.get(name, default)  # omitted keys: the documented defaults
        prob.set_val(name, np.reshape(np.asarray(val, dtype=float), shape), units=units)
    prob.set_val("T_in", T_in, units="K")
    prob.set_val("mdot", mdot, units="kg/s")
    prob.set_val("P_in", P_in, units="Pa")
    prob.set_val("T0", T0, units="K")
    names = state_names(dyn)
    # initial guess: a linear wall profile between the inlets; dynamic cells at the wall
    frac = (np.arange(n_axial) + 0.5) / n_axial  # 0 at the hot inlet, 1 at the cold inlet
    guess = T_in[:, 1:2] + (T_in[:, 0:1] - T_in[:, 1:2]) * (0.25 + 0.5 * frac)
    for s in names:
        prob.set_val(s, guess, units="K")
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", om.SolverWarning)
        prob.run_model()
    out = {s: np.array(prob.get_val(s, units="K"), dtype=float) for s in names}
    rates = np.concatenate([np.ravel(prob.get_val(f"d{s}_dt", units="K/s")) for s in names])
    # convergence check: energy imbalance of every node's wall and dynamic cells, relative
    # to the largest heat flow of the operating point
    Qw = np.array(prob.get_val("Q_wall", units="W"))
    scale = np.max(np.abs(Qw), axis=(1, 2)) + 1e-3
    cw = MATERIALS[material]["cp"]
    mm = float(np.ravel(prob.get_val("m_metal", units="kg"))[0])
    imbalance = np.abs(np.array(prob.get_val("dT_wall_dt"))) * mm * cw / n_axial
    TF = np.array(prob.get_val("T_fluid", units="K"))
    mf = np.ravel(prob.get_val("m_fluid", units="kg"))
    fl = [resolve_fluid(f) for f in fluids]
    for x in range(2):
        if dyn[x]:
            cap = mf[x] * fl[x].cp(TF[:, :, x])[0] / n_axial
            imbalance = np.maximum(imbalance, np.abs(np.array(
                prob.get_val(f"dT_{SIDES[x]}_dt"))) * cap)
    worst = np.max(imbalance / scale[:, None])
    if not np.isfinite(worst) or worst > 1e-9:
        raise om.AnalysisError(f"steady state of the exchanger did not converge: node energy "
                               f"imbalance {worst:.3g} of the largest heat flow")
    if single:
        out = {k: v[0] for k, v in out.items()}
    if return_outputs:
        keys = ("T_out", "Q", "dP", "Sgen", "Sgen_nodes", "Sgen_parts", "Sgen_dP", "Xdot_des",
                "Xdot_des_nodes", "T_fluid", "Q_wall", "P_fluid", "Re")
        vals = {k: np.array(prob.get_val(k), dtype=float) for k in keys}
        out["outputs"] = {k: (v[0] if single else v) for k, v in vals.items()}
        out["outputs"]["max_rate"] = float(np.max(np.abs(rates)))
        out["outputs"]["max_energy_imbalance"] = float(worst)
    return out
