"""Film-coefficient correlations of the exchanger rating models (docs/model.md §7.6-§7.9).

Every correlation returns the Nusselt number ``Nu`` (based on the hydraulic diameter) and
its logarithmic derivatives ``d ln Nu / d ln x`` with respect to ``Re``, ``Pr``, ``alpha``,
``delta``, ``gamma`` and ``Dh_L = D_h / L``, so that film coefficients ``h = Nu k / D_h``
and their partials follow by the chain rule. All are smooth and complex-step safe.

Correlations
------------
``manglik_bergles`` (default of the transient model, the same as the sizing)
    ``Nu = j Re Pr**(1/3)`` with the Manglik & Bergles (1995) Colburn factor of
    :mod:`~t2t_mdao.components.hx.osf_correlations` (``St Pr**(2/3) = j``), valid laminar
    through turbulent.
``gnielinski`` (the original's choice, made smooth)
    * turbulent, Re 2,300-5e4, Pr 0.2-2,000 (Gnielinski 1976):
      ``Nu1 = (f/2)(Re - 1000) Pr / (1 + 12.7 sqrt(f/2)(Pr**(2/3) - 1))`` with the
      smooth-tube Fanning factor of Filonenko/Petukhov, ``f = (1.58 ln Re - 3.28)**-2``
      (the pairing Gnielinski used);
    * Re 1e4-5e5, Pr 0.5-1.5: ``Nu2 = 0.0214 (Re**0.8 - 100) Pr**0.4``;
    * Re 3e3-1e6, Pr 1.5-500: ``Nu3 = 0.012 (Re**0.87 - 280) Pr**0.4``;
    each multiplied by the developing-flow factor ``1 + (D_h/L)**(2/3)``.
    Blend: ``Nu2`` and ``Nu3`` are joined by a logistic weight in ``ln Pr`` centred on
    Pr = 1.5 (width 0.1 in ln Pr); that high-Re form is joined to ``Nu1`` by a logistic
    weight in ``ln Re`` centred on Re = 2.2e4 (the geometric mean of the overlap 1e4-5e4,
    width 0.25 in ln Re, so the switch is done within the overlap). ``Re - 1000`` is
    replaced by a softplus (width 100) so that ``Nu1`` stays positive and vanishes smoothly
    below Re 1,000, and ``Nu2``/``Nu3`` are evaluated at a softplus-floored Re >= 5,000
    (where their weight is below 1e-3). Laminar floor: Churchill-Usagi combination
    ``Nu = (Nu_lam**6 + Nu_turb**6)**(1/6)`` with the fully developed laminar Nusselt
    number of a rectangular duct at constant wall temperature (Shah & London 1978,
    ``Nu_T = 7.541 (1 - 2.610 a + 4.970 a**2 - 5.119 a**3 + 2.702 a**4 - 0.548 a**5)``)
    at the channel aspect ratio ``a = alpha (1 + alpha**8)**(-1/8)`` (``alpha = s/h``,
    smoothly capped at 1).
``dittus_boelter`` (the original lumped model, docs/model.md §7.9)
    ``Nu = 0.023 Re**0.8 Pr**n``, ``n = 0.4`` for the fluid being heated, ``0.3`` cooled.
"""

import numpy as np

from t2t_mdao.components.hx.osf_correlations import MB_J, blended_power_law
from t2t_mdao.components.hx.thermo import resolve_fluid
from t2t_mdao.components.smooth import sigmoid, softplus

CORRELATIONS = ("manglik_bergles", "gnielinski")
LOG_VARS = ("Re", "Pr", "alpha", "delta", "gamma", "Dh_L")

# Gnielinski blend constants (see the module docstring)
_RE_SHIFT, _RE_SHIFT_W = 1000.0, 100.0
_RE_HI_FLOOR, _RE_HI_W = 5000.0, 500.0
_RE_MID, _RE_MID_W = 2.2e4, 0.25
_PR_MID, _PR_MID_W = 1.5, 0.1
_CU_EXP = 6.0
_SL_COEFFS = (1.0, -2.610, 4.970, -5.119, 2.702, -0.548)


