"""The original lumped heat-exchanger model (docs/model.md §7.9), the "before integration" baseline.

One wall temperature per exchanger, Dittus-Boelter film coefficients
``Nu = 0.023 Re**0.8 Pr**n`` (``n = 0.4`` on the cold side, which is heated, ``0.3`` on the
hot side), ``h = Nu k / D_h`` with ``D_h`` an input (no link to the fin geometry), and the
outlet temperatures as first-order states:

    Q_x = h_x A_x (T_x,o - T_w)                                   (heat into the wall)
    m_metal c_metal dT_w/dt = Q_1 + Q_2
    c_x (m_hx) dT_x,o/dt = -Q_x + mdot_x (h_x(T_x,in) - h_x(T_x,o))

The capacitance ``c_x (m_hx)`` is read literally as ``c_p,x m_hx`` (fluid specific heat
times exchanger mass; option ``fluid_capacitance='hx_mass'``, default) or, as an option,
``c_p,x m_fluid,x`` (the fluid hold-up, ``'holdup'``). Properties are evaluated at each
side's inlet temperature (the model's constant ``c_p``), except the enthalpy flux of the
outlet-state balance, ``mdot (h(T_in) - h(T_o))`` (the original's ``mdot c_p (T_in - T_o)``
with the fluid's real ``h(T)``: otherwise a loop of enthalpy-based components around the
exchanger would not close its first law, by ~0.5 % of the duty for PAO). With ``dynamic``
False for a side its outlet is quasi-steady in the constant-``c_p`` form:
``T_o = (C T_in + hA T_w)/(C + hA)``.

Pressure drop (the original had none; the interface needs one): ``dP = 2 f L G**2/(rho D_h)``
with the smooth-duct Fanning factor ``f = ((16/Re)**4 + (0.046 Re**-0.2)**4)**(1/4)``
(laminar and McAdams turbulent, joined smoothly).

Steady state (:func:`lumped_hx_steady_state`): in the constant-``c_p`` form, with
``a_x = C_x hA_x/(C_x + hA_x)``, ``T_w = (a_1 T_1,in + a_2 T_2,in)/(a_1 + a_2)``,
``T_x,o = (C_x T_x,in + hA_x T_w)/(C_x + hA_x)``; with outlet states (enthalpy fluxes) a few
Newton steps from there.

Entropy generation (docs/model.md §8), from the balances of each fluid (a well-mixed volume at
``T_o``) and of the wall with its films:

* fluid with an outlet state: ``C_cap/T_o dT_o/dt + mdot (s(T_o) - s(T_in)) + Q/T_o``
  ``= mdot Phi(T_in, T_o)`` (:func:`~hx_thermo.mixing_entropy`, real ``h`` and ``s``);
  quasi-steady side (constant ``c_p``): ``mdot c_p [x - ln(1 + x)]``,
  ``x = (T_in - T_o)/T_o``; plus friction ``mdot R ln(P_in/P_out)`` (gas) or
  ``mdot dP/(rho T_o)`` (liquid);
* wall: ``m c/T_w dT_w/dt - sum Q_x/T_o,x = sum h_x A_x (T_o,x - T_w)**2/(T_o,x T_w)``;

all non-negative for any state. The interface matches
:class:`~hx_transient.TransientOSFHX` with one axial node.
"""

import numpy as np
import openmdao.api as om

from t2t_mdao.components.constants import DEFAULT_MATERIAL, MATERIALS, P_STD, SIDES
from t2t_mdao.components.hx.film_correlations import dittus_boelter_nusselt, side_properties
from t2t_mdao.components.hx.interface import NODE_INPUTS, STATIC_INPUTS, T_GUESS, HXModel
from t2t_mdao.components.hx.sparse_partials import PartialValues, SparsePartials
from t2t_mdao.components.hx.thermo import (
    cp_polynomial,
    enthalpy_change,
    mixing_entropy,
    resolve_fluid,
    x_minus_log1p,
)

#: Dittus-Boelter Prandtl exponents: cold side heated (0.4), hot side cooled (0.3).
DB_EXPONENT = np.array([0.4, 0.3])
CAPACITANCE_MODES = ("hx_mass", "holdup")
_F_BLEND = 4.0
_LUMPED_STATIC = {
    "m_hx": ((1,), "kg", [20.6], "exchanger mass (fluid capacitance c_p m_hx)"),
}


