"""`t2t optimize`: settings, the back-off driver, a shortened end-to-end optimization.

The default run optimizes the first mission segment for two SLSQP iterations (the
machinery end to end: design variables, adjoint totals, constraints, recorders, outputs);
the full 12-segment optimizations of both objectives, their second start points and the
finite-difference check of the optimization's totals are ``slow``.
"""

import json

import numpy as np
import openmdao
import openmdao.api as om
import pytest

from t2t_mdao.cli import main
from t2t_mdao.config.data import cases_dir
from t2t_mdao.config.mission_case import load_mission_case
from t2t_mdao.errors import UserInputError
from t2t_mdao.mission.problem import initialize_mission
from t2t_mdao.mission.thermal import HX_IDS
from t2t_mdao.studies.drivers import (
    OPENMDAO_INTERNALS,
    BackOffScipyDriver,
    pyoptsparse_optimizer,
    scipy_result,
)
from t2t_mdao.studies.optimize import (
    DEFAULT_BOUNDS,
    best_start,
    build_optimization_problem,
    make_driver,
    optimize_case,
    optimize_multistart,
    optimize_settings,
    solve_final_design,
)

from helpers import short_case_data


class FlakyParaboloid(om.ExplicitComponent):
    """``f = (x - 3)^2 + (y + 4)^2`` that fails (AnalysisError) on chosen evaluations."""

    def initialize(self):
        self.options.declare("fail_on", default=(), desc="evaluation numbers that fail")

    def setup(self):
        self.add_input("x", 0.0, desc="first variable")
        self.add_input("y", 0.0, desc="second variable")
        self.add_output("f", 0.0, desc="objective")
        self.add_output("g", 0.0, desc="constraint x + y")
        self.declare_partials("*", "*")
        self.count = 0

    def compute(self, inputs, outputs):
        self.count += 1
        if self.count in self.options["fail_on"]:
            raise om.AnalysisError(f"evaluation {self.count} fails")
        x, y = inputs["x"], inputs["y"]
        outputs["f"] = (x - 3.0) ** 2 + (y + 4.0) ** 2
        outputs["g"] = x + y

    def compute_partials(self, inputs, partials):
        partials["f", "x"] = 2.0 * (inputs["x"] - 3.0)
        partials["f", "y"] = 2.0 * (inputs["y"] + 4.0)
        partials["g", "x"] = 1.0
        partials["g", "y"] = 1.0


def _toy(fail_on, max_failures=10):
    prob = om.Problem(reports=False)
    prob.model.add_subsystem("p", FlakyParaboloid(fail_on=fail_on), promotes=["*"])
    prob.model.add_design_var("x", lower=-10.0, upper=10.0)
    prob.model.add_design_var("y", lower=-10.0, upper=10.0)
    prob.model.add_objective("f")
    prob.model.add_constraint("g", upper=-2.0)  # active: optimum x = 2.5, y = -4.5
    prob.driver = BackOffScipyDriver(optimizer="SLSQP", tol=1e-10, disp=False,
                                     max_failures=max_failures)
    prob.setup()
    prob.set_val("x", 0.0)
    prob.set_val("y", 0.0)
    return prob


def test_back_off_driver_recovers_from_failed_evaluations():
    # evaluations 2 and 3 (the first line-search trials) fail: the driver restores the last
    # converged point, penalizes, and SLSQP still reaches the constrained optimum
    clean = _toy(())
    clean.run_driver()
    prob = _toy((2, 3))
    prob.run_driver()
    assert prob.driver.failed_evaluations == 2
    assert prob.driver.result.success
    for name, exact in (("x", 2.5), ("y", -4.5)):
        assert abs(prob.get_val(name)[0] - exact) < 1e-6
        assert abs(clean.get_val(name)[0] - exact) < 1e-6


