"""Optimizer drivers: pyOptSparse (IPOPT/SNOPT) when it is installed, SciPy SLSQP otherwise
(optionally backing off from failed model evaluations), and IPOPT without pyOptSparse through
cyipopt (:class:`~t2t_mdao.studies.ipopt_driver.IpoptDriver`, the ``[ipopt]`` extra).

This module and :mod:`t2t_mdao.studies.ipopt_driver` (its own list, checked in
``tests/studies/test_ipopt_driver.py``) are the places where the optimization reaches into
OpenMDAO internals (pinned by ``openmdao<3.46`` in pyproject.toml, and each checked by name in
``tests/studies/test_optimize.py::test_the_openmdao_internals_of_the_drivers_are_there``, which
fails with the list of what an upgrade removed):

* ``ScipyOptimizeDriver._objfunc`` (overridden: an evaluation that raised
  ``om.AnalysisError`` is answered with the last converged one), its ``_exc_info`` (the error
  SciPy re-raises) and ``_con_cache`` (the constraints of the last evaluation);
* ``ScipyOptimizeDriver._scipy_optimize_result`` (SciPy's own result: iterations, message);
* the model's output vector ``model._outputs`` (``asarray``/``set_val``: the snapshot of a
  converged evaluation, states and Newton unknowns included).
"""

import importlib.util

import numpy as np
import openmdao.api as om

from t2t_mdao.errors import UserInputError
from t2t_mdao.studies.ipopt_driver import IpoptDriver, import_cyipopt

#: The optimizers a driver can be made for (besides ``'auto'``).
OPTIMIZERS = ("SLSQP", "IPOPT", "SNOPT")


def pyoptsparse_has(name):
    """Whether pyOptSparse is installed with the optimizer ``name`` (``'SNOPT'``, ``'IPOPT'``)."""
    if importlib.util.find_spec("pyoptsparse") is None:
        return False
    try:
        from pyoptsparse import OPT
    except Exception:  # a broken pyoptsparse install must not stop the study
        return False
    try:
        OPT(name)
    except Exception:
        return False
    return True


def pyoptsparse_optimizer():
    """Name of the best pyOptSparse optimizer that is installed, or None.

    SNOPT is preferred over IPOPT; pyOptSparse's own SLSQP is not used (SciPy's is the
    fallback either way).
    """
    return next((name for name in ("SNOPT", "IPOPT") if pyoptsparse_has(name)), None)


def resolve_optimizer(optimizer=None, what=None):
    """The optimizer a driver is made for, checked to be installed.

    Parameters
    ----------
    optimizer : str, optional
        ``'auto'`` or None (the best pyOptSparse optimizer, else SciPy SLSQP), ``'SLSQP'``,
        ``'IPOPT'`` (pyOptSparse's, else cyipopt's) or ``'SNOPT'`` (pyOptSparse's), in any
        case.
    what : str, optional
        Where the choice was made, as an error names it (``"optimize.optimizer = 'IPOPT'"``,
        ``"--optimizer 'ipopt'"``); ``"optimizer '<optimizer>'"`` by default.

    Returns
    -------
    str
        One of :data:`OPTIMIZERS`.

    Raises
    ------
    UserInputError
        One line naming ``what`` and the allowed values: an unknown optimizer, SNOPT without
        pyOptSparse, IPOPT with neither pyOptSparse's nor cyipopt.
    """
    if optimizer is None or str(optimizer).lower() == "auto":
        return pyoptsparse_optimizer() or "SLSQP"
    what = what or f"optimizer {optimizer!r}"
    name = str(optimizer).upper()
    if name not in OPTIMIZERS:
        raise UserInputError(f"{what} is not allowed; allowed: auto, SLSQP, IPOPT, SNOPT")
    if name == "SNOPT" and not pyoptsparse_has("SNOPT"):
        raise UserInputError(f"{what} needs pyOptSparse with SNOPT, which is not installed; "
                             f"allowed: auto, SLSQP or IPOPT")
    if name == "IPOPT" and not pyoptsparse_has("IPOPT"):
        import_cyipopt(what)
    return name


