"""The examples (``examples/*.py``, the README's "Python API" as scripts) run as documented.

Each example runs in a subprocess, as ``python examples/<name>.py --out DIR`` from an empty
working folder (which must stay empty: the examples find ``cases/`` from their own path and
write only to ``--out``). The quick ones run by default; the thermal missions, the
single-HX transient study and the optimizations (1 iteration) are ``slow``.
"""

import ast
import json
import re
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
EXAMPLES = ROOT / "examples"


def run_example(name, *args, cwd, timeout=3600):
    """Run ``examples/<name>.py`` with ``args`` in the empty folder ``cwd``; its stdout."""
    cwd.mkdir(parents=True, exist_ok=True)
    run = subprocess.run([sys.executable, str(EXAMPLES / f"{name}.py"), *map(str, args)],
                         capture_output=True, text=True, cwd=cwd, timeout=timeout)
    assert run.returncode == 0, run.stdout + run.stderr
    assert not any(cwd.iterdir()), f"{name} wrote into the working folder: {list(cwd.iterdir())}"
    return run.stdout


def printed(stdout, key):
    """The number of a ``key = value`` line of an example's output."""
    match = re.search(rf"^{re.escape(key)} = (\S+)", stdout, re.MULTILINE)
    assert match, f"no '{key} = ...' line in:\n{stdout}"
    return float(match.group(1))


# ------------------------------------------------------------------------------------------
# every example is tested and documented
# ------------------------------------------------------------------------------------------
def _tested_examples():
    """Names of the examples this file runs (the first argument of every run_example call)."""
    tree = ast.parse(Path(__file__).read_text())
    return {node.args[0].value for node in ast.walk(tree)
            if isinstance(node, ast.Call) and getattr(node.func, "id", None) == "run_example"
            and node.args and isinstance(node.args[0], ast.Constant)}


EXAMPLE_NAMES = sorted(p.stem for p in EXAMPLES.glob("*.py"))


def test_every_example_is_run_by_a_test():
    assert EXAMPLE_NAMES, "no examples found"
    assert set(EXAMPLE_NAMES) - _tested_examples() == set()
    assert _tested_examples() - set(EXAMPLE_NAMES) == set()


@pytest.mark.parametrize("name", EXAMPLE_NAMES)
def test_example_is_documented(name):
    source = (EXAMPLES / f"{name}.py").read_text()
    doc = ast.get_docstring(ast.parse(source))
    assert doc, f"{name}.py has no module docstring"
    for part in ("Run time", "Writes", "--out", f"python examples/{name}.py"):
        assert part in doc, f"{name}.py's docstring does not say {part!r}"
    assert "RUNTIME" not in doc
    assert f"`{name}.py`" in (EXAMPLES / "README.md").read_text()


# ------------------------------------------------------------------------------------------
# quick examples (default run)
# ------------------------------------------------------------------------------------------
def test_hx_sizing_problem(tmp_path):
    out = tmp_path / "out"
    stdout = run_example("hx_sizing_problem", "--out", out, cwd=tmp_path / "cwd")
    mass = printed(stdout, "m_hx_kg")
    assert mass > 0.0
    result = json.loads((out / "hx_sizing_problem.json").read_text())
    assert result["m_hx_kg"] == pytest.approx(mass)
    assert result["success"]
    assert len(result["dP_Pa"]) == 2 and min(result["dP_Pa"]) > 0.0


def test_size_one_exchanger(tmp_path):
    out = tmp_path / "out"
    stdout = run_example("size_one_exchanger", "--out", out, cwd=tmp_path / "cwd")
    mass = printed(stdout, "mass_kg")
    assert mass > 0.0
    results = json.loads((out / "hx_sizing.json").read_text())
    assert results["5"]["global"]["mass_kg"] == pytest.approx(mass)
    assert (out / "report.html").is_file()


def test_compare_hx_physics(tmp_path):
    out = tmp_path / "out"
    stdout = run_example("compare_hx_physics", "--out", out, cwd=tmp_path / "cwd")
    # the original optima of HX 2 and 3 cannot pass their cooling air (issue 14's rating);
    # every engineering optimum keeps its gas sides at or below the Mach limit of 0.5, and
    # pays for it in mass
    assert printed(stdout, "original_choked") == 2
    assert printed(stdout, "engineering_mach_max") <= 0.5 + 1e-6
    assert printed(stdout, "engineering_mass_kg") > printed(stdout, "original_mass_kg")
    rows = json.loads((out / "hx_physics.json").read_text())
    assert [r["id"] for r in rows] == ["1", "2", "3", "4", "5", "6"]
    assert rows[1]["original"]["dP_rated_Pa"][0] is None  # choked


@pytest.fixture(scope="module")
def mission_run(tmp_path_factory):
    """``examples/run_mission.py``: its output folder and stdout."""
    tmp = tmp_path_factory.mktemp("run_mission")
    out = tmp / "mission"
    return out, run_example("run_mission", "--out", out, cwd=tmp / "cwd")


