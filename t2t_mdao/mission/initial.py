"""Consistent initial values of the mission states, by simulation.

Every exchanger state has a time constant below a second and the loops' reservoirs and
controllers tens to hundreds of seconds, against collocation segments of 50-100 s; the
Gauss-Lobatto collocation does not damp fast modes. So the states must start at
equilibrium, and the Newton solves of the phases need guesses on the slow manifold *at
every node*: a guess off it has rates of error/tau, which the collocation interpolation
amplifies by h/(8 tau).

The guesses come from the model itself:

1. **settle** (seconds): the ODE at the mission's first instant, flight condition and loads
   held, driven to its steady state by pseudo-transient continuation with exact Jacobians
   from OpenMDAO's total derivatives (the fuel mass and tank temperature frozen) -- the
   fixed initial state of the first phase and its guess at every node;
2. **from the predecessor** (free): every later phase, just before its Newton solve, at the
   converged final state of the phase before it at every node (the profile and the loads are
   continuous across phases, so that state is on the slow manifold of the phase's start).
   Settling every phase start instead cost 40-50 s per phase and gave no fewer Newton
   iterations;
3. **march** (``march=True``, minutes; :func:`t2t_mdao.mission.problem.simulate_bdf`): the mission
   flown segment after segment from the settled start with SciPy's stiff BDF method
   (L-stable: it damps the fast modes the collocation cannot), the states sampled at every
   collocation node -- an independent check of the collocation.

Started on the slow manifold, the phases' Newton solves take few iterations and stay inside
the fits' validity ranges.
"""

import time

import numpy as np
import openmdao.api as om
from scipy.integrate import solve_ivp

from t2t_mdao.mission.builders import FUEL_STATES
from t2t_mdao.mission.ode import T2TMissionODE

#: States held fixed during the settle: they do not have an equilibrium.
FROZEN_IN_SETTLE = ("m_fuel", "fuel_used_engine", "fuel_used_ipp", "T_tank")


class SegmentODE:
    """The mission ODE of one segment at a single time, as a function ``x -> dx/dt``.

    Parameters
    ----------
    case, thermal, engine_builder : the mission's case, ThermalSystem and engine builder
    segment : Segment
    states : dict
        ``{name: info}`` with ``rate_source``, ``targets``, ``shape``, ``units``.
    static : dict
        ``{ODE input: value}`` of the static parameters.
    """

    def __init__(self, case, thermal, engine_builder, segment, states, static):
        self.segment = segment
        self.states = states
        prob = om.Problem(reports=False)
        ivc = prob.model.add_subsystem("ivc", om.IndepVarComp())
        ivc.add_output("t_phase", val=0.0, units="s")
        ivc.add_output("time", val=segment.t_start, units="s")
        prob.model.add_subsystem("ode", T2TMissionODE(num_nodes=1, segment=segment, case=case,
                                                      engine_builder=engine_builder,
                                                      thermal=thermal, cycle_solver="newton"))
        prob.model.connect("ivc.t_phase", "ode.profile.t_phase")
        if thermal is not None:
            prob.model.connect("ivc.time", "ode.time")
        prob.model.linear_solver = om.DirectSolver()
        prob.setup()
        for name, val in static.items():
            prob.set_val(f"ode.{name}", val)
        self.prob = prob
        self.sizes = [int(np.prod(info["shape"])) for info in states.values()]
        self.split = np.cumsum(self.sizes)[:-1]
        self.units = {n: info["units"] for n, info in states.items()}
        self.evaluations = 0
        #: (t_phase, x) the model was last solved at, None if unknown or failed
        self._solved_at = None

    def _set(self, t_phase, x):
        p = self.prob
        p.set_val("ivc.t_phase", t_phase)
        p.set_val("ivc.time", self.segment.t_start + t_phase)
        for (name, info), v in zip(self.states.items(), np.split(x, self.split)):
            for tgt in info["targets"]:
                p.set_val(f"ode.{tgt}", v.reshape((1,) + tuple(info["shape"])), units=info["units"])

    def _solve(self, t_phase, x):
        """Solve the model at ``(t_phase, x)``, unless that is where it was last solved (the
        Jacobian is asked for where the rates were just evaluated)."""
        last = self._solved_at
        if last is not None and last[0] == t_phase and np.array_equal(last[1], x):
            return
        self._solved_at = None
        self._set(t_phase, x)
        self.prob.run_model()
        self.evaluations += 1
        self._solved_at = (t_phase, np.array(x, dtype=float))

    def rates(self, t_phase, x):
        """Rates of every state (one vector, the states' order)."""
        self._solve(t_phase, x)
        return np.concatenate([np.ravel(self.prob.get_val(f"ode.{i['rate_source']}",
                                                          units=_rate_units(i["units"])))
                               for i in self.states.values()])

    def jacobian(self, t_phase, x):
        """d(rates)/d(states), dense, from OpenMDAO's total derivatives."""
        self._solve(t_phase, x)
        of = [f"ode.{i['rate_source']}" for i in self.states.values()]
        wrt = [f"ode.{i['targets'][0]}" for i in self.states.values() if i["targets"]]
        J = self.prob.compute_totals(of=of, wrt=wrt, return_format="dict")
        n = sum(self.sizes)
        out = np.zeros((n, n))
        offs = np.concatenate([[0], np.cumsum(self.sizes)])
        col = {f"ode.{i['targets'][0]}": k for k, i in enumerate(self.states.values())
               if i["targets"]}
        for r, (name, info) in enumerate(self.states.items()):
            for w, c in col.items():
                block = J[f"ode.{info['rate_source']}"][w]
                out[offs[r]:offs[r + 1], offs[c]:offs[c + 1]] = block
        return out