class BackOffScipyDriver(om.ScipyOptimizeDriver):
    """``ScipyOptimizeDriver`` that backs off from failed model evaluations.

    A model evaluation that raises ``om.AnalysisError`` (a Newton solve that does not
    converge, an exchanger that cannot be sized) restores the model's outputs to its last
    converged evaluation and reports that evaluation's constraints and its objective times
    ``1 + penalty``: the SLSQP line search then shortens the step. After ``max_failures``
    failures the error propagates (the optimizer stops; the recorder holds every evaluation).
    """

    def _declare_options(self):
        super()._declare_options()
        self.options.declare("max_failures", default=10, types=int, lower=0,
                             desc="failed evaluations to back off from before stopping")
        self.options.declare("penalty", default=0.1, types=float, lower=0.0,
                             desc="relative objective penalty of a failed evaluation")

    def __init__(self, **kwargs):
        super().__init__(**kwargs)
        self.failed_evaluations = 0
        # the last converged evaluation; kept across the problem's later set-ups
        # (`run_model` after `run_driver` sets the driver up again) until the next run
        self._last_good = None

    def run(self):
        """Run the optimization (a fresh count of failed evaluations)."""
        self.failed_evaluations = 0
        self._last_good = None
        return super().run()

    def _snapshot(self, f):
        # the whole output vector: states, Newton unknowns and the design variables
        self._last_good = (self._problem().model._outputs.asarray().copy(),
                           float(np.real(f)), self._con_cache)

    def restore_last_good(self):
        """Return the model to its last converged evaluation (after the optimizer stopped on
        a failure); False if there is none."""
        if self._last_good is None:
            return False
        self._problem().model._outputs.set_val(self._last_good[0])
        return True

    def _objfunc(self, x_new):
        model = self._problem().model
        if self._last_good is None:
            # the driver's initial run converged (it raises otherwise): the first fallback
            self._snapshot(next(iter(self.get_objective_values().values())))
        f = super()._objfunc(x_new)
        exc = self._exc_info
        if exc is None:
            self._snapshot(f)
            return f
        if (not issubclass(exc[0], om.AnalysisError)
                or self.failed_evaluations >= self.options["max_failures"]):
            return f  # re-raised when SciPy returns
        self._exc_info = None
        self.failed_evaluations += 1
        outputs, f_good, cons = self._last_good
        model._outputs.set_val(outputs)
        self._con_cache = cons
        return f_good + self.options["penalty"] * max(abs(f_good), 1.0)


#: The OpenMDAO internals this module uses: (object, attribute).
OPENMDAO_INTERNALS = (("ScipyOptimizeDriver", "_objfunc"), ("ScipyOptimizeDriver", "_exc_info"),
                      ("ScipyOptimizeDriver", "_con_cache"),
                      ("ScipyOptimizeDriver", "_scipy_optimize_result"),
                      ("model._outputs", "asarray"), ("model._outputs", "set_val"))


def scipy_result(driver):
    """The SciPy ``OptimizeResult`` of a driver's last run: SciPy's own for a SciPy driver,
    :attr:`IpoptDriver.optimize_result <t2t_mdao.studies.ipopt_driver.IpoptDriver>` for
    IPOPT through cyipopt (``nit``, ``message``: IPOPT's status text); None for other drivers
    or before a run."""
    if isinstance(driver, IpoptDriver):
        return driver.optimize_result
    return getattr(driver, "_scipy_optimize_result", None)


def make_optimizer_driver(maxiter=200, tol=1e-8, optimizer=None, disp=False, back_off=None):
    """Return a gradient-based optimizer driver.

    Parameters
    ----------
    maxiter : int
        Iteration limit.
    tol : float
        Convergence tolerance (SLSQP ``tol``; IPOPT ``tol``; SNOPT optimality tolerance).
    optimizer : str, optional
        ``'SLSQP'`` forces SciPy; ``'IPOPT'`` is pyOptSparse's IPOPT where pyOptSparse has it,
        else :class:`~t2t_mdao.studies.ipopt_driver.IpoptDriver` (cyipopt); ``'SNOPT'`` needs
        pyOptSparse. By default (None or ``'auto'``) the best pyOptSparse optimizer, else
        SciPy SLSQP (:func:`resolve_optimizer`).
    disp : bool
        Let the optimizer print its progress.
    back_off : dict, optional
        ``max_failures`` and ``penalty`` of a :class:`BackOffScipyDriver` for SciPy SLSQP;
        an :class:`~t2t_mdao.studies.ipopt_driver.IpoptDriver` takes its ``max_failures``
        (IPOPT cuts its step back from a failed evaluation itself, as pyOptSparse's
        optimizers do).
    """
    name = resolve_optimizer(optimizer)
    if name == "SLSQP":
        if back_off is not None:
            return BackOffScipyDriver(optimizer="SLSQP", maxiter=maxiter, tol=tol, disp=disp,
                                      **back_off)
        return om.ScipyOptimizeDriver(optimizer="SLSQP", maxiter=maxiter, tol=tol, disp=disp)
    if name == "IPOPT" and not pyoptsparse_has("IPOPT"):
        failures = {} if back_off is None else {"max_failures": back_off["max_failures"]}
        return IpoptDriver(maxiter=maxiter, tol=float(tol), print_level=5 if disp else 0,
                           **failures)
    driver = om.pyOptSparseDriver(optimizer=name, print_results=disp)
    if name == "IPOPT":
        driver.opt_settings.update({"max_iter": maxiter, "tol": tol,
                                    "print_level": 5 if disp else 0})
    elif name == "SNOPT":
        driver.opt_settings.update({"Major iterations limit": maxiter,
                                    "Major optimality tolerance": tol,
                                    "iPrint": -1 if not disp else 18})
    return driver