def lumped_hx_states(fluids=("air", "pao"), dynamic=(True, True)):
    """States of :class:`LumpedHX` (same layout as :func:`~hx_transient.transient_hx_states`)."""
    dyn = _resolve(dynamic)
    out = {"T_wall": {"rate_source": "dT_wall_dt", "targets": ["T_wall"], "shape": (1,),
                      "units": "K", "ref": 100.0, "defect_ref": 1.0,
                      "desc": "lumped wall temperature"}}
    for x in range(2):
        if dyn[x]:
            s = f"T_{SIDES[x]}"
            out[s] = {"rate_source": f"d{s}_dt", "targets": [s], "shape": (1,), "units": "K",
                      "ref": 100.0, "defect_ref": 1.0,
                      "desc": f"{SIDES[x]} outlet temperature (lumped state)"}
    return out


def _resolve(dynamic):
    dyn = tuple(bool(d) for d in (dynamic if dynamic is not None else (True, True)))
    if len(dyn) != 2:
        raise ValueError(f"dynamic must give one flag per side (cold, hot), got {dynamic!r}")
    return dyn


def _static_names(capacitance):
    return ["A_s", "A_c", "D_h", "L", "m_metal"] + (
        ["m_hx"] if capacitance == "hx_mass" else ["m_fluid"])


