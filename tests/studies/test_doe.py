"""`t2t doe`: the design of experiments of a case, serial and on two MPI ranks.

The shipped tiny DOE (``cases/doe_mission.toml``: 2 factors x 2 levels, each point the
first two segments of the air-vehicle mission, a few seconds) is flown once for the module;
its outputs are checked against OpenMDAO's generator, a direct ``run_case`` of one point,
the recorder read back and a surrogate refitted by hand. A second small DOE (a CSV of two
points, one of which runs out of fuel) checks that a failed point is recorded, not fatal;
the parallel DOE (``mpiexec -n 2``) must write the serial one's doe.csv.
"""

import csv
import json
import math
import os
import subprocess
import sys

import numpy as np
import openmdao.api as om
import pytest

from t2t_mdao import MPI_SIZE_VARIABLES
from t2t_mdao.cli import main
from t2t_mdao.config.data import cases_dir, read_hx_sizes
from t2t_mdao.config.mission_case import read_case_file
from t2t_mdao.studies.doe import (
    fit_surrogates,
    holdout_split,
    load_doe,
    response_catalogue,
    scaled_inputs,
    summary_value,
)
from t2t_mdao.studies.parallel import mpi_world
from t2t_mdao.studies.run import run_case

from helpers import assert_user_error, mpi_launcher

CASE = cases_dir() / "doe_mission.toml"
FACTORS = ("vehicle.m_empty_payload_kg", "engine.parameters.T4_max")
RESPONSES = ("fuel_total_kg", "thrust_shortfall_max_N", "exergy_destroyed_GJ.total")


def _rows(path):
    with open(path, newline="") as fh:
        return list(csv.DictReader(fh))


@pytest.fixture(scope="module")
def serial(tmp_path_factory):
    """The tiny DOE flown by `t2t doe` in this process: its folder."""
    out = tmp_path_factory.mktemp("doe") / "serial"
    assert main(["doe", str(CASE), "--out", str(out)]) == 0
    return out


def test_serial_doe_writes_its_outputs(serial):
    for name in ("doe.csv", "doe.sql", "doe.json", "report.html", "main_effects.png",
                 "scatter_matrix.png", "surrogate_holdout.png"):
        assert (serial / name).is_file(), name
    rows = _rows(serial / "doe.csv")
    assert len(rows) == 4
    assert [r["point"] for r in rows] == ["1", "2", "3", "4"]
    assert all(r["status"] == "ok" and r["message"] == "" for r in rows)
    assert all(float(r["wall_s"]) > 0 for r in rows)
    for k in range(1, 5):
        assert (serial / "points" / f"{k:04d}" / "summary.json").is_file()
    report = (serial / "report.html").read_text()
    for img in ("main_effects.png", "scatter_matrix.png", "surrogate_holdout.png"):
        assert f'src="{img}"' in report  # relative links to the files beside it
    record = json.loads((serial / "doe.json").read_text())
    assert record["counts"] == {"ok": 4, "failed": 0, "error": 0}
    assert not list(serial.parent.glob(".serial.partial-*"))  # the staging folder is gone


def test_inputs_are_the_generators_points(serial):
    # OpenMDAO's full factorial over the same bounds, in its order (first factor fastest)
    prob = om.Problem(reports=False)
    ivc = prob.model.add_subsystem("ivc", om.IndepVarComp(), promotes=["*"])
    bounds = {"m": (88000.0, 96000.0), "T4": (1700.0, 1800.0)}
    for name, (lo, hi) in bounds.items():
        ivc.add_output(name, lo)
        prob.model.add_design_var(name, lower=lo, upper=hi)
    prob.setup()
    prob.final_setup()
    dvs = prob.model.get_design_vars(recurse=True, get_sizes=True, use_prom_ivc=True)
    expected = [[float(v[0]) for _, v in case]
                for case in om.FullFactorialGenerator(levels=2)(dvs, prob.model)]
    rows = _rows(serial / "doe.csv")
    assert [[float(r[f]) for f in FACTORS] for r in rows] == expected


