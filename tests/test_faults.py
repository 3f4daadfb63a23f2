"""Faults: a run stopped by SIGINT or SIGTERM mid-solve, and an optimization whose phase
Newton solves fail, lose nothing.

The stopped run is a real `t2t` process flying the mission case's first six segments,
signalled as soon as it reports its first converged phase; the earlier run's folder must be
byte-identical afterwards, the partial recorder and the log kept in ``<out>.failed/``, and the
scratch space emptied. The failing optimization is the shortened optimization of
``tests/studies/test_optimize.py`` whose phase solves all fail after the start point: it
must back off, stop cleanly, and leave readable recorders.
"""

import json
import os
import signal
import subprocess
import sys
from pathlib import Path

import openmdao.api as om
import pytest

from t2t_mdao.cli import main
from t2t_mdao.config.data import cases_dir
from t2t_mdao.mission.solvers import PhaseNewton

from helpers import folder_snapshot

SCRATCH = Path("/dev/shm")


def _short_case(tmp_path, shipped, segments, extra=""):
    """A case file flying the first ``segments`` segments of a shipped case."""
    path = tmp_path / f"{Path(shipped).stem}_{segments}.toml"
    path.write_text(f'include = "{cases_dir() / shipped}"\n[case]\nname = "{path.stem}"\n'
                    f"[mission]\nsegments = {segments}\n{extra}")
    return path


@pytest.fixture(scope="module")
def earlier_run(tmp_path_factory):
    """The folder of an earlier, finished `t2t run` (one segment)."""
    tmp = tmp_path_factory.mktemp("earlier")
    out = tmp / "out"
    assert main(["run", str(_short_case(tmp, "mission.toml", 1)), "--out", str(out)]) == 0
    return out


@pytest.mark.parametrize("signum", [signal.SIGINT, signal.SIGTERM], ids=["SIGINT", "SIGTERM"])
def test_a_run_stopped_mid_solve_keeps_the_earlier_results(tmp_path, earlier_run, signum):
    out = tmp_path / "out"
    subprocess.run(["cp", "-a", str(earlier_run), str(out)], check=True)
    before = folder_snapshot(out)
    env = {**os.environ, "OPENMDAO_REPORTS": "0", "MPLBACKEND": "Agg"}
    proc = subprocess.Popen([sys.executable, "-m", "t2t_mdao", "run",
                             str(_short_case(tmp_path, "mission.toml", 6)), "--out", str(out)],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                            cwd=tmp_path, env=env)
    progress = []
    for line in proc.stdout:  # the phases report as they converge: stop it in the solve
        progress.append(line)
        if line.strip().startswith("seg01:"):
            proc.send_signal(signum)
            break
    stdout, stderr = proc.communicate(timeout=120)
    assert proc.returncode == 128 + signum, (progress, stdout, stderr)
    lines = stderr.strip().splitlines()
    assert len(lines) == 1 and f"interrupted by {signal.Signals(signum).name}" in lines[0]
    assert "Traceback" not in stdout + stderr
    assert folder_snapshot(out) == before  # the earlier results, byte for byte
    failed = tmp_path / "out.failed"
    assert str(failed) in lines[0]
    assert (failed / "cases.sql").stat().st_size > 0
    assert signal.Signals(signum).name in (failed / "error.log").read_text()
    # nothing left behind: no staging folder beside the results, no scratch recorder
    assert sorted(p.name for p in tmp_path.iterdir() if p.is_dir()) == ["out", "out.failed"]
    if SCRATCH.is_dir():
        assert not list(SCRATCH.glob(f"t2t_{proc.pid}-*"))


def test_an_optimization_whose_newton_solves_fail_stops_cleanly(tmp_path, monkeypatch, capsys):
    case = _short_case(tmp_path, "optimize_fuel.toml", 1,
                       "[optimize]\nmaxiter = 3\nmax_failures = 2\n")
    solve = PhaseNewton.solve
    calls = {"n": 0}

    def failing_solve(self):
        # the start point converges; every solve of the optimizer's iterates fails
        calls["n"] += 1
        if calls["n"] > 2:
            raise om.AnalysisError(f"injected failure of {self._system().pathname}")
        return solve(self)

    monkeypatch.setattr(PhaseNewton, "solve", failing_solve)
    out = tmp_path / "out"
    assert main(["optimize", str(case), "--out", str(out)]) == 0
    captured = capsys.readouterr()
    assert captured.err == "" and "NOT converged" in captured.out
    result = json.loads((out / "optimization.json").read_text())
    assert result["failed_evaluations"] >= 1 and not result["success"]
    assert result["message"].startswith("stopped")
    # the recorders are whole: the final case of the problem, every driver evaluation
    problem = om.CaseReader(str(out / "cases.sql"))
    assert "final" in problem.list_cases("problem", out_stream=None)
    driver = om.CaseReader(str(out / "driver_cases.sql"))
    assert len(driver.list_cases("driver", out_stream=None)) >= 1
    summary = json.loads((out / "summary.json").read_text())
    assert summary["fuel_total_kg"] == pytest.approx(result["initial"], rel=1e-9)
    assert not (tmp_path / "out.failed").exists()