class LumpedHX(HXModel, om.ExplicitComponent):
    """Original lumped exchanger (module docstring) with the transient model's interface.

    Inputs
    ------
    T_in, mdot, P_in : (num_nodes, 2), K, kg/s, Pa
    T0 : (num_nodes,), K
    T_wall : (num_nodes, 1), K (state)
    T_cold, T_hot : (num_nodes, 1), K (outlet-temperature states, dynamic sides)
    A_s, A_c, D_h : (2,), m**2, m**2, m; L, m_metal : scalar, m, kg;
    m_hx : scalar, kg ('hx_mass') or m_fluid : (2,), kg ('holdup') (static)

    Outputs
    -------
    T_out : (num_nodes, 2), K;  Q : (num_nodes,), W (hot -> cold);  dP : (num_nodes, 2), Pa
    dP_P_in : (num_nodes, 2), Pa**2 (``dP P_in``, for a fan upstream: CoolingAirFan)
    Sgen, Xdot_des : (num_nodes,), W/K, W;  Sgen_nodes, Xdot_des_nodes : (num_nodes, 1)
    Sgen_parts : (num_nodes, 3), W/K (cold fluid, hot fluid, wall);  Sgen_dP : (num_nodes, 2)
    dT_wall_dt, dT_cold_dt, dT_hot_dt : (num_nodes, 1), K/s (state rates)

    Options
    -------
    num_nodes : int
    fluids : (cold, hot)
    dynamic : (bool, bool), default (True, True) as in the original
    fluid_capacitance : 'hx_mass' (c_p m_hx, default) or 'holdup' (c_p m_fluid)
    material : wall material
    check_range : bool
    """

    def initialize(self):
        self.options.declare("num_nodes", default=1, types=int, desc="number of time nodes")
        self.options.declare("fluids", default=("air", "pao"), types=(tuple, list),
                             desc="(cold, hot) fluid names or Fluid instances")
        self.options.declare("dynamic", default=(True, True), types=(tuple, list, type(None)),
                             desc="per side: outlet temperature as a state (True) or "
                                  "quasi-steady (False)")
        self.options.declare("fluid_capacitance", default="hx_mass", values=CAPACITANCE_MODES,
                             desc="c_x(m_hx) as c_p m_hx or c_p m_fluid")
        self.options.declare("material", default=DEFAULT_MATERIAL, values=tuple(MATERIALS),
                             desc="core material")
        self.options.declare("check_range", default=True, types=bool,
                             desc="raise AnalysisError outside the property fits' range")
        self.options.declare("state_tags", default=True, types=bool,
                             desc="tag the state rates for dymos' state discovery (off when "
                                  "several exchangers share an ODE: their names would collide)")

    def state_info(self):
        """States of this model (see :func:`lumped_hx_states`)."""
        return lumped_hx_states(self.options["fluids"], self.options["dynamic"])

    def static_inputs(self):
        """Names of the static (sizing) inputs this model reads."""
        return _static_names(self.options["fluid_capacitance"])

    def _tags(self, state):
        if not self.options["state_tags"]:
            return []
        return [f"dymos.state_rate_source:{state}", "dymos.state_units:K"]

    def steady_state(self, geometry, T_in, mdot, P_in=None, T0=None, return_outputs=False):
        """Closed-form steady states for this model's options (:func:`lumped_hx_steady_state`;
        ``T0`` is not needed: no returned output depends on it)."""
        o = self.options
        return lumped_hx_steady_state(geometry, T_in, mdot, P_in, fluids=o["fluids"],
                                      dynamic=o["dynamic"],
                                      fluid_capacitance=o["fluid_capacitance"],
                                      material=o["material"], return_outputs=return_outputs)

    # -------------------------------------------------------------------------------------
    def setup(self):
        nn = self.options["num_nodes"]
        self._fl = [resolve_fluid(f) for f in self.options["fluids"]]
        self._poly = [cp_polynomial(f) for f in self._fl]
        self._dyn = _resolve(self.options["dynamic"])
        self._gas = np.array([f.is_gas for f in self._fl])
        self._R = np.array([1.0 / (300.0 * f.rho(300.0, P_STD)[2]) if f.is_gas else 0.0
                            for f in self._fl])
        self._cw = MATERIALS[self.options["material"]]["cp"]
        self._statics = _static_names(self.options["fluid_capacitance"])
        defaults = {}

        def add(name, val, **kw):
            defaults[name] = val
            self.add_input(name, val=val, **kw)

        for name in ("T_in", "mdot", "P_in", "T0"):
            shape, units, val, desc = NODE_INPUTS[name]
            add(name, np.broadcast_to(val, (nn,) + shape).copy(), units=units, desc=desc)
        add("T_wall", 0.5 * np.sum(NODE_INPUTS["T_in"][2]) * np.ones((nn, 1)), units="K",
            desc="lumped wall temperature (state)")
        for x in range(2):
            if self._dyn[x]:
                add(f"T_{SIDES[x]}", 0.5 * np.sum(NODE_INPUTS["T_in"][2]) * np.ones((nn, 1)),
                    units="K", desc=f"{SIDES[x]} outlet temperature (state)")
        for name in self._statics:
            shape, units, val, desc = {**STATIC_INPUTS, **_LUMPED_STATIC}[name]
            add(name, np.array(val, dtype=float).reshape(shape), units=units, desc=desc,
                tags=["dymos.static_target"])
        # (name, shape, units, start value, reference scale, description); the scales of
        # the transient model's outputs, so that Newton's residual norms are comparable
        outs = [("T_out", (nn, 2), "K", T_GUESS, 100.0, "outlet temperature of each side"),
                ("Q", (nn,), "W", 0.0, 1e4, "duty hot -> cold"),
                ("dP", (nn, 2), "Pa", 0.0, 1e4, "pressure drop of each side"),
                ("dP_P_in", (nn, 2), "Pa**2", 0.0, 1e9,
                 "pressure drop times inlet pressure of each side (see TransientOSFHX)"),
                ("Sgen", (nn,), "W/K", 0.0, 1.0, "entropy generation rate"),
                ("Sgen_nodes", (nn, 1), "W/K", 0.0, 1.0, "entropy generation rate (one node)"),
                ("Sgen_parts", (nn, 3), "W/K", 0.0, 1.0,
                 "entropy generation of the cold fluid, hot fluid and wall"),
                ("Sgen_dP", (nn, 2), "W/K", 0.0, 1.0,
                 "pressure-drop part of each fluid's generation"),
                ("Xdot_des", (nn,), "W", 0.0, 1e3, "exergy destruction rate T0 Sgen"),
                ("Xdot_des_nodes", (nn, 1), "W", 0.0, 1e3, "exergy destruction rate (one node)")]
        for name, shape, units, val, ref, desc in outs:
            self.add_output(name, val=val * np.ones(shape), units=units, ref=ref, desc=desc)
        self.add_output("dT_wall_dt", val=np.zeros((nn, 1)), units="K/s",
                        desc="rate of the wall temperature",
                        tags=self._tags("T_wall"))
        for x in range(2):
            if self._dyn[x]:
                s = f"T_{SIDES[x]}"
                self.add_output(f"d{s}_dt", val=np.zeros((nn, 1)), units="K/s",
                                desc=f"rate of the {SIDES[x]} outlet temperature",
                                tags=self._tags(s))
        # sparsity from the structure of the derivative dictionaries (dry run at defaults)
        self._sp = SparsePartials()
        self._wrt = {}  # (out, part, x, key) -> input name, for compute_partials
        for out, part, x, keys in self._output_terms(self._evaluate(defaults, derivs=True)[1]):
            for key in keys:
                wrt, rows, cols = self._index(out, part, x, key)
                self._wrt[out, part, x, key] = wrt
                self._sp.add(out, wrt, f"{part}{x}{key}", rows, cols)
        self._sp.declare(self)

    def _index(self, out, part, x, key):
        """(input name, rows, cols) of the contribution of side x's ``key`` to ``out``."""
        t = np.arange(self.options["num_nodes"])
        if out in ("T_out", "dP", "dP_P_in", "Sgen_dP"):
            rows = t * 2 + x
        elif out == "Sgen_parts":
            rows = t * 3 + (2 if part == "w" else x)
        else:
            rows = t
        cols = {"T_in": ("T_in", t * 2 + x), "mdot": ("mdot", t * 2 + x),
                "P_in": ("P_in", t * 2 + x), "state": (f"T_{SIDES[x]}", t),
                "T_w": ("T_wall", t), "A_s": ("A_s", 0 * t + x), "A_c": ("A_c", 0 * t + x),
                "D_h": ("D_h", 0 * t + x), "L": ("L", 0 * t), "m_metal": ("m_metal", 0 * t),
                "T0": ("T0", t),
                "M": (("m_hx", 0 * t) if "m_hx" in self._statics else ("m_fluid", 0 * t + x))}
        wrt, c = cols[key]
        return wrt, rows, c

    # -------------------------------------------------------------------------------------
    def _evaluate(self, inputs, derivs):
        """Side quantities (nn, 2) and, with ``derivs``, their derivative dictionaries."""
        dyn = np.array(self._dyn)
        Tin, mdot, Pin = (np.asarray(inputs[k]) for k in ("T_in", "mdot", "P_in"))
        Tw = np.asarray(inputs["T_wall"])[:, :1]  # (nn, 1) broadcasts over sides
        if not np.all(np.isfinite(np.real(Tw))) or np.any(np.real(Tw) <= 0.0):
            raise om.AnalysisError(f"{self.msginfo}: the wall temperature must be positive")
        m = np.real(mdot)
        if np.any(~np.isfinite(m)) or np.any(m <= 0.0):
            raise om.AnalysisError(f"{self.msginfo}: mass flows must be positive and finite")
        if self.options["check_range"]:
            for x, fl in enumerate(self._fl):
                fl.check_range(Tin[:, x], what=f"{SIDES[x]} inlet temperature")
                if dyn[x]:
                    fl.check_range(np.asarray(inputs[f"T_{SIDES[x]}"])[:, 0],
                                   what=f"{SIDES[x]} outlet temperature")
        As, Ac, Dh = (np.asarray(inputs[k]) for k in ("A_s", "A_c", "D_h"))
        L = np.asarray(inputs["L"])[0]
        M = (np.asarray(inputs["m_hx"])[0] * np.ones(2) if "m_hx" in self._statics
             else np.asarray(inputs["m_fluid"]))
        pr = side_properties(self._fl, Tin, Pin, names=("cp", "mu", "k", "rho"))
        cp, dcp, _ = pr["cp"]
        mu, dmu, _ = pr["mu"]
        k, dk, _ = pr["k"]
        rho, drT, drP = pr["rho"]
        Re = mdot * Dh / (Ac * mu)
        Pr = cp * mu / k
        Nu, _ = dittus_boelter_nusselt(Re, Pr, DB_EXPONENT)
        h = Nu * k / Dh
        hA = h * As
        C = mdot * cp
        T_qs = (C * Tin + hA * Tw) / (C + hA)
        Ts = np.concatenate([np.asarray(inputs[f"T_{SIDES[x]}"]) if dyn[x] else T_qs[:, x:x + 1]
                             for x in range(2)], axis=1)
        To = np.where(dyn, Ts, T_qs)
        dTo = To - Tw
        Q = hA * dTo
        cap = cp * M
        # the fluid's energy balance carries the enthalpy flux mdot (h(T_in) - h(T_o)), exact
        # for a c_p that varies with T, so that the loops it sits in close their first law
        ent = [enthalpy_change(b, Tin[:, x], To[:, x]) for x, b in enumerate(self._poly)]
        dh_io = np.stack([e[0] for e in ent], axis=-1)
        cp_o = -np.stack([e[2] for e in ent], axis=-1)  # c_p(T_o)
        rate = (mdot * dh_io - Q) / cap
        # smooth-duct Fanning factor and pressure drop
        fl_, ft_ = 16.0 / Re, 0.046 * Re**-0.2
        f = (fl_**_F_BLEND + ft_**_F_BLEND) ** (1.0 / _F_BLEND)
        wl = fl_**_F_BLEND / (fl_**_F_BLEND + ft_**_F_BLEND)
        phi_f = -wl - 0.2 * (1.0 - wl)  # d ln f / d ln Re
        G = mdot / Ac
        dP = 2.0 * f * L * G**2 / (rho * Dh)
        if np.any(np.real(dP) >= np.real(Pin)):
            raise om.AnalysisError(f"{self.msginfo}: pressure drop exceeds the inlet pressure")
        # entropy
        # flow + storage + heat terms of a well-mixed volume at T_o, consistent with each
        # side's energy balance: mdot Phi(T_in, T_o) (real h and s) for an outlet state,
        # mdot c_p [x - ln(1 + x)] (constant c_p) for the quasi-steady closed form; both >= 0
        xr = (Tin - To) / To
        ph0, dph0 = x_minus_log1p(xr)
        mix = [mixing_entropy(b, Tin[:, x], To[:, x]) for x, b in enumerate(self._poly)]
        phi = np.where(dyn, np.stack([m_[0] for m_ in mix], axis=-1), cp * ph0)
        dphi_in = np.where(dyn, np.stack([m_[1] for m_ in mix], axis=-1),
                           dcp * ph0 + cp * dph0 / To)
        dphi_o = np.where(dyn, np.stack([m_[2] for m_ in mix], axis=-1),
                          -cp * dph0 * Tin / To**2)
        s_th = mdot * phi
        lnr = -np.log1p(-dP / Pin)
        fr_liq = dP / (rho * To)
        s_fr = mdot * np.where(self._gas, self._R * lnr, fr_liq)
        s_w = Q * dTo / (To * Tw)
        q = {"To": To, "Q": Q, "rate": rate, "dP": dP, "s_th": s_th, "s_fr": s_fr, "s_w": s_w}
        if not derivs:
            return q, None
        # ---- derivative dictionaries per side quantity (keys: see _index) --------------
        n_ = DB_EXPONENT
        dlnh_T = (n_ - 0.8) * dmu / mu + (1.0 - n_) * dk / k + n_ * dcp / cp
        d_hA = {"T_in": hA * dlnh_T, "mdot": 0.8 * hA / mdot, "A_s": hA / As,
                "A_c": -0.8 * hA / Ac, "D_h": -0.2 * hA / Dh}
        d_C = {"T_in": mdot * dcp, "mdot": cp}
        den = C + hA
        qs_T = {"T_w": hA / den + 0.0 * Tin}
        for key in d_hA:
            qs_T[key] = (Tw - T_qs) / den * d_hA[key]
        for key in d_C:
            qs_T[key] = qs_T[key] + (Tin - T_qs) / den * d_C[key]
        qs_T["T_in"] = qs_T["T_in"] + C / den
        D = {}
        sides = range(2)
        # T_o: per side its own dictionary (dynamic: the state)
        D["To"] = [({"state": 1.0 + 0.0 * Tin[:, x]} if dyn[x] else
                    {kk: v[:, x] for kk, v in qs_T.items()}) for x in sides]

        def combine(*terms):
            out = {}
            for coef, dct in terms:
                for kk, v in dct.items():
                    out[kk] = out.get(kk, 0.0) + coef * v
            return out

        D["Q"], D["rate"], D["dP"], D["s_th"], D["s_fr"], D["s_w"] = ([], [], [], [], [], [])
        lndP = {"T_in": phi_f * (-dmu / mu) - drT / rho, "P_in": -drP / rho,
                "mdot": (phi_f + 2.0) / mdot, "A_c": (-phi_f - 2.0) / Ac,
                "D_h": (phi_f - 1.0) / Dh, "L": 1.0 / L + 0.0 * Tin}
        for x in sides:
            dTo_x = D["To"][x]
            hAx, dTox, Tox, Twx = hA[:, x], dTo[:, x], To[:, x], Tw[:, 0]
            dhA_x = {kk: v[:, x] for kk, v in d_hA.items()}
            dQ = combine((dTox, dhA_x), (hAx, dTo_x), (-hAx, {"T_w": 1.0}))
            D["Q"].append(dQ)
            capx = cap[:, x]
            drate = combine((dh_io[:, x] / capx, {"mdot": 1.0}),
                            (mdot[:, x] * cp[:, x] / capx, {"T_in": 1.0}),
                            (-mdot[:, x] * cp_o[:, x] / capx, dTo_x), (-1.0 / capx, dQ),
                            (-rate[:, x] / cp[:, x], {"T_in": dcp[:, x]}),
                            (-rate[:, x] / M[x], {"M": 1.0}))
            D["rate"].append(drate)
            ddP = {kk: dP[:, x] * v[:, x] for kk, v in lndP.items()
                   if kk != "P_in" or self._gas[x]}  # liquid density ignores pressure
            D["dP"].append(ddP)
            mx = mdot[:, x]
            D["s_th"].append(combine((phi[:, x], {"mdot": 1.0}),
                                     (mx * dphi_in[:, x], {"T_in": 1.0}),
                                     (mx * dphi_o[:, x], dTo_x)))
            if self._gas[x]:
                Rx, Px, dPx = self._R[x], Pin[:, x], dP[:, x]
                D["s_fr"].append(combine((Rx * lnr[:, x], {"mdot": 1.0}),
                                         (mx * Rx / (Px - dPx), ddP),
                                         (-mx * Rx * dPx / (Px * (Px - dPx)), {"P_in": 1.0})))
            else:
                sx = fr_liq[:, x]
                D["s_fr"].append(combine((sx, {"mdot": 1.0}), (mx / (rho[:, x] * Tox), ddP),
                                         (-mx * sx / rho[:, x] * drT[:, x], {"T_in": 1.0}),
                                         (-mx * sx / Tox, dTo_x)))
            # s_w = Q dTo/(To Tw)
            D["s_w"].append(combine((dTox / (Tox * Twx), dQ), (Q[:, x] / Tox**2, dTo_x),
                                    (-Q[:, x] / Twx**2, {"T_w": 1.0})))
        return q, D

    def _output_terms(self, D):
        """(output, part, side, keys): the contributions that make up every partial.

        ``part`` is ``'f'`` (fluid terms), ``'w'`` (wall term) or ``''``; keys are the
        variables (see :meth:`_index`) the side's quantity depends on.
        """
        terms = []
        for x in range(2):
            fluid = set(D["s_th"][x]) | set(D["s_fr"][x])
            total = fluid | set(D["s_w"][x])
            terms += [("T_out", "", x, set(D["To"][x])), ("dP", "", x, set(D["dP"][x])),
                      ("dP_P_in", "", x, set(D["dP"][x]) | {"P_in"}),
                      ("Sgen", "", x, total), ("Sgen_nodes", "", x, total),
                      ("Xdot_des", "", x, total | ({"T0"} if x == 0 else set())),
                      ("Xdot_des_nodes", "", x, total | ({"T0"} if x == 0 else set())),
                      ("Sgen_parts", "f", x, fluid), ("Sgen_parts", "w", x, set(D["s_w"][x])),
                      ("Sgen_dP", "", x, set(D["s_fr"][x])),
                      ("dT_wall_dt", "", x, set(D["Q"][x]) | ({"m_metal"} if x == 0 else set()))]
            if self._dyn[x]:
                terms.append((f"dT_{SIDES[x]}_dt", "", x, set(D["rate"][x])))
        terms.append(("Q", "", 1, set(D["Q"][1])))
        return [(o, part, x, sorted(k)) for o, part, x, k in terms]

    def compute(self, inputs, outputs):
        q, _ = self._evaluate(inputs, derivs=False)
        mm = inputs["m_metal"][0]
        outputs["T_out"] = q["To"]
        outputs["Q"] = q["Q"][:, 1]
        outputs["dP"] = q["dP"]
        outputs["dP_P_in"] = q["dP"] * inputs["P_in"]
        fluid = q["s_th"] + q["s_fr"]
        outputs["Sgen_parts"] = np.stack([fluid[:, 0], fluid[:, 1],
                                          q["s_w"][:, 0] + q["s_w"][:, 1]], axis=-1)
        outputs["Sgen_dP"] = q["s_fr"]
        tot = np.sum(fluid + q["s_w"], axis=1)
        outputs["Sgen"] = tot
        outputs["Sgen_nodes"] = tot[:, None]
        outputs["Xdot_des"] = inputs["T0"] * tot
        outputs["Xdot_des_nodes"] = (inputs["T0"] * tot)[:, None]
        outputs["dT_wall_dt"] = ((q["Q"][:, 0] + q["Q"][:, 1]) / (mm * self._cw))[:, None]
        for x in range(2):
            if self._dyn[x]:
                outputs[f"dT_{SIDES[x]}_dt"] = q["rate"][:, x:x + 1]

    def compute_partials(self, inputs, partials):
        q, D = self._evaluate(inputs, derivs=True)
        mm = inputs["m_metal"][0]
        T0 = inputs["T0"]
        tot = np.sum(q["s_th"] + q["s_fr"] + q["s_w"], axis=1)
        vals = PartialValues()
        for out, part, x, keys in self._output_terms(D):
            for key in keys:
                wrt = self._wrt[out, part, x, key]
                if out in ("T_out", "dP", "Q", "Sgen_dP"):
                    v = D[{"T_out": "To", "dP": "dP", "Q": "Q", "Sgen_dP": "s_fr"}[out]][x][key]
                elif out == "dP_P_in":
                    v = (D["dP"][x].get(key, 0.0) * inputs["P_in"][:, x]
                         + (q["dP"][:, x] if key == "P_in" else 0.0))
                elif out == "Sgen_parts":
                    srcs = ("s_w",) if part == "w" else ("s_th", "s_fr")
                    v = sum(D[s][x].get(key, 0.0) for s in srcs)
                elif out in ("Sgen", "Sgen_nodes"):
                    v = sum(D[s][x].get(key, 0.0) for s in ("s_th", "s_fr", "s_w"))
                elif out in ("Xdot_des", "Xdot_des_nodes"):
                    v = tot if key == "T0" else T0 * sum(D[s][x].get(key, 0.0)
                                                         for s in ("s_th", "s_fr", "s_w"))
                elif out == "dT_wall_dt":
                    v = (-(q["Q"][:, 0] + q["Q"][:, 1]) / (mm**2 * self._cw) if key == "m_metal"
                         else D["Q"][x][key] / (mm * self._cw))
                else:  # fluid rate
                    v = D["rate"][x][key]
                vals.put(out, wrt, f"{part}{x}{key}", v)
        self._sp.assemble(partials, vals)