def test_the_openmdao_internals_of_the_drivers_are_there():
    # the back-off driver and the optimization's summary use these OpenMDAO internals
    # (t2t_mdao/studies/drivers.py): an OpenMDAO upgrade that renames one fails here, by name
    prob = _toy(())
    prob.run_driver()
    objects = {"ScipyOptimizeDriver": prob.driver, "model._outputs": prob.model._outputs}
    gone = [f"{obj}.{attr}" for obj, attr in OPENMDAO_INTERNALS
            if not hasattr(objects[obj], attr)]
    assert not gone, f"OpenMDAO {openmdao.__version__} has no {', '.join(gone)}"
    assert scipy_result(prob.driver).nit >= 1


def test_back_off_driver_stops_after_max_failures():
    prob = _toy((2, 3), max_failures=1)
    with pytest.raises(om.AnalysisError, match="evaluation 3 fails"):
        prob.run_driver()
    # the last converged evaluation (the start) can be restored for a readable end state
    assert prob.driver.restore_last_good()
    assert prob.get_val("x")[0] == 0.0 and prob.get_val("f")[0] == 25.0


def test_a_final_design_that_cannot_be_solved_reports_the_last_converged_one():
    prob = _toy(())
    prob.run_driver()
    x_opt = prob.get_val("x")[0]
    comp = prob.model.p
    assert solve_final_design(prob, "ok") == "ok"  # solves: the message is kept
    comp.options["fail_on"] = (comp.count + 1,)  # the next evaluation fails
    prob.set_val("x", 7.0)
    message = solve_final_design(prob, "ok")
    assert message.startswith("stopped: the final design could not be solved")
    assert prob.get_val("x")[0] == x_opt  # the driver's last converged evaluation
    assert prob.get_val("f")[0] == pytest.approx((x_opt - 3.0) ** 2 + (prob.get_val("y")[0]
                                                                     + 4.0) ** 2, rel=1e-12)
    plain = _toy(())
    plain.driver = om.ScipyOptimizeDriver(optimizer="SLSQP", disp=False)
    plain.setup()
    plain.model.p.options["fail_on"] = (1,)
    with pytest.raises(om.AnalysisError):  # nothing to return to: the error goes through
        solve_final_design(plain)


def _short(**optimize):
    return short_case_data(mission={"segment_length_s": 100.0}, optimize=optimize)


def test_settings_defaults_and_validation():
    data = _short()
    case = load_mission_case(data)
    for objective in ("fuel", "exergy"):
        opt = optimize_settings(case, objective=objective)
        assert opt["bounds"] == DEFAULT_BOUNDS[objective]
    assert optimize_settings(case, maxiter=3)["maxiter"] == 3
    for bad, fragment in (({"s_bounds_mm": [1.0]}, "optimize.s_bounds_mm"),
                          ({"L_bounds_m": [2.0, 1.0]}, "optimize.L_bounds_m"),
                          ({"objective": "mass"}, "optimize.objective"),
                          ({"dP_min_Pa": 5e4}, "optimize.dP_min_Pa"),
                          ({"optimizer": "COBYLA"}, "optimize.optimizer")):
        with pytest.raises(UserInputError, match=fragment):
            optimize_settings(load_mission_case(_short(**bad)))
    # SciPy SLSQP with back-off unless pyOptSparse is there; SNOPT needs pyOptSparse (IPOPT
    # without it is cyipopt's: tests/studies/test_ipopt_driver.py)
    driver = make_driver(optimize_settings(case))
    if pyoptsparse_optimizer() is None:
        assert isinstance(driver, BackOffScipyDriver)
        with pytest.raises(UserInputError, match="optimize.optimizer = 'SNOPT'"):
            make_driver(optimize_settings(case, optimizer="SNOPT"))
    mission_only = load_mission_case(cases_dir() / "mission.toml")
    with pytest.raises(UserInputError, match="thermal.enabled"):
        optimize_settings(mission_only)


