"""Off-design solves: all nodes' operating points by one batched Newton method.

:class:`_Batch` stacks the maximum-thrust, idle and delivered points of every node and adds
the fifth (throttle) condition to the cycle residuals; :func:`_newton` is the damped,
per-point backtracking Newton method, :func:`_solve_cold` the robust nested path and
:func:`_solve_batch` the warm flat path with the cold one as fallback; :func:`_ift` gives
the input derivatives by the implicit-function theorem. :func:`evaluate_turbofan` is the
entry point; a failure raises :class:`TurbofanAnalysisError`.
"""

import math

import numpy as np
import openmdao.api as om

from t2t_mdao.components.propulsion.turbofan.cycle import _cycle, _freestream
from t2t_mdao.components.propulsion.turbofan.design import design_turbofan
from t2t_mdao.components.propulsion.turbofan.gas import R_AIR_TF
from t2t_mdao.components.propulsion.turbofan.inner import _NXF, INNER
from t2t_mdao.components.propulsion.turbofan.jets import Jet, hyperbolic_max, hyperbolic_min
from t2t_mdao.components.propulsion.turbofan.variables import _IREQ, INPUT_NAMES, INPUTS


class TurbofanAnalysisError(om.AnalysisError):
    """The engine model could not be evaluated (no converged or no physical solution)."""


def _check_inputs(u):
    # P_offtake may be negative (shaft power supplied, a motoring starter-generator): the
    # cycle is defined for it, and a Newton iterate of a coupled model may pass there
    checks = (("T_amb", 180.0, 340.0), ("P_amb", 1.0e3, 1.2e5), ("mach", 0.0, 0.95),
              ("W_bleed_fan", 0.0, None), ("W_bleed_hpc", 0.0, None),
              ("P_offtake", -1.0e7, None), ("T_fuel", 220.0, 420.0))
    for name, lo, hi in checks:
        v = np.real(u[name])
        bad = ~np.isfinite(v) | (v < lo) | ((v > hi) if hi is not None else False)
        if np.any(bad):
            i = int(np.flatnonzero(bad)[0])
            rng = f"[{lo:g}, {hi:g}]" if hi is not None else f">= {lo:g}"
            raise TurbofanAnalysisError(
                f"turbofan input {name} = {v[i]:.6g} at node {i} is outside the model's "
                f"range {rng}")
    if not np.all(np.isfinite(np.real(u["thrust_req"]))):
        raise TurbofanAnalysisError("turbofan input thrust_req is not finite")


def _seed_jets(vals, offset, nv):
    out = []
    for i, v in enumerate(vals):
        d = np.zeros((nv,) + v.shape, dtype=v.dtype)
        d[offset + i] = 1.0
        out.append(Jet(v, d))
    return out


