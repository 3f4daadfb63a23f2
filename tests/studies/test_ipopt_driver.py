"""IPOPT through cyipopt as an OpenMDAO driver (t2t_mdao/studies/ipopt_driver.py): optima of
problems with known answers, scaling, equality and double-sided constraints, linear
constraints, back-off from failed evaluations, recording, the driver choice, an HX sizing
and the ``--optimizer`` flag. They need the ``[ipopt]`` extra (cyipopt), which CI installs.

The optima are checked to 1e-6: IPOPT stops at ``tol`` 1e-10 (1e-9 for the Sellar problem)
on its scaled KKT error, but relaxes every bound by 1e-8 (its ``bound_relax_factor``), so an
active constraint may be off by ~1e-8 relative; 1e-6 leaves room for that and still tells a
wrong active set (which moves the optimum by O(1)) from the right one.
"""

import json
import sys

import numpy as np
import openmdao.api as om
import openmdao.core.driver as om_driver
import pytest
from openmdao.test_suite.components.sellar import SellarDerivatives

from t2t_mdao.cli import main
from t2t_mdao.config.data import cases_dir
from t2t_mdao.config.mission_case import load_mission_case
from t2t_mdao.errors import UserInputError
from t2t_mdao.studies import drivers
from t2t_mdao.studies.drivers import (
    BackOffScipyDriver,
    make_optimizer_driver,
    resolve_optimizer,
    scipy_result,
)
from t2t_mdao.studies.hx_sizing import size_hx
from t2t_mdao.studies.ipopt_driver import OPENMDAO_INTERNALS, IpoptDriver
from t2t_mdao.studies.optimize import make_driver, optimize_case, optimize_settings

from helpers import short_case_data

TOL = 1e-6  # see the module docstring

#: The Sellar optimum (OpenMDAO's own tests): objective, z, x.
SELLAR_OBJ, SELLAR_Z, SELLAR_X = 3.18339395, (1.97763888, 0.0), 0.0


def _sellar(scaled=False):
    prob = om.Problem(model=SellarDerivatives(), reports=False)
    m = prob.model
    m.nonlinear_solver = om.NonlinearBlockGS(atol=1e-12, rtol=1e-12, iprint=-1)
    if scaled:  # ref/ref0 on the design variables, ref and scaler/adder on the responses
        m.add_design_var("z", lower=np.array([-10.0, 0.0]), upper=np.array([10.0, 10.0]),
                         ref0=np.array([-10.0, 0.0]), ref=np.array([10.0, 10.0]))
        m.add_design_var("x", lower=0.0, upper=10.0, scaler=0.5, adder=1.0)
        m.add_objective("obj", ref=10.0, ref0=1.0)
        m.add_constraint("con1", upper=0.0, ref=3.0)
        m.add_constraint("con2", upper=0.0, scaler=0.01, adder=5.0)
    else:
        m.add_design_var("z", lower=np.array([-10.0, 0.0]), upper=np.array([10.0, 10.0]))
        m.add_design_var("x", lower=0.0, upper=10.0)
        m.add_objective("obj")
        m.add_constraint("con1", upper=0.0)
        m.add_constraint("con2", upper=0.0)
    prob.driver = IpoptDriver(tol=1e-9)
    prob.setup()
    return prob


@pytest.mark.parametrize("scaled", [False, True])
def test_sellar_reaches_the_known_optimum(scaled, capfd):
    prob = _sellar(scaled)
    result = prob.run_driver()
    assert result.success
    assert prob.get_val("obj")[0] == pytest.approx(SELLAR_OBJ, rel=TOL)
    assert prob.get_val("z")[0] == pytest.approx(SELLAR_Z[0], rel=TOL)
    # z[1] and x sit on their lower bounds: the answer is projected onto them
    assert 0.0 <= prob.get_val("z")[1] < TOL and 0.0 <= prob.get_val("x")[0] < TOL
    res = prob.driver.optimize_result
    assert res.success and res.status == 0 and "locally optimal" in res.message
    assert res is scipy_result(prob.driver)
    # counted: an OpenMDAO iteration per model evaluation, IPOPT's iterations apart
    assert 5 < res.nit < 100 and result.model_evals == prob.driver.iter_count == res.nfev
    assert res.nfev > res.nit
    assert result.deriv_evals >= res.nit
    assert prob.driver.options["optimizer"] == "IPOPT"
    # quiet: no IPOPT banner or table on the terminal (IPOPT prints from C, hence capfd)
    assert capfd.readouterr().out == ""


