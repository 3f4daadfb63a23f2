"""The design point: sizing the engine from its cycle parameters.

:func:`design_turbofan` finds the fan pressure ratio that gives the design mixer
total-pressure ratio, then sizes the turbine flow capacities, mixer and nozzle areas and
the air flow for the rated thrust (:class:`TurbofanDesign`, cached per parameter set);
:func:`design_isentropic_efficiencies` converts the polytropic efficiencies at that point.
"""

import math
from dataclasses import dataclass
from functools import lru_cache

import numpy as np

from t2t_mdao.components.propulsion.turbofan.cycle import _burner_far, _freestream
from t2t_mdao.components.propulsion.turbofan.gas import R_AIR_TF, T_REF, Gas
from t2t_mdao.components.propulsion.turbofan.inner import (
    _Inner,
    _mixed_out,
    _T_from,
    _T_from_mach,
    _throat,
)
from t2t_mdao.components.propulsion.turbofan.jets import Jet, jexp, jlog, jsqrt
from t2t_mdao.components.propulsion.turbofan.parameters import (
    DEFAULT_PARAMETERS,
    TurbofanParameters,
)


@dataclass(frozen=True)
class TurbofanDesign:
    """The sized engine: fixed geometry and the design-point cycle.

    ``Gamma4``, ``Gamma45``: HPT and LPT entry flow capacities ``W sqrt(Tt)/Pt``
    (kg K^0.5/(s Pa)); ``A6``, ``A16``, ``A8``: core and bypass mixer-inlet areas and nozzle
    throat area (m**2); ``fan_PR``, ``hpc_PR``; ``W2`` design air flow (kg/s); ``fuel_flow``
    (kg/s), ``tsfc`` (kg/(N s)); ``x`` the design values of the off-design unknowns;
    ``stations`` the design station states (SI).
    """

    params: TurbofanParameters
    W2: float
    fan_PR: float
    hpc_PR: float
    Gamma4: float
    Gamma45: float
    A6: float
    A16: float
    A8: float
    fuel_flow: float
    tsfc: float
    mixer_ER: float
    x: tuple
    stations: dict


def _design_cycle(p, fan_PR, full):
    one = lambda v: Jet(np.atleast_1d(np.asarray(v, dtype=float)))  # noqa: E731
    u = dict(T_amb=one(p.design_T_amb), P_amb=one(p.design_P_amb),
             mach=one(p.design_mach), T_fuel=one(T_REF))
    fs = _freestream(u, p, {})
    g2, Pt2 = fs["g2"], fs["Pt2"]
    T13, _ = _T_from("phi", g2.phi + R_AIR_TF * math.log(fan_PR) / p.e_fan, None,
                         1.3 * fs["Tt0"].v)
    g13 = Gas(T13)
    hpc_PR = p.OPR / fan_PR
    T3, _ = _T_from("phi", g13.phi + R_AIR_TF * math.log(hpc_PR) / p.e_hpc, None, 2.0 * T13.v)
    g3 = Gas(T3)
    T4 = one(p.T4_max)
    far = _burner_far(g3, T4, fs["h_fuel"], p)
    g4 = Gas(T4, far)
    W25 = 1.0  # per kg/s of core air; scaled to the rated thrust below
    W4 = W25 * (1.0 + far)
    W2 = W25 * (1.0 + p.BPR)
    T45, _ = _T_from("h", g4.h - W25 * (g3.h - g13.h) / (p.eta_mech_hp * W4), far, 0.8 * T4.v)
    g45 = Gas(T45, far)
    T5, _ = _T_from("h", g45.h - W2 * (g13.h - g2.h) / (p.eta_mech_lp * W4), far, 0.8 * T45.v)
    g5 = Gas(T5, far)
    Pt13 = Pt2 * fan_PR
    Pt3 = Pt13 * hpc_PR
    Pt4 = Pt3 * (1.0 - p.burner_dPqP)
    Pt45 = Pt4 * jexp(-(g4.phi - g45.phi) / (p.e_hpt * g4.R))
    Pt5 = Pt45 * jexp(-(g45.phi - g5.phi) / (p.e_lpt * g4.R))
    Pt6 = Pt5 * (1.0 - p.core_duct_dPqP)
    Pt16 = Pt13 * (1.0 - p.bypass_dPqP)
    ER = float((Pt6 / Pt16).v[0])
    if not full:
        return ER
    # mixer: bypass static from the design Mach number, core static pressure matched to it
    W16 = p.BPR * W25
    T16s, _ = _T_from_mach(T13, g13, None, p.mach_mixer_bypass)
    g16s = Gas(T16s)
    P16s = Pt16 * jexp(-(g13.phi - g16s.phi) / R_AIR_TF)
    V16 = jsqrt(2.0 * (g13.h - g16s.h))
    A16 = W16 * R_AIR_TF * T16s / (P16s * V16)
    T6s, _ = _T_from("phi", g5.phi - g4.R * jlog(Pt6 / P16s), far, 0.97 * T5.v)
    g6s = Gas(T6s, far)
    V6 = jsqrt(2.0 * (g5.h - g6s.h))
    A6 = W4 * g4.R * T6s / (P16s * V6)
    W6A = W4 + W16
    far6A = far * W25 / (W25 + W16)
    Tt6A, _ = _T_from("h", (W4 * g5.h + W16 * g13.h) / W6A, far6A, 0.5 * (T5.v + T13.v))
    g6A = Gas(Tt6A, far6A)
    impulse = P16s * (A6 + A16) + W4 * V6 + W16 * V16
    T6As, _, _, Pt6A, okm = _mixed_out(_Inner((), {}), Tt6A, g6A, far6A, W6A, impulse, A6 + A16,
                                       0.97 * Tt6A.v)
    Pt7 = Pt6A * (1.0 - p.tailpipe_dPqP)
    T8, g8, P8, V8, ok8 = _throat(_Inner((), {}), Tt6A, g6A, Pt7, far6A, fs["P0"],
                                  p.nozzle_smoothing, 0.86 * Tt6A.v)
    if not (okm.all() and ok8.all()):
        raise ValueError("engine design point: mixer or nozzle has no subsonic solution")
    A8 = W6A * g8.R * T8 / (P8 * V8)
    Fn = p.nozzle_Cv * W6A * V8 + (P8 - fs["P0"]) * A8 - W2 * fs["V0"]
    k = p.thrust_design / float(np.real(Fn.v[0]))  # kg/s of core air for the rated thrust
    v = lambda j: float(np.real(np.atleast_1d(j.v if isinstance(j, Jet) else j)[0]))  # noqa
    st = {"Tt2": v(fs["Tt0"]), "Pt2": v(Pt2), "Tt13": v(T13), "Pt13": v(Pt13),
          "Tt3": v(T3), "Pt3": v(Pt3), "Tt4": p.T4_max, "Pt4": v(Pt4), "Tt45": v(T45),
          "Pt45": v(Pt45), "Tt5": v(T5), "Pt5": v(Pt5), "Tt6A": v(Tt6A), "Pt6A": v(Pt6A),
          "T8": v(T8), "P8": v(P8), "V8": v(V8), "FAR": v(far), "W25": k,
          "W2": v(W2) * k, "HPT_power": v(W4 * (g4.h - g45.h)) * k,
          "LPT_power": v(W4 * (g45.h - g5.h)) * k, "mixer_T6s": v(T6s),
          "mixer_T16s": v(T16s), "M6": v(V6) / math.sqrt(v(g6s.gamma() * g6s.R * T6s))}
    return TurbofanDesign(
        params=p, W2=v(W2) * k, fan_PR=fan_PR, hpc_PR=hpc_PR,
        Gamma4=v(W4 * jsqrt(T4) / Pt4) * k, Gamma45=v(W4 * jsqrt(T45) / Pt45) * k,
        A6=v(A6) * k, A16=v(A16) * k, A8=v(A8) * k, fuel_flow=v(far) * k,
        tsfc=v(far) * k / p.thrust_design, mixer_ER=ER,
        x=(math.log(v(T13)), math.log(v(T3)), math.log(v(T5)), math.log(p.BPR)), stations=st)


