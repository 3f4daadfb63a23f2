"""Nonlinear-solver pieces of the mission's phases.

:class:`ErrorBackoffLS` is the line search of every thermal phase's Newton solve. The phases
are solved by Newton with the ODE's own loops converged inside every iteration
(``solve_subsystems``): measured on the first two segments of the integrated case, both
solves from the same seeds, OpenMDAO's ``ArmijoGoldsteinLS`` rejected the full step in half
of the iterations (two halvings each) and needed 15 Newton iterations and 534 ODE
evaluations, where full steps converge the same solution (to 1e-9) in 10 iterations and 328
evaluations. (Over the whole mission: 112 iterations before, 60 with full steps;
``benchmarks/mission.py`` prints the count.) What a line search is still needed for is an iterate where a component has no
physical answer (a negative flow, an exchanger wall at a non-positive temperature): that
evaluation raises ``om.AnalysisError`` and the step is halved, as many times as it takes.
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
    as ``ArmijoGoldsteinLS``, plus ``growth``.
    """

    SOLVER = "LS: backoff"

    def _declare_options(self):
        super()._declare_options()
        self.options.declare("growth", default=1.0e3, lower=1.0,
                             desc="largest accepted ratio of the residual norm after a step to "
                                  "the norm before it")

    #: a :class:`SolveLog` counting the back-offs, or None
    log = None

    def _stopping_criteria(self, fval, method):
        ok = bool(np.isfinite(fval)) and fval <= self.options["growth"] * self._phi0
        if not ok and self.log is not None:
            self.log.backoffs += 1
        return ok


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
                "line_search_backoffs": int(self.backoffs)}


class PhaseNewton(om.NewtonSolver):
    """Newton solve of one mission phase that reports every solve to a :class:`SolveLog`.

    Parameters
    ----------
    log : SolveLog or None
    **kwargs
        Options of ``om.NewtonSolver``.
    """

    def __init__(self, log=None, **kwargs):
        super().__init__(**kwargs)
        self.log = log
        #: called once, with no argument, before the next solve (then cleared): how a phase
        #: is seeded from the converged phase before it (t2t_mdao/initial.py)
        self.before_solve = None

    def solve(self):
        if self.before_solve is not None:
            seed, self.before_solve = self.before_solve, None
            seed()
        t0 = time.perf_counter()
        converged = False
        try:
            super().solve()
            converged = True
        finally:
            if self.log is not None:
                system = self._system()
                self.log.add(system.pathname.rsplit(".", 1)[-1], self._iter_count,
                             float(system._residuals.get_norm()), time.perf_counter() - t0,
                             converged)