def test_the_openmdao_internals_of_the_ipopt_driver_are_there():
    # an OpenMDAO upgrade that renames one of them fails here, by name
    prob = _sellar()
    prob.run_driver()
    objects = {"driver": prob.driver, "model": prob.model, "openmdao.core.driver": om_driver}
    gone = [f"{obj}.{attr}" for obj, attr in OPENMDAO_INTERNALS
            if not hasattr(objects[obj], attr)]
    assert not gone, gone


def test_an_iteration_limit_stops_cleanly_with_ipopts_message():
    prob = _sellar()
    prob.driver.options["maxiter"] = 2
    result = prob.run_driver()
    assert not result.success
    res = prob.driver.optimize_result
    assert res.nit == 2 and "Maximum number of iterations" in res.message
    # the model holds IPOPT's last iterate, its objective the recorded one
    assert prob.get_val("obj")[0] == pytest.approx(res.fun, rel=1e-12)


class Quadratic(om.ExplicitComponent):
    """``f = (x - a)^2 + (y - b)^2``, ``c1 = x + y``, ``c2 = x - y``; raises
    ``om.AnalysisError`` where ``x > x_fail`` and on the evaluations ``fail_on`` (numbers),
    leaving NaN outputs, and ``KeyboardInterrupt`` on the evaluation ``interrupt_on``."""

    def initialize(self):
        self.options.declare("center", default=(3.0, -4.0), desc="(a, b)")
        self.options.declare("x_fail", default=np.inf, desc="failure region x > x_fail")
        self.options.declare("fail_on", default=(), desc="evaluation numbers that fail")
        self.options.declare("interrupt_on", default=None, desc="evaluation interrupted")

    def setup(self):
        self.add_input("x", 0.0, desc="first variable")
        self.add_input("y", 0.0, desc="second variable")
        self.add_output("f", 0.0, desc="objective")
        self.add_output("c1", 0.0, desc="x + y")
        self.add_output("c2", 0.0, desc="x - y")
        self.declare_partials("f", "*")
        self.declare_partials("c1", "*", val=1.0)
        self.declare_partials("c2", "x", val=1.0)
        self.declare_partials("c2", "y", val=-1.0)
        self.count = 0
        self.failures = []  # the evaluation numbers that failed

    def compute(self, inputs, outputs):
        self.count += 1
        x, y = inputs["x"][0], inputs["y"][0]
        if self.count == self.options["interrupt_on"]:
            raise KeyboardInterrupt
        if x > self.options["x_fail"] or self.count in self.options["fail_on"]:
            self.failures.append(self.count)
            outputs.set_val(np.nan)  # a solve that failed leaves no answer
            raise om.AnalysisError(f"evaluation {self.count} fails (x = {x:.4g})")
        a, b = self.options["center"]
        outputs["f"] = (x - a) ** 2 + (y - b) ** 2
        outputs["c1"] = x + y
        outputs["c2"] = x - y

    def compute_partials(self, inputs, partials):
        a, b = self.options["center"]
        partials["f", "x"] = 2.0 * (inputs["x"] - a)
        partials["f", "y"] = 2.0 * (inputs["y"] - b)


def _quadratic(c1=None, c2=None, linear=False, scaled=False, max_failures=10, **comp):
    """The quadratic with ``c1 = x + y`` as ``{"equals": v}`` or ``{"upper": v}`` and
    ``c2 = x - y`` as ``{"lower": lo, "upper": hi}``."""
    prob = om.Problem(reports=False)
    prob.model.add_subsystem("q", Quadratic(**comp), promotes=["*"])
    dv = {"ref0": -10.0, "ref": 10.0} if scaled else {}
    prob.model.add_design_var("x", lower=-10.0, upper=10.0, **dv)
    prob.model.add_design_var("y", lower=-10.0, upper=10.0, **dv)
    prob.model.add_objective("f", **({"ref": 50.0} if scaled else {}))
    if c1 is not None:
        prob.model.add_constraint("c1", linear=linear, **c1,
                                  **({"scaler": 0.2, "adder": 3.0} if scaled else {}))
    if c2 is not None:
        prob.model.add_constraint("c2", **c2, **({"ref": 4.0} if scaled else {}))
    prob.driver = IpoptDriver(tol=1e-10, max_failures=max_failures)
    prob.setup()
    return prob


def _xy(prob):
    return prob.get_val("x")[0], prob.get_val("y")[0]


