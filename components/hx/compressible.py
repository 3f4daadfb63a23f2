"""Core pressure drop of a compact exchanger with compressible gas flow (docs/model.md §7.11).

The original model (and ``physics = "original"``) takes the core friction alone at the inlet
density, ``dP = 2 f L G**2 / (rho_in D_h)``. For a gas whose pressure falls by a third
across the core, or whose Mach number approaches one, that form is wrong by tens of per
cent and never sees choking. :class:`CompressibleCorePressureDrop` follows Kays & London
(*Compact Heat Exchangers*, 3rd ed., 1984, ch. 2) and Shah & Sekulic (*Fundamentals of Heat
Exchanger Design*, 2003, sec. 6.2): the drop from the inlet header to the outlet header is

* the **entrance** contraction, ``G**2 / (2 rho_i) (1 - sigma**2 + K_c)``,
* the **core**: friction and flow acceleration, from the 1-D momentum equation of an ideal
  gas in a constant-area passage ``dp + G**2 dv = -(4 f / D_h) (G**2 v / 2) dx`` with the
  static temperature from the stagnation temperature (linear along the core between the
  inlet and outlet values) and the local velocity; the equation is integrated over
  ``n_segments`` equal segments, each in its exact isothermal form with the segment's mean
  static temperature

      p_k**2 - p_(k+1)**2 = 2 G**2 R (T_(k+1) - T_k) + G**2 R T_m,k (2 ln(p_k / p_(k+1))
                            + 4 f (L / n) / D_h),

  so the error falls as ``1/n**2`` (12 segments, the default: within 0.41 % of the exact
  Fanno solution for outlet Mach numbers up to 0.9 and outlet pressures down to a fifth of
  the inlet's, see ``tests/components/hx/test_compressible.py``),
* the **exit** expansion, a pressure recovery ``G**2 / (2 rho_o) (1 - sigma**2 - K_e)``.

A segment with no subsonic solution is choked: :class:`ChokedFlowError` (an
``om.AnalysisError``) is raised, or, for a sizing optimizer, the choked side is flagged by an
outlet Mach number above one. Liquids keep the incompressible form with the same entrance
and exit terms, ``dP = G**2 / (2 rho) (K_c + 4 f L / D_h + K_e)``.

The loss coefficients are Kays's (1950) momentum-theory expressions, from which the
Kays & London charts are drawn:

    K_c = (1 - 2 C_c + C_c**2 (2 K_d - 1)) / C_c**2,    K_e = 1 - 2 K_d sigma + sigma**2,

with the jet contraction ratio ``C_c(sigma)`` (Weisbach's table below) and the momentum
distribution coefficient of the passage's velocity profile ``K_d`` (1.2 for fully developed
laminar flow between parallel plates, Re <= 2,000; 1.0 for the flat profile of
Re -> infinity, reached at Re = 10,000; a smooth blend in ln Re between them). With
``K_d = 1`` they reduce to the Borda-Carnot losses ``(1/C_c - 1)**2`` and ``(1 - sigma)**2``.
"""

import numpy as np
import openmdao.api as om

from t2t_mdao.components.constants import R_AIR

#: Contraction coefficient of a sharp-edged contraction against the area ratio sigma:
#: Weisbach's measurements as tabulated in the fluid-mechanics handbooks (e.g. V. L.
#: Streeter, *Fluid Mechanics*, table of C_c), with the free-streamline limit
#: pi / (pi + 2) = 0.611 at sigma = 0 (Kirchhoff) and 1 at sigma = 1.
WEISBACH_CC = (
    (0.0, 0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 1.0),
    (0.611, 0.624, 0.632, 0.643, 0.659, 0.681, 0.712, 0.755, 0.813, 0.892, 1.0),
)
#: Degree-5 least-squares polynomial through the table: within 5.4e-4 of every point and
#: monotone on [0, 1] (checked in the tests), smooth for the derivatives.
_CC_POLY = np.polyfit(*WEISBACH_CC, 5)
_CC_DPOLY = np.polyder(_CC_POLY)
#: Momentum distribution coefficient of fully developed laminar flow between parallel
#: plates (the plate-fin passage's limit): int(u**2) / (u_mean**2 A) of the parabolic profile.
KD_LAMINAR = 1.2
#: Reynolds numbers between which K_d blends from laminar to the flat profile.
RE_LAMINAR, RE_FLAT = 2.0e3, 1.0e4


