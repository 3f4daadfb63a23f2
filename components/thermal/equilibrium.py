"""Steady-state (equilibrium) initial values of the thermal states.

Gauss-Lobatto collocation does not damp fast modes (docs/numerics.md section 3), so every
state must start at a consistent value. :func:`solve_equilibrium` finds the values of chosen
states at which their rates vanish, for whatever model holds them (the APTMS/FTMS groups
with the real or a stand-in exchanger model, exchanger wall states included if listed):
Newton's method on the rates, with the Jacobian from ``prob.compute_totals`` and a
backtracking line search. The other states (the fuel tank's mass and temperature, which
start at their given initial values) stay fixed.

Usage::

    prob = om.Problem(model); prob.setup(); (set flight condition, loads, fixed states)
    states = {**aptms_state_info(p), **ftms_state_info(p)}
    x = solve_equilibrium(prob, states, guess={**aptms_initial_guess(), ...}, prefix="ode.")
"""

import numpy as np
import openmdao.api as om


class EquilibriumError(om.AnalysisError):
    """No equilibrium was found from the given start."""


def solve_equilibrium(prob, states, guess=None, prefix="", tol=1e-9, maxiter=60, verbose=False):
    """Set the listed states of ``prob`` to their equilibrium and return ``{name: value}``.

    Parameters
    ----------
    prob : om.Problem
        Set up, with every input (flight condition, loads, fixed states) already set.
    states : dict
        ``{name: info}`` as returned by ``aptms_state_info``/``ftms_state_info``; only those
        with ``info['equilibrium']`` true are solved for. ``info['targets'][0]`` is the input
        holding the state, ``info['rate_source']`` its rate output (both relative to
        ``prefix``); ``info['defect_ref']`` and ``info['tau_s']`` scale the convergence test.
    guess : dict, optional
        Start values ``{name: float or array}``; the current values otherwise.
    tol : float
        Convergence on ``max |rate| tau / defect_ref`` (the state's equilibrium error in units
        of its defect reference).
    """
    names = [n for n, i in states.items() if i.get("equilibrium", True)]
    tgt = {n: prefix + states[n]["targets"][0] for n in names}
    rate = {n: prefix + states[n]["rate_source"] for n in names}
    scale = {n: states[n].get("tau_s", 1.0) / states[n].get("defect_ref", 1.0) for n in names}
    if guess:
        for n in names:
            if n in guess:
                prob.set_val(tgt[n], guess[n] * np.ones_like(prob.get_val(tgt[n])))
    sizes = [prob.get_val(tgt[n]).size for n in names]
    split = np.cumsum(sizes)[:-1]
    wscale = np.concatenate([scale[n] * np.ones(s) for n, s in zip(names, sizes)])
    # Newton steps are limited to 10 defect references per state and iteration: a controller
    # whose command saturates has a nearly singular rate near the limit.
    dmax = np.concatenate([10.0 * states[n].get("defect_ref", 1.0) * np.ones(s)
                           for n, s in zip(names, sizes)])

    def _set(x):
        for n, v in zip(names, np.split(x, split)):
            prob.set_val(tgt[n], v.reshape(prob.get_val(tgt[n]).shape))

    def _residual(x):
        _set(x)
        try:
            prob.run_model()
        except om.AnalysisError:
            return None
        r = np.concatenate([np.ravel(prob.get_val(rate[n])) for n in names])
        return r if np.all(np.isfinite(r)) else None

    x = np.concatenate([np.ravel(prob.get_val(tgt[n])) for n in names])
    r = _residual(x)
    if r is None:
        raise EquilibriumError("the model fails at the initial guess of the equilibrium")
    for it in range(maxiter):
        err = np.max(np.abs(r * wscale))
        if verbose:
            print(f"equilibrium iteration {it}: scaled rate error {err:.3e}")
        if err < tol:
            return {n: prob.get_val(tgt[n]).copy() for n in names}
        tot = prob.compute_totals(of=[rate[n] for n in names], wrt=[tgt[n] for n in names],
                                  return_format="array")
        try:
            dx = -np.linalg.solve(tot, r)
        except np.linalg.LinAlgError:
            dx = -np.linalg.lstsq(tot, r, rcond=None)[0]
        step = min(1.0, float(np.min(dmax / np.maximum(np.abs(dx), 1e-300))))
        merit = np.sum((r * wscale) ** 2)
        for _ in range(30):
            xn = x + step * dx
            rn = _residual(xn)
            if rn is not None and np.sum((rn * wscale) ** 2) < (1.0 - 1e-4 * step) * merit:
                break
            step *= 0.5
        else:
            _set(x)
            prob.run_model()
            raise EquilibriumError(f"equilibrium line search failed at scaled error {err:.3e}")
        x, r = xn, rn
    raise EquilibriumError(f"no equilibrium after {maxiter} Newton iterations "
                           f"(scaled error {np.max(np.abs(r * wscale)):.3e})")
