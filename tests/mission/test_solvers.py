"""The phases' solver pieces: the back-off line search, the solve log, quiet trial points."""

import numpy as np
import openmdao.api as om
import pytest
from openmdao.utils.assert_utils import assert_near_equal

from t2t_mdao.mission.solvers import ErrorBackoffLS, FullStep, PhaseNewton, SolveLog
from t2t_mdao.studies.run import FloatingPointCounter


class Arctan(om.ImplicitComponent):
    """``arctan(x - a) = 0`` with no answer (AnalysisError) for ``x <= x_min``.

    Newton converges from within 1.39 of the root and overshoots, further each step,
    from beyond."""

    def initialize(self):
        self.options.declare("x_min", default=-np.inf)
        self.options.declare("lower", default=None, desc="lower bound of x")
        self.options.declare("power", default=1, desc="residual arctan(x - a**power / 2**p)")
        self.evaluations = 0

    def setup(self):
        self.add_input("a", 2.0)
        self.add_output("x", 10.0, lower=self.options["lower"])
        self.declare_partials("x", ["x", "a"])

    def _target(self, a):
        p = self.options["power"]
        return a ** p / 2.0 ** (p - 1), p * a ** (p - 1) / 2.0 ** (p - 1)

    def apply_nonlinear(self, inputs, outputs, residuals):
        self.evaluations += 1
        if outputs["x"][0] <= self.options["x_min"]:
            raise om.AnalysisError(f"x = {outputs['x'][0]} has no answer")
        residuals["x"] = np.arctan(outputs["x"] - self._target(inputs["a"])[0])

    def linearize(self, inputs, outputs, J):
        target, slope = self._target(inputs["a"])
        d = 1.0 / (1.0 + (outputs["x"] - target) ** 2)
        J["x", "x"] = d
        J["x", "a"] = -d * slope


def _solve(x0, x_min=-np.inf, linesearch=True):
    prob = om.Problem(reports=False)
    prob.model.add_subsystem("c", Arctan(x_min=x_min), promotes=["*"])
    log = SolveLog()
    newton = PhaseNewton(log=log, solve_subsystems=False, maxiter=60, atol=1e-12, rtol=1e-14,
                         iprint=-1, err_on_non_converge=True)
    if linesearch:
        newton.linesearch = ErrorBackoffLS(maxiter=20, iprint=-1)
        newton.linesearch.log = log
    else:
        newton.linesearch = None
    prob.model.nonlinear_solver = newton
    prob.model.linear_solver = om.DirectSolver()
    prob.setup()
    prob.set_val("x", x0)
    prob.run_model()
    return prob, log


def test_full_steps_are_taken_where_the_model_answers():
    # from x = 3.3 the first full step lowers the residual by 6 % only, which Armijo's
    # sufficient-decrease test (10 %) rejects: every step taken full (the iterations of
    # Newton without a line search, 6, where Armijo's criterion gives 4), nothing backed off.
    # The count fails loudly if OpenMDAO stops calling ErrorBackoffLS._stopping_criteria.
    prob, log = _solve(3.3)
    assert_near_equal(prob.get_val("x"), 2.0, 1e-10)
    assert log.backoffs == 0
    (phase, iterations, residual, seconds, converged), = log.records
    _, plain = _solve(3.3, linesearch=False)
    assert converged and residual < 1e-10 and iterations == plain.records[0][1] > 3


def test_a_step_into_a_failing_region_is_halved():
    # from x = 3.5 the first Newton step goes to 0.31, below x_min = 1, where the model
    # raises AnalysisError: the line search halves that step (to 1.90) and converges
    prob, log = _solve(3.5, x_min=1.0)
    assert_near_equal(prob.get_val("x"), 2.0, 1e-10)
    assert log.backoffs > 0
    summary = log.summary()
    assert summary["line_search_backoffs"] == log.backoffs
    assert summary["newton_iterations"] == log.records[0][1]


def test_floating_point_warnings_are_counted_not_printed(recwarn):
    with FloatingPointCounter() as fp:
        np.log(np.zeros(3))
        np.array([1.0]) / 0.0
    assert fp.count == 2
    assert not [w for w in recwarn if issubclass(w.category, RuntimeWarning)]
    with pytest.warns(RuntimeWarning):  # the usual behaviour is back afterwards
        np.log(np.zeros(1))