class ChokedFlowError(om.AnalysisError):
    """A gas side of an exchanger cannot pass its mass flow: the flow chokes in the core."""


def contraction_coefficient(sigma):
    """Jet contraction ratio ``C_c(sigma)`` and its derivative (Weisbach, see ``WEISBACH_CC``)."""
    return np.polyval(_CC_POLY, sigma), np.polyval(_CC_DPOLY, sigma)


def momentum_coefficient(Re):
    """Momentum distribution coefficient ``K_d(Re)`` of the passage and ``dK_d/dRe``.

    ``KD_LAMINAR`` up to ``RE_LAMINAR``, 1 from ``RE_FLAT``, a cubic smooth step in ``ln Re``
    between them (continuous value and slope).
    """
    Re = np.asarray(Re)
    span = np.log(RE_FLAT / RE_LAMINAR)
    t = (np.log(Re) - np.log(RE_LAMINAR)) / span
    inside = (np.real(t) > 0.0) & (np.real(t) < 1.0)
    t = np.where(inside, t, np.where(np.real(t) <= 0.0, 0.0, 1.0))
    step = t * t * (3.0 - 2.0 * t)
    dstep = np.where(inside, 6.0 * t * (1.0 - t) / (span * Re), 0.0)
    return KD_LAMINAR - (KD_LAMINAR - 1.0) * step, -(KD_LAMINAR - 1.0) * dstep


def loss_coefficients(sigma, Re):
    """Entrance and exit loss coefficients of a core (Kays & London, see the module text).

    Returns
    -------
    Kc, Ke : arrays
    dKc : (dKc/dsigma, dKc/dRe)
    dKe : (dKe/dsigma, dKe/dRe)
    """
    cc, dcc = contraction_coefficient(sigma)
    kd, dkd = momentum_coefficient(Re)
    Kc = (1.0 - 2.0 * cc + cc**2 * (2.0 * kd - 1.0)) / cc**2
    dKc_dcc = 2.0 * (cc - 1.0) / cc**3  # K_c = 1/cc**2 - 2/cc + (2 K_d - 1)
    Ke = 1.0 - 2.0 * kd * sigma + sigma**2
    return (Kc, Ke, (dKc_dcc * dcc, 2.0 * dkd),
            (-2.0 * kd + 2.0 * sigma, -2.0 * sigma * dkd))


def fanno_parameter(mach, gamma):
    """``4 f L* / D_h`` of Fanno flow: the friction length that brings ``mach`` to one."""
    return _fanno_parameter_and_derivatives(mach, gamma)[0]


# Index of each parameter in the forward derivatives of the gas march.
_P_IN, _T0_IN, _T0_OUT, _G, _PHI, _KC, _KE, _SIGMA, _CP = range(9)
_N_PARAMS = 9


def _static_temperature(T0, p, G, cp, dT0, dp, dG, dcp, R):
    """Static temperature of a stream of mass velocity G at stagnation T0 and pressure p.

    ``T + V**2 / (2 c_p) = T0`` with ``V = G R T / p`` is ``c T**2 + T - T0 = 0``,
    ``c = G**2 R**2 / (2 c_p p**2)``; its positive root and the forward derivatives (the
    ``d*`` arguments are arrays of shape ``(n, _N_PARAMS)``, or None for zero).
    """
    c = G**2 * R**2 / (2.0 * cp * p**2)
    T = 2.0 * T0 / (1.0 + np.sqrt(1.0 + 4.0 * c * T0))
    den = 1.0 + 2.0 * c * T
    dc = c[:, None] * (2.0 * dG / G[:, None] - dcp / cp[:, None] - 2.0 * dp / p[:, None])
    dT = (dT0 - (T**2)[:, None] * dc) / den[:, None]
    return T, dT, c