class _Batch:
    """Operating points solved together: per point the matching unknowns and a fifth
    condition, ``mode`` 0: T4 = T4_max; 1: HPC PR = hpc_PR_idle; 2: thrust requirement.

    For mode 2 the fifth residual is ``smax(smin(A, 10 C), 10 B)`` with
    ``A = (F - F_req)/F_design``, ``B = ln(T4/T4_max)``, ``C = ln(PR/PR_idle)`` (all rising
    with throttle): its root is the requirement clipped between idle and maximum.
    With 5 unknowns the inner states are solved in place (robust cold start); with 11 they
    are unknowns of the same Newton system (fast warm start).
    """

    def __init__(self, u, mode, p, dz):
        self.u, self.mode, self.p, self.dz = u, mode, p, dz
        self.m = [(mode == k).astype(float) for k in range(3)]
        self.ctx = {}
        self.uj = {k: Jet(v) for k, v in u.items()}
        self.fs = _freestream(self.uj, p, self.ctx)
        self.eps = p.thrust_smoothing / p.thrust_design

    def _fifth(self, x4, key, F_req):
        p = self.p
        B = x4 - math.log(p.T4_max)
        C = key["ln_hpc"] - math.log(p.hpc_PR_idle)
        A = (key["Fn"] - F_req) / p.thrust_design
        # B and C weighted 10x so that, away from the limits, the smooth clip moves the
        # matched thrust by less than eps^2 F_design / (40 |B|) (< 0.05 N at 95 % throttle)
        G = hyperbolic_max(hyperbolic_min(A, 10.0 * C, self.eps), 10.0 * B, self.eps)
        # idle, or the maximum point where holding the idle HPC pressure ratio would need
        # more than T4_max (large offtake at high altitude)
        I = hyperbolic_max(10.0 * C, 10.0 * B, self.eps)
        return self.m[0] * B + self.m[1] * I + self.m[2] * G

    def evaluate(self, x):
        """Residuals (nx, N), Jacobian (N, nx, nx) and feasibility at the unknowns x."""
        nx = x.shape[0]
        xj = _seed_jets(list(x), 0, nx)
        res, key, _, ok = _cycle(xj, self.fs, self.uj, self.p, self.dz, self.ctx)
        res.insert(4, self._fifth(xj[4], key, self.uj["thrust_req"]))
        R = np.array([r.v for r in res])
        J = np.moveaxis(np.array([r.d for r in res]), -1, 0)
        return R, J, ok

    def take(self, idx):
        """The sub-batch of the points ``idx`` (inner-state guesses carried over)."""
        sub = _Batch.__new__(_Batch)
        sub.u = {k: v[idx] for k, v in self.u.items()}
        sub.mode, sub.p, sub.dz, sub.eps = self.mode[idx], self.p, self.dz, self.eps
        sub.m = [m[idx] for m in self.m]
        sub.ctx = {k: v[idx] for k, v in self.ctx.items()}
        sub.uj = {k: Jet(v) for k, v in sub.u.items()}
        sub.fs = _freestream(sub.uj, self.p, sub.ctx)
        return sub

    def final(self, x, outputs=True):
        """Residual and output Jets with gradients over (unknowns, inputs)."""
        nx = x.shape[0]
        nv = nx + len(INPUT_NAMES)
        uj = dict(zip(INPUT_NAMES, _seed_jets([self.u[k] for k in INPUT_NAMES], nx, nv)))
        ctx = dict(self.ctx)
        fs = _freestream(uj, self.p, ctx)
        xj = _seed_jets(list(x), 0, nv)
        res, key, out, ok = _cycle(xj, fs, uj, self.p, self.dz, ctx, outputs=outputs)
        res.insert(4, self._fifth(xj[4], key, uj["thrust_req"]))
        out = out or {}
        out["Fn"] = key["Fn"]
        return res, out, ok

    def flat_x(self, x5):
        """Unknowns of the flat system from a converged cold solve (inner states in ctx)."""
        return np.vstack([x5] + [np.log(self.ctx[k])[None] for k in INNER])


def _newton(batch, x0, tol=1e-10, maxiter=40, step_max=0.4):
    """Damped Newton with per-point backtracking, iterating only on the points not yet
    converged. Returns ``(x, converged mask)``; ``batch.ctx`` is left at the solution."""
    x = np.array(x0, dtype=np.result_type(x0, *batch.u.values(), float))
    n = x.shape[1]
    conv = np.zeros(n, dtype=bool)
    act = np.arange(n)          # points of the working batch b
    b = batch
    xa = x
    R, J, ok = b.evaluate(xa)
    for _ in range(maxiter + 1):
        nrm = np.where(ok, np.sqrt(np.sum(np.abs(R) ** 2, axis=0)), np.inf)
        ca = ok & (np.max(np.abs(R), axis=0) < tol)
        if np.iscomplexobj(xa) and ca.any():
            # one more Newton step carries complex-step perturbations to full accuracy
            with np.errstate(all="ignore"):
                dxc = -np.linalg.solve(J[ca], R[:, ca].T[..., None])[..., 0].T
            xa[:, ca] = xa[:, ca] + np.where(np.isfinite(dxc), dxc, 0.0)
        x[:, act] = xa
        conv[act[ca]] = True
        for k, v in b.ctx.items():  # keep the inner states of converged points
            batch.ctx.setdefault(k, np.array(v if b is batch else np.zeros(n, v.dtype)))
            if b is not batch:
                batch.ctx[k][act] = v
        if ca.all() or _ == maxiter:
            break
        if ca.any():
            keep = np.flatnonzero(~ca)
            act, xa = act[keep], xa[:, keep]
            R, J, ok, nrm = R[:, keep], J[keep], ok[keep], nrm[keep]
            b = b.take(keep)
        with np.errstate(all="ignore"):
            try:
                dx = -np.linalg.solve(J, R.T[..., None])[..., 0].T
            except np.linalg.LinAlgError:
                dx = np.full_like(xa, np.nan)
        finite = np.all(np.isfinite(dx), axis=0) & ok
        dx[:, ~finite] = 0.0
        big = np.max(np.abs(np.real(dx)), axis=0)
        lam = np.where(finite, np.minimum(1.0, step_max / np.maximum(big, 1e-300)), 0.0)
        xt = xa + lam * dx
        for _ls in range(16):
            Rt, Jt, okt = b.evaluate(xt)
            nrm_t = np.where(okt, np.sqrt(np.sum(np.abs(Rt) ** 2, axis=0)), np.inf)
            bad = finite & ~(nrm_t <= (1.0 - 1e-4 * lam) * nrm)
            if not bad.any():
                break
            lam[bad] *= 0.5
            xt[:, bad] = xa[:, bad] + lam[bad] * dx[:, bad]
        stuck = bad | ~finite
        if stuck.all():
            break
        if stuck.any():  # points whose line search failed stay put
            xa = np.where(stuck, xa, xt)
            R, J, ok = b.evaluate(xa)
        else:
            xa, R, J, ok = xt, Rt, Jt, okt
    return x, conv