def lumped_hx_steady_state(geometry, T_in, mdot, P_in=None, fluids=("air", "pao"),
                           dynamic=(True, True), fluid_capacitance="hx_mass",
                           material=DEFAULT_MATERIAL, return_outputs=False):
    """Closed-form steady state of :class:`LumpedHX` (module docstring).

    Parameters
    ----------
    geometry : dict
        Static inputs by name (``A_s``, ``A_c``, ``D_h``, ...).
    T_in, mdot : (2,) or (m, 2) arrays, K and kg/s
    P_in : (2,) or (m, 2) array, Pa (1 atm by default)

    Returns
    -------
    dict
        ``{state name: (1,) or (m, 1) array}``; with ``return_outputs`` also ``"outputs"``
        holding ``T_out``, ``Q``, ``T_wall``, ``hA`` and ``C`` of the closed form.
    """
    fl = [resolve_fluid(f) for f in fluids]
    T_in = np.asarray(T_in, dtype=float)
    single = T_in.ndim == 1
    T_in = np.atleast_2d(T_in)
    mdot = np.broadcast_to(np.asarray(mdot, dtype=float), T_in.shape)
    P_in = np.broadcast_to(np.full(2, P_STD) if P_in is None else np.asarray(P_in, float),
                           T_in.shape)
    g = {k: np.atleast_1d(np.asarray(v, dtype=float)) for k, v in geometry.items()}
    pr = side_properties(fl, T_in, P_in, names=("cp", "mu", "k"))
    cp, mu, k = pr["cp"][0], pr["mu"][0], pr["k"][0]
    Re = mdot * g["D_h"] / (g["A_c"] * mu)
    Nu, _ = dittus_boelter_nusselt(Re, cp * mu / k, DB_EXPONENT)
    hA = Nu * k / g["D_h"] * g["A_s"]
    C = mdot * cp
    a = C * hA / (C + hA)
    T_w = (a[:, 0] * T_in[:, 0] + a[:, 1] * T_in[:, 1]) / (a[:, 0] + a[:, 1])
    T_o = (C * T_in + hA * T_w[:, None]) / (C + hA)
    dyn = _resolve(dynamic)
    if any(dyn):
        T_w, T_o = _refine_steady_state(fl, dyn, T_in, mdot, hA, C, T_w, T_o)
    out = {"T_wall": T_w[:, None]}
    for x in range(2):
        if dyn[x]:
            out[f"T_{SIDES[x]}"] = T_o[:, x:x + 1]
    res = {"T_out": T_o, "Q": hA[:, 0] * (T_w - T_o[:, 0]), "T_wall": T_w, "hA": hA, "C": C}
    if single:
        out = {k_: v[0] for k_, v in out.items()}
        res = {k_: v[0] for k_, v in res.items()}
    if return_outputs:
        out["outputs"] = res
    return out