def gas_core_march(p_in, T0_in, T0_out, G, phi, Kc, Ke, sigma, cp, n_segments, R=R_AIR):
    """Header-to-header pressure drop of a gas side, with forward derivatives.

    All arguments are 1-D arrays of one length (one entry per stream and time node);
    ``phi = 4 f L / D_h``.

    Returns
    -------
    dP : array, Pa
    mach_out : array, Mach number at the core outlet
    d_dP, d_mach : arrays (n, 9)
        Derivatives with respect to (p_in, T0_in, T0_out, G, phi, Kc, Ke, sigma, cp).
    choked : bool array
        Where the flow chokes: a core segment has no subsonic solution, or the entrance
        contraction alone would take half the inlet pressure (its incompressible form means
        nothing there: the contraction itself chokes near that ratio). There the stream
        cannot pass its flow,
        and ``mach_out = X`` and ``dP = X p_in`` with ``X = 1 + ln(1 + phi / (4 f L*/D_h)(M_h))``
        (the Fanno friction ratio at the header Mach number
        ``M_h = G sqrt(R T0_in / gamma) / p_in``): above one and above the whole inlet
        pressure, and growing (with a gradient) as the core is driven deeper into choking, so
        that an optimizer's constraints on them point back out.
    """
    n = p_in.shape[0]
    dtype = np.result_type(p_in, T0_in, T0_out, G, phi, Kc, Ke, sigma, cp)
    eye = np.zeros((n, _N_PARAMS), dtype=dtype)

    def unit(k):
        d = eye.copy()
        d[:, k] = 1.0
        return d

    dG, dphi, dcp, dpin = unit(_G), unit(_PHI), unit(_CP), unit(_P_IN)
    a = G**2 * R
    da = (2.0 * a / G)[:, None] * dG
    # entrance: from the header (at rest, stagnation state) into the core
    A = 1.0 - sigma**2 + Kc
    dA = unit(_KC) - (2.0 * sigma)[:, None] * unit(_SIGMA)
    drop_in = a * T0_in * A / (2.0 * p_in)
    d_drop_in = ((T0_in * A / (2.0 * p_in))[:, None] * da
                 + (a * A / (2.0 * p_in))[:, None] * unit(_T0_IN)
                 + (a * T0_in / (2.0 * p_in))[:, None] * dA - (drop_in / p_in)[:, None] * dpin)
    choked = np.real(drop_in) >= 0.5 * np.real(p_in)
    p = np.where(choked, 0.5 * p_in, p_in - drop_in)
    dp = dpin - d_drop_in
    T, dT, _ = _static_temperature(T0_in, p, G, cp, unit(_T0_IN), dp, dG, dcp, R)
    for k in range(n_segments):
        w = (k + 1.0) / n_segments
        T0 = T0_in + w * (T0_out - T0_in)
        dT0 = (1.0 - w) * unit(_T0_IN) + w * unit(_T0_OUT)
        q, Tq, c, dTq_dq, choked = _segment(p, T, T0, a, phi / n_segments, G, cp, R, choked)
        # partials of the residual; r_q is its total slope in q (T_q follows q)
        _, r_q, _, _, _ = _segment_residual(q, p, T, T0, a, phi / n_segments, G, cp, R)
        r_q = np.where(choked, -1.0, r_q)
        lg = np.log(p / q)
        fr = phi / (2.0 * n_segments)
        r_Tq = -2.0 * a - a * lg - a * fr
        r_p = 2.0 * p - a * (T + Tq) / p
        r_T = 2.0 * a - a * lg - a * fr
        r_a = -2.0 * (Tq - T) - (T + Tq) * lg - fr * (T + Tq)
        r_phi = -a * (T + Tq) / (2.0 * n_segments)
        # explicit part of dT_q (through T0, G, cp at fixed q)
        _, dTq_expl, _ = _static_temperature(T0, q, G, cp, dT0, 0.0 * dp, dG, dcp, R)
        dq = -(r_p[:, None] * dp + r_T[:, None] * dT + r_Tq[:, None] * dTq_expl
               + r_a[:, None] * da + r_phi[:, None] * dphi) / r_q[:, None]
        dT = dTq_expl + dTq_dq[:, None] * dq
        p, dp, T = q, dq, Tq
    # exit: pressure recovery into the outlet header
    B = 1.0 - sigma**2 - Ke
    dB = -unit(_KE) - (2.0 * sigma)[:, None] * unit(_SIGMA)
    rec = a * T * B / (2.0 * p)
    d_rec = (a * B / (2.0 * p))[:, None] * dT + (T * B / (2.0 * p))[:, None] * da \
        + (a * T / (2.0 * p))[:, None] * dB - (rec / p)[:, None] * dp
    dP = p_in - (p + rec)
    d_dP = dpin - dp - d_rec
    gamma = cp / (cp - R)
    dgamma = (-R / (cp - R) ** 2)[:, None] * dcp
    mach = G * np.sqrt(R * T / gamma) / p
    d_mach = mach[:, None] * (dG / G[:, None] + 0.5 * dT / T[:, None]
                              - 0.5 * dgamma / gamma[:, None] - dp / p[:, None])
    if np.any(choked):
        m_h = G * np.sqrt(R * T0_in / gamma) / p_in
        dm_h = m_h[:, None] * (dG / G[:, None] + 0.5 * unit(_T0_IN) / T0_in[:, None]
                               - 0.5 * dgamma / gamma[:, None] - dpin / p_in[:, None])
        deep = np.real(m_h) > 0.99  # beyond sonic at the header: the ratio is held
        m_h = np.where(deep, 0.99, m_h)
        dm_h = np.where(deep[:, None], 0.0, dm_h)
        star, dstar_dm, dstar_dg = _fanno_parameter_and_derivatives(m_h, gamma)
        ratio = phi / star
        d_ratio = dphi / star[:, None] - (ratio / star)[:, None] * (
            dstar_dm[:, None] * dm_h + dstar_dg[:, None] * dgamma)
        excess = 1.0 + np.log1p(ratio)
        d_excess = d_ratio / (1.0 + ratio)[:, None]
        dP = np.where(choked, p_in * excess, dP)
        d_dP = np.where(choked[:, None], excess[:, None] * dpin + p_in[:, None] * d_excess, d_dP)
        mach = np.where(choked, excess, mach)
        d_mach = np.where(choked[:, None], d_excess, d_mach)
    return dP, mach, d_dP, d_mach, choked