def test_full_step_enforces_bounds_and_does_not_evaluate():
    # from x = 3.5 the first step (to 0.31) crosses the bound x >= 1: it stops there, and
    # Newton converges from 1.0 (within 1.39 of the root); the model is evaluated once per
    # iteration (the Newton loop's evaluation) and once at the start, where
    # om.BoundsEnforceLS evaluates it twice more per iteration
    counts = {}
    for name, ls in (("full", FullStep), ("bounds", om.BoundsEnforceLS)):
        prob = om.Problem(reports=False)
        comp = prob.model.add_subsystem("c", Arctan(lower=1.0), promotes=["*"])
        newton = prob.model.nonlinear_solver = om.NewtonSolver(
            solve_subsystems=False, maxiter=30, atol=1e-12, rtol=1e-14, iprint=-1,
            err_on_non_converge=True)
        newton.linesearch = ls(bound_enforcement="vector", iprint=-1)
        prob.model.linear_solver = om.DirectSolver()
        prob.setup()
        prob.set_val("x", 3.5)
        prob.run_model()
        assert_near_equal(prob.get_val("x"), 2.0, 1e-10)
        counts[name] = (comp.evaluations, newton._iter_count)
    evaluations, iterations = counts["full"]
    assert evaluations == 1 + iterations
    assert counts["bounds"] == (1 + 3 * iterations, iterations)


def test_each_newton_step_is_evaluated_once():
    # the Newton iteration has evaluated the point the step starts from: the line search
    # evaluates only the point it steps to, and PhaseNewton does not evaluate that point
    # again (om.NewtonSolver would: 1 + 2 per iteration). The same iterates as without the
    # skip: the solution to round-off and the iteration count of the plain Newton solve.
    prob, log = _solve(3.3)
    comp, newton = prob.model.c, prob.model.nonlinear_solver
    iterations = log.records[0][1]
    assert comp.evaluations == 1 + iterations
    assert newton.skipped_evaluations == iterations
    _, plain = _solve(3.3, linesearch=False)
    assert iterations == plain.records[0][1]
    assert_near_equal(prob.get_val("x"), 2.0, 1e-12)


def test_a_backed_off_step_is_evaluated_where_it_ends():
    # from x = 3.5 the first step lands where the model has no answer and is halved: the
    # residuals Newton judges are those of the halved step (the same iterations as before
    # the skip: it only removes evaluations that repeat one just made)
    prob, log = _solve(3.5, x_min=1.0)
    newton = prob.model.nonlinear_solver
    assert log.backoffs > 0 and newton.skipped_evaluations == log.records[0][1]
    assert_near_equal(prob.get_val("x"), 2.0, 1e-10)
    norm = log.records[0][2]
    prob.model.run_apply_nonlinear()  # a fresh evaluation gives the residual Newton judged
    assert prob.model._residuals.get_norm() == pytest.approx(norm, rel=1e-12, abs=1e-300)


def _nested(x0, a0, predictor, power=1):
    """Outer Newton on ``a`` (``x(a) = 2``) around an inner loop converging ``x`` (Arctan:
    ``x = a**power / 2**(power - 1)``) with its own Newton, as a phase around its ODE."""
    prob = om.Problem(reports=False)
    inner = prob.model.add_subsystem("inner", om.Group(), promotes=["*"])
    comp = inner.add_subsystem("c", Arctan(power=power), promotes=["*"])
    inner.nonlinear_solver = om.NewtonSolver(solve_subsystems=False, maxiter=100, atol=1e-13,
                                             rtol=1e-15, iprint=-1, err_on_non_converge=True)
    inner.nonlinear_solver.linesearch = om.ArmijoGoldsteinLS(maxiter=40, iprint=-1)
    inner.linear_solver = om.DirectSolver()
    prob.model.add_subsystem("outer", om.ExecComp("r = x - 2.0"), promotes=["*"])
    prob.model.add_subsystem("balance", om.BalanceComp("a", val=a0, rhs_val=0.0), promotes=["a"])
    prob.model.connect("r", "balance.lhs:a")
    log = SolveLog()
    newton = PhaseNewton(log=log, predictor=predictor, solve_subsystems=True, maxiter=30,
                         atol=1e-11, rtol=1e-15, iprint=-1, err_on_non_converge=True)
    newton.linesearch = ErrorBackoffLS(maxiter=12, iprint=-1)
    newton.linesearch.log = log
    prob.model.nonlinear_solver = newton
    prob.model.linear_solver = om.DirectSolver()
    prob.setup()
    prob.set_val("x", x0)
    prob.run_model()
    return prob, log, comp