def test_cli_bad_optimize_field_is_one_line_exit_2(tmp_path, capsys):
    text = (cases_dir() / "optimize_fuel.toml").read_text().replace('objective = "fuel"',
                                                                   'objective = "weight"')
    case = cases_dir() / "optimize_fuel.toml"
    bad = tmp_path / "bad.toml"
    bad.write_text(text.replace('"data/', f'"{case.parent}/data/').replace(
        '"hx_sizing.toml"', f'"{case.parent}/hx_sizing.toml"').replace(
        'include = "', f'include = "{case.parent}/'))
    out = tmp_path / "out"
    rc = main(["optimize", str(bad), "--out", str(out)])
    err = capsys.readouterr().err
    assert rc == 2 and len(err.strip().splitlines()) == 1, err
    assert "optimize.objective" in err and "'fuel', 'exergy'" in err
    assert not out.exists()


def test_optimization_problem_has_18_variables_and_every_constraint():
    prob = build_optimization_problem(load_mission_case(_short()))
    prob.setup()
    prob.final_setup()
    dvs = prob.model.get_design_vars()
    assert sum(meta["size"] for meta in dvs.values()) == 18
    cons = prob.model.get_constraints()
    for i in HX_IDS:
        meta = cons[f"pre_mission.hx{i}.dP"]
        assert meta["size"] == 2
    for name in ("T_tank", "T_fuel_feed", "ipp_TIT", "N_ipp"):
        assert f"limits.{name}.max" in cons
    assert list(prob.model.get_objectives()) == ["mission_fuel.fuel_total"]


def test_shortened_optimization_end_to_end(tmp_path, capsys):
    out = tmp_path / "opt"
    # the first segment (the acceleration from Mach 0, one phase): the files' contract and
    # the optimizer's first steps, not the optimum
    data = _short(maxiter=2)
    data["mission"]["segments"] = 1
    res = optimize_case(data, out=out, verbose=True)
    printed = capsys.readouterr().out.splitlines()
    on_disk = json.loads((out / "optimization.json").read_text())
    assert on_disk == json.loads(json.dumps(res))
    for key in ("objective", "initial", "final", "design", "iterations", "model_evaluations",
                "gradient_evaluations", "success", "max_constraint_violation", "wall_s"):
        assert key in on_disk, key
    assert set(on_disk["design"]) == set(HX_IDS)
    assert on_disk["model_evaluations"] >= 2 and on_disk["gradient_evaluations"] >= 1
    # one record and one progress line per model evaluation and per gradient (an optimizer
    # iteration), and none of SciPy's own printout
    evals, grads = on_disk["evaluations"], on_disk["gradients"]
    assert len(evals) == on_disk["model_evaluations"]
    assert len(grads) == on_disk["gradient_evaluations"]
    assert sum(line.startswith("  evaluation ") for line in printed) == len(evals)
    assert sum(line.startswith("  iteration ") for line in printed) == len(grads)
    assert not [line for line in printed if "Optimization" in line or set(line) == {"-"}]
    assert all(e["converged"] for e in evals)
    # the driver's first evaluation is the start point, converged already: at most one
    # Newton iteration per phase (its residual can re-enter just above the tolerance); a
    # step of the optimizer costs more
    assert evals[0]["objective"] == pytest.approx(on_disk["initial"], rel=1e-9)
    assert evals[0]["newton_iterations"] <= 1
    assert max(e["newton_iterations"] for e in evals) > evals[0]["newton_iterations"]
    assert evals[-1]["objective"] == pytest.approx(on_disk["final"], rel=1e-7)
    timing = on_disk["timing_s"]
    assert set(timing) == {"setup", "seeding", "solve", "derivatives", "reports", "total"}
    assert timing["derivatives"] == pytest.approx(sum(g["seconds"] for g in grads), abs=1e-3)
    steps = sum(v for k, v in timing.items() if k != "total")
    assert steps == pytest.approx(timing["total"], abs=0.5)  # consecutive laps: the whole run
    # SLSQP decreases its merit function: not worse than the start beyond the tolerance
    assert on_disk["final"] <= on_disk["initial"] * (1.0 + 1e-6)
    summary = json.loads((out / "summary.json").read_text())
    assert summary["fuel_total_kg"] == pytest.approx(on_disk["final"], rel=1e-9)
    for i in HX_IDS:
        assert summary["hx"][i]["s_cold_mm"] == pytest.approx(on_disk["design"][i]["s_cold_mm"])
    reader = om.CaseReader(str(out / "driver_cases.sql"))
    assert len(reader.list_cases("driver", out_stream=None)) >= 2
    for name in ("convergence.png", "cases.sql", "n2.html", "report.html",
                 "exergy_destruction_rate.png"):
        assert (out / name).is_file(), name
    # `t2t report` rebuilds the optimization's plots, its convergence plot included
    (out / "convergence.png").unlink()
    assert main(["report", str(out)]) == 0
    assert (out / "convergence.png").stat().st_size > 1000