@pytest.mark.parametrize("scaled", [False, True])
@pytest.mark.parametrize("linear", [False, True])
def test_an_equality_and_both_sides_of_a_double_sided_constraint(linear, scaled):
    # x + y = -2 alone: the projection of (3, -4) onto the line, (2.5, -4.5)
    prob = _quadratic(c1={"equals": -2.0}, linear=linear, scaled=scaled)
    assert prob.run_driver().success
    assert _xy(prob) == pytest.approx((2.5, -4.5), abs=TOL)
    # with 1 <= x - y <= 5 the upper side is active (x - y = 7 above): (1.5, -3.5)
    prob = _quadratic(c1={"equals": -2.0}, c2={"lower": 1.0, "upper": 5.0}, linear=linear,
                      scaled=scaled)
    assert prob.run_driver().success
    assert _xy(prob) == pytest.approx((1.5, -3.5), abs=TOL)
    # centred at (-3, 4) the lower side is (x - y = -7 below): (-0.5, -1.5)
    prob = _quadratic(c1={"equals": -2.0}, c2={"lower": 1.0, "upper": 5.0}, linear=linear,
                      scaled=scaled, center=(-3.0, 4.0))
    assert prob.run_driver().success
    assert _xy(prob) == pytest.approx((-0.5, -1.5), abs=TOL)


def test_a_one_sided_inequality_and_the_bounds():
    # x + y <= -2 active at (2.5, -4.5); centred at (30, 0) the bound x <= 10 is active,
    # the constraint not: (10, 0)
    prob = _quadratic(c1={"upper": -2.0})
    assert prob.run_driver().success
    assert _xy(prob) == pytest.approx((2.5, -4.5), abs=TOL)
    prob = _quadratic(c1={"upper": 20.0}, center=(30.0, 0.0))
    assert prob.run_driver().success
    assert _xy(prob) == pytest.approx((10.0, 0.0), abs=TOL)
    assert prob.get_val("x")[0] <= 10.0  # projected onto the bound it had relaxed
    # no constraint at all (an empty Jacobian): the bound alone
    prob = _quadratic(center=(30.0, 0.0))
    assert prob.run_driver().success
    assert _xy(prob) == pytest.approx((10.0, 0.0), abs=TOL)


def test_failed_evaluations_in_a_region_are_backed_off_from():
    # the unconstrained minimum (3, -4) lies in the failure region x > 2.7: IPOPT's first
    # steps towards it fail, it cuts them back and still reaches the constrained optimum
    clean = _quadratic(c1={"upper": -2.0})
    clean.run_driver()
    prob = _quadratic(c1={"upper": -2.0}, x_fail=2.7)
    result = prob.run_driver()
    comp = prob.model.q
    assert result.success
    assert _xy(prob) == pytest.approx((2.5, -4.5), abs=TOL)
    assert _xy(prob) == pytest.approx(_xy(clean), abs=TOL)
    assert prob.driver.failed_evaluations == len(comp.failures) >= 1
    # the model holds a converged evaluation of the answer
    x, y = _xy(prob)
    assert prob.get_val("f")[0] == pytest.approx((x - 3.0) ** 2 + (y + 4.0) ** 2, rel=1e-12)


def test_the_error_propagates_after_max_failures():
    # evaluations 3 and 4 (two of IPOPT's trial steps) fail; one failure is backed off
    # from, the second stops IPOPT at once and its error propagates
    prob = _quadratic(c1={"upper": -2.0}, fail_on=(3, 4), max_failures=1)
    with pytest.raises(om.AnalysisError, match="evaluation 4 fails"):
        prob.run_driver()
    comp = prob.model.q
    assert prob.driver.failed_evaluations == 1 and comp.failures == [3, 4]
    assert comp.count == 4  # no model evaluation after the one that stopped the run
    assert np.isnan(prob.get_val("f")[0])  # what the failed evaluation left
    # the last converged evaluation can be restored for a readable end state
    assert prob.driver.restore_last_good()
    x, y = _xy(prob)
    assert prob.get_val("f")[0] == pytest.approx((x - 3.0) ** 2 + (y + 4.0) ** 2, rel=1e-12)
    # and the same problem backs off from both with max_failures = 2
    prob = _quadratic(c1={"upper": -2.0}, fail_on=(3, 4), max_failures=2)
    assert prob.run_driver().success and prob.driver.failed_evaluations == 2
    assert _xy(prob) == pytest.approx((2.5, -4.5), abs=TOL)


def test_an_interrupt_stops_ipopt_at_once():
    prob = _quadratic(c1={"upper": -2.0}, interrupt_on=4)
    with pytest.raises(KeyboardInterrupt):
        prob.run_driver()
    assert prob.model.q.count == 4


