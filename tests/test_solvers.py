"""The phases' solver pieces: the back-off line search, the solve log, quiet trial points."""

import numpy as np
import openmdao.api as om
import pytest
from openmdao.utils.assert_utils import assert_near_equal

from t2t_mdao.run import FloatingPointCounter
from t2t_mdao.solvers import ErrorBackoffLS, PhaseNewton, SolveLog


class Arctan(om.ImplicitComponent):
    """``arctan(x - a) = 0`` with no answer (AnalysisError) for ``x <= x_min``.

    Newton converges from within 1.39 of the root and overshoots, further each step,
    from beyond."""

    def initialize(self):
        self.options.declare("x_min", default=-np.inf)

    def setup(self):
        self.add_input("a", 2.0)
        self.add_output("x", 10.0)
        self.declare_partials("x", ["x", "a"])

    def apply_nonlinear(self, inputs, outputs, residuals):
        if outputs["x"][0] <= self.options["x_min"]:
            raise om.AnalysisError(f"x = {outputs['x'][0]} has no answer")
        residuals["x"] = np.arctan(outputs["x"] - inputs["a"])

    def linearize(self, inputs, outputs, J):
        d = 1.0 / (1.0 + (outputs["x"] - inputs["a"]) ** 2)
        J["x", "x"] = d
        J["x", "a"] = -d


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
