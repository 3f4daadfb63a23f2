"""IPOPT as an OpenMDAO driver through cyipopt (the ``[ipopt]`` extra), without pyOptSparse.

:class:`IpoptDriver` hands the problem to IPOPT's interior-point method in the driver's
scaled space: the design variables with their bounds, every constraint (equality,
one-sided and double-sided, linear ones with the Jacobian computed once), the objective
and the analytic total derivatives (``compute_totals``; IPOPT gets the constraint Jacobian
dense in its nonlinear rows and at the non-zeros of its linear rows) and a limited-memory
quasi-Newton Hessian.

A model evaluation that raises ``om.AnalysisError`` returns the model to its last
converged evaluation (states and Newton unknowns included) and tells IPOPT that the
evaluation failed (``cyipopt.CyIpoptEvaluationError``): IPOPT cuts the step back and tries
a shorter one (or, where no step is left, goes into its restoration phase). After
``max_failures`` such failures the next one stops IPOPT and its error propagates, as from
:class:`~t2t_mdao.studies.drivers.BackOffScipyDriver`.

cyipopt is imported only when an :class:`IpoptDriver` is made (``pip install
"t2t-mdao[ipopt]"``, the PyPI wheel ``cyipopt-wheels`` with IPOPT built in); without it
the driver raises a one-line :class:`~t2t_mdao.errors.UserInputError`.

The driver uses these OpenMDAO internals, as the installed ``ScipyOptimizeDriver`` and
``pyOptSparseDriver`` do (pinned by ``openmdao<3.46``; each checked by name in
``tests/studies/test_ipopt_driver.py``, see :data:`OPENMDAO_INTERNALS`): the driver's
``_designvars``, ``_cons``, ``_objs``, its design-variable vector ``_vectors`` with
``_set_design_vars`` (the scaled optimizer vector into the model), the scaled bounds of
``_autoscaler.get_bounds_scaling``, the counted ``_run_solve_nonlinear`` and
``_compute_totals`` (``driver.result.model_evals`` / ``deriv_evals``),
``openmdao.core.driver.RecordingDebugging`` (one driver case per evaluation), the
relevance context ``model._relevance.nonlinear_active`` and the model's output vector
``model._outputs`` (``asarray`` / ``set_val``: the snapshot of a converged evaluation).
"""

import sys

import numpy as np
import openmdao.api as om
from openmdao.core.driver import Driver, RecordingDebugging
from scipy.optimize import OptimizeResult

from t2t_mdao.errors import UserInputError

#: IPOPT's return statuses that are a solution: 0 ``Solve_Succeeded``, 1
#: ``Solved_To_Acceptable_Level`` (pyOptSparse's IPOPT counts the same two).
SUCCESS_STATUSES = (0, 1)

#: Bounds at or beyond this magnitude are no bound for IPOPT (its ``nlp_upper_bound_inf``
#: is 1e19).
_NO_BOUND = 1.0e20

#: The OpenMDAO internals this module uses: (object, attribute), the objects being an
#: :class:`IpoptDriver` after a run, its problem's model and the module
#: ``openmdao.core.driver``.
OPENMDAO_INTERNALS = (("driver", "_designvars"), ("driver", "_cons"), ("driver", "_objs"),
                      ("driver", "_vectors"), ("driver", "_set_design_vars"),
                      ("driver", "_autoscaler"), ("driver", "_run_solve_nonlinear"),
                      ("driver", "_compute_totals"), ("driver", "_total_jac"),
                      ("driver", "_check_for_missing_objective"),
                      ("driver", "_check_for_invalid_desvar_values"),
                      ("driver", "_coloring_info"),
                      ("model", "_relevance"), ("model", "_outputs"),
                      ("openmdao.core.driver", "RecordingDebugging"))

INSTALL_HINT = 'pip install "t2t-mdao[ipopt]"'


def import_cyipopt(what="optimizer 'IPOPT'"):
    """Import cyipopt (lazily: the package runs without it).

    Parameters
    ----------
    what : str
        What asked for IPOPT, as the error message names it (a case field or an option).

    Returns
    -------
    module
        ``cyipopt``.

    Raises
    ------
    UserInputError
        One line naming ``what``, the install command and the optimizers allowed without it.
    """
    try:
        import cyipopt
    except ImportError:
        raise UserInputError(f"{what} needs cyipopt, which is not installed ({INSTALL_HINT}); "
                             f"allowed without it: SLSQP") from None
    return cyipopt