def test_the_recorder_records_every_evaluation_and_gradient(tmp_path):
    prob = _quadratic(c1={"upper": -2.0}, x_fail=2.7)
    path = tmp_path / "driver.sql"
    prob.driver.add_recorder(om.SqliteRecorder(str(path)))
    for key in ("record_desvars", "record_objectives", "record_constraints",
                "record_derivatives"):
        prob.driver.recording_options[key] = True
    prob.run_driver()
    prob.cleanup()
    cr = om.CaseReader(str(path))
    cases = cr.list_cases("driver", out_stream=None)
    # the failed evaluations are cases too (as with OpenMDAO's own drivers), which
    # result.model_evals does not count (OpenMDAO counts the evaluations that returned)
    failed = prob.driver.failed_evaluations
    assert failed >= 1
    assert len(cases) == prob.driver.iter_count == prob.driver.result.model_evals + failed
    assert prob.driver.optimize_result.nfev == len(cases)
    assert cases[0] == "rank0:IpoptDriver|0"
    last = cr.get_case(cases[-1])
    assert last.get_objectives()["f"][0] == pytest.approx(0.5, rel=TOL)
    assert last.get_design_vars()["x"][0] == pytest.approx(2.5, abs=TOL)
    assert last.get_constraints()["c1"][0] == pytest.approx(-2.0, abs=TOL)
    assert last.derivatives[("f", "x")][0, 0] == pytest.approx(-1.0, abs=1e-5)


def test_make_optimizer_driver_picks_ipopt_without_pyoptsparse(monkeypatch):
    monkeypatch.setattr(drivers, "pyoptsparse_has", lambda name: False)
    driver = make_optimizer_driver(maxiter=7, tol=1e-5, optimizer="IPOPT",
                                   back_off={"max_failures": 3, "penalty": 0.1})
    assert isinstance(driver, IpoptDriver)
    assert (driver.options["maxiter"], driver.options["tol"],
            driver.options["max_failures"], driver.options["print_level"]) == (7, 1e-5, 3, 0)
    assert make_optimizer_driver(optimizer="ipopt", disp=True).options["print_level"] == 5
    # 'auto' stays SciPy SLSQP without pyOptSparse (the results of the default runs are kept)
    assert isinstance(make_optimizer_driver(), om.ScipyOptimizeDriver)
    assert isinstance(make_optimizer_driver(optimizer="auto", back_off={"max_failures": 1,
                                                                        "penalty": 0.1}),
                      BackOffScipyDriver)
    with pytest.raises(UserInputError, match="'snopt' needs pyOptSparse with SNOPT"):
        resolve_optimizer("snopt", "--optimizer 'snopt'")
    with pytest.raises(UserInputError, match="'COBYLA' is not allowed; allowed: auto, SLSQP"):
        resolve_optimizer("COBYLA")


def test_pyoptsparse_stays_the_first_choice(monkeypatch):
    # with pyOptSparse's IPOPT installed, "IPOPT" and "auto" are om.pyOptSparseDriver
    class FakePyOptSparseDriver:
        def __init__(self, optimizer, print_results):
            self.optimizer, self.opt_settings = optimizer, {}

    monkeypatch.setattr(drivers, "pyoptsparse_has", lambda name: name == "IPOPT")
    monkeypatch.setattr(om, "pyOptSparseDriver", FakePyOptSparseDriver)
    for choice in ("IPOPT", None):
        driver = make_optimizer_driver(maxiter=9, tol=1e-7, optimizer=choice)
        assert isinstance(driver, FakePyOptSparseDriver) and driver.optimizer == "IPOPT"
        assert driver.opt_settings["max_iter"] == 9


def test_the_case_field_and_its_override_choose_ipopt():
    case = load_mission_case(short_case_data(mission={"segment_length_s": 100.0},
                                             optimize={"optimizer": "IPOPT",
                                                       "max_failures": 4}))
    driver = make_driver(optimize_settings(case))
    assert isinstance(driver, IpoptDriver) and driver.options["max_failures"] == 4
    assert isinstance(make_driver(optimize_settings(case, optimizer="SLSQP")),
                      BackOffScipyDriver)


def test_hx_sizing_with_ipopt_reaches_the_slsqp_mass(tmp_path):
    # both stop at the sizing's tol 1e-9 at the same KKT point (measured 1e-8 apart on
    # every exchanger); 1e-6 allows for IPOPT's 1e-8 bound relaxation on the active
    # pressure drops
    res = {opt: size_hx(hx="1", method="local", optimizer=opt, out=tmp_path / opt)["1"]["local"]
           for opt in ("slsqp", "ipopt")}
    assert res["ipopt"]["success"] and res["slsqp"]["success"]
    assert res["ipopt"]["mass_kg"] == pytest.approx(res["slsqp"]["mass_kg"], rel=TOL)
    assert res["ipopt"]["max_constraint_violation"] <= 1e-6
    assert json.loads((tmp_path / "ipopt" / "hx_sizing.json").read_text())["1"]["local"][
        "mass_kg"] == res["ipopt"]["mass_kg"]


