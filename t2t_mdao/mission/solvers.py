"""Nonlinear-solver pieces of the mission's phases.

A thermal phase is solved by Newton with the ODE's own loops (bleed, offtake, fuel
temperature, quasi-steady exchangers) converged inside its iterations. The pieces below keep
that solve from doing work twice (measured on the first two segments of the integrated
case, ``benchmarks/mission.py`` prints the whole mission's counts) and accept what its
arithmetic allows:

* :class:`ErrorBackoffLS`, the phase's line search, takes full Newton steps: OpenMDAO's
  ``ArmijoGoldsteinLS`` rejected the full step in half of the iterations (two halvings each)
  and needed 15 Newton iterations and 534 ODE evaluations where full steps converge the same
  solution (to 1e-9) in 10 iterations and 328 evaluations. A step is halved only where a
  component has no physical answer (a negative flow, an exchanger wall at a non-positive
  temperature: ``om.AnalysisError``) or the residual is not finite. It does not evaluate
  the model before the step (the Newton iteration has just done so).
* :class:`FullStep`, the line search of the ODE's own Newton, enforces the bounds and does
  not evaluate at all: the Newton iteration re-solves the explicit components and evaluates
  the residuals right after it. (``om.BoundsEnforceLS`` evaluates the model before and after
  every step for its printout: two of the four ODE evaluations of every inner iteration.)
* :class:`ResolvedNewton`, the ODE's own Newton with the engineering physics, has its
  :class:`ErrorBackoffLS` judge each step with the subsystems re-solved
  (``subsolve_trial``), where the iteration continues, and does not repeat that re-solve:
  a step whose re-solve has no answer (an exchanger that chokes once its flow is
  recomputed, not at the step's linear extrapolation) is backed off instead of failing the
  ODE's solve (and with it the phase's), the same iterates otherwise, one ODE evaluation
  fewer per iteration.
* :class:`PhaseNewton` does not evaluate the model again at the point its line search has
  just evaluated (``om.NewtonSolver`` evaluates after every iteration, sub-solve or not):
  the same iterates, one phase evaluation fewer per iteration without sub-solves (8
  evaluations fewer in the 13 Newton iterations of the first two segments of the integrated
  case, the same fuel to the last bit).
* :class:`PhaseNewton` solves in two stages. A *predictor* converges the loops inside the
  first ``sub_solves`` iterations only, then continues as Newton on the whole phase (states
  and every ODE output at once), until the residual is below ``predictor_atol``; the
  *corrector* is the nested Newton solve to the phase's tolerance, started there (typically
  one nested evaluation, zero or one iteration). The corrector is what judges convergence:
  the tolerance keeps its meaning (the state defects with the ODE's loops closed, not the
  round-off of the ODE's large outputs, ~5e-8 in the plain Newton norm). A predictor that
  does not reach its tolerance in ``maxiter`` iterations (or stalls there, or meets a step
  with no answer after every back-off) is forgotten: the corrector starts from the seeds.
  One that converges within its nested iterations (a warm start, an optimizer's next
  iterate) hands over its last iterate as it is: the corrector continues from there without
  re-solving the loops, so a warm phase costs what the nested solve alone costs: the same
  iterates and the same evaluations (``tests/mission/test_solvers.py``), one re-solve of the loops
  and one phase evaluation fewer than a hand-over from the predictor.
  On the two segments: 182 evaluations of each exchanger before the three changes, 112 with
  the two line searches, 84 with the predictor as well; the same fuel to 1e-11.
* A phase started from its own converged solution of nearby inputs (an optimizer's next
  iterate, a re-run; not a phase seeded again by ``before_solve``) is a *warm start*: its
  predictor does ``warm_sub_solves`` nested iterations, by default none, so Newton steps on
  the whole phase from its first iteration, with no loop solve before it. A nested
  iteration costs 2-5 s in the integrated case, a plain one 0.6-1.2 s, and from a warm
  start plain steps converge as fast: the warm re-solve of the integrated case's first
  three segments after a 1 % change of the 18 exchanger variables took 11.1 s instead of
  21.6 s (11 Newton iterations both), the fuel equal to 1e-12.
* :class:`PhaseNewton` accepts a nested solve that has reached the round-off floor of its
  residual: where the norm stays within ``floor_atol`` of the same level for
  ``stall_limit`` iterations (OpenMDAO's stall test, absolute) and ends at or below
  ``floor_atol``, the phase is converged as far as its arithmetic allows. The baseline
  case's seg10 (the original's lumped exchangers) ends its Newton steps between 1.1e-8 and
  1.7e-8, against ``newton_atol = 1e-8``, and went on doing so for 50 iterations (150 s)
  before it failed; it now stops after five. A stall above ``floor_atol`` still fails.
  ``SolveLog.floor_stops`` counts those solves.
"""