def _rate_units(units):
    return None if units in (None, "unitless") else f"{units}/s"


def mission_states(thermal):
    """Every state of the mission: fuel states first, then the thermal ones."""
    states = {}
    for name, (rate, target, units, ref) in FUEL_STATES.items():
        states[name] = {"rate_source": rate, "targets": [target] if target else [],
                        "shape": (1,), "units": units}
    if thermal is not None:
        for name, info in thermal.states().items():
            states[name] = {"rate_source": info["rate_source"], "targets": info["targets"],
                            "shape": tuple(info["shape"]), "units": info["units"]}
    return states


def _integrate(ode, t_span, x0, t_eval, frozen=None, rtol=1e-6, atol=None):
    mask = np.ones_like(x0)
    if frozen is not None:
        mask[frozen] = 0.0

    def f(t, x):
        # a trial state where the model has no solution gives NaN rates: BDF then rejects
        # the step and retries a shorter one
        try:
            return mask * ode.rates(t, x)
        except om.AnalysisError:
            return np.full_like(x, np.nan)

    def jac(t, x):
        return mask[:, None] * ode.jacobian(t, x)

    atol = atol if atol is not None else 1e-6 * np.maximum(1.0, np.abs(x0))
    sol = solve_ivp(f, t_span, x0, method="BDF", jac=jac, t_eval=t_eval, rtol=rtol, atol=atol)
    if not sol.success:
        raise om.AnalysisError(f"initial-state simulation of {ode.segment.name} failed: "
                               f"{sol.message}")
    return sol


def settle(ode, x, frozen, t_phase=0.0, dt0=10.0, growth=3.0, dt_max=1.0e5, tol=1e-8,
           maxiter=80, scale=None):
    """Steady state of ``ode`` at one instant by pseudo-transient continuation.

    Implicit-Euler steps ``(I/dt - J) dx = f(x)`` with a growing step (``dt *= growth`` on
    success, halved on failure) are a damped Newton method that follows the system's own
    dynamics, so saturating controllers and stiff loops settle where a plain Newton solve
    on the rates may wander; once ``dt`` is large the steps are Newton steps and converge
    quadratically. Frozen states keep their values. The first step (10 s) is a tenth of the
    loops' slowest time constants; from the mission start of the integrated case this
    settles in 10 evaluations to the same state (1e-12) as 17 from ``dt0=1, growth=2``.

    Returns the settled state vector.
    """
    n = x.size
    keep = np.ones(n, dtype=bool)
    keep[frozen] = False
    scale = np.ones(n) if scale is None else scale
    dt = dt0
    f = ode.rates(t_phase, x)
    for _ in range(maxiter):
        err = np.max(np.abs(f[keep]) / scale[keep])
        if err < tol:
            return x
        J = ode.jacobian(t_phase, x)[np.ix_(keep, keep)]
        A = np.eye(keep.sum()) / dt - J
        try:
            dx = np.linalg.solve(A, f[keep])
        except np.linalg.LinAlgError:
            dt *= 0.5
            continue
        xn = x.copy()
        xn[keep] += dx
        try:
            fn = ode.rates(t_phase, xn)
            ok = np.all(np.isfinite(fn))
        except om.AnalysisError:
            ok = False
        if ok and np.max(np.abs(fn[keep]) / scale[keep]) < 2.0 * err + 1e-12:
            x, f = xn, fn
            dt = min(dt * growth, dt_max)
        else:
            dt *= 0.25
            if dt < 1e-6:
                break
    raise om.AnalysisError(f"the initial state of {ode.segment.name} did not settle "
                           f"(scaled rate error {np.max(np.abs(f[keep]) / scale[keep]):.3g})")


