"""The `t2t` command line: outputs and bad input (exit 2, one line, nothing written)."""

import json
import shutil
import subprocess
import sys

import pytest

from t2t_mdao.cli import main
from t2t_mdao.config.data import data_path

from helpers import assert_user_error


def _run(args, capsys):
    rc = main(args)
    out, err = capsys.readouterr()
    return rc, out, err


def _case_with(tmp_path, design_rows=None, bounds_rows=None, extra=""):
    """A sizing case file whose data tables are edited copies of the shipped ones."""
    dp = data_path("hx_design_points.csv").read_text().splitlines()
    bd = data_path("hx_bounds.csv").read_text().splitlines()
    for i, row in (design_rows or {}).items():
        dp[i] = row
    for i, row in (bounds_rows or {}).items():
        bd[i] = row
    (tmp_path / "dp.csv").write_text("\n".join(dp) + "\n")
    (tmp_path / "bounds.csv").write_text("\n".join(bd) + "\n")
    case = tmp_path / "case.toml"
    case.write_text(f'[hx_sizing]\ndesign_points = "dp.csv"\nbounds = "bounds.csv"\n{extra}\n')
    return case


def test_size_hx_console_script(tmp_path):
    exe = shutil.which("t2t")
    assert exe, "the t2t console script is installed by pyproject"
    out = tmp_path / "o"
    proc = subprocess.run([exe, "size-hx", "--hx", "3", "--method", "local", "--out", str(out)],
                          capture_output=True, text=True, timeout=300)
    assert proc.returncode == 0, proc.stderr
    assert "mass kg" in proc.stdout and "  3 local" in proc.stdout
    data = json.loads((out / "hx_sizing.json").read_text())
    assert data["3"]["local"]["success"] is True


def test_size_hx_both_fin_efficiencies(tmp_path, capsys):
    out = tmp_path / "o"
    rc, stdout, _ = _run(["size-hx", "--hx", "6", "--method", "global", "--fin-efficiency", "both",
                          "--out", str(out)], capsys)
    assert rc == 0
    fixed = json.loads((out / "hx_sizing_fixed.json").read_text())
    variable = json.loads((out / "hx_sizing_variable.json").read_text())
    assert json.loads((out / "hx_sizing.json").read_text()) == fixed
    assert fixed["6"]["fin_efficiency"] == "fixed" and variable["6"]["fin_efficiency"] == "variable"
    assert (out / "fin_efficiency_comparison.png").is_file()
    assert "Fixed vs variable" in (out / "report.html").read_text()


def test_unknown_hx_id(tmp_path, capsys):
    out = tmp_path / "o"
    rc, _, err = _run(["size-hx", "--hx", "9", "--out", str(out)], capsys)
    assert_user_error(rc, err, "--hx '9'", "allowed: 1, 2, 3, 4, 5, 6 or all", out_dir=out)


def test_impossible_duty(tmp_path, capsys):
    case = _case_with(tmp_path, {5: "5,PAO-Air HX,FTMS,air,254.04,2.6185,pao,294.78,0.7257,90000"})
    out = tmp_path / "o"
    rc, _, err = _run(["size-hx", "--hx", "5", "--case", str(case), "--out", str(out)], capsys)
    assert_user_error(rc, err, "hx 5", "Q_design_W = 90000", "impossible duty",
                       "allowed 0 < Q_design_W <", out_dir=out)


def test_non_positive_flow(tmp_path, capsys):
    case = _case_with(
        tmp_path, {2: "2,Air-Air HX,APTMS,air,274.36,-4.1228,air,354.19,0.7696,40900"}
    )
    out = tmp_path / "o"
    rc, _, err = _run(["size-hx", "--case", str(case), "--out", str(out)], capsys)
    assert_user_error(rc, err, "hx 2", "mdot_cold_kg_s = -4.1228", "allowed mdot_cold_kg_s > 0",
                       out_dir=out)


def test_geometry_outside_bounds(tmp_path, capsys):
    case = _case_with(tmp_path, bounds_rows={1: "s,mm,0.83,2.08,3.0,0.83,2.08,0.83,1.0"})
    out = tmp_path / "o"
    rc, _, err = _run(["size-hx", "--case", str(case), "--out", str(out)], capsys)
    assert_user_error(
        rc, err, "variable s", "local_start = 3", "allowed 0.83 <= local_start <= 2.08", out_dir=out
    )


