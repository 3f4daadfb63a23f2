"""The 1-D solves of the cycle and its inner states.

:func:`_solve_1d` is a bracketed Newton solve per node whose root carries its gradient by
the implicit-function theorem; on it build the temperature inversions (``h``, ``phi``,
Mach number) and the inner states of the cycle (HPT exit, mixer-inlet statics, mixed-out
state, nozzle throat), with their monotone residuals. :class:`_Inner` solves each inner
state in place (cold start, 5 outer unknowns) or takes it from the unknowns of the flat
11-unknown Newton system and records its residual (warm start).
"""

import numpy as np

from t2t_mdao.components.propulsion.turbofan.gas import T_MAX_GAS, T_MIN_GAS, Gas
from t2t_mdao.components.propulsion.turbofan.jets import (
    Jet,
    _dmul,
    _re,
    hyperbolic_min,
    jexp,
    jlog,
    jsqrt,
)


def _solve_1d(resid, x0, lo, hi, increasing, params, tol=1e-12, maxiter=60):
    """Root of ``resid(x, *params)`` (Jets) in ``[lo, hi]`` per node, with its gradient.

    Bracketed Newton on the values (the bracket uses real parts; bisection where Newton
    leaves it), two plain Newton steps to carry complex-step perturbations, then the
    gradient ``dx = -(dr/dparams) / (dr/dx)`` (implicit-function theorem). ``resid`` must
    be monotone in ``x`` on the bracket. Returns ``(x Jet, converged mask)``.
    """
    pv = [p.const() if isinstance(p, Jet) else p for p in params]
    cplx = any(isinstance(p, Jet) and np.iscomplexobj(p.v) for p in params)
    lo = np.array(np.real(lo), dtype=float)
    hi = np.array(np.real(hi), dtype=float)
    x = np.array(x0, dtype=complex if cplx else float)
    if x.shape != lo.shape:
        x = np.broadcast_to(x, lo.shape).copy()
    one = np.ones((1,) + x.shape)
    xr = np.real(x)
    x = np.where((xr <= lo) | (xr >= hi) | ~np.isfinite(xr), 0.5 * (lo + hi), x)
    ok = np.zeros(x.shape, dtype=bool)
    with np.errstate(all="ignore"):
        for _ in range(maxiter):
            r = resid(Jet(x, one), *pv)
            rr = np.real(r.v)
            step = -r.v / r.d[0]
            xr = np.real(x)
            ok = np.abs(np.real(step)) <= tol * np.abs(xr)
            up = (rr < 0) if increasing else (rr > 0)  # the root lies above x
            lo = np.where(up, np.maximum(lo, xr), lo)
            hi = np.where(up, hi, np.minimum(hi, xr))
            xn = x + step
            xnr = np.real(xn)
            out = ((xnr < lo) | (xnr > hi) | ~np.isfinite(xnr)) & ~ok
            x = np.where(out, 0.5 * (lo + hi), xn)
            if ok.all():
                break
        if cplx:  # bisection steps drop the imaginary part: restore it by Newton steps
            for _ in range(2):
                r = resid(Jet(x, one), *pv)
                x = x - r.v / r.d[0]
            r = resid(Jet(x, one), *pv)
    rx = r.d[0]
    ok = ok & np.isfinite(np.real(x))
    if all(not isinstance(p, Jet) or p.d is None for p in params):
        return Jet(x), ok
    rj = resid(Jet(x), *params)
    return Jet(x, _dmul(rj.d, -1.0 / rx)), ok


def _T_from(prop, target, f, guess):
    """Temperature at which the gas property ``prop`` (``"h"``, the sensible enthalpy, or
    ``"phi"``, the entropy function) equals ``target`` (Jet)."""
    def r(T, value, ff):
        return getattr(Gas(T, ff), prop) - value
    shape = np.shape(target.v)
    return _solve_1d(r, guess, np.full(shape, T_MIN_GAS), np.full(shape, T_MAX_GAS), True,
                     (target, f))


def _T_from_mach(Tt, gt, f, M):
    """Static temperature at Mach number M (design-point sizing)."""
    def r(T, ht, ff):
        g = Gas(T, ff)
        return 2.0 * (ht - g.h) - M * M * g.cp * g.R * T / (g.cp - g.R)
    return _solve_1d(r, Tt.v / (1 + 0.2 * M * M), 0.5 * _re(Tt), _re(Tt), False, (gt.h, f))


def _sonic_estimate(Tt, gt):
    """Upper estimate of the sonic static temperature, 2 Tt / (gamma(Tt) + 1).

    c_p grows with T, so gamma at the (lower) sonic temperature is larger than at Tt and the
    true sonic temperature lies below this estimate: above it the flow is subsonic.
    """
    cp, R = _re(gt.cp), _re(gt.R)
    return _re(Tt) * 2.0 / (cp / (cp - R) + 1.0)


# Residuals of the inner states: each is monotone in its unknown on its bracket, solved by
# :func:`_solve_1d` from a cold start, or appended to the outer Newton system when warm.
_H_SCALE = 3.0e5     # J/kg
_V_SCALE = 1.0e3     # m/s


def _r_h(T, h, f):
    """Enthalpy inversion: (h(T) - h) / 3e5 (increasing)."""
    return (Gas(T, f).h - h) * (1.0 / _H_SCALE)