class _Nlp:
    """The callbacks cyipopt calls (``problem_obj`` of ``cyipopt.Problem``), each handed to
    the driver."""

    def __init__(self, driver, structure):
        self._driver = driver
        self._structure = structure

    def objective(self, x):
        return self._driver._evaluate(x)[0]

    def constraints(self, x):
        return self._driver._evaluate(x)[1]

    def gradient(self, x):
        return self._driver._derivatives(x)[0]

    def jacobianstructure(self):
        return self._structure

    def jacobian(self, x):
        return self._driver._derivatives(x)[1][self._structure]

    def intermediate(self, alg_mod, iter_count, obj_value, inf_pr, inf_du, mu, d_norm,
                     regularization_size, alpha_du, alpha_pr, ls_trials):
        return self._driver._intermediate(iter_count)


class IpoptDriver(Driver):
    """IPOPT (cyipopt) as an OpenMDAO optimization driver.

    Design variables, constraints and the objective are handed to IPOPT scaled as declared
    (``ref``/``ref0``/``scaler``/``adder``); derivatives are OpenMDAO's analytic totals. A
    model evaluation that raises ``om.AnalysisError`` is reported to IPOPT as a failed
    evaluation (it cuts the step back); the model returns to its last converged
    evaluation. After ``max_failures`` failures the next one stops IPOPT and the error
    propagates; :meth:`restore_last_good` then returns the model to its last converged
    evaluation.

    Parameters
    ----------
    **kwargs : dict
        Driver options:

        * ``maxiter`` (int, 200): IPOPT iterations (``max_iter``);
        * ``tol`` (float, 1e-8, dimensionless): IPOPT's convergence tolerance on its scaled
          NLP (``tol``);
        * ``max_failures`` (int, 10): failed model evaluations backed off from before the
          next one stops the run;
        * ``print_level`` (int, 0): IPOPT's output (0 quiet, 5 its iteration table); its
          banner is always off;
        * ``hessian_approximation`` (str): ``'limited-memory'`` (the models have no second
          derivatives);
        * ``ipopt_options`` (dict, optional): further IPOPT options ``{name: value}``,
          applied last (they override the above);
        * ``optimizer`` (str): ``'IPOPT'``, the name that ``optimization.json`` records.

    Attributes
    ----------
    failed_evaluations : int
        Failed model evaluations of the last run.
    optimize_result : scipy.optimize.OptimizeResult or None
        The last run's result: ``x`` (scaled), ``fun`` (scaled objective), ``status`` and
        ``message`` (IPOPT's), ``success``, ``nit`` (IPOPT iterations, restoration ones
        included), ``nfev`` (model evaluations, failed ones included: the driver's
        ``iter_count`` and recorded cases; ``result.model_evals`` counts those that
        returned) and ``njev`` (total-derivative evaluations).
    """

    def __init__(self, **kwargs):
        super().__init__(**kwargs)
        self._cyipopt = import_cyipopt()
        self.supports["optimization"] = True
        self.supports["gradients"] = True
        self.supports["inequality_constraints"] = True
        self.supports["equality_constraints"] = True
        self.supports["two_sided_constraints"] = True
        self.supports["linear_constraints"] = True
        self.supports["simultaneous_derivatives"] = True
        self.supports["multiple_objectives"] = False
        self.supports["active_set"] = False
        self.supports["integer_design_vars"] = False
        self.supports["distributed_design_vars"] = False
        self.supports._read_only = True
        self.failed_evaluations = 0
        self.optimize_result = None
        self.fail = False
        self._last_good = None
        self._reset_run_state()

    def _declare_options(self):
        self.options.declare("optimizer", default="IPOPT", values=("IPOPT",),
                             desc="the optimizer (IPOPT through cyipopt)")
        self.options.declare("maxiter", default=200, types=int, lower=0,
                             desc="IPOPT iterations (max_iter)")
        self.options.declare("tol", default=1.0e-8, types=float, lower=0.0,
                             desc="IPOPT convergence tolerance on its scaled NLP (tol)")
        self.options.declare("max_failures", default=10, types=int, lower=0,
                             desc="failed evaluations to back off from before stopping")
        self.options.declare("print_level", default=0, types=int, lower=0, upper=12,
                             desc="IPOPT output: 0 quiet, 5 its iteration table")
        self.options.declare("hessian_approximation", default="limited-memory",
                             values=("limited-memory",),
                             desc="IPOPT Hessian: quasi-Newton (no second derivatives)")
        self.options.declare("ipopt_options", default=None, types=dict, allow_none=True,
                             desc="further IPOPT options {name: value}, applied last")

    def _get_name(self):
        return "IpoptDriver"

    def _setup_driver(self, problem):
        super()._setup_driver(problem)
        if len(self._objs) > 1:
            raise RuntimeError(f"{self.msginfo} does not support multiple objectives.")

    def _reset_run_state(self):
        self._exc_info = None
        self._x_model = None  # the design (scaled) of the model's current converged state
        self._values = None  # its objective and constraints (scaled)
        self._jac = None  # its gradient and constraint Jacobian (scaled), once computed
        self._nit = 0

    # -- the run ---------------------------------------------------------------------------

    def run(self):
        """Run IPOPT from the model's current design.

        Returns
        -------
        bool
            True if IPOPT did not reach a solution (the OpenMDAO driver convention).
        """
        self.result.reset()
        prob = self._problem()
        model = prob.model
        self.iter_count = 0
        self.failed_evaluations = 0
        self.optimize_result = None
        self._last_good = None
        self._total_jac = None
        self._total_jac_linear = None
        self._reset_run_state()
        self._check_for_missing_objective()
        self._check_for_invalid_desvar_values()

        # the initial evaluation (an error here propagates: there is nothing to back off to)
        with RecordingDebugging(self._get_name(), self.iter_count, self):
            with model._relevance.nonlinear_active("iter"):
                self._run_solve_nonlinear()
            self.iter_count += 1
        dvs = self.get_design_var_values()
        self._dvlist = list(self._designvars)
        x0 = np.concatenate([np.atleast_1d(dvs[n]).ravel() for n in self._dvlist])
        if x0.size == 0:
            raise RuntimeError("Problem has no design variables.")
        self._accept(x0.copy(), self._read_values())

        lower, upper = self._design_bounds()
        cl, cu, linear_rows = self._constraint_bounds()
        self._obj_and_nlcons = list(self._objs) + [n for n, m in self._cons.items()
                                                   if not m["linear"]]
        lincons = [n for n, m in self._cons.items() if m["linear"]]
        self._lin_jac = None
        if lincons:
            self._lin_jac = np.atleast_2d(self._compute_totals(
                of=lincons, wrt=self._dvlist, return_format="array"))
        # the constraint Jacobian's non-zeros: every entry of a nonlinear row, the structural
        # non-zeros of a linear one (its Jacobian is constant)
        mask = np.ones((cl.size, x0.size), dtype=bool)
        if lincons:
            mask[linear_rows] = self._lin_jac != 0.0
        structure = np.nonzero(mask)
        self._linear_rows = linear_rows

        # total-derivative coloring, where one is declared
        prob.get_total_coloring(self._coloring_info, run_model=False)

        nlp = self._cyipopt.Problem(n=int(x0.size), m=int(cl.size),
                                    problem_obj=_Nlp(self, structure),
                                    lb=lower, ub=upper, cl=cl, cu=cu)
        self._set_ipopt_options(nlp)
        x, info = nlp.solve(x0)
        if self._exc_info is not None:
            self._reraise()
        status = int(info["status"])
        message = info["status_msg"]
        message = message.decode() if isinstance(message, bytes) else str(message)

        # leave the model at IPOPT's answer (its last evaluation may have been a trial step)
        self.fail = status not in SUCCESS_STATUSES
        if not np.array_equal(x, self._x_model):
            try:
                self._evaluate(x)
            except self._cyipopt.CyIpoptEvaluationError:
                if self._exc_info is not None:
                    self._reraise()
                self.fail = True
                message = (f"{message} The final design could not be evaluated; the model "
                           f"holds its last converged evaluation.")
        self.optimize_result = OptimizeResult(
            x=self._x_model.copy(), fun=float(self._values[0]), status=status,
            message=message, success=not self.fail, nit=self._nit,
            nfev=int(self.iter_count), njev=int(self.result.deriv_evals))
        return self.fail

    def _set_ipopt_options(self, nlp):
        # honor_original_bounds: IPOPT relaxes the bounds by 1e-8 (bound_relax_factor);
        # its answer is projected back into them (re-evaluated there if it moved)
        opts = {"sb": "yes", "print_level": self.options["print_level"],
                "max_iter": self.options["maxiter"], "tol": self.options["tol"],
                "hessian_approximation": self.options["hessian_approximation"],
                "honor_original_bounds": "yes"}
        opts.update(self.options["ipopt_options"] or {})
        for name, value in opts.items():
            nlp.add_option(name, value)

    def _design_bounds(self):
        """IPOPT's variable bounds: the scaled design-variable bounds, flat."""
        bounds = self._autoscaler.get_bounds_scaling("design_var")
        lower, upper = [], []
        for name, meta in self._designvars.items():
            size = meta["size"]
            lower.append(_flat_bound(bounds[name].lower, size, -_NO_BOUND))
            upper.append(_flat_bound(bounds[name].upper, size, _NO_BOUND))
        return np.concatenate(lower), np.concatenate(upper)

    def _constraint_bounds(self):
        """IPOPT's constraint bounds (scaled, flat, in the order of ``_cons``) and the rows
        of the linear constraints."""
        bounds = self._autoscaler.get_bounds_scaling("constraint")
        cl, cu, linear_rows = [], [], []
        row = 0
        for name, meta in self._cons.items():
            size = np.atleast_1d(self._con_values[name]).size
            b = bounds[name]
            if meta["equals"] is not None:
                eq = _flat_bound(b.equals, size, 0.0)
                cl.append(eq)
                cu.append(eq)
            else:
                cl.append(_flat_bound(b.lower, size, -_NO_BOUND))
                cu.append(_flat_bound(b.upper, size, _NO_BOUND))
            if meta["linear"]:
                linear_rows.extend(range(row, row + size))
            row += size
        empty = np.zeros(0)
        return (np.concatenate(cl) if cl else empty, np.concatenate(cu) if cu else empty,
                np.array(linear_rows, dtype=int))

    # -- evaluations -----------------------------------------------------------------------

    def _read_values(self):
        """The scaled objective and constraints of the model's current state."""
        f = float(np.real(next(iter(self.get_objective_values().values()))).ravel()[0])
        self._con_values = self.get_constraint_values()
        g = [np.atleast_1d(v).ravel() for v in self._con_values.values()]
        return f, (np.concatenate(g) if g else np.zeros(0))

    def _accept(self, x, values):
        """A converged evaluation: the model's state, kept as the one to return to."""
        self._x_model, self._values, self._jac = x, values, None
        self._last_good = (self._problem().model._outputs.asarray().copy(), x, values,
                           self._con_values)

    def restore_last_good(self):
        """Return the model to its last converged evaluation (after a failure stopped the
        run); False if there is none."""
        if self._last_good is None:
            return False
        outputs, x, values, con_values = self._last_good
        self._problem().model._outputs.set_val(outputs)
        self._x_model, self._values, self._con_values, self._jac = x, values, con_values, None
        return True

    def _stop(self):
        """Keep the exception being handled (re-raised when IPOPT returns) and stop IPOPT:
        the evaluation fails and every later callback fails at once."""
        if self._exc_info is None:
            self._exc_info = sys.exc_info()
        return self._cyipopt.CyIpoptEvaluationError("stopped: " + str(self._exc_info[1]))

    def _evaluate(self, x):
        """The scaled objective and constraints at ``x`` (scaled), running the model unless
        it is there already.

        Raises ``cyipopt.CyIpoptEvaluationError`` where the model could not be evaluated
        (the model is then back at its last converged evaluation).
        """
        if self._exc_info is not None:
            raise self._cyipopt.CyIpoptEvaluationError("the run is stopping")
        if self._x_model is not None and np.array_equal(x, self._x_model):
            return self._values
        model = self._problem().model
        try:
            try:
                self._vectors["design_var"].set_data(x, driver_scaling=True)
                self._set_design_vars(driver_scaling=True)
                with RecordingDebugging(self._get_name(), self.iter_count, self):
                    self.iter_count += 1
                    with model._relevance.nonlinear_active("iter"):
                        self._run_solve_nonlinear()
                values = self._read_values()
                if not (np.isfinite(values[0]) and np.all(np.isfinite(values[1]))):
                    raise om.AnalysisError("the model returned a non-finite objective or "
                                           "constraint")
            except om.AnalysisError:
                if self.failed_evaluations >= self.options["max_failures"]:
                    raise
                self.failed_evaluations += 1
                self.restore_last_good()
                raise self._cyipopt.CyIpoptEvaluationError("failed model evaluation") from None
        except self._cyipopt.CyIpoptEvaluationError:
            raise
        except BaseException:  # too many failures, an interrupt, an internal error: stop
            raise self._stop() from None
        self._accept(np.array(x, dtype=float), values)
        return values

    def _derivatives(self, x):
        """Gradient of the objective and the full constraint Jacobian at ``x`` (scaled)."""
        self._evaluate(x)
        if self._jac is None:
            try:
                jac = np.atleast_2d(self._compute_totals(of=self._obj_and_nlcons,
                                                         wrt=self._dvlist,
                                                         return_format="array"))
            except BaseException:
                raise self._stop() from None
            n = jac.shape[1]
            m = self._values[1].size
            full = np.empty((m, n))
            nonlinear = np.setdiff1d(np.arange(m), self._linear_rows)
            full[nonlinear] = jac[1:]
            if self._linear_rows.size:
                full[self._linear_rows] = self._lin_jac
            self._jac = (jac[0].copy(), full)
        return self._jac

    def _intermediate(self, iter_count):
        """IPOPT's per-iteration callback: count the iteration; False stops IPOPT."""
        self._nit = int(iter_count)
        return self._exc_info is None


def _flat_bound(value, size, default):
    """A bound as a flat float array of ``size`` (``default`` where there is none; infinite
    values as IPOPT's no-bound)."""
    if value is None:
        return np.full(size, default)
    arr = np.broadcast_to(np.asarray(value, dtype=float).ravel(), (size,)).copy()
    return np.clip(arr, -_NO_BOUND, _NO_BOUND)