import time

import numpy as np
import openmdao.api as om
from openmdao.solvers.linesearch.backtracking import ArmijoGoldsteinLS


class ErrorBackoffLS(ArmijoGoldsteinLS):
    """Full Newton steps, halved only where the evaluation fails.

    A step is accepted when the residual norm it gives is finite and below
    ``growth`` times the norm before it; an evaluation that raises ``om.AnalysisError``
    or gives a non-finite norm halves the step (``rho``), up to ``maxiter`` times. Options
    as ``ArmijoGoldsteinLS``, plus ``growth`` and ``subsolve_trial``.

    With ``subsolve_trial`` and a Newton iteration that re-solves its subsystems after the
    step (``solve_subsystems``), the full step is judged where that iteration continues:
    the subsystems re-solved at it, then the residuals evaluated (``ArmijoGoldsteinLS``
    evaluates the full step as the step leaves the explicit outputs, linearly extrapolated,
    and re-solves only its back-offs). An evaluation that fails in that re-solve (an
    exchanger that chokes once its inputs are recomputed) then backs the step off like any
    other. Use it with :class:`ResolvedNewton`, which does not repeat that re-solve and
    evaluation.
    """

    SOLVER = "LS: backoff"

    def _declare_options(self):
        super()._declare_options()
        self.options.declare("growth", default=1.0e3, lower=1.0,
                             desc="largest accepted ratio of the residual norm after a step to "
                                  "the norm before it")
        self.options.declare("subsolve_trial", default=False, types=bool,
                             desc="with a Newton that re-solves its subsystems after the step, "
                                  "evaluate the full step with the subsystems re-solved too")

    #: a :class:`SolveLog` counting the back-offs, or None
    log = None
    #: True while the system's residuals are those of its present outputs: the search's last
    #: evaluation succeeded and the outputs have not moved since (read by PhaseNewton)
    evaluated = False
    #: True while, in addition, that evaluation followed a re-solve of the subsystems at the
    #: present outputs (read by ResolvedNewton)
    resolved = False

    def _run_apply(self):
        self.evaluated = False
        super()._run_apply()
        self.evaluated = True

    def _single_iteration(self):
        # a back-off: the outputs have just moved (its sub-solve, if any, may fail before
        # the evaluation)
        self.evaluated = self.resolved = False
        super()._single_iteration()
        # ArmijoGoldsteinLS re-solves the subsystems of every back-off after the first
        # evaluation (and catches a failure there itself)
        self.resolved = (self.evaluated and self._do_subsolve and self._iter_count > 0
                         and not self._analysis_error_raised)

    def _trial(self):
        """Evaluate the full step: the residuals, after the subsystems' re-solve with
        ``subsolve_trial`` (the re-solve is the Newton iteration's own)."""
        if not (self.options["subsolve_trial"] and self._do_subsolve):
            self._run_apply()
            return
        self._solver_info.append_solver()
        try:
            self._gs_iter()
            self._run_apply()
        finally:
            self._solver_info.pop()
        self.resolved = True

    def _iter_initialize(self):
        # ArmijoGoldsteinLS._iter_initialize without its first evaluation: the Newton
        # iteration calling this has just evaluated the residuals at the current point
        system = self._system()
        self.alpha = alpha = self.options["alpha"]
        self.evaluated = self.resolved = False
        phi0 = self._iter_get_norm()
        self._phi0 = phi0 if phi0 != 0.0 else 1.0
        self._dir_derivative = -self._phi0
        system._outputs.add_scal_vec(alpha, system._doutputs)
        self._enforce_bounds(step=system._doutputs, alpha=alpha)
        if self.options["subsolve_trial"] and self._do_subsolve:
            # the full step counts as the search's first evaluation: a back-off follows at
            # once, re-solved, instead of ArmijoGoldsteinLS's plain re-evaluation of the same
            # step (the partly re-solved outputs of a failed trial are not the step's)
            self._iter_count = 1
        try:
            cache = self._solver_info.save_cache()
            self._trial()
            return self._line_search_objective()
        except om.AnalysisError:
            self._solver_info.restore_cache(cache)
            if not self.options["retry_on_analysis_error"]:
                raise
            self._analysis_error_raised = True
            return np.nan

    def _stopping_criteria(self, fval, method):
        ok = bool(np.isfinite(fval)) and fval <= self.options["growth"] * self._phi0
        if not ok and self.log is not None:
            self.log.backoffs += 1
        return ok