def _cold_guess(u, mode, dz):
    """Starting point from the design point scaled with the corrected T4 (Mattingly)."""
    s, p = dz.stations, dz.params
    T0, M = np.real(u["T_amb"]), np.real(u["mach"])
    Tt2 = T0 * (1.0 + 0.2 * M ** 2)
    th = p.T4_max / s["Tt2"]
    # idle: the corrected T4 at which the HPC pressure ratio falls to hpc_PR_idle
    tau_c = s["Tt3"] / s["Tt13"]
    tau_idle = p.hpc_PR_idle ** (R_AIR_TF / (p.e_hpc * 1020.0))
    r_idle = (tau_idle - 1.0) / (tau_c - 1.0)
    T4_idle = np.clip(r_idle * th * Tt2, 0.3 * p.T4_max, 0.9 * p.T4_max)
    Pt2 = np.real(u["P_amb"]) * (1.0 + 0.2 * M ** 2) ** 3.5
    F_max = p.thrust_design * Pt2 / s["Pt2"] * (1.0 - 0.35 * M)
    frac = np.clip(np.real(u["thrust_req"]) / F_max, 0.05, 1.0)
    T4 = np.where(mode == 0, p.T4_max, np.where(mode == 1, T4_idle,
                                               T4_idle + frac * (p.T4_max - T4_idle)))
    T4 = np.minimum(T4, p.T4_max)
    r4 = (T4 / Tt2) / th
    T13 = Tt2 * (1.0 + (s["Tt13"] / s["Tt2"] - 1.0) * r4)
    T3 = T13 * (1.0 + (tau_c - 1.0) * r4)
    T5 = T4 * s["Tt5"] / s["Tt4"]
    bpr = p.BPR / np.sqrt(r4)
    return np.log(np.array([T13, T3, T5, bpr, T4]))


def _solve_cold(batch, idx, maxiter, tol):
    """Robust path for the points ``idx``: nested Newton (5 unknowns, inner states solved in
    place) from the design-scaled guess, then the flat system's unknowns."""
    sub = _Batch({k: v[idx] for k, v in batch.u.items()}, batch.mode[idx], batch.p, batch.dz)
    x5, conv = _newton(sub, _cold_guess(sub.u, sub.mode, sub.dz), tol, maxiter)
    if not conv.all():
        # second chance from the maximum-thrust guess (a low-power guess may have no
        # physical cycle when much power or bleed is taken)
        bad = np.flatnonzero(~conv)
        sb = sub.take(bad)
        xb, cb = _newton(sb, _cold_guess(sb.u, np.zeros_like(sb.mode), sb.dz), tol, maxiter)
        x5[:, bad] = xb
        conv[bad] = cb
        for k, v in sb.ctx.items():
            sub.ctx[k][bad] = v
    sub.evaluate(x5)  # refresh the inner states at the solution
    return sub.flat_x(np.real(x5)), conv