def design_isentropic_efficiencies(design):
    """Isentropic (adiabatic) efficiencies equivalent to the polytropic ones at the design
    point: ``{'fan', 'hpc', 'hpt', 'lpt'}`` (for peer tools such as pyCycle and reports)."""
    s = design.stations

    def gas(T, f=None):
        return Gas(Jet(np.atleast_1d(float(T))), None if f is None else Jet(np.atleast_1d(f)))

    def T_ideal(g_in, f, ln_pr):
        fuel = None if f is None else Jet(np.atleast_1d(f))
        T, _ = _T_from("phi", g_in.phi + g_in.R * ln_pr, fuel, g_in.T.v)
        return gas(float(np.real(T.v[0])), f)

    def comp(T_in, T_out, pr):
        gi, go = gas(T_in), gas(T_out)
        return float(((T_ideal(gi, None, math.log(pr)).h - gi.h) / (go.h - gi.h)).v[0])

    def turb(T_in, T_out, pr, f):
        gi, go = gas(T_in, f), gas(T_out, f)
        return float(((gi.h - go.h) / (gi.h - T_ideal(gi, f, -math.log(pr)).h)).v[0])

    f = s["FAR"]
    return {"fan": comp(s["Tt2"], s["Tt13"], design.fan_PR),
            "hpc": comp(s["Tt13"], s["Tt3"], design.hpc_PR),
            "hpt": turb(s["Tt4"], s["Tt45"], s["Pt4"] / s["Pt45"], f),
            "lpt": turb(s["Tt45"], s["Tt5"], s["Pt45"] / s["Pt5"], f)}


@lru_cache(maxsize=32)
def design_turbofan(params=DEFAULT_PARAMETERS):
    """Size the engine at its design point (:class:`TurbofanDesign`).

    The fan pressure ratio is found by bisection such that the mixer total-pressure ratio
    Pt6/Pt16 equals ``mixer_ER`` (the LPT, which drives the fan, then leaves the core stream
    at the right pressure to mix); the air flow is then scaled to the rated thrust.
    """
    p = params
    lo, hi = 1.1, min(8.0, p.OPR / 1.5)
    f_lo, f_hi = _design_cycle(p, lo, False) - p.mixer_ER, _design_cycle(p, hi, False) - p.mixer_ER
    if not np.isfinite(f_lo * f_hi) or f_lo * f_hi > 0:
        raise ValueError(f"engine design: no fan pressure ratio in [{lo}, {hi:.3g}] gives "
                         f"mixer_ER = {p.mixer_ER:g}; change BPR, OPR or T4_max")
    for _ in range(100):
        mid = 0.5 * (lo + hi)
        fm = _design_cycle(p, mid, False) - p.mixer_ER
        if (fm > 0) == (f_lo > 0):
            lo, f_lo = mid, fm
        else:
            hi = mid
        if hi - lo < 1e-14:
            break
    return _design_cycle(p, 0.5 * (lo + hi), True)