class FullStep(om.BoundsEnforceLS):
    """The full Newton step, bounds enforced (``bound_enforcement``), the model not
    evaluated: for a Newton solve whose iteration re-solves its subsystems and evaluates
    the residuals right after the step (``solve_subsystems``)."""

    SOLVER = "LS: full step"

    def _solve(self):
        system = self._system()
        self._iter_count = 0
        system._outputs += system._doutputs
        if system._has_bounds:
            self._enforce_bounds(step=system._doutputs, alpha=1.0)


class ResolvedNewton(om.NewtonSolver):
    """``om.NewtonSolver`` for a line search that judges its steps with the subsystems
    re-solved (:class:`ErrorBackoffLS` with ``subsolve_trial``): where its accepted step was
    so evaluated, the iteration's own re-solve and evaluation after the step would repeat it
    exactly (the same outputs, the same inputs) and are skipped. The same iterates as
    ``om.NewtonSolver`` with the line search's plain trial, one model evaluation fewer per
    iteration, as long as the full step has an answer; where its re-solve fails, the step is
    backed off instead of failing the solve (the engineering physics' ODE: a fan balance
    stepped below its solution chokes an exchanger only once the exchanger's inputs are
    re-solved)."""

    #: within an iteration's step (its line search and the re-solve after it)
    _in_step = False
    #: the present iteration's line search re-solved and evaluated the accepted step
    _step_resolved = False

    def _resolved(self):
        ls = self.linesearch
        return isinstance(ls, ErrorBackoffLS) and ls.resolved

    def _single_iteration(self):
        if isinstance(self.linesearch, ErrorBackoffLS):
            self.linesearch.resolved = False
        self._in_step = True
        try:
            super()._single_iteration()
        finally:
            self._in_step = False
        self._step_resolved = self._resolved()

    def _gs_iter(self):
        if self._in_step and self._resolved():
            return
        super()._gs_iter()

    def _run_apply(self):
        if self._step_resolved:
            self._step_resolved = False
            return
        super()._run_apply()

    def _iter_initialize(self):
        self._step_resolved = self._in_step = False
        return super()._iter_initialize()