def _r_hpt(T, phi4, f, lnT4, R4, e_hpt, ln_g):
    """HPT exit with both NGVs choked: ln(Pt4/Pt45) polytropic = ln(G45/G4) + ln(T4/T45)/2
    (decreasing)."""
    g = Gas(T, f)
    return (phi4 - g.phi) / (e_hpt * R4) - ln_g - 0.5 * (lnT4 - jlog(T))


def _r_flux(T, ht, phit, f, lnq):
    """Subsonic static state carrying the mass flux q = W/(Pt A): ln(P V/(R T Pt)) - ln q
    (decreasing between the sonic point and Tt)."""
    g = Gas(T, f)
    return -(phit - g.phi) / g.R + 0.5 * jlog(2.0 * (ht - g.h)) - jlog(g.R * T) - lnq


def _r_impulse(T, ht, f, i_w):
    """Mixed-out state of a constant-area mixer: (R T/V + V - impulse/W)/1e3 (increasing
    between the sonic point and Tt; continuity and momentum with P = W R T/(V A))."""
    g = Gas(T, f)
    V = jsqrt(2.0 * (ht - g.h))
    return (g.R * T / V + V - i_w) * (1.0 / _V_SCALE)


def _r_throat(T, ht, phit, f, lnpr, eps):
    """Convergent-nozzle throat: smin(-ln M, ln(P/P0)) (both increasing with T): Mach 1 when
    the pressure ratio is supercritical, P = P0 otherwise, blended over eps."""
    g = Gas(T, f)
    a = 0.5 * jlog(g.cp * g.R * T / ((g.cp - g.R) * 2.0 * (ht - g.h)))
    b = lnpr - (phit - g.phi) / g.R
    return hyperbolic_min(a, b, eps)


#: Inner states, in the order of the outer unknowns 5.. of the warm (flat) Newton system.
INNER = ("T45", "T6s", "T16s", "Tt6A", "T6As", "T8")
_NX5 = 5
_NXF = _NX5 + len(INNER)


class _Inner:
    """Provides the inner states: solved in place (``x`` of length 5, cold start) or taken
    from the unknowns with their residual recorded (``x`` of length 11, warm start)."""

    def __init__(self, x, ctx):
        self.flat = len(x) == _NXF
        self.x, self.ctx = x, ctx
        self.res = {}

    def get(self, name, resid, params, guess, lo, hi, increasing):
        if not self.flat:
            T, ok = _solve_1d(resid, self.ctx.get(name, guess), lo, hi, increasing, params)
            self.ctx[name] = np.real(T.v)
            return T, ok
        T = jexp(self.x[_NX5 + INNER.index(name)])
        self.res[name] = resid(T, *params)
        Tr = np.real(T.v)
        return T, (Tr > lo) & (Tr < hi)

    def residuals(self):
        return [self.res[k] for k in INNER] if self.flat else []


def _static_from_flux(inner, name, Tt, gt, Pt, flux, f, guess):
    """Subsonic static temperature at which the mass flux P V/(R T) equals ``flux``.
    Infeasible where even the (near-)sonic flux is too small."""
    lnq = jlog(flux / Pt)
    lo = _sonic_estimate(Tt, gt)
    hi = _re(Tt) * (1.0 - 1e-9)
    fc = None if f is None else f.const()
    r_lo = _r_flux(Jet(lo + 0.0 * Tt.v), gt.h.const(), gt.phi.const(), fc, lnq.const())
    T, ok = inner.get(name, _r_flux, (gt.h, gt.phi, f, lnq), guess, lo, hi, False)
    return T, ok & (np.real(r_lo.v) > 0)


def _mixed_out(inner, Tt, gt, f, W, impulse, area, guess):
    """Subsonic mixed-out static state and total pressure of the constant-area mixer.
    Returns ``(T, gas, V, Pt, feasible)``."""
    i_w = impulse / W
    lo = _sonic_estimate(Tt, gt)
    hi = _re(Tt) * (1.0 - 1e-9)
    fc = None if f is None else f.const()
    r_lo = _r_impulse(Jet(lo + 0.0 * Tt.v), gt.h.const(), fc, i_w.const())
    T, ok = inner.get("T6As", _r_impulse, (gt.h, f, i_w), guess, lo, hi, True)
    g = Gas(T, f)
    V = jsqrt(2.0 * (gt.h - g.h))
    Pt = W * g.R * T / (V * area) * jexp((gt.phi - g.phi) / g.R)
    return T, g, V, Pt, ok & (np.real(r_lo.v) < 0)


def _throat(inner, Tt, gt, Pt, f, P0, eps, guess):
    """Static state at the throat of the convergent nozzle, choked or expanded to ambient.
    Returns ``(T, gas, P, V, feasible)``; infeasible where Pt <= P0 (no forward flow)."""
    lnpr = jlog(Pt / P0)
    lo = 0.6 * _re(Tt)
    hi = _re(Tt) * (1.0 - 1e-9)
    T, ok = inner.get("T8", _r_throat, (gt.h, gt.phi, f, lnpr, eps), guess, lo, hi, True)
    g = Gas(T, f)
    P = Pt * jexp(-(gt.phi - g.phi) / g.R)
    V = jsqrt(2.0 * (gt.h - g.h))
    return T, g, P, V, ok & (np.real(lnpr.v) > 1e-6)