def test_responses_equal_a_direct_run_case(serial, tmp_path):
    # point 4 flown by `run_case` (what `t2t run` does) from the case file's own content
    raw = read_case_file(CASE)
    raw.pop("doe")
    row = _rows(serial / "doe.csv")[3]
    raw["vehicle"]["m_empty_payload_kg"] = float(row[FACTORS[0]])
    raw.setdefault("engine", {}).setdefault("parameters", {})["T4_max"] = float(row[FACTORS[1]])
    summary = run_case(raw, out=tmp_path / "direct")
    for name in RESPONSES:
        assert float(row[name]) == summary_value(summary, name), name  # exactly: same code
    # the point's summary.json is the run's, but for the times
    point = json.loads((serial / "points" / "0004" / "summary.json").read_text())
    study = load_doe(CASE)
    catalogue = response_catalogue(study.case)
    for name in catalogue:
        if name == "wall_s" or name.startswith("timing_s."):
            continue
        assert summary_value(point, name) == summary_value(summary, name), name
    # the catalogue of responses is every number of a summary.json
    numbers = []

    def walk(node, prefix=""):
        for key, value in node.items():
            if isinstance(value, dict):
                walk(value, f"{prefix}{key}.")
            elif isinstance(value, (int, float)) and not isinstance(value, bool):
                numbers.append(f"{prefix}{key}")

    walk(summary)
    assert sorted(numbers) == sorted(catalogue)


def test_recorder_reads_back(serial):
    rows = _rows(serial / "doe.csv")
    cases = om.CaseReader(str(serial / "doe.sql")).get_cases("driver")
    assert len(cases) == len(rows)
    for case, row in zip(cases, rows):
        assert case.success
        dvs = case.get_design_vars()
        assert sorted(dvs) == sorted(f.replace(".", ":") for f in FACTORS)
        for f in FACTORS:
            assert float(dvs[f.replace(".", ":")][0]) == float(row[f])
        for name in RESPONSES:
            assert float(case[name.replace(".", ":")][0]) == float(row[name])
    assert cases[0].get_val("engine:parameters:T4_max", units="degR")[0] == \
        pytest.approx(1700.0 * 1.8)


def test_surrogate_holdout_check_is_computed(serial):
    record = json.loads((serial / "doe.json").read_text())
    sur = record["surrogate"]
    assert sur["kind"] == "kriging"
    assert len(sur["holdout"]) == 1 and len(sur["train"]) == 3
    assert sorted(sur["holdout"] + sur["train"]) == [1, 2, 3, 4]
    # refit by hand on the training rows (factors scaled to [0, 1] by their ranges)
    study = load_doe(CASE)
    points = {p["point"]: p for p in record["points"]}
    x_train = scaled_inputs([points[k] for k in sur["train"]], study.factors)
    x_test = scaled_inputs([points[k] for k in sur["holdout"]], study.factors)
    for name in RESPONSES:
        entry = sur["responses"][name]
        assert entry["status"] == "ok"
        y = np.array([points[k]["responses"][name] for k in sur["train"]])
        model = om.KrigingSurrogate()
        model.train(x_train, y.reshape(-1, 1))
        pred = float(np.asarray(model.predict(x_test[0])).ravel()[0])
        actual = points[sur["holdout"][0]]["responses"][name]
        assert entry["predicted"] == [pytest.approx(pred, rel=1e-9)]
        assert entry["rms"] == pytest.approx(abs(pred - actual), rel=1e-9)
        assert entry["r2"] is None  # one held-back point: no R^2
        spread = max(p["responses"][name] for p in points.values()) - \
            min(p["responses"][name] for p in points.values())
        assert entry["rms_relative"] == pytest.approx(entry["rms"] / spread, rel=1e-12)


def test_surrogates_on_known_functions():
    rng = np.random.default_rng(1)
    x = rng.random((40, 2))
    quad = 1.0 + 2.0 * x[:, 0] - x[:, 1] + 0.5 * x[:, 0] * x[:, 1] + 3.0 * x[:, 1] ** 2
    smooth = np.sin(2.0 * x[:, 0]) + np.cos(1.5 * x[:, 1])
    y = np.column_stack([quad, smooth, np.full(40, 7.0)])
    names = ["quad", "smooth", "constant"]
    rs = fit_surrogates(x, y, "response_surface", 0.25, 0, names)
    assert len(rs["holdout"]) == 10 and len(rs["train"]) == 30
    assert rs["responses"]["quad"]["r2"] == pytest.approx(1.0, abs=1e-9)
    assert rs["responses"]["quad"]["rms"] < 1e-9
    assert rs["responses"]["constant"]["status"] == "constant"
    kr = fit_surrogates(x, y, "kriging", 0.25, 0, names)
    assert kr["responses"]["smooth"]["r2"] > 0.999
    assert kr["responses"]["smooth"]["rms"] < 1e-2
    # too few points for a quadratic in 2 factors (6 needed)
    few = fit_surrogates(x[:6], y[:6], "response_surface", 0.25, 0, names)
    assert few["responses"]["quad"]["status"].startswith("too few points")
    # the held-back points: a seeded random choice
    assert holdout_split(8, 0.25, 0) == holdout_split(8, 0.25, 0)
    assert len(holdout_split(8, 0.25, 0)[1]) == 2 and holdout_split(2, 0.25, 0)[1] == []