def _fanno_parameter_and_derivatives(mach, gamma):
    """:func:`fanno_parameter` and its derivatives with respect to ``mach`` and ``gamma``."""
    m2 = mach**2
    g = gamma
    arg = (g + 1.0) * m2 / (2.0 + (g - 1.0) * m2)
    value = (1.0 - m2) / (g * m2) + (g + 1.0) / (2.0 * g) * np.log(arg)
    d_m2 = -1.0 / (g * m2**2) + (g + 1.0) / (2.0 * g) * (1.0 / m2 - (g - 1.0)
                                                          / (2.0 + (g - 1.0) * m2))
    d_g = (-(1.0 - m2) / (g**2 * m2) - np.log(arg) / (2.0 * g**2)
           + (g + 1.0) / (2.0 * g) * (1.0 / (g + 1.0) - m2 / (2.0 + (g - 1.0) * m2)))
    return value, d_m2 * 2.0 * mach, d_g


def _segment_residual(q, p, T, T0, a, phi_seg, G, cp, R):
    """Residual of one segment's momentum balance at outlet pressure ``q``, and its slope.

    Returns ``(res, dres/dq, T_q, c_q, dT_q/dq)`` with the outlet static temperature
    ``T_q`` following ``q`` (see :func:`_static_temperature`).
    """
    c = G**2 * R**2 / (2.0 * cp * q**2)
    Tq = 2.0 * T0 / (1.0 + np.sqrt(1.0 + 4.0 * c * T0))
    lg = np.log(p / q)
    res = p**2 - q**2 - 2.0 * a * (Tq - T) - a * (T + Tq) * lg - 0.5 * phi_seg * a * (T + Tq)
    dTq_dq = (Tq**2 * 2.0 * c / q) / (1.0 + 2.0 * c * Tq)
    slope = -2.0 * q + a * (T + Tq) / q + (-2.0 * a - a * lg - 0.5 * phi_seg * a) * dTq_dq
    return res, slope, Tq, c, dTq_dq