def test_temperature_outside_property_range(tmp_path, capsys):
    case = _case_with(tmp_path, {4: "4,PAO-Fuel HX,FTMS,pao,187.57,3.63,jp8,294.79,13.99,50000"})
    out = tmp_path / "o"
    rc, _, err = _run(["size-hx", "--case", str(case), "--out", str(out)], capsys)
    assert_user_error(rc, err, "hx 4", "T_cold_K = 187.57", "allowed 220 <= T_cold_K <= 420",
                       out_dir=out)


@pytest.mark.parametrize(
    "text,fragments",
    [
        ("[hx_sizing\neta_0 = 0.8\n", ["malformed TOML"]),
        ("[hx_sizing]\neta_0 = 1.5\n", ["hx_sizing.eta_0 = 1.5", "allowed 0 < eta_0 <= 1"]),
        (
            "[hx_sizing]\nfin_efficiency = 'magic'\n",
            ["hx_sizing.fin_efficiency", "allowed: 'fixed', 'variable'"],
        ),
        ("[hx_sizing]\nbogus = 1\n", ["hx_sizing.bogus is not a known field"]),
        ("[hx_sizing.global]\nsamples = 'many'\n", ["hx_sizing.global.samples", "wrong type"]),
        (
            "[hx_sizing]\ndesign_points = 'nope.csv'\n",
            ["hx_sizing.design_points = 'nope.csv'", "does not exist"],
        ),
        (
            "[hx_sizing]\npressure_Pa = { '2' = [1.0, 2.0] }\n",
            ["hx_sizing.pressure_Pa.2[0] = 1.0", "out of range"],
        ),
    ],
)
def test_malformed_case_file(tmp_path, capsys, text, fragments):
    case = tmp_path / "bad.toml"
    case.write_text(text)
    out = tmp_path / "o"
    rc, _, err = _run(["size-hx", "--case", str(case), "--out", str(out)], capsys)
    assert_user_error(rc, err, *fragments, out_dir=out)


def test_missing_case_file(tmp_path, capsys):
    out = tmp_path / "o"
    rc, _, err = _run(["size-hx", "--case", str(tmp_path / "none.toml"), "--out", str(out)], capsys)
    assert_user_error(rc, err, "does not exist", out_dir=out)


def test_bad_choice_is_one_line(capsys):
    with pytest.raises(SystemExit) as exc:
        main(["size-hx", "--method", "magic"])
    assert exc.value.code == 2
    err = capsys.readouterr().err
    assert len(err.strip().splitlines()) == 1 and "invalid choice" in err


def test_module_entry_point(tmp_path):
    proc = subprocess.run([sys.executable, "-m", "t2t_mdao", "size-hx", "--hx", "0"],
                          capture_output=True, text=True, timeout=120)
    assert proc.returncode == 2 and "--hx '0'" in proc.stderr


@pytest.mark.parametrize("error,code,fragment", [
    (RuntimeError("a bug\nover two lines"), 1,
     "internal error: RuntimeError: a bug over two lines"),
    ("analysis", 1, "analysis failed: no solution"),
    (KeyboardInterrupt(), 130, "interrupted by SIGINT"),
])
def test_every_failure_is_one_line(monkeypatch, tmp_path, capsys, error, code, fragment):
    import tempfile

    import openmdao.api as om

    import t2t_mdao.studies.run as run

    def fail(*args, **kwargs):
        raise om.AnalysisError("no\nsolution") if error == "analysis" else error

    monkeypatch.setattr(run, "run_case", fail)
    monkeypatch.setattr(tempfile, "tempdir", str(tmp_path))  # where the log goes
    rc, out, err = _run(["run", "case.toml"], capsys)
    lines = err.strip().splitlines()
    assert rc == code and len(lines) == 1 and lines[0].startswith("t2t run: ")
    assert fragment in lines[0] and "Traceback" not in out + err
    logs = list(tmp_path.glob("t2t-run-*.log"))
    if code == 1 and error != "analysis":  # an internal error: its traceback in a log
        assert len(logs) == 1 and str(logs[0]) in lines[0]
        assert "Traceback" in logs[0].read_text() and "a bug" in logs[0].read_text()
    else:
        assert not logs