def _solve_batch(batch, x_warm, maxiter, tol):
    """Flat Newton from the warm start; points that fail go through the cold path."""
    n = batch.mode.size
    if x_warm is not None and x_warm.shape == (_NXF, n):
        x, conv = _newton(batch, x_warm.astype(np.result_type(x_warm, batch.u["T_amb"])),
                          tol, maxiter)
        if conv.all():
            return x
        x = np.array(x)
        todo = np.flatnonzero(~conv)
    else:
        x = np.zeros((_NXF, n), dtype=np.result_type(batch.u["T_amb"], float))
        todo = np.arange(n)
    xc, convc = _solve_cold(batch, todo, maxiter, tol)
    x[:, todo] = xc
    bad = todo[~convc]
    if bad.size == 0:
        batch.ctx.clear()
        x, conv = _newton(batch, x, tol, maxiter)
        bad = np.flatnonzero(~conv)
    if bad.size:
        i = int(bad[0])
        u = {k: float(np.real(v[i])) for k, v in batch.u.items()}
        what = ("maximum thrust", "idle", "thrust matching")[int(batch.mode[i])]
        raise TurbofanAnalysisError(
            f"turbofan cycle ({what}) did not converge at {bad.size} of {n} points (no "
            f"physical operating point, e.g. more bleed or offtake than the engine can give "
            f"at this flight condition, or a numerical failure); "
            f"first: T_amb={u['T_amb']:.6g} K, P_amb={u['P_amb']:.6g} Pa, "
            f"mach={u['mach']:.4g}, thrust_req={u['thrust_req']:.6g} N, "
            f"W_bleed_fan={u['W_bleed_fan']:.4g} kg/s, W_bleed_hpc={u['W_bleed_hpc']:.4g} kg/s, "
            f"P_offtake={u['P_offtake']:.6g} W, T_fuel={u['T_fuel']:.5g} K")
    return x


def _ift(res, outs, nx, cols=None):
    """Input gradients of outputs from the implicit-function theorem.

    ``res``: residual Jets (gradient rows: nx unknowns, then the inputs); ``outs``: output
    Jets; ``cols``: the points to return (default all). ``dY/du = dY/du|_x - dY/dx
    J_x^-1 dR/du``. Returns ``{name: (n_inputs, n_points)}``.
    """
    Rd = np.array([r.d for r in res])               # (nx, nv, N)
    if cols is not None:
        Rd = Rd[..., cols]
    Jx = np.moveaxis(Rd[:, :nx], -1, 0)             # (N, nx, nx)
    Ju = np.moveaxis(Rd[:, nx:], -1, 0)             # (N, nx, nu)
    S = np.moveaxis(np.linalg.solve(Jx, Ju), 0, -1)  # (nx, nu, N): dx/du = -S
    out = {}
    for k, y in outs.items():
        d = y.d if cols is None else y.d[..., cols]
        out[k] = d[nx:] - np.einsum("xn,xun->un", d[:nx], S)
    return out, S