def _segment(p, T, T0, a, phi_seg, G, cp, R, choked, tol=1e-13, maxiter=50):
    """Outlet pressure of one core segment: Newton from the inlet pressure downward.

    The residual rises from ``p`` downward to the sonic point and falls beyond it; a
    slope of the wrong sign (at or past the sonic point) or a pressure falling to zero
    means the segment has no subsonic solution: the element is marked ``choked`` and held
    at its inlet pressure from there on (its value is replaced by the caller).
    Returns ``(q, T_q, c_q, dT_q/dq, choked)``.
    """
    q = p - 0.5 * a * T * phi_seg / p  # incompressible first guess
    q = np.where(np.real(q) > 0.5 * np.real(p), q, 0.5 * p)
    choked = choked.copy()
    for _ in range(maxiter):
        res, slope, _, _, _ = _segment_residual(q, p, T, T0, a, phi_seg, G, cp, R)
        choked |= np.real(slope) >= 0.0
        step = np.where(choked, 0.0, res / np.where(choked, -1.0, slope))
        q_new = q - step
        choked |= np.real(q_new) <= 0.0
        q = np.where(choked, p, q_new)
        if np.all(choked | (np.abs(np.real(step)) <= tol * np.abs(np.real(q)))):
            break
    else:
        choked |= np.abs(np.real(step)) > tol * np.abs(np.real(q))
        q = np.where(choked, p, q)
    # one more step carries a complex-step perturbation of the inputs to the root
    res, slope, _, _, _ = _segment_residual(q, p, T, T0, a, phi_seg, G, cp, R)
    q = np.where(choked, p, q - res / np.where(choked, -1.0, slope))
    _, _, Tq, c, dTq_dq = _segment_residual(q, p, T, T0, a, phi_seg, G, cp, R)
    return q, Tq, c, dTq_dq, choked


#: Core segments of the compressible march by default: within 0.41 % of the exact Fanno
#: drop up to an outlet Mach number of 0.9 (the error falls as 1/n**2).
DEFAULT_PRESSURE_SEGMENTS = 12