class SolveLog:
    """What the mission's phase solves did: one record per solve, and the line-search
    back-offs.

    ``records`` holds ``(phase, Newton iterations, final residual norm, seconds,
    converged)``. With ``verbose`` every solve prints one progress line.
    """

    def __init__(self, verbose=False):
        self.verbose = verbose
        self.records = []
        self.backoffs = 0
        #: predictors that failed (their phase solved from its seeds, nested throughout)
        self.fallbacks = 0
        #: solves accepted at the round-off floor of their residual (PhaseNewton floor_atol)
        self.floor_stops = 0

    def add(self, phase, iterations, residual, seconds, converged):
        self.records.append((phase, iterations, residual, seconds, converged))
        if self.verbose:
            state = "" if converged else "  FAILED"
            print(f"  {phase}: {iterations:2d} Newton iterations, residual {residual:.1e}, "
                  f"{seconds:5.1f} s{state}", flush=True)

    def summary(self, since=0):
        """Totals of the records from index ``since`` on (for ``summary.json``)."""
        recs = self.records[since:]
        return {"phases": [{"phase": p, "newton_iterations": int(n), "residual": float(r),
                            "seconds": float(s), "converged": bool(ok)}
                           for p, n, r, s, ok in recs],
                "newton_iterations": int(sum(r[1] for r in recs)),
                "line_search_backoffs": int(self.backoffs),
                "predictor_fallbacks": int(self.fallbacks),
                "round_off_stops": int(self.floor_stops)}

    def mark(self):
        """Where the log stands now, for :meth:`since`."""
        return len(self.records), self.backoffs, self.fallbacks, self.floor_stops

    def since(self, mark):
        """What the solves after ``mark`` did: Newton iterations, back-offs, predictor
        fallbacks, round-off stops and whether every one converged."""
        n, backoffs, fallbacks, floor_stops = mark
        recs = self.records[n:]
        return {"newton_iterations": int(sum(r[1] for r in recs)),
                "line_search_backoffs": int(self.backoffs - backoffs),
                "predictor_fallbacks": int(self.fallbacks - fallbacks),
                "round_off_stops": int(self.floor_stops - floor_stops),
                "converged": all(r[4] for r in recs)}