def side_properties(fluids, T, P=None, names=("cp", "mu", "k")):
    """Properties of both streams at temperatures ``T`` of shape ``(..., n_sides)``.

    Returns
    -------
    dict
        ``{name: (value, d value/dT, d value/dP)}``, each of the shape of ``T``.
    """
    fluids = [resolve_fluid(f) for f in fluids]
    shape = np.shape(T)
    out = {}
    for name in names:
        val = np.empty(shape, dtype=np.result_type(T, float))
        dT = np.empty_like(val)
        dP = np.zeros_like(val)
        for x, fl in enumerate(fluids):
            args = (T[..., x],) if P is None else (T[..., x], P[..., x])
            v, d, p = getattr(fl, name)(*args)
            val[..., x], dT[..., x], dP[..., x] = v, d, p
        out[name] = (val, dT, dP)
    return out


def manglik_bergles_nusselt(Re, Pr, alpha, delta, gamma):
    """``Nu = j Re Pr**(1/3)`` from the Manglik-Bergles Colburn factor (``j`` only: the
    exchanger models' cell-by-cell heat transfer calls this at every cell, and their
    pressure drop evaluates the friction factor on its own)."""
    log_x = [np.log(Re), np.log(alpha), np.log(delta), np.log(gamma)]
    j, dlnj = blended_power_law(log_x, MB_J)
    Nu = j * Re * Pr ** (1.0 / 3.0)
    zero = 0.0 * Re
    dlog = {"Re": 1.0 + dlnj[0], "Pr": 1.0 / 3.0 + zero, "alpha": dlnj[1] + zero,
            "delta": dlnj[2] + zero, "gamma": dlnj[3] + zero, "Dh_L": zero}
    return Nu, dlog


def laminar_nusselt_rectangular(alpha):
    """Fully developed laminar ``Nu_T`` of a rectangular duct (Shah & London 1978).

    Returns ``Nu`` and ``d ln Nu / d ln alpha``; the aspect ratio is ``alpha`` smoothly
    capped at 1 (``a = alpha (1 + alpha**8)**(-1/8)``).
    """
    a8 = alpha**8
    a = alpha * (1.0 + a8) ** (-0.125)
    dlna = 1.0 / (1.0 + a8)
    poly = np.zeros_like(a)
    dpoly = np.zeros_like(a)
    for c in _SL_COEFFS[::-1]:
        dpoly = dpoly * a + poly
        poly = poly * a + c
    return 7.541 * poly, a * dpoly / poly * dlna


def gnielinski_nusselt(Re, Pr, alpha, Dh_L):
    """Smooth Gnielinski blend with a laminar floor (module docstring)."""
    lnRe, lnPr = np.log(Re), np.log(Pr)
    # --- Nu1: Gnielinski with the Filonenko/Petukhov smooth-tube friction factor
    r, dr = softplus(Re - _RE_SHIFT, _RE_SHIFT_W)  # smooth (Re - 1000)+
    Re_c = _RE_SHIFT + r
    dlnRec = Re * dr / Re_c  # d ln Re_c / d ln Re
    dlnr = Re * dr / r
    den_f = 1.58 * np.log(Re_c) - 3.28
    F = 0.5 / den_f**2  # f/2
    dlnF = -2.0 * 1.58 / den_f * dlnRec
    sF = np.sqrt(F)
    g = Pr ** (2.0 / 3.0) - 1.0
    D = 1.0 + 12.7 * sF * g
    Nu1 = F * r * Pr / D
    n1_Re = dlnF * (1.0 - 0.5 * 12.7 * sF * g / D) + dlnr
    n1_Pr = 1.0 - 12.7 * sF * (2.0 / 3.0) * Pr ** (2.0 / 3.0) / D
    # --- Nu2 (gases) and Nu3 (liquids) at Re floored smoothly at 5,000
    rh, drh = softplus(Re - _RE_HI_FLOOR, _RE_HI_W)
    Re_h = _RE_HI_FLOOR + rh
    dlnReh = Re * drh / Re_h
    p2, p3 = Re_h**0.8, Re_h**0.87
    Nu2 = 0.0214 * (p2 - 100.0) * Pr**0.4
    Nu3 = 0.012 * (p3 - 280.0) * Pr**0.4
    n2_Re = 0.8 * p2 / (p2 - 100.0) * dlnReh
    n3_Re = 0.87 * p3 / (p3 - 280.0) * dlnReh
    w_pr = sigmoid((lnPr - np.log(_PR_MID)) / _PR_MID_W)
    dw_pr = w_pr * (1.0 - w_pr) / _PR_MID_W
    Nu23 = (1.0 - w_pr) * Nu2 + w_pr * Nu3
    d23_Re = (1.0 - w_pr) * Nu2 * n2_Re + w_pr * Nu3 * n3_Re  # d Nu23 / d ln Re
    d23_Pr = 0.4 * Nu23 + (Nu3 - Nu2) * dw_pr
    # --- Reynolds blend
    w_re = sigmoid((lnRe - np.log(_RE_MID)) / _RE_MID_W)
    dw_re = w_re * (1.0 - w_re) / _RE_MID_W
    Nut0 = (1.0 - w_re) * Nu1 + w_re * Nu23
    dt_Re = (1.0 - w_re) * Nu1 * n1_Re + w_re * d23_Re + (Nu23 - Nu1) * dw_re
    dt_Pr = (1.0 - w_re) * Nu1 * n1_Pr + w_re * d23_Pr
    dev_p = Dh_L ** (2.0 / 3.0)
    dev = 1.0 + dev_p
    Nut = Nut0 * dev
    # --- laminar floor (Churchill-Usagi)
    Nul, nl_alpha = laminar_nusselt_rectangular(alpha)
    m = _CU_EXP
    # weights in logs to stay finite for any magnitudes
    lam_m, tur_m = Nul**m, Nut**m
    Nu = (lam_m + tur_m) ** (1.0 / m)
    wl = lam_m / (lam_m + tur_m)
    wt = 1.0 - wl
    zero = 0.0 * Nu
    dlog = {"Re": wt * dt_Re / Nut0, "Pr": wt * dt_Pr / Nut0, "alpha": wl * nl_alpha,
            "delta": zero, "gamma": zero, "Dh_L": wt * (2.0 / 3.0) * dev_p / dev}
    return Nu, dlog


