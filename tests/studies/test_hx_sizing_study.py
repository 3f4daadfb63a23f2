"""Per-HX minimum-mass sizing (docs/model.md §9): local vs global, seeds, recorders."""

import json

import numpy as np
import openmdao.api as om
import pytest

from t2t_mdao import size_hx
from t2t_mdao.config.sizing_case import load_sizing_case
from t2t_mdao.studies.hx_sizing import run_global, run_local

from helpers import shipped_global_designs

POINTS, BOUNDS, SETTINGS = load_sizing_case()
HX_IDS = list(POINTS)
DP_TOL = 1e-3  # the "within 0.1 %"


def _feasible(r):
    lo, hi = BOUNDS.dP
    return all(lo * (1 - DP_TOL) <= r[k] <= hi * (1 + DP_TOL) for k in ("dP_cold_Pa", "dP_hot_Pa"))


def _in_bounds(r):
    d = r["design"]
    for var in ("s", "h", "l", "t_f", "t"):
        key = var.replace("t_f", "tf")
        for side in ("cold", "hot"):
            v = d[f"{key}_{side}_mm"]
            if not BOUNDS.lower[var] * (1 - 1e-9) <= v <= BOUNDS.upper[var] * (1 + 1e-9):
                return False
    return BOUNDS.lower["L"] * (1 - 1e-9) <= d["L_m"] <= BOUNDS.upper["L"] * (1 + 1e-9)


@pytest.fixture(scope="module")
def study(tmp_path_factory):
    out = tmp_path_factory.mktemp("sizing")
    results = {}
    for hx_id in HX_IDS:
        dp = POINTS[hx_id]
        results[hx_id] = {
            "local": run_local(dp, BOUNDS, SETTINGS, out / f"l{hx_id}.sql"),
            "global": {
                seed: run_global(dp, BOUNDS, SETTINGS, out / f"g{hx_id}_{seed}.sql", seed=seed)
                for seed in (0, 1, 2)
            },
        }
    return out, results


@pytest.mark.parametrize("hx_id", HX_IDS)
def test_global_not_heavier_than_local_and_feasible(study, hx_id):
    _, res = study
    local, glob = res[hx_id]["local"], res[hx_id]["global"][0]
    for r in (local, glob):
        assert r["success"] and _feasible(r) and _in_bounds(r)
        assert r["model_evaluations"] > 0 and r["wall_s"] > 0
    # both optimizers stop at tol 1e-9; allow a 1e-6 relative tie
    assert glob["mass_kg"] <= local["mass_kg"] * (1 + 1e-6)


@pytest.mark.parametrize("hx_id", HX_IDS)
def test_three_seeds_agree(study, hx_id):
    _, res = study
    masses = np.array([r["mass_kg"] for r in res[hx_id]["global"].values()])
    assert np.ptp(masses) / masses.min() < 0.01


@pytest.mark.parametrize("hx_id", HX_IDS)
def test_shipped_sizes_are_todays_global_optima(study, hx_id):
    # cases/data/hx_sizes_global.json (the exchangers of every thermal case and of the
    # rating tests) is what `t2t size-hx --method global` gives today: same mass and
    # design to 1e-6 relative (both SLSQP runs stop at 1e-9)
    _, res = study
    fresh, shipped = res[hx_id]["global"][0], shipped_global_designs()[hx_id]
    assert fresh["mass_kg"] == pytest.approx(shipped["mass_kg"], rel=1e-6)
    for key, value in shipped["design"].items():
        assert fresh["design"][key] == pytest.approx(value, rel=1e-6), key


def test_global_explores_many_starts(study):
    _, res = study
    g = res["1"]["global"][0]
    assert g["starts"] == SETTINGS.starts
    assert g["model_evaluations"] > SETTINGS.samples
    assert g["local_minima_kg"][0] == pytest.approx(g["mass_kg"])