@pytest.mark.slow
def test_a_shortened_mission_optimization_with_ipopt(tmp_path):
    # the first mission segment for two IPOPT iterations (40 s): what optimize_case reads
    # of the driver (iterations, message, counts, the driver's name) in optimization.json
    data = short_case_data(mission={"segment_length_s": 100.0}, optimize={"maxiter": 2})
    data["mission"]["segments"] = 1
    out = tmp_path / "opt"
    res = optimize_case(data, out=out, optimizer="ipopt")
    assert json.loads((out / "optimization.json").read_text()) == json.loads(json.dumps(res))
    assert (res["driver"], res["optimizer"]) == ("IpoptDriver", "IPOPT")
    assert res["iterations"] == 2 and "Maximum number of iterations" in res["message"]
    assert not res["success"] and res["failed_evaluations"] == 0
    assert res["model_evaluations"] == len(res["evaluations"]) >= 3
    assert res["gradient_evaluations"] == len(res["gradients"]) >= 2
    assert all(e["converged"] for e in res["evaluations"])


def _fake_optimization():
    return {"objective": "fuel", "start": "individual", "driver": "IpoptDriver",
            "success": True, "message": "ok", "initial": 2.0, "final": 1.0,
            "objective_units": "kg", "improvement_percent": 50.0, "iterations": 3,
            "model_evaluations": 4, "gradient_evaluations": 3, "failed_evaluations": 0,
            "max_constraint_violation": 0.0, "wall_s": 1.0}


def test_the_optimizer_flag_reaches_the_studies(monkeypatch, capsys):
    import t2t_mdao.studies.hx_sizing as hx_sizing
    import t2t_mdao.studies.optimize as optimize

    seen = {}
    monkeypatch.setattr(optimize, "optimize_case",
                        lambda case, **kw: seen.update(optimize=kw) or _fake_optimization())
    monkeypatch.setattr(hx_sizing, "size_hx", lambda **kw: seen.update(size_hx=kw))
    assert main(["optimize", "case.toml", "--optimizer", "ipopt"]) == 0
    assert seen["optimize"]["optimizer"] == "ipopt"
    assert main(["size-hx", "--hx", "1", "--optimizer", "slsqp"]) == 0
    assert seen["size_hx"]["optimizer"] == "slsqp"
    assert main(["optimize", "case.toml"]) == 0 and seen["optimize"]["optimizer"] is None
    capsys.readouterr()
    with pytest.raises(SystemExit) as exc:  # argparse's own one-line error, status 2
        main(["size-hx", "--optimizer", "cobyla"])
    assert exc.value.code == 2
    assert "invalid choice: 'cobyla'" in capsys.readouterr().err


def test_a_missing_cyipopt_is_one_line_exit_2(monkeypatch, tmp_path, capsys):
    monkeypatch.setitem(sys.modules, "cyipopt", None)  # `import cyipopt` raises ImportError
    with pytest.raises(UserInputError, match=r'pip install "t2t-mdao\[ipopt\]"'):
        IpoptDriver()
    for argv in (["size-hx", "--hx", "1", "--method", "local"],
                 ["optimize", str(cases_dir() / "optimize_fuel.toml")]):
        out = tmp_path / argv[0]
        assert main(argv + ["--optimizer", "ipopt", "--out", str(out)]) == 2
        err = capsys.readouterr().err.strip()
        assert len(err.splitlines()) == 1, err
        assert "--optimizer 'ipopt' needs cyipopt" in err and "[ipopt]" in err
        assert not out.exists()  # said before anything is written
    # SLSQP needs no cyipopt
    assert isinstance(make_optimizer_driver(optimizer="SLSQP"), om.ScipyOptimizeDriver)


def test_the_package_imports_without_cyipopt():
    # cyipopt is imported only when an IpoptDriver is made
    import subprocess

    code = ("import sys; sys.modules['cyipopt'] = None; import t2t_mdao, t2t_mdao.cli, "
            "t2t_mdao.studies.optimize, t2t_mdao.studies.hx_sizing; print('ok')")
    run = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert run.returncode == 0 and run.stdout.strip() == "ok", run.stderr