class CompressibleCorePressureDrop(om.ExplicitComponent):
    """Header-to-header pressure drop of each side: compressible gas, incompressible liquid.

    Gas sides: entrance contraction, core friction and acceleration marched in
    ``n_segments`` (see :func:`gas_core_march`), exit recovery; the outlet Mach number is an
    output (the choking margin). Liquid sides: ``G**2 / (2 rho) (K_c + 4 f L / D_h + K_e)``.
    The loss coefficients follow from the porosity and Reynolds number
    (:func:`loss_coefficients`).

    Inputs
    ------
    mdot, P_in, T_in, T_out, cp, rho, f, Re : (num_nodes, n_sides) or (n_sides,)
        Mass flow (kg/s), inlet pressure (Pa), inlet and outlet stagnation temperatures (K),
        specific heat (J/(kg K)), density (kg/m**3, liquid sides), Fanning friction factor
        and Reynolds number.
    A_c, D_h, sigma : (n_sides,), m**2, m, dimensionless
    L : scalar, m

    Outputs
    -------
    dP : same shape as mdot, Pa
    mach_out : same shape, dimensionless (0 on liquid sides)
    K_c, K_e : same shape, dimensionless

    Options
    -------
    num_nodes : int or None
    gas_sides : tuple of bool, one per side
    n_segments : int
    on_choke : 'raise' or 'flag'
        What a choked gas side does: raise :class:`ChokedFlowError` (an
        ``om.AnalysisError``: a mission's Newton solve or an optimizer backs off), or report
        ``dP = P_in`` and ``mach_out > 1`` (see :func:`gas_core_march`), so that a sizing
        optimizer's Mach constraint leads it back out of the choked region.
    """

    def initialize(self):
        self.options.declare("num_nodes", default=None, types=(int, type(None)),
                             desc="number of time nodes (None: static design point)")
        self.options.declare("gas_sides", default=(True, True), types=tuple,
                             desc="whether each side's fluid is a gas")
        self.options.declare("n_segments", default=DEFAULT_PRESSURE_SEGMENTS, types=int,
                             lower=1, desc="core segments of the compressible march")
        self.options.declare("on_choke", default="raise", values=("raise", "flag"),
                             desc="raise ChokedFlowError, or flag by mach_out > 1")

    def setup(self):
        nn = self.options["num_nodes"]
        ns = len(self.options["gas_sides"])
        shape = (ns,) if nn is None else (nn, ns)
        nodes = 1 if nn is None else nn
        self._gas = np.tile(np.array(self.options["gas_sides"], dtype=bool), nodes)
        node_inputs = (("mdot", "kg/s", 1.0, "mass flow"),
                       ("P_in", "Pa", 101325.0, "inlet pressure"),
                       ("T_in", "K", 300.0, "inlet stagnation temperature"),
                       ("T_out", "K", 300.0, "outlet stagnation temperature"),
                       ("cp", "J/(kg*K)", 1006.0, "specific heat"),
                       ("rho", "kg/m**3", 1.2, "density (liquid sides)"),
                       ("f", None, 0.05, "Fanning friction factor"),
                       ("Re", None, 1000.0, "Reynolds number"))
        for name, units, val, desc in node_inputs:
            self.add_input(name, val=val * np.ones(shape), units=units, desc=desc)
        self.add_input("A_c", val=0.01 * np.ones(ns), units="m**2", desc="free-flow area")
        self.add_input("D_h", val=2e-3 * np.ones(ns), units="m", desc="hydraulic diameter")
        self.add_input("sigma", val=0.5 * np.ones(ns), desc="porosity (free-flow/frontal area)")
        self.add_input("L", val=0.5, units="m", desc="core length")
        self.add_output("dP", val=1e3 * np.ones(shape), units="Pa", ref=1e4,
                        desc="header-to-header pressure drop")
        self.add_output("mach_out", val=0.1 * np.ones(shape),
                        desc="Mach number at the core outlet (0 for a liquid)")
        self.add_output("K_c", val=0.5 * np.ones(shape),
                        desc="entrance contraction loss coefficient")
        self.add_output("K_e", val=0.5 * np.ones(shape), desc="exit expansion loss coefficient")
        ar = np.arange(nodes * ns)
        static = np.tile(np.arange(ns), nodes)
        per_node = [n for n, *_ in node_inputs]
        for out in ("dP", "mach_out"):
            self.declare_partials(out, [n for n in per_node if out == "dP" or n != "rho"],
                                  rows=ar, cols=ar)
            self.declare_partials(out, ["A_c", "D_h", "sigma"], rows=ar, cols=static)
            self.declare_partials(out, "L", rows=ar, cols=np.zeros_like(ar))
        for out in ("K_c", "K_e"):
            self.declare_partials(out, "Re", rows=ar, cols=ar)
            self.declare_partials(out, "sigma", rows=ar, cols=static)

    def _evaluate(self, inputs):
        ns = len(self.options["gas_sides"])
        flat = {n: inputs[n].ravel() for n in ("mdot", "P_in", "T_in", "T_out", "cp", "rho",
                                               "f", "Re")}
        nodes = flat["mdot"].size // ns
        A_c, D_h, sigma = (np.tile(inputs[n], nodes) for n in ("A_c", "D_h", "sigma"))
        L = inputs["L"][0]
        G = flat["mdot"] / A_c
        phi = 4.0 * flat["f"] * L / D_h
        Kc, Ke, dKc, dKe = loss_coefficients(sigma, flat["Re"])
        dtype = np.result_type(G, phi, Kc, flat["P_in"], flat["T_in"], flat["cp"])
        dP = np.zeros(G.size, dtype=dtype)
        mach = np.zeros(G.size, dtype=dtype)
        d_dP = np.zeros((G.size, _N_PARAMS), dtype=dtype)
        d_mach = np.zeros((G.size, _N_PARAMS), dtype=dtype)
        gas = self._gas
        if np.any(gas):
            dP[gas], mach[gas], d_dP[gas], d_mach[gas], choked = gas_core_march(
                flat["P_in"][gas], flat["T_in"][gas], flat["T_out"][gas], G[gas], phi[gas],
                Kc[gas], Ke[gas], sigma[gas], flat["cp"][gas], self.options["n_segments"])
            if np.any(choked) and self.options["on_choke"] == "raise":
                e = int(np.flatnonzero(gas)[np.argmax(choked)])
                raise ChokedFlowError(
                    f"{self.msginfo}: the gas flow of side {e % ns} chokes in the core "
                    f"(node {e // ns}: mass velocity {np.real(G[e]):.4g} kg/(m**2 s), inlet "
                    f"pressure {np.real(flat['P_in'][e]):.6g} Pa, 4fL/D_h {np.real(phi[e]):.4g})")
        liq = ~gas
        d_rho = np.zeros(G.size, dtype=dtype)
        if np.any(liq):
            q = G[liq] ** 2 / (2.0 * flat["rho"][liq])
            dP[liq] = q * (Kc[liq] + Ke[liq] + phi[liq])
            d_dP[liq, _G] = 2.0 * dP[liq] / G[liq]
            for k in (_KC, _KE, _PHI):
                d_dP[liq, k] = q
            d_rho[liq] = -dP[liq] / flat["rho"][liq]
        return dict(flat=flat, A_c=A_c, D_h=D_h, L=L, G=G, phi=phi, Kc=Kc, Ke=Ke, dKc=dKc,
                    dKe=dKe, dP=dP, mach=mach, d_dP=d_dP, d_mach=d_mach, d_rho=d_rho)

    def compute(self, inputs, outputs):
        ev = self._evaluate(inputs)
        outputs["dP"] = ev["dP"].reshape(outputs["dP"].shape)
        outputs["mach_out"] = ev["mach"].reshape(outputs["dP"].shape)
        outputs["K_c"] = ev["Kc"].reshape(outputs["dP"].shape)
        outputs["K_e"] = ev["Ke"].reshape(outputs["dP"].shape)

    def compute_partials(self, inputs, partials):
        ev = self._evaluate(inputs)
        fl, G, phi = ev["flat"], ev["G"], ev["phi"]
        for out, d, d_rho in (("dP", ev["d_dP"], ev["d_rho"]),
                              ("mach_out", ev["d_mach"], None)):
            dG, dphi = d[:, _G], d[:, _PHI]
            partials[out, "mdot"] = dG / ev["A_c"]
            partials[out, "A_c"] = -dG * G / ev["A_c"]
            partials[out, "f"] = dphi * 4.0 * ev["L"] / ev["D_h"]
            partials[out, "D_h"] = -dphi * phi / ev["D_h"]
            partials[out, "L"] = dphi * 4.0 * fl["f"] / ev["D_h"]
            partials[out, "P_in"] = d[:, _P_IN]
            partials[out, "T_in"] = d[:, _T0_IN]
            partials[out, "T_out"] = d[:, _T0_OUT]
            partials[out, "cp"] = d[:, _CP]
            if d_rho is not None:
                partials[out, "rho"] = d_rho
            partials[out, "sigma"] = (d[:, _SIGMA] + d[:, _KC] * ev["dKc"][0]
                                      + d[:, _KE] * ev["dKe"][0])
            partials[out, "Re"] = d[:, _KC] * ev["dKc"][1] + d[:, _KE] * ev["dKe"][1]
        partials["K_c", "sigma"] = ev["dKc"][0]
        partials["K_c", "Re"] = ev["dKc"][1]
        partials["K_e", "sigma"] = ev["dKe"][0]
        partials["K_e", "Re"] = ev["dKe"][1]