def evaluate_turbofan(inputs, design=None, derivatives=True, warm=None, maxiter=40, tol=1e-10,
                      limits=True):
    """Evaluate one engine at every node: maximum, idle and delivered operating points.

    Parameters
    ----------
    inputs : dict
        ``{name: array (nn,)}`` for the names of :data:`INPUTS` (missing ones take their
        defaults). Values may be complex (complex step).
    design : TurbofanDesign, optional
        The sized engine (default: ``design_turbofan()``).
    derivatives : bool
        Also return the partial derivatives of every output with respect to every input.
    warm : dict, optional
        State kept between calls (solutions used as starting points, and the maximum/idle
        points, reused when only ``thrust_req`` changed); updated in place.
    limits : bool
        Solve the maximum-thrust and idle points too (outputs ``thrust_max``,
        ``thrust_idle``, ``throttle``, ``thrust_excess``). Without them (about three times
        faster) the delivered point is the same, and ``thrust_shortfall`` is the smooth
        ``max(thrust_req - thrust, 0)`` of width ``thrust_smoothing / 50`` (within 0.5 N of
        zero when the requirement is met).

    Returns
    -------
    values : dict ``{output: (nn,) array}`` (per engine);
    partials : dict ``{output: (n_inputs, nn) array}`` in :data:`INPUT_NAMES` order, or None.

    Raises
    ------
    TurbofanAnalysisError
        Inputs outside the model's range, or a cycle that does not converge.
    """
    dz = design or design_turbofan()
    p = dz.params
    nn = max(int(np.size(np.asarray(v))) for v in inputs.values()) if inputs else 1
    cplx = any(np.iscomplexobj(np.asarray(v)) for v in inputs.values())
    dt = complex if cplx else float
    u = {}
    for name, _, default, _ in INPUTS:
        v = np.asarray(inputs.get(name, default), dtype=dt).reshape(-1)
        u[name] = np.broadcast_to(v, (nn,)).copy()
    _check_inputs(u)
    warm = {} if warm is None else warm
    # The maximum and idle points do not depend on thrust_req: they are reused when nothing
    # else changed (the usual case inside a Newton solve of the mission). Starting points
    # are the previous solution plus its first-order change with the inputs.
    others = [k for k in INPUT_NAMES if k != "thrust_req"]
    wkey = nn if limits else ("delivered", nn)
    prev = warm.get(wkey)
    reuse = (limits and not cplx and prev is not None and (prev["derivs"] or not derivatives)
             and all(np.array_equal(prev["u"][k], u[k]) for k in others))
    blocks = (2,) if reuse or not limits else (0, 1, 2)
    mode = np.repeat(np.array(blocks), nn)
    ub = {k: np.tile(v, len(blocks)) for k, v in u.items()}
    batch = _Batch(ub, mode, p, dz)
    xw = None
    if prev is not None:
        cols = np.concatenate([np.arange(b * nn, (b + 1) * nn) for b in blocks]) if limits \
            else np.arange(nn)
        xw = prev["x"][:, cols]
        if prev["S"] is not None:
            du = np.array([np.tile(np.real(u[k]) - prev["u"][k], len(blocks))
                           for k in INPUT_NAMES])
            xw = xw - np.einsum("xun,un->xn", prev["S"][..., cols], du)
    x = _solve_batch(batch, xw, maxiter, tol)
    # final evaluations with input gradients: thrust only at the limits, everything else
    # at the delivered points
    nb = len(blocks)
    idx_d = np.arange((nb - 1) * nn, nb * nn)
    bd = batch.take(idx_d) if nb > 1 else batch
    res, out, ok = bd.final(x[:, idx_d])
    dY, S_d = _ift(res, out, x.shape[0]) if derivatives else ({}, None)
    if not limits:
        Fmax = Fidle = None
        x_all, S_all = np.real(x), S_d
    elif reuse:
        Fmax, Fidle = prev["Fmax"], prev["Fidle"]
        x_all = np.hstack([prev["x"][:, :2 * nn], np.real(x)])
        S_all = None if S_d is None else np.concatenate([prev["S"][..., :2 * nn], S_d], -1)
    else:
        idx_l = np.arange(2 * nn)
        bl = batch.take(idx_l)
        res_l, out_l, ok_l = bl.final(x[:, idx_l], outputs=False)
        ok = np.concatenate([ok_l, ok])
        dF, S_l = _ift(res_l, out_l, x.shape[0]) if derivatives else ({}, None)
        dF = dF.get("Fn")
        Fmax = Jet(out_l["Fn"].v[:nn], dF[:, :nn] if derivatives else None)
        Fidle = Jet(out_l["Fn"].v[nn:], dF[:, nn:] if derivatives else None)
        x_all = np.real(x)
        S_all = None if S_d is None else np.concatenate([S_l, S_d], -1)
    if not ok.all():
        raise TurbofanAnalysisError("turbofan: the converged state left the model's range")
    if not cplx:
        warm[wkey] = dict(u={k: np.real(u[k]).copy() for k in INPUT_NAMES}, x=x_all.copy(),
                        S=None if S_all is None else np.real(S_all), Fmax=Fmax, Fidle=Fidle,
                        derivs=derivatives)
    res_j = {k: Jet(v.v, dY.get(k)) for k, v in out.items()}
    F = res_j.pop("Fn")
    dreq = None
    if derivatives:
        dreq = np.zeros((len(INPUT_NAMES), nn), dtype=dt)
        dreq[_IREQ] = 1.0
    Freq = Jet(u["thrust_req"], dreq)
    w = p.thrust_smoothing
    Wf = res_j["fuel_flow"]
    zero = 0.0 * F.v
    res_j.update(thrust=F, TSFC=Wf * F / (F * F + p.tsfc_floor ** 2))
    if limits:
        res_j.update(
            thrust_max=Fmax, thrust_idle=Fidle,
            thrust_shortfall=hyperbolic_max(Freq - Fmax, zero, w),
            thrust_excess=hyperbolic_max(Fidle - Freq, zero, w),
            throttle=(F - Fidle) / (Fmax - Fidle))
    else:
        res_j["thrust_shortfall"] = hyperbolic_max(Freq - F, zero, w / 50.0)
    values = {k: np.asarray(v.v) for k, v in res_j.items()}
    if not derivatives:
        return values, None
    return values, {k: v.d for k, v in res_j.items()}
