"""A seeded phase's first Newton step that fails only once its subsystems are re-solved.

The engineering physics' ODE (t2t_mdao/mission/ode.py) is solved by Newton with its
subsystems re-solved after every step. A phase seeded from the previous phase's end starts
the fan balances' source pressure (the ram pressure, computed downstream of its consumers)
at the previous end's value; the first step, linearized there, drops the balances to the
ram pressure of a climb's upper nodes, where the exchanger chokes once its flow and friction
are recomputed, but not at the step's linear extrapolation, which is all the line search
used to evaluate (seg08 of the mission of cases/data/hx_sizes_global_mission.json). The toy
below has the same structure: a balance upstream of the explicit output it reads, and a
component that has no answer at the re-solved step only.
"""

import numpy as np
import openmdao.api as om
import pytest
from openmdao.utils.assert_utils import assert_near_equal

from t2t_mdao.mission.solvers import ErrorBackoffLS, ResolvedNewton

#: the balance's solution: w = sqrt(x) = 2
X_SOLUTION = 4.0


class Balance(om.ImplicitComponent):
    """``w - 2 = 0``, with ``w`` computed downstream (an explicit output re-solved after
    every Newton step)."""

    def setup(self):
        self.add_input("w", 1.0)
        self.add_output("x", 1.0, lower=1e-3)
        self.declare_partials("x", "w", val=1.0)

    def apply_nonlinear(self, inputs, outputs, residuals):
        residuals["x"] = inputs["w"] - 2.0


class Root(om.ExplicitComponent):
    """``w = sqrt(x)``: concave, so its linear extrapolation overestimates it."""

    def setup(self):
        self.add_input("x", 1.0)
        self.add_output("w", 1.0)
        self.declare_partials("w", "x")

    def compute(self, inputs, outputs):
        outputs["w"] = np.sqrt(inputs["x"])

    def compute_partials(self, inputs, partials):
        partials["w", "x"] = 0.5 / np.sqrt(inputs["x"])


class Core(om.ExplicitComponent):
    """No answer (``om.AnalysisError``, as a choked exchanger) for ``w < w_min``; counts
    its evaluations."""

    def initialize(self):
        self.options.declare("w_min", default=1.9)
        self.evaluations = 0

    def setup(self):
        self.add_input("w", 1.0)
        self.add_output("c", 1.0)
        self.declare_partials("c", "w", val=1.0)

    def compute(self, inputs, outputs):
        self.evaluations += 1
        if inputs["w"][0] < self.options["w_min"]:
            raise om.AnalysisError(f"w = {inputs['w'][0]:.4g} has no answer")
        outputs["c"] = inputs["w"]


def _solve(x0, resolved):
    """Newton on the toy from ``x = x0`` (the downstream ``w`` seeded consistently): the
    engineering ODE's solver (``resolved``) or the one it had before. Returns the problem,
    the core and the iterates of x."""
    prob = om.Problem(reports=False)
    model = prob.model
    model.add_subsystem("balance", Balance(), promotes=["*"])
    model.add_subsystem("root", Root(), promotes=["*"])
    core = model.add_subsystem("core", Core(), promotes=["*"])
    newton = (ResolvedNewton if resolved else om.NewtonSolver)(
        solve_subsystems=True, max_sub_solves=100, maxiter=30, atol=1e-12, rtol=1e-14,
        iprint=-1, err_on_non_converge=True)
    newton.linesearch = ErrorBackoffLS(maxiter=12, retry_on_analysis_error=True,
                                       bound_enforcement="vector", iprint=-1,
                                       subsolve_trial=resolved)
    model.nonlinear_solver = newton
    model.linear_solver = om.DirectSolver()
    prob.setup()
    prob.set_val("x", x0)
    prob.set_val("w", np.sqrt(x0))
    iterates = []
    step = newton._single_iteration

    def single_iteration():
        step()
        iterates.append(float(prob.get_val("x")[0]))

    newton._single_iteration = single_iteration
    prob.run_model()
    return prob, core, iterates


def test_a_step_failing_only_where_re_solved_is_backed_off():
    # from x = 9 (w = 3) the first step goes to x = 3: extrapolated, w = 2.0 has an answer,
    # re-solved, w = sqrt(3) = 1.73 has none. Judged at the extrapolation the step was taken
    # and the solve failed in the re-solve after it; judged re-solved, it is halved (x = 6)
    # and Newton converges
    with pytest.raises(om.AnalysisError, match="has no answer"):
        _solve(9.0, resolved=False)
    prob, _, iterates = _solve(9.0, resolved=True)
    assert_near_equal(prob.get_val("x"), X_SOLUTION, 1e-12)
    assert_near_equal(iterates[0], 6.0, 1e-12)


def test_steps_with_an_answer_are_the_same_with_fewer_evaluations():
    # from x = 5 no step fails: the same iterates to the last bit, and one evaluation fewer
    # per iteration (the line search's evaluation is the iteration's own)
    _, core0, plain = _solve(5.0, resolved=False)
    _, core1, resolved = _solve(5.0, resolved=True)
    assert len(plain) > 2 and resolved == plain
    assert core1.evaluations == core0.evaluations - len(plain)