# ------------------------------------------------------------------------------------------
# bad input: exit 2, one line, nothing written
# ------------------------------------------------------------------------------------------
def _doe_case(tmp_path, doe_lines, extra=""):
    """A DOE case on the first two segments of the shipped mission case."""
    path = tmp_path / "doe.toml"
    base = (cases_dir() / "mission.toml").as_posix()
    path.write_text(f'include = "{base}"\n{extra}\n[case]\nname = "doe_test"\n'
                    f'[mission]\nsegments = 2\n[doe]\n' + "\n".join(doe_lines) + "\n")
    return path


@pytest.mark.parametrize("factor, fragments", [
    ('"vehicle.S_ref" = { lower = 400.0, upper = 500.0 }',
     ("doe.factors: 'vehicle.S_ref' names no field of [vehicle]", "allowed: S_ref_m2")),
    ('"engine.parameters.T4" = { lower = 1700.0, upper = 1800.0 }',
     ("'engine.parameters.T4' names no parameter of engine.parameters", "T4_max")),
    ('"hx.model" = { lower = 1.0, upper = 2.0 }',
     ("'hx.model' is a str field", "allowed: a number field")),
    ('"vehicle.m_empty_payload_kg" = { lower = 90000.0, upper = 2.0e6 }',
     ("doe.factors: upper of vehicle.m_empty_payload_kg = 2000000.0 is out of range",
      "allowed 1000 <= m_empty_payload_kg <= 1e+06")),
    ('"thermal.parameters.ftms.fuel.T_limit" = { lower = -5.0, upper = 340.0 }',
     ("lower of thermal.parameters.ftms.fuel.T_limit = -5.0 is out of range",
      "allowed 0 < T_limit")),
    ('"vehicle.CL_max" = { lower = 1.2, upper = 1.1 }', ("must be below upper",)),
    ('"solver.newton_maxiter" = { lower = 2.5, upper = 10.0 }', ("is not a whole number",)),
    ('"hx.sizes.9.L_m" = { lower = 0.1, upper = 0.2 }',
     ("'hx.sizes.9.L_m' is not an exchanger's design value", "id one of 1, 2, 3")),
])
def test_bad_factor_is_one_line(tmp_path, capsys, factor, fragments):
    case = _doe_case(tmp_path, ["[doe.factors]", factor])
    out = tmp_path / "o"
    rc = main(["doe", str(case), "--out", str(out)])
    out_s, err = capsys.readouterr()
    assert_user_error(rc, err, "t2t doe: error:", str(case), *fragments)
    assert out_s == ""
    assert not out.exists() and not list(tmp_path.glob(".o.*"))