def _refine_steady_state(fluids, dynamic, T_in, mdot, hA, C, T_w, T_o, tol=1e-12, maxiter=30):
    """Steady state with the dynamic sides' enthalpy balances (Newton from the c_p closed form).

    Unknowns per row ``(T_w, T_o,cold, T_o,hot)``; equations: the wall balance
    ``sum hA_x (T_o,x - T_w) = 0``, and per side ``mdot (h(T_in) - h(T_o)) = hA (T_o - T_w)``
    (dynamic) or the quasi-steady closed form ``(C + hA) T_o = C T_in + hA T_w``.
    """
    poly = [cp_polynomial(f) for f in fluids]
    z = np.concatenate([T_w[:, None], T_o], axis=1)
    m = z.shape[0]
    for _ in range(maxiter):
        Tw, To = z[:, 0], z[:, 1:]
        R = np.zeros((m, 3))
        J = np.zeros((m, 3, 3))
        R[:, 0] = np.sum(hA * (To - Tw[:, None]), axis=1)
        J[:, 0, 0] = -np.sum(hA, axis=1)
        J[:, 0, 1:] = hA
        for x in range(2):
            if dynamic[x]:
                dh, _, d_dTo = enthalpy_change(poly[x], T_in[:, x], To[:, x])
                R[:, 1 + x] = mdot[:, x] * dh - hA[:, x] * (To[:, x] - Tw)
                J[:, 1 + x, 0] = hA[:, x]
                J[:, 1 + x, 1 + x] = mdot[:, x] * d_dTo - hA[:, x]
            else:
                R[:, 1 + x] = (C[:, x] + hA[:, x]) * To[:, x] - C[:, x] * T_in[:, x] - hA[:, x] * Tw
                J[:, 1 + x, 0] = -hA[:, x]
                J[:, 1 + x, 1 + x] = C[:, x] + hA[:, x]
        step = np.linalg.solve(J, -R[..., None])[..., 0]
        z = z + step
        if np.max(np.abs(step)) < tol * np.max(np.abs(z)):
            break
    return z[:, 0], z[:, 1:]