def initial_states(case, thermal, engine_builder, static, x_start, node_times, march=False,
                   verbose=False):
    """States at the mission start (settled) and, with ``march``, at every node.

    The first phase's initial state is the steady state of the mission's first instant
    (:func:`settle`); without ``march`` that is all (the later phases are seeded, as they
    are solved, from the converged end of the phase before: :func:`seed_from_predecessor`).
    With ``march=True`` the states at every node come from a stiff BDF simulation of the
    whole mission from there (exact but slow: minutes;
    :func:`t2t_mdao.mission.problem.simulate_bdf`).

    Parameters
    ----------
    x_start : dict
        ``{state: value}`` start of the settle (rough guesses; fuel states exact).
    node_times : dict
        ``{segment name: array of times since the segment start}`` to sample.

    Returns
    -------
    dict ``{segment name: {state: array (len(times), *shape)}}``, the first segment only
    without ``march``.
    """
    states = mission_states(thermal)
    names = list(states)
    sizes = [int(np.prod(states[n]["shape"])) for n in names]
    offs = np.concatenate([[0], np.cumsum(sizes)])
    x = np.concatenate([np.broadcast_to(np.asarray(x_start[n], dtype=float), (s,)).ravel()
                        for n, s in zip(names, sizes)])
    frozen = np.concatenate([np.arange(offs[k], offs[k + 1]) for k, n in enumerate(names)
                             if n in FROZEN_IN_SETTLE])
    info = thermal.states() if thermal is not None else {}
    scale = np.concatenate([np.full(s, info[n]["defect_ref"] / info[n].get("tau_s", 1.0)
                                    if n in info else 1.0) for n, s in zip(names, sizes)])
    out = {}
    for k, seg in enumerate(case.segments if march else case.segments[:1]):
        t0 = time.perf_counter()
        times = np.asarray(node_times[seg.name], dtype=float)
        ode = SegmentODE(case, thermal, engine_builder, seg, states, static)
        if k == 0:
            x = settle(ode, x, frozen, scale=scale)
        if march:
            vals = _integrate(ode, (0.0, seg.duration), x, times).y.T
            x = vals[-1]
        else:
            vals = np.tile(x, (len(times), 1))
        out[seg.name] = {n: vals[:, offs[j]:offs[j + 1]].reshape((len(times),) +
                                                                 tuple(states[n]["shape"]))
                         for j, n in enumerate(names)}
        if verbose:
            print(f"  {seg.name}: initial states in {time.perf_counter() - t0:.1f} s "
                  f"({ode.evaluations} model evaluations)", flush=True)
    return out


def seed_from_predecessor(prob, phase_name, previous, states, outputs=None):
    """Set ``states`` at every node of a phase to the converged final state of the phase
    before it; with ``outputs`` (``{path in the ODE: factor}``) also every output of both
    its ODE instances, at the previous end's value (times the factor for the paths named:
    a pressure balance started above its solution, where an exchanger's flow cannot
    choke), so that the phase's first evaluation sees consistent values, not defaults.

    The mission's signals are continuous across phases, so the end of the previous phase
    lies on the slow manifold of this phase's start: a guess from which its Newton solve
    converges in a few full steps (the fast states follow the ramps within the phase).
    """
    for name in states:
        end = prob.get_val(f"traj.phases.{previous}.states:{name}")[-1]
        cur = prob.get_val(f"traj.phases.{phase_name}.states:{name}")
        prob.set_val(f"traj.phases.{phase_name}.states:{name}", np.broadcast_to(end, cur.shape))
    if outputs is not None:
        _seed_ode_outputs(prob, phase_name, previous, outputs)


def _seed_ode_outputs(prob, phase_name, previous, factors):
    """Every output of the phase's ODE instances at the previous phase's final node (the
    vectors as they are: the same variable has the same scaling in every phase)."""
    phases = prob.model.traj.phases
    src = getattr(phases, previous).rhs_disc
    lead = len(src.pathname) + 1
    vec = src._outputs
    odes = [getattr(getattr(phases, phase_name), name) for name in ("rhs_disc", "rhs_col")]
    for abs_name in vec._abs_iter():
        rel = abs_name[lead:]
        end = np.asarray(vec._abs_get_val(abs_name, flat=False))[-1] * factors.get(rel, 1.0)
        for ode in odes:
            target = f"{ode.pathname}.{rel}"
            shape = np.shape(ode._outputs._abs_get_val(target, flat=False))
            ode._outputs._abs_set_val(target, np.broadcast_to(end, shape))