@pytest.mark.slow
@pytest.mark.parametrize("objective", ["fuel", "exergy"])
def test_optimization_totals_against_finite_differences(objective):
    # objective and every constraint wrt the 18 variables at the start point, central
    # differences with a 1e-3 relative step (the solver noise argument of the mission's
    # totals test): 1e-5 relative to each row's largest entry
    data = short_case_data(solver={"newton_atol": 1e-9, "newton_rtol": 1e-12},
                           mission={"segment_length_s": 100.0}, optimize={"objective": objective})
    case = load_mission_case(data)
    prob = build_optimization_problem(case)
    prob.setup(mode="rev")
    initialize_mission(prob, case)
    prob.run_model()
    data = prob.check_totals(method="fd", form="central", step=1e-3, step_calc="rel_avg",
                             out_stream=None, driver_scaling=False)
    rows = {}
    for (of, wrt), d in data.items():
        fd = d["J_fd"][0] if isinstance(d["J_fd"], list) else d["J_fd"]
        a = np.atleast_2d(d.get("J_fwd", d.get("J_rev")))
        rows.setdefault(of, []).append((a, np.atleast_2d(fd)))
    for of, pairs in rows.items():
        scale = max(np.max(np.abs(f)) for _, f in pairs)
        err = max(np.max(np.abs(a - f)) for a, f in pairs)
        assert err <= 1e-5 * scale + 1e-12, (of, err, scale)


@pytest.mark.slow
@pytest.mark.parametrize("objective", ["fuel", "exergy"])
def test_full_optimization_and_second_start(objective, tmp_path):
    case = cases_dir() / f"optimize_{objective}.toml"
    first = optimize_case(case, out=tmp_path / "individual")
    assert first["success"], first["message"]
    assert first["max_constraint_violation"] <= 1e-6
    assert first["final"] <= first["initial"]
    second = optimize_case(case, out=tmp_path / "center", start="center")
    assert second["success"], second["message"]
    assert abs(second["final"] - first["final"]) <= 5e-3 * first["final"]


def test_the_engineering_optimization_constrains_the_fans_and_the_outlet_mach_numbers():
    # cases/optimize_fuel_engineering.toml: besides the original's constraints every
    # cooling-air fan's pressure ratio (at most thermal.fan_pressure_ratio_max) and every gas
    # side's outlet Mach number (at most the sizing's mach_max), as mission maxima; the
    # original physics adds neither
    from t2t_mdao.studies.optimize import constraint_bounds, optimize_settings

    case = load_mission_case(cases_dir() / "optimize_fuel_engineering.toml")
    prob = build_optimization_problem(case)
    cons = constraint_bounds(prob, optimize_settings(case))
    for i in ("1", "2", "3", "5"):
        assert cons[f"limits.hx{i}_fan_pr.max"] == (None, 1.3, None)
        assert cons[f"limits.hx{i}_mach_cold.max"] == (None, 0.5, None)
    for i in ("2", "3"):  # their bleed air
        assert cons[f"limits.hx{i}_mach_hot.max"] == (None, 0.5, None)
    assert not any(f"hx{i}_" in n for n in cons for i in ("4", "6"))  # liquids, no fans
    plain = load_mission_case(cases_dir() / "optimize_fuel.toml")
    original = build_optimization_problem(plain)
    assert not any("fan_pr" in n or "_mach_" in n
                   for n in constraint_bounds(original, optimize_settings(plain)))