def test_recorders_readable(study):
    out, _ = study
    cr = om.CaseReader(str(out / "g1_0.sql"))
    problem_cases = cr.list_cases("problem", out_stream=None)
    assert sum(c.startswith("doe_") for c in problem_cases) > 0.9 * SETTINGS.samples
    final = cr.get_case("final")
    assert final.get_val("m_hx")[0] > 0.0
    driver_cases = cr.list_cases("driver", out_stream=None)
    assert any(c.startswith("start_0") for c in driver_cases)
    local = om.CaseReader(str(out / "l1.sql"))
    assert len(local.list_cases("driver", out_stream=None)) > 1


def test_fixed_efficiency_drives_fins_to_bounds(study):
    # the spec's observation: with eta_0 fixed, thin fins cost nothing
    _, res = study
    for hx_id in HX_IDS:
        d = res[hx_id]["global"][0]["design"]
        assert d["tf_cold_mm"] == pytest.approx(BOUNDS.lower["t_f"], rel=1e-6)
        assert d["h_hot_mm"] == pytest.approx(BOUNDS.upper["h"], rel=1e-6)


def test_variable_fin_efficiency_changes_the_optimum(study, tmp_path):
    _, res = study
    settings = load_sizing_case()[2]
    settings.fin_efficiency = "variable"
    r = run_global(POINTS["6"], BOUNDS, settings, tmp_path / "v6.sql")
    assert r["success"] and _feasible(r)
    fixed = res["6"]["global"][0]
    # a real fin efficiency below 0.8-equivalent makes the core heavier, and fin height
    # becomes an interior optimum instead of its upper bound
    assert r["mass_kg"] > fixed["mass_kg"]
    assert r["design"]["h_hot_mm"] < 0.9 * BOUNDS.upper["h"]


def test_size_hx_api_writes_contract_files(tmp_path):
    out = tmp_path / "hx2"
    res = size_hx(hx="2", method="both", out=out)
    data = json.loads((out / "hx_sizing.json").read_text())
    assert set(data) == {"2"}
    entry = data["2"]
    assert entry["name"] == "Air-Air HX"
    for method in ("local", "global"):
        r = entry[method]
        assert set(r["design"]) == {f"{v}_{s}_mm" for v in ("s", "h", "l", "tf", "t")
                                    for s in ("cold", "hot")} | {"L_m"}
        for key in ("mass_kg", "dP_cold_Pa", "dP_hot_Pa", "success", "model_evaluations", "wall_s"):
            assert key in r
        assert (out / f"hx_2_{method}.sql").is_file()
        assert (out / f"n2_hx_2_{method}.html").stat().st_size > 10000
    assert (out / "hx_mass_comparison.png").is_file() and (out / "report.html").is_file()
    assert res == data


def test_parallel_sizing_equals_serial(tmp_path):
    # `mpiexec -n 2 t2t size-hx`: the ranks share the (exchanger, method) sizings
    # round-robin and rank 0 writes the results; every sizing is the same computation on
    # whichever rank, so the results equal the serial run's to round-off (1e-12 relative)
    import subprocess

    from helpers import mpi_launcher

    mpiexec, t2t = mpi_launcher()
    serial = size_hx(hx="all", method="local", out=tmp_path / "serial")
    proc = subprocess.run([mpiexec, "-n", "2", t2t, "size-hx", "--method", "local", "--out",
                           str(tmp_path / "parallel")], capture_output=True, text=True,
                          timeout=600)
    assert proc.returncode == 0, proc.stdout + proc.stderr
    assert "[rank 0]" in proc.stdout and "[rank 1]" in proc.stdout
    assert proc.stdout.count("done in") == 1  # rank 0's line only
    parallel = json.loads((tmp_path / "parallel" / "hx_sizing.json").read_text())
    assert list(parallel) == list(serial)
    for hx_id, entry in serial.items():
        got = parallel[hx_id]["local"]
        assert got["mass_kg"] == pytest.approx(entry["local"]["mass_kg"], rel=1e-12)
        assert got["design"] == pytest.approx(entry["local"]["design"], rel=1e-12)
        assert (tmp_path / "parallel" / f"hx_{hx_id}_local.sql").is_file()
    assert (tmp_path / "parallel" / "report.html").is_file()