def test_bad_response_and_design_are_one_line(tmp_path, capsys):
    factor = ['[doe.factors]', '"vehicle.CL_max" = { lower = 1.0, upper = 1.2 }']
    case = _doe_case(tmp_path, ['responses = ["fuel_totl_kg"]'] + factor)
    rc = main(["doe", str(case), "--out", str(tmp_path / "o")])
    assert_user_error(rc, capsys.readouterr()[1], "doe.responses[0] = 'fuel_totl_kg'",
                "closest: fuel_total_kg")
    case = _doe_case(tmp_path, ["levels = 20", "max_points = 100", "[doe.factors]",
                                '"vehicle.CL_max" = { lower = 1.0, upper = 1.2 }',
                                '"vehicle.S_ref_m2" = { lower = 400.0, upper = 500.0 }'])
    rc = main(["doe", str(case), "--out", str(tmp_path / "o")])
    assert_user_error(rc, capsys.readouterr()[1], "has 400 points, more than doe.max_points = 100")
    # a point that is no valid case: idle HPC pressure ratio above the design's
    case = _doe_case(tmp_path, ['[doe.factors]',
                                '"engine.parameters.OPR" = { lower = 5.0, upper = 30.0 }'],
                     extra="[engine.parameters]\nhpc_PR_idle = 4.5")
    rc = main(["doe", str(case), "--out", str(tmp_path / "o")])
    assert_user_error(rc, capsys.readouterr()[1], "doe point 1 (engine.parameters.OPR = 5)",
                "hpc_PR_idle")
    points = tmp_path / "points.csv"
    points.write_text("vehicle.CL_max\n1.1\n4.0\n")
    case = _doe_case(tmp_path, ['generator = "csv"', 'points = "points.csv"', "[doe.factors]",
                                '"vehicle.CL_max" = {}'])
    rc = main(["doe", str(case), "--out", str(tmp_path / "o")])
    assert_user_error(rc, capsys.readouterr()[1], f"{points}: row 2 vehicle.CL_max = 4.0 is out of "
                                           "range; allowed 0.2 <= CL_max <= 3")
    assert not (tmp_path / "o").exists()
    # a case without [doe]
    rc = main(["doe", str(cases_dir() / "mission.toml"), "--out", str(tmp_path / "o")])
    assert_user_error(rc, capsys.readouterr()[1], "has no [doe] section")


# ------------------------------------------------------------------------------------------
# generators and factors (no mission flown)
# ------------------------------------------------------------------------------------------
def test_latin_hypercube_values_and_integer_factors(tmp_path):
    case = _doe_case(tmp_path, [
        'generator = "latin_hypercube"', "samples = 6", "seed = 3", "[doe.factors]",
        '"vehicle.CL_max" = { lower = 1.0, upper = 1.2 }',
        '"solver.newton_maxiter" = { lower = 10.0, upper = 20.0 }',
        '"electrical.generator_efficiency" = { values = [0.85, 0.9, 0.95] }',
        '[doe.factors.vehicle.m_fuel_initial_kg]', "lower = 20000.0", "upper = 25000.0"])
    study = load_doe(case)
    assert [f.name for f in study.factors] == ["vehicle.CL_max", "solver.newton_maxiter",
                                               "electrical.generator_efficiency",
                                               "vehicle.m_fuel_initial_kg"]
    assert len(study.points) == 6
    assert study.points == load_doe(case).points  # seeded
    for p in study.points:
        assert 1.0 <= p["vehicle.CL_max"] <= 1.2
        assert isinstance(p["solver.newton_maxiter"], int)
        assert 10 <= p["solver.newton_maxiter"] <= 20
        assert p["electrical.generator_efficiency"] in (0.85, 0.9, 0.95)
    # a Latin hypercube: one sample in each sixth of every range
    cl = sorted(p["vehicle.CL_max"] for p in study.points)
    assert [int((v - 1.0) / 0.2 * 6) for v in cl] == list(range(6))
    # each value of a values factor takes an equal share of the samples
    effs = [p["electrical.generator_efficiency"] for p in study.points]
    assert sorted(effs.count(v) for v in (0.85, 0.9, 0.95)) == [2, 2, 2]
    # the point's case: the values set where the case file sets them
    point = study.point_case(study.points[0])
    assert point["solver"]["newton_maxiter"] == study.points[0]["solver.newton_maxiter"]
    assert point["vehicle"]["CL_max"] == study.points[0]["vehicle.CL_max"]
    assert "doe" not in point


def test_exchanger_design_factor(tmp_path):
    case = _doe_case(tmp_path, ["levels = 3", "[doe.factors]",
                                '"hx.sizes.3.L_m" = { lower = 0.2, upper = 0.4 }'])
    study = load_doe(case)
    assert [p["hx.sizes.3.L_m"] for p in study.points] == [0.2, pytest.approx(0.3), 0.4]
    sizes = study.write_hx_sizes(study.points[2], tmp_path / "sizes" / "0003.json")
    designs = read_hx_sizes(sizes, method="global")
    assert designs["3"]["L"] == 0.4
    base = read_hx_sizes(cases_dir() / "data" / "hx_sizes_global.json", method="global")
    assert designs["1"]["L"] == base["1"]["L"]
    assert study.point_case(study.points[2], sizes)["hx"]["sizes"] == str(sizes)