def test_the_correlation_range_can_constrain_the_mission_optimization():
    # [optimize] correlation_range = "constrain": every exchanger's alpha, delta, gamma and
    # design-point Re (both sides) inside the Manglik-Bergles data; "report" (the default)
    # adds none
    from t2t_mdao.components.hx.osf_correlations import MB_RANGE
    from t2t_mdao.studies.optimize import constraint_bounds, optimize_settings

    case = load_mission_case(_short(correlation_range="constrain"))
    prob = build_optimization_problem(case)
    cons = constraint_bounds(prob, optimize_settings(case))
    for i in HX_IDS:
        for name, (lo, hi) in MB_RANGE.items():
            assert cons[f"pre_mission.hx{i}.{name}"] == (lo, hi, None)
    plain = load_mission_case(_short())
    assert not any(k.endswith(".alpha") for k in
                   constraint_bounds(build_optimization_problem(plain), optimize_settings(plain)))


def test_the_best_start_is_the_lowest_feasible_optimum():
    # feasible (violation <= 1e-6) before infeasible, then the lowest final objective; with
    # none feasible, the least infeasible
    res = {"individual": {"final": 10.0, "max_constraint_violation": 0.0},
           "center": {"final": 9.0, "max_constraint_violation": 1e-3},
           "other": {"final": 9.5, "max_constraint_violation": 1e-7}}
    assert best_start(res) == "other"
    res["other"]["max_constraint_violation"] = 2e-3
    assert best_start({k: res[k] for k in ("center", "other")}) == "center"


def test_a_bad_multistart_is_one_line_and_writes_nothing(tmp_path, capsys):
    from t2t_mdao.cli import main

    out = tmp_path / "opt"
    assert main(["optimize", str(cases_dir() / "optimize_fuel.toml"), "--start",
                 "individual,middle", "--out", str(out)]) == 2
    err = capsys.readouterr().err.strip()
    assert "\n" not in err and "--start" in err and "individual, center" in err
    assert not out.exists()


@pytest.mark.slow
def test_a_multistart_on_two_ranks_equals_the_serial_one(tmp_path):
    # `mpiexec -n 2 t2t optimize CASE --start individual,center`: one start per rank, rank 0
    # keeps the best; each start is the same computation on whichever rank (1e-10)
    import subprocess

    from helpers import mpi_launcher

    mpiexec, t2t = mpi_launcher()
    case = tmp_path / "short.toml"
    case.write_text(f'include = "{cases_dir() / "optimize_fuel.toml"}"\n[case]\nname = "short"\n'
                    "[mission]\nsegments = 1\nsegment_length_s = 100.0\n[optimize]\nmaxiter = 1\n")
    serial = optimize_multistart(case, starts=("individual", "center"), out=tmp_path / "serial")
    proc = subprocess.run([mpiexec, "-n", "2", t2t, "optimize", str(case), "--start",
                           "individual,center", "--out", str(tmp_path / "parallel")],
                          capture_output=True, text=True, timeout=1800)
    assert proc.returncode == 0, proc.stdout + proc.stderr
    parallel = json.loads((tmp_path / "parallel" / "optimization.json").read_text())
    ms = parallel["multistart"]
    assert ms["best"] == serial["multistart"]["best"] == best_start(
        {s: json.loads((tmp_path / "parallel" / "starts" / s / "optimization.json").read_text())
         for s in ("individual", "center")})
    assert {s["rank"] for s in ms["starts"].values()} == {0, 1}
    for s, r in ms["starts"].items():
        assert r["final"] == pytest.approx(serial["multistart"]["starts"][s]["final"], rel=1e-10)
    assert parallel["final"] == ms["starts"][ms["best"]]["final"]
    for name in ("summary.json", "cases.sql", "driver_cases.sql", "report.html"):
        assert (tmp_path / "parallel" / name).is_file()