def test_predictor_reaches_the_nested_solution_with_fewer_inner_solves():
    # the loop x = a**2 / 2, the outer equation x = 2: the nested solve re-converges the
    # loop after each of its 5 outer steps (50 evaluations of the loop); the predictor
    # converges it once, then takes plain Newton steps on (x, a) together (40)
    nested = _nested(4.0, 3.0, None, power=2)
    pred = _nested(4.0, 3.0, {"sub_solves": 1, "atol": 1e-6, "maxiter": 10}, power=2)
    for prob, log, _ in (nested, pred):
        assert_near_equal(prob.get_val("a"), 2.0, 1e-12)
        assert_near_equal(prob.get_val("x"), 2.0, 1e-12)
        assert log.records[0][4] and log.records[0][2] < 1e-11
    assert pred[1].fallbacks == 0
    assert pred[2].evaluations < nested[2].evaluations


def test_a_warm_predictor_costs_what_the_nested_solve_costs():
    # started near the solution (a warm start: an optimizer's next iterate), the predictor
    # converges within its nested iterations; the corrector continues from its last iterate
    # instead of re-solving the loop there: the same iterates and the same evaluations of
    # the loop as the nested solve alone
    nested = _nested(2.05, 2.02, None, power=2)
    pred = _nested(2.05, 2.02, {"sub_solves": 3, "atol": 1e-6, "maxiter": 10}, power=2)
    newton = pred[0].model.nonlinear_solver
    assert newton.resumed == 1 and pred[1].fallbacks == 0
    assert pred[2].evaluations == nested[2].evaluations
    assert pred[1].records[0][1] == nested[1].records[0][1]  # Newton iterations
    for prob, log, _ in (nested, pred):
        assert_near_equal(prob.get_val("a"), 2.0, 1e-12)
        assert log.records[0][2] < 1e-11
    # a cold start that needs plain iterations after the nested ones does not resume
    cold = _nested(4.0, 3.0, {"sub_solves": 1, "atol": 1e-6, "maxiter": 10}, power=2)
    assert cold[0].model.nonlinear_solver.resumed == 0


def test_a_warm_start_is_solved_by_plain_newton_from_the_start():
    # an optimizer's next iterate: the phase starts from its own converged solution of
    # nearby inputs. With warm_sub_solves = 0 the predictor takes plain Newton steps from the
    # first one (no loop solve before it): the same answer for fewer evaluations of the
    # loop; a phase seeded again (before_solve) is solved from its seeds as a cold one
    runs = {}
    for warm in (None, 0):
        pred = {"sub_solves": 2, "atol": 1e-6, "maxiter": 10, "warm_sub_solves": warm}
        prob, log, comp = _nested(4.0, 3.0, pred, power=2)
        newton = prob.model.nonlinear_solver
        start, skipped = comp.evaluations, newton.skipped_evaluations
        prob.set_val("balance.rhs:a", 0.01)  # x = a**2 / 2 = 2.01
        prob.run_model()
        runs[warm] = (prob.get_val("a")[0], comp.evaluations - start, log)
        plain = newton.skipped_evaluations - skipped
        assert log.fallbacks == 0 and all(r[4] for r in log.records)
        if warm == 0:
            # its steps were plain: each evaluated once, by the line search
            assert plain > 0
            newton.before_solve = lambda: None  # re-seeded: a cold start again
            prob.set_val("balance.rhs:a", 0.02)
            prob.run_model()
            assert_near_equal(prob.get_val("a")[0], np.sqrt(4.04), 1e-12)
            assert newton._converged_before
    for a, _, _ in runs.values():
        assert_near_equal(a, np.sqrt(4.02), 1e-12)
    assert runs[0][1] < runs[None][1]


