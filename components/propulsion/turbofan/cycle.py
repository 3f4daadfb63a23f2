"""The off-design cycle: freestream state and the matching residuals at given unknowns.

:func:`_freestream` gives the freestream and fan-face states and the fuel's enthalpy and
entropy; :func:`_cycle` runs the engine from the fan face to the nozzle for the unknowns
(``ln`` of Tt13, Tt3, Tt5, BPR, T4, and the inner states when warm) and returns the HP and
LP power, mixer static-pressure and nozzle-flow residuals, and on request every output:
station states, flows, shaft powers, oil heat, entropy generation and exhaust exergy.
"""

import math

import numpy as np

from t2t_mdao.components.properties.fluids import JP8
from t2t_mdao.components.propulsion.turbofan.gas import (
    R_AIR_TF,
    T_MAX_GAS,
    T_MIN_GAS,
    Gas,
    _entropy,
    _gas_arrays,
)
from t2t_mdao.components.propulsion.turbofan.inner import (
    _Inner,
    _mixed_out,
    _r_h,
    _r_hpt,
    _solve_1d,
    _static_from_flux,
    _throat,
)
from t2t_mdao.components.propulsion.turbofan.jets import Jet, _dmul, _re, jexp, jlog, jsqrt


def _burner_far(g3, T4, h_fuel, p):
    """Fuel-air ratio that heats air from the HPC exit to T4 (energy balance, sensible h).

    ``h_air(T3) + f (eta_b LHV + h_fuel) = h_air(T4) + f h_d(T4)``.
    """
    a = _gas_arrays(T4.v)
    ha4 = Jet(a[2], _dmul(T4.d, a[0]))
    hd4 = Jet(a[3], _dmul(T4.d, a[1]))
    return (ha4 - g3.h) / (p.eta_burner * p.LHV + h_fuel - hd4)


def _freestream(u, p, ctx):
    """Freestream stagnation state and fan-face state from ambient T, P and Mach."""
    T0, P0, M0 = u["T_amb"], u["P_amb"], u["mach"]
    g0 = Gas(T0)
    V0 = M0 * jsqrt(g0.gamma() * g0.R * T0)
    shape = np.shape(T0.v)
    Tt0, ok = _solve_1d(_r_h, ctx.get("Tt0", _re(T0) * (1.0 + 0.2 * _re(M0) ** 2)),
                        np.full(shape, T_MIN_GAS), np.full(shape, T_MAX_GAS), True,
                        (g0.h + 0.5 * V0 * V0, None))
    ctx["Tt0"] = np.real(Tt0.v)
    g2 = Gas(Tt0)
    Pt0 = P0 * jexp((g2.phi - g0.phi) / g0.R)
    Pt2 = Pt0 * p.inlet_recovery
    Tf = u["T_fuel"]
    h_f, cp_f = JP8().enthalpy(Tf.v)
    s_f, ds_f, _ = JP8().entropy(Tf.v)
    return dict(T0=T0, P0=P0, V0=V0, g0=g0, Tt0=Tt0, g2=g2, Pt0=Pt0, Pt2=Pt2,
                h_fuel=Jet(h_f, _dmul(Tf.d, cp_f)), s_fuel=Jet(s_f, _dmul(Tf.d, ds_f)), ok=ok)