def dittus_boelter_nusselt(Re, Pr, n):
    """``Nu = 0.023 Re**0.8 Pr**n`` and its log-derivatives (``n`` per side)."""
    Nu = 0.023 * Re**0.8 * Pr**n
    zero = 0.0 * Nu
    return Nu, {"Re": 0.8 + zero, "Pr": n + zero, "alpha": zero, "delta": zero,
                "gamma": zero, "Dh_L": zero}


def nusselt(correlation, Re, Pr, alpha, delta, gamma, Dh_L):
    """Dispatch to the named OSF correlation (``'manglik_bergles'`` or ``'gnielinski'``)."""
    if correlation == "manglik_bergles":
        return manglik_bergles_nusselt(Re, Pr, alpha, delta, gamma)
    if correlation == "gnielinski":
        return gnielinski_nusselt(Re, Pr, alpha, Dh_L)
    raise ValueError(f"correlation '{correlation}' is unknown; allowed: {', '.join(CORRELATIONS)}")


def film_coefficient(correlation, fluids, T, mdot, A_c, D_h, alpha, delta, gamma, L=1.0):
    """Film coefficient ``h = Nu k / D_h`` of both streams at fluid temperatures ``T``.

    Parameters
    ----------
    correlation : str
        ``'manglik_bergles'`` or ``'gnielinski'``.
    fluids : sequence of 2 fluids (names or Fluid instances)
    T, mdot : arrays of shape (..., 2)
        Temperature at which the properties are evaluated (K) and mass flow (kg/s).
    A_c, D_h, alpha, delta, gamma : arrays of shape (2,)
    L : float
        Flow length, m (Gnielinski's developing-flow factor only).

    Returns
    -------
    h : array (..., 2), W/(m**2 K)
    Re : array (..., 2)
    dlnh : dict
        ``'T'``: d ln h / dT (1/K); ``'mdot'``, ``'A_c'``, ``'D_h'``, ``'alpha'``,
        ``'delta'``, ``'gamma'``, ``'L'``: d ln h / d ln(input).
    """
    props = side_properties(fluids, T)
    cp, dcp, _ = props["cp"]
    mu, dmu, _ = props["mu"]
    k, dk, _ = props["k"]
    Re = mdot * D_h / (A_c * mu)
    Pr = cp * mu / k
    Nu, nl = nusselt(correlation, Re, Pr, alpha, delta, gamma, D_h / L)
    h = Nu * k / D_h
    dlnh = {
        "T": (nl["Pr"] - nl["Re"]) * dmu / mu + (1.0 - nl["Pr"]) * dk / k + nl["Pr"] * dcp / cp,
        "mdot": nl["Re"], "A_c": -nl["Re"], "D_h": nl["Re"] + nl["Dh_L"] - 1.0,
        "L": -nl["Dh_L"], "alpha": nl["alpha"], "delta": nl["delta"], "gamma": nl["gamma"],
    }
    return h, Re, dlnh