def test_predictor_that_diverges_is_undone():
    # from a = 10 the predictor's plain steps (after one nested step, to a = 5.2) go to
    # a = 2.99, 0.20, 27, -8e3, 2e11: the loop's residual, arctan(x - a**2 / 2), is flat
    # away from its root and Newton overshoots there. It does not reach its tolerance in 8
    # iterations, its iterate is forgotten and the nested solve, which re-converges the
    # loop after every step (a = 5.2, 2.99, 2.16, ...), converges from the seeds
    prob, log, _ = _nested(50.0, 10.0, {"sub_solves": 1, "atol": 1e-6, "maxiter": 8}, power=2)
    assert log.fallbacks == 1
    assert_near_equal(prob.get_val("a"), 2.0, 1e-12)
    assert_near_equal(prob.get_val("x"), 2.0, 1e-12)
    assert log.summary()["predictor_fallbacks"] == 1


def test_solve_log_counts_what_happened_since_a_mark():
    # an optimizer's evaluation is every phase solve after the previous one's mark
    log = SolveLog()
    log.add("seg01", 4, 1e-9, 1.0, True)
    log.backoffs, log.fallbacks = 3, 1
    mark = log.mark()
    log.add("seg01", 2, 1e-9, 1.0, True)
    log.add("seg02", 5, 1e-3, 1.0, False)
    log.backoffs += 2
    assert log.since(mark) == {"newton_iterations": 7, "line_search_backoffs": 2,
                               "predictor_fallbacks": 0, "round_off_stops": 0,
                               "converged": False}
    assert log.since(log.mark())["newton_iterations"] == 0


class NoisyLinear(om.ImplicitComponent):
    """``x - 2 + e_k = 0``, ``e_k = (-1)^k 1e-9 (1.5 + 0.5 sin k)`` at the k-th evaluation:
    after a Newton step (which removes ``e_(k-1)``) the residual is ``e_k - e_(k-1)``, between
    2e-9 and 4e-9 in size: a round-off floor, as a phase whose arithmetic cannot give less."""

    def setup(self):
        self.add_output("x", 10.0)
        self.declare_partials("x", "x", val=1.0)
        self.evaluations = 0

    def apply_nonlinear(self, inputs, outputs, residuals):
        self.evaluations += 1
        k = self.evaluations
        residuals["x"] = outputs["x"] - 2.0 + (-1.0) ** k * 1e-9 * (1.5 + 0.5 * np.sin(k))


def _noisy(floor_atol):
    prob = om.Problem(reports=False)
    prob.model.add_subsystem("c", NoisyLinear(), promotes=["*"])
    log = SolveLog()
    newton = PhaseNewton(log=log, floor_atol=floor_atol, solve_subsystems=False, maxiter=40,
                         atol=1e-10, rtol=1e-16, stall_limit=5, iprint=-1,
                         err_on_non_converge=True)
    newton.linesearch = ErrorBackoffLS(maxiter=5, iprint=-1)
    prob.model.nonlinear_solver = newton
    prob.model.linear_solver = om.DirectSolver()
    prob.setup()
    return prob, log


def test_a_stall_at_the_round_off_floor_is_converged():
    # the residual cannot fall below 2e-9 (atol 1e-10): Newton reaches x = 2 in one step,
    # then stalls there; accepted after stall_limit iterations instead of failing at maxiter
    prob, log = _noisy(1e-8)
    prob.run_model()
    (phase, iterations, residual, seconds, converged), = log.records
    assert converged and log.floor_stops == 1 and iterations <= 1 + 5 + 1
    assert_near_equal(prob.get_val("x"), 2.0, 1e-8)
    assert log.summary()["round_off_stops"] == 1
    # without the floor, or with a floor below the residual's, the solve fails as before
    for floor in (None, 1e-10):
        prob, log = _noisy(floor)
        with pytest.raises(om.AnalysisError):
            prob.run_model()
        assert log.floor_stops == 0 and not log.records[0][4]