def test_run_mission(mission_run):
    out, stdout = mission_run
    fuel = printed(stdout, "fuel_engine_kg")
    assert fuel > 0.0
    summary = json.loads((out / "summary.json").read_text())
    assert summary["fuel_engine_kg"] == pytest.approx(fuel)
    assert (out / "report.html").is_file()


def test_compare_runs(mission_run, tmp_path):
    run_dir, _ = mission_run
    out = tmp_path / "comparison"
    stdout = run_example("compare_runs", run_dir, run_dir, "--out", out, cwd=tmp_path / "cwd")
    assert "fuel engines, kg" in stdout
    table = json.loads((out / "comparison.json").read_text())
    summary = json.loads((run_dir / "summary.json").read_text())
    assert table["runs"] == ["mission", "mission"]
    assert table["mission"]["fuel engines, kg"] == [pytest.approx(summary["fuel_engine_kg"])] * 2
    assert (out / "comparison.html").is_file()



def test_load_run(mission_run, tmp_path):
    run_dir, _ = mission_run
    out = tmp_path / "out"
    stdout = run_example("load_run", run_dir, "--out", out, cwd=tmp_path / "cwd")
    summary = json.loads((run_dir / "summary.json").read_text())
    assert printed(stdout, "fuel_total_kg") == pytest.approx(summary["fuel_total_kg"])
    assert printed(stdout, "phases") == 12
    assert printed(stdout, "mission_end_s") == summary["mission_duration_s"]
    assert printed(stdout, "max_altitude_ft") == pytest.approx(35000.0, rel=1e-6)
    assert "close matches: T_amb" in stdout
    rows = (out / "timeseries.csv").read_text().splitlines()
    assert rows[0].startswith("time_s,phase,h_m,mach,T_amb_K")
    assert len(rows) == summary["nodes"] + 1
    assert (out / "altitude.png").stat().st_size > 1000

def test_mission_problem(mission_run, tmp_path):
    out = tmp_path / "out"
    stdout = run_example("mission_problem", "--out", out, cwd=tmp_path / "cwd")
    fuel = printed(stdout, "fuel_engine_kg")
    assert printed(stdout, "X_des_total_GJ") > 0.0
    # the same mission as examples/run_mission.py flies
    summary = json.loads((mission_run[0] / "summary.json").read_text())
    assert fuel == pytest.approx(summary["fuel_engine_kg"], rel=1e-6)
    assert json.loads((out / "mission_problem.json").read_text())["fuel_engine_kg"] == fuel


# ------------------------------------------------------------------------------------------
# long examples (pytest -m slow)
# ------------------------------------------------------------------------------------------
@pytest.mark.slow
def test_single_hx_transient(tmp_path):
    out = tmp_path / "out"
    stdout = run_example("single_hx_transient", "--out", out, cwd=tmp_path / "cwd")
    # collocation and BDF re-integration agree
    assert 0.0 <= printed(stdout, "max_abs_diff_K") < 0.5
    study = json.loads((out / "hx_transient_study.json").read_text())
    assert len(study["plots"]) >= 3
    assert all(Path(p).is_file() for p in study["plots"])


@pytest.mark.slow
def test_run_baseline(tmp_path):
    out = tmp_path / "out"
    stdout = run_example("run_baseline", "--out", out, cwd=tmp_path / "cwd")
    summary = json.loads((out / "summary.json").read_text())
    assert summary["fuel_ipp_kg"] == pytest.approx(printed(stdout, "fuel_ipp_kg"))
    assert summary["fuel_ipp_kg"] > 0.0
    assert printed(stdout, "fuel_total_kg") > summary["fuel_ipp_kg"]
    assert printed(stdout, "max_fuel_tank_K") > 200.0


@pytest.mark.slow
def test_optimize_fuel_one_iteration(tmp_path):
    out = tmp_path / "out"
    stdout = run_example("optimize_fuel", "--out", out, "--maxiter", 1, cwd=tmp_path / "cwd")
    result = json.loads((out / "optimization.json").read_text())
    assert result["initial"] == pytest.approx(printed(stdout, "initial_kg"))
    assert printed(stdout, "final_kg") > 0.0
    assert (out / "summary.json").is_file()


@pytest.mark.slow
def test_optimization_problem_one_iteration(tmp_path):
    out = tmp_path / "out"
    stdout = run_example("optimization_problem", "--out", out, "--maxiter", 1,
                         cwd=tmp_path / "cwd")
    result = json.loads((out / "optimization_problem.json").read_text())
    assert result["X_des_total_GJ"] == pytest.approx(printed(stdout, "X_des_total_GJ"))
    assert result["X_des_total_GJ"] > 0.0
    assert sorted(result["design"]) == ["1", "2", "3", "4", "5", "6"]