class PhaseNewton(om.NewtonSolver):
    """Newton solve of one mission phase: an optional predictor stage (module docstring),
    every solve reported to a :class:`SolveLog`.

    Parameters
    ----------
    log : SolveLog or None
    predictor : dict or None
        ``{"sub_solves": int, "atol": float, "maxiter": int, "warm_sub_solves": int or
        None}``: the predictor's iterations with the subsystems solved inside, the residual
        norm where it hands over to the nested solve (above the plain Newton norm's
        round-off floor), its most iterations, and the nested iterations of a warm start
        (module docstring; None: ``sub_solves``). None: the nested solve only.
    floor_atol : float or None
        The round-off floor accepted as convergence (module docstring): with ``stall_limit``
        > 0, a nested solve whose norm stalls (within ``floor_atol``) at or below it is
        converged. None: every stall fails.
    **kwargs
        Options of ``om.NewtonSolver`` (those of the nested solve).
    """

    def __init__(self, log=None, predictor=None, floor_atol=None, **kwargs):
        super().__init__(**kwargs)
        self.log = log
        self.predictor = predictor
        self.floor_atol = floor_atol
        if floor_atol is not None:
            # OpenMDAO's stall test: stall_limit iterations whose norms differ from the
            # first of them by at most floor_atol
            self.options["stall_tol"] = floor_atol
            self.options["stall_tol_type"] = "abs"
        #: called once, with no argument, before the next solve (then cleared): how a phase
        #: is seeded from the converged phase before it (t2t_mdao/mission/initial.py)
        self.before_solve = None
        #: the residuals are those of the present outputs (see _single_iteration)
        self._residuals_current = False
        #: model evaluations skipped that way (for the tests)
        self.skipped_evaluations = 0
        #: the corrector starts where a predictor that needed only nested iterations
        #: stopped (see _predict); how often it did (for the tests)
        self._resume = False
        self.resumed = 0
        #: the last solve ended at the round-off floor (see report_failure)
        self._floor_stop = False
        #: called with the phase after every converged solve (not under complex step): the
        #: check of its physical domain (t2t_mdao/mission/domain.py), which may raise
        self.after_solve = None
        #: the phase has converged before and has not been re-seeded since: its present
        #: outputs are a converged solution of nearby inputs (a warm start)
        self._converged_before = False

    def _single_iteration(self):
        # om.NewtonSolver evaluates the model after every iteration. When the line search
        # has just evaluated it at the accepted step and no sub-solve followed, that second
        # evaluation repeats the first exactly (same outputs, same inputs): it is skipped.
        system = self._system()
        subsolve = (self.options["solve_subsystems"] and not system.under_complex_step
                    and self._iter_count < self.options["max_sub_solves"])
        ls = self.linesearch
        if isinstance(ls, ErrorBackoffLS):
            ls.evaluated = False
        super()._single_iteration()
        self._residuals_current = (isinstance(ls, ErrorBackoffLS) and ls.evaluated
                                   and not subsolve and not system.under_complex_step)

    def _run_apply(self):
        if self._residuals_current:
            self._residuals_current = False
            self.skipped_evaluations += 1
            return
        super()._run_apply()

    def _predict(self):
        """Run the predictor stage; return its iterations. One that does not reach its
        tolerance is undone."""
        system = self._system()
        opts = self.options
        nested = {k: opts[k] for k in ("solve_subsystems", "max_sub_solves", "atol", "maxiter",
                                       "err_on_non_converge")}
        start = system._outputs.asarray(copy=True)
        sub_solves = self.predictor["sub_solves"]
        if self._converged_before and self.predictor.get("warm_sub_solves") is not None:
            # a warm start (an optimizer's next iterate): the phase's own converged solution
            sub_solves = self.predictor["warm_sub_solves"]
        if sub_solves == 0:
            # plain Newton from the start: the first residual evaluated, the loops not solved
            opts["solve_subsystems"] = False
        opts["max_sub_solves"] = sub_solves
        opts["atol"] = atol = max(self.predictor["atol"], nested["atol"])
        opts["maxiter"] = self.predictor["maxiter"]
        opts["err_on_non_converge"] = False
        try:
            super().solve()
            # converged, or stopped early on rtol or a stall; a non-finite residual also
            # ends the iterations early
            norm = system._residuals.get_norm()
            ok = bool(np.isfinite(norm)) and (norm <= atol or self._iter_count < opts["maxiter"])
        except om.AnalysisError:
            ok = False
        finally:
            opts.update(nested)
        if not ok:
            system._outputs.set_val(start)
            if self.log is not None:
                self.log.fallbacks += 1
        # stopped within its nested iterations (a start near the solution): the last
        # iterate had its loops solved and its residuals evaluated, as the corrector's
        # start would; a plain predictor (no nested iterations) always hands over
        self._resume = ok and self._iter_count <= sub_solves and sub_solves > 0
        return self._iter_count

    def _iter_initialize(self):
        if self._resume:
            # the corrector continues from the predictor's last nested iterate: re-solving
            # the loops there would repeat the same evaluations
            self._resume = False
            self.resumed += 1
            norm = self._iter_get_norm()
            return (norm if norm != 0.0 else 1.0), norm
        return super()._iter_initialize()

    def report_failure(self, msg):
        # called once the iterations have ended without an exception (the residuals are
        # those of the last iterate): before maxiter with a finite norm means a stall, at or
        # below floor_atol the round-off floor, which is convergence
        if (self.floor_atol is not None and not self._system().under_complex_step
                and self._iter_count < self.options["maxiter"]):
            norm = self._iter_get_norm()
            if np.isfinite(norm) and norm <= self.floor_atol:
                self._floor_stop = True
                return
        super().report_failure(msg)

    def solve(self):
        self._residuals_current = self._resume = False
        if self.before_solve is not None:
            seed, self.before_solve = self.before_solve, None
            self._converged_before = False
            seed()
        t0 = time.perf_counter()
        converged = False
        iterations = 0
        try:
            if self.predictor is not None and not self._system().under_complex_step:
                iterations = self._predict()
            self._floor_stop = False
            super().solve()
            if self._floor_stop and self.log is not None:
                self.log.floor_stops += 1
            iterations += self._iter_count
            converged = True
        finally:
            self._converged_before = converged
            self._log_solve(iterations, converged, t0)
        if self.after_solve is not None and not self._system().under_complex_step:
            self.after_solve(self._system())

    def _log_solve(self, iterations, converged, t0):
        """Tell the log of a solve that ended (converged or not)."""
        if self.log is not None:
            system = self._system()
            self.log.add(system.pathname.rsplit(".", 1)[-1],
                         iterations + (0 if converged else self._iter_count),
                         float(system._residuals.get_norm()), time.perf_counter() - t0,
                         converged)