def _cycle(x, fs, u, p, dz, ctx, outputs=False):
    """Matching residuals (and, optionally, every output) at the unknowns ``x``.

    ``x``: Jets ``ln`` of (Tt13, Tt3, Tt5, BPR, T4) and, for the warm (flat) system, of the
    inner states :data:`INNER`. Returns ``(residuals (4, + 6 if flat), key quantities,
    outputs or None, feasible mask)``.
    """
    inner = _Inner(x, ctx)
    g2, Pt2, Tt2 = fs["g2"], fs["Pt2"], fs["Tt0"]
    T13 = jexp(x[0])
    T3 = jexp(x[1])
    T5 = jexp(x[2])
    bpr = jexp(x[3])
    T4 = jexp(x[4])
    g13, g3 = Gas(T13), Gas(T3)
    ln_fan = p.e_fan * (g13.phi - g2.phi) / R_AIR_TF
    ln_hpc = p.e_hpc * (g3.phi - g13.phi) / R_AIR_TF
    Pt13 = Pt2 * jexp(ln_fan)
    Pt3 = Pt13 * jexp(ln_hpc)
    far = _burner_far(g3, T4, fs["h_fuel"], p)
    g4 = Gas(T4, far)
    R4 = g4.R
    Pt4 = Pt3 * (1.0 - p.burner_dPqP)
    W4 = dz.Gamma4 * Pt4 / jsqrt(T4)
    W31 = W4 / (1.0 + far)
    Wf = W31 * far
    W25 = W31 + u["W_bleed_hpc"]
    W13 = bpr * W25
    W2 = W25 + W13
    W16 = W13 - u["W_bleed_fan"]
    ok = np.real(W16.v) > 0
    # HPT exit: both nozzle guide vanes choked
    T4r = _re(T4)
    T45, ok45 = inner.get("T45", _r_hpt, (g4.phi, far, x[4], R4, p.e_hpt,
                                          math.log(dz.Gamma45 / dz.Gamma4)),
                          T4r * dz.stations["Tt45"] / p.T4_max, 0.3 * T4r, T4r, False)
    g45, g5 = Gas(T45, far), Gas(T5, far)
    Pt45 = Pt4 * jexp(-(g4.phi - g45.phi) / (p.e_hpt * R4))
    Pt5 = Pt45 * jexp(-(g45.phi - g5.phi) / (p.e_lpt * R4))
    P_hpt = W4 * (g4.h - g45.h)
    P_lpt = W4 * (g45.h - g5.h)
    scale = 1004.0 * Tt2
    r_hp = (p.eta_mech_hp * P_hpt - W25 * (g3.h - g13.h) - u["P_offtake"]) / (W25 * scale)
    r_lp = (p.eta_mech_lp * P_lpt - W2 * (g13.h - g2.h)) / (W2 * scale)
    # mixer inlets: subsonic statics in the fixed design areas, equal static pressures
    Pt6 = Pt5 * (1.0 - p.core_duct_dPqP)
    Pt16 = Pt13 * (1.0 - p.bypass_dPqP)
    T6s, ok6 = _static_from_flux(inner, "T6s", T5, g5, Pt6, W4 / dz.A6, far, 0.96 * _re(T5))
    T16s, ok16 = _static_from_flux(inner, "T16s", T13, g13, Pt16, W16 / dz.A16, None,
                                   0.96 * _re(T13))
    g6s, g16s = Gas(T6s, far), Gas(T16s)
    ln_P6 = jlog(Pt6) - (g5.phi - g6s.phi) / R4
    ln_P16 = jlog(Pt16) - (g13.phi - g16s.phi) / R_AIR_TF
    r_mix = ln_P6 - ln_P16
    V6 = jsqrt(2.0 * (g5.h - g6s.h))
    V16 = jsqrt(2.0 * (g13.h - g16s.h))
    P6s, P16s = jexp(ln_P6), jexp(ln_P16)
    # mixed-out state: mass, energy, impulse
    W6A = W4 + W16
    far6A = Wf / (W31 + W16)
    h6A = (W4 * g5.h + W16 * g13.h) / W6A
    Tt6A, ok6A = inner.get("Tt6A", _r_h, (h6A, far6A), 0.5 * (_re(T5) + _re(T13)),
                           T_MIN_GAS + 0.0 * T4r, T_MAX_GAS + 0.0 * T4r, True)
    g6A = Gas(Tt6A, far6A)
    impulse = P6s * dz.A6 + W4 * V6 + P16s * dz.A16 + W16 * V16
    T6As, g6As, V6A, Pt6A, okm = _mixed_out(inner, Tt6A, g6A, far6A, W6A, impulse,
                                            dz.A6 + dz.A16, 0.96 * _re(Tt6A))
    # nozzle
    Pt7 = Pt6A * (1.0 - p.tailpipe_dPqP)
    T8, g8, P8, V8, ok8 = _throat(inner, Tt6A, g6A, Pt7, far6A, fs["P0"], p.nozzle_smoothing,
                                  0.86 * _re(Tt6A))
    ln_W8 = jlog(P8 * V8 * dz.A8 / (g8.R * T8))
    r_noz = ln_W8 - jlog(W6A)
    Fg = p.nozzle_Cv * W6A * V8 + (P8 - fs["P0"]) * dz.A8
    Fn = Fg - W2 * fs["V0"]
    ok = ok & ok45 & ok6 & ok16 & ok6A & okm & ok8 & fs["ok"]
    res = [r_hp, r_lp, r_mix, r_noz] + inner.residuals()
    key = {"Fn": Fn, "ln_hpc": ln_hpc}
    if not outputs:
        return res, key, None, ok
    # ---- outputs: states, entropy generation, exergy, heat ------------------------------
    s0 = _entropy(fs["g0"], fs["P0"])
    s2 = _entropy(g2, Pt2)
    s13 = _entropy(g13, Pt13)
    s16 = _entropy(g13, Pt16)
    s3 = _entropy(g3, Pt3)
    s4 = _entropy(g4, Pt4)
    s45 = _entropy(g45, Pt45)
    s5 = _entropy(g5, Pt5)
    s6A = _entropy(g6A, Pt6A)
    # nozzle velocity loss: kinetic energy (1 - Cv^2) V^2/2 dissipated at the jet temperature
    ds_cv = (1.0 - p.nozzle_Cv ** 2) * 0.5 * V8 * V8 / T8
    s9 = _entropy(g6A, Pt7) + ds_cv
    Pt9 = Pt7 * jexp(-ds_cv / g6A.R)
    out = {
        "fuel_flow": Wf, "T4": T4, "FAR": far, "BPR": bpr,
        "OPR": Pt3 / Pt2, "fan_PR": jexp(ln_fan), "hpc_PR": jexp(ln_hpc),
        "W_air": W2, "W_core": W25, "W_bypass": W16, "W_exhaust": W6A,
        "FAR_exhaust": far6A,
        "Tt2": Tt2, "Pt2": Pt2, "Tt13": T13, "Pt13": Pt13, "Tt16": T13, "Pt16": Pt16,
        "Tt3": T3, "Pt3": Pt3, "Pt4": Pt4, "Tt45": T45, "Pt45": Pt45, "Tt5": T5, "Pt5": Pt5,
        "Tt6A": Tt6A, "Pt6A": Pt6A,
        "T9": T8, "P9": P8, "V9": p.nozzle_Cv * V8, "Pt9": Pt9,
        "HPT_power": P_hpt, "LPT_power": P_lpt,
        "oil_heat": (1.0 - p.eta_mech_hp) * P_hpt + (1.0 - p.eta_mech_lp) * P_lpt,
        "S_gen_inlet": W2 * (s2 - s0),
        "S_gen_fan": W2 * (s13 - s2),
        "S_gen_hpc": W25 * (s3 - s13),
        "S_gen_combustor": W4 * s4 - W31 * s3 - Wf * fs["s_fuel"],
        "S_gen_hpt": W4 * (s45 - s4),
        "S_gen_lpt": W4 * (s5 - s45),
        "S_gen_bypass_duct": W16 * (s16 - s13),
        "S_gen_mixer": W6A * s6A - W4 * s5 - W16 * s16,
        "S_gen_nozzle": W6A * (s9 - s6A),
    }
    total = None
    for k in list(out):
        if k.startswith("S_gen_"):
            total = out[k] if total is None else total + out[k]
    out["S_gen_total"] = total
    # exhaust flow exergy against the local ambient (thermo-mechanical, pseudo-pure gas)
    ga = Gas(fs["T0"], far6A)
    out["exhaust_exergy"] = W6A * ((g6A.h - ga.h) - fs["T0"] * (s9 - _entropy(ga, fs["P0"])))
    return res, key, out, ok