def test_mpi_is_detected_from_the_launcher(monkeypatch):
    for var in ("OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "MV2_COMM_WORLD_SIZE"):
        monkeypatch.delenv(var, raising=False)
    assert mpi_world() is None
    monkeypatch.setenv("PMI_SIZE", "1")  # one rank: serial
    assert mpi_world() is None


# ------------------------------------------------------------------------------------------
# failed points
# ------------------------------------------------------------------------------------------
def test_failed_point_is_recorded_not_fatal(tmp_path, capsys):
    points = tmp_path / "points.csv"
    points.write_text("vehicle.m_fuel_initial_kg\n500.0\n25000.0\n")
    case = _doe_case(tmp_path, ['generator = "csv"', 'points = "points.csv"',
                                'responses = ["fuel_total_kg"]', 'surrogate = "none"',
                                'point_files = "all"', "[doe.factors]",
                                '"vehicle.m_fuel_initial_kg" = {}'])
    out = tmp_path / "o"
    assert main(["doe", str(case), "--out", str(out)]) == 0
    stdout = capsys.readouterr()[0]
    assert "point 1/2: m_fuel_initial_kg 500 -> failed: the mission leaves" in stdout
    rows = _rows(out / "doe.csv")
    assert [r["status"] for r in rows] == ["failed", "ok"]
    assert "the fuel runs out" in rows[0]["message"]
    assert rows[0]["fuel_total_kg"] == "" and float(rows[1]["fuel_total_kg"]) > 1000.0
    assert (out / "points" / "0001.failed" / "error.log").is_file()
    assert (out / "points" / "0002" / "n2.html").is_file()  # point_files = "all"
    cases = om.CaseReader(str(out / "doe.sql")).get_cases("driver")
    assert [bool(c.success) for c in cases] == [False, True]
    assert "point 1 failed" in cases[0].msg and "fuel runs out" in cases[0].msg
    assert math.isnan(cases[0]["fuel_total_kg"][0])
    record = json.loads((out / "doe.json").read_text())
    assert record["counts"] == {"ok": 1, "failed": 1, "error": 0}
    assert record["surrogate"] is None


# ------------------------------------------------------------------------------------------
# parallel
# ------------------------------------------------------------------------------------------
def test_parallel_doe_equals_serial(serial, tmp_path):
    mpiexec, t2t = mpi_launcher()
    out = tmp_path / "parallel"
    # plain `mpiexec -n 2 t2t doe`: t2t_mdao keeps OpenMDAO's own MPI off under a launcher
    env = {k: v for k, v in os.environ.items() if k != "OPENMDAO_USE_MPI"}
    proc = subprocess.run([mpiexec, "-n", "2", t2t, "doe", str(CASE), "--out", str(out)],
                          capture_output=True, text=True, timeout=900, env=env)
    assert proc.returncode == 0, proc.stdout + proc.stderr
    assert "[rank 1]" in proc.stdout
    par, ser = _rows(out / "doe.csv"), _rows(serial / "doe.csv")
    assert list(par[0]) == list(ser[0])
    assert len(par) == len(ser) == 4
    assert {r["rank"] for r in par} == {"0", "1"}
    for p, s in zip(par, ser):
        assert p["point"] == s["point"] and p["status"] == s["status"] == "ok"
        for f in FACTORS:
            assert float(p[f]) == float(s[f])
        for name in RESPONSES:
            assert float(p[name]) == pytest.approx(float(s[name]), rel=1e-10, abs=0.0), name
    assert om.CaseReader(str(out / "doe.sql")).get_cases("driver")[3].success


@pytest.mark.parametrize("size, expected", [("2", "0"), ("1", "unset"), ("abc", "unset")])
def test_under_a_launcher_openmdao_stays_out_of_mpi(size, expected):
    # importing t2t_mdao where a launcher says there are several ranks keeps OpenMDAO's own
    # MPI off (every rank flies serial problems); one rank or a malformed count leaves it be
    code = ("import os, t2t_mdao; from openmdao.utils.mpi import MPI; "
            "print(os.environ.get('OPENMDAO_USE_MPI', 'unset'), MPI is None)")
    env = {k: v for k, v in os.environ.items()
           if k not in ("OPENMDAO_USE_MPI",) + MPI_SIZE_VARIABLES}
    env["PMI_SIZE"] = size
    proc = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                          env=env, timeout=120)
    assert proc.returncode == 0, proc.stderr
    flag, no_mpi = proc.stdout.split()
    assert flag == expected
    if expected == "0":
        assert no_mpi == "True"
