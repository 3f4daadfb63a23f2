"""Output files: run folders that no failure loses (RunFolder, ScratchFile), the readers of
run files, and the recorder's linear-time variable listing against OpenMDAO's own."""

import json
import os
import signal
import subprocess
import sys

import numpy as np
import openmdao.api as om
import pytest

from t2t_mdao.errors import Interrupted, UserInputError
from t2t_mdao.output import (
    Recorder,
    RunFolder,
    ScratchFile,
    folder_kind,
    read_json_object,
    stop_on_signals,
    vars_exec_order,
)

from helpers import folder_snapshot


def _earlier_run(tmp_path):
    """A folder holding an earlier `t2t run`'s results."""
    out = tmp_path / "out"
    out.mkdir()
    (out / "summary.json").write_text('{"case": "earlier"}')
    (out / "cases.sql").write_bytes(b"earlier recorder")
    return out


def test_a_successful_run_replaces_the_earlier_results_as_a_whole(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    out = _earlier_run(tmp_path)
    (tmp_path / "out.failed").mkdir()  # an earlier attempt's failure: out of date after
    folder = RunFolder(out, default="x", kind="run")
    with folder:
        assert folder.path.parent == tmp_path and folder.path != out
        (folder.path / "summary.json").write_text('{"case": "new"}')
        assert (out / "cases.sql").read_bytes() == b"earlier recorder"  # untouched
    assert list(folder_snapshot(out)) == ["summary.json"]  # no stale file
    assert (out / "summary.json").read_text() == '{"case": "new"}'
    assert sorted(p.name for p in tmp_path.iterdir()) == ["out"]  # no staging, no .failed
    assert oct(out.stat().st_mode & 0o777) == oct(0o777 & ~_umask())


def _umask():
    mask = os.umask(0)
    os.umask(mask)
    return mask


@pytest.mark.parametrize("error", [RuntimeError("solver blew up"), Interrupted(signal.SIGTERM)])
def test_a_failed_run_keeps_the_earlier_results_and_its_partial_ones_beside(tmp_path, error):
    out = _earlier_run(tmp_path)
    before = folder_snapshot(out)
    with pytest.raises(type(error)) as info:
        with RunFolder(out, default="x", kind="run") as folder:
            with ScratchFile(folder.path / "cases.sql") as scratch:
                scratch.path.write_bytes(b"partial recorder")
                raise error
    assert folder_snapshot(out) == before
    failed = tmp_path / "out.failed"
    assert info.value.failed_folder == failed
    assert (failed / "cases.sql").read_bytes() == b"partial recorder"
    log = (failed / "error.log").read_text()
    assert "Traceback" in log and type(error).__name__ in log
    assert not scratch._dir.exists()  # the scratch space is emptied
    assert sorted(p.name for p in tmp_path.iterdir()) == ["out", "out.failed"]


def test_a_run_that_failed_before_writing_leaves_nothing(tmp_path):
    with pytest.raises(RuntimeError), RunFolder(tmp_path / "new", default="x", kind="run"):
        raise RuntimeError("before anything was written")
    assert list(tmp_path.iterdir()) == []


@pytest.mark.parametrize("setup,out,fragment", [
    (None, "", "is empty"),
    ("file", "f", "is a file"),
    ("file", "f/sub", "lies under the file"),
    (None, "x" * 256, "allowed at most 255"),
    (None, ".", "is the working folder"),
    ("foreign", "notes", "holds files that t2t did not write"),
    ("optimize", "opt", "holds the results of `t2t optimize`"),
])
def test_a_folder_that_cannot_take_the_results_is_refused_before_any_work(
        tmp_path, monkeypatch, setup, out, fragment):
    monkeypatch.chdir(tmp_path)
    if setup == "file":
        (tmp_path / "f").write_text("a file")
    elif setup == "foreign":
        (tmp_path / "notes").mkdir()
        (tmp_path / "notes" / "a.txt").write_text("mine")
    elif setup == "optimize":
        (tmp_path / "opt").mkdir()
        (tmp_path / "opt" / "optimization.json").write_text("{}")
        (tmp_path / "opt" / "summary.json").write_text("{}")
    before = sorted(tmp_path.rglob("*"))
    with pytest.raises(UserInputError, match="--out") as info:
        RunFolder(out, default="x", kind="run")
    assert fragment in str(info.value) and "\n" not in str(info.value)
    assert sorted(tmp_path.rglob("*")) == before


def test_folder_kinds(tmp_path):
    assert folder_kind(tmp_path / "missing") is None
    assert folder_kind(tmp_path) is None
    (tmp_path / "hx_sizing.json").write_text("{}")
    assert folder_kind(tmp_path) == "size-hx"
    (tmp_path / "optimization.json").write_text("{}")
    (tmp_path / "summary.json").write_text("{}")
    assert folder_kind(tmp_path) == "optimize"  # an optimization's folder has a summary too


def test_scratch_folders_of_dead_processes_are_removed(tmp_path):
    dead = subprocess.run([sys.executable, "-c", "import os; print(os.getpid())"],
                          capture_output=True, text=True, check=True).stdout.strip()
    stale = tmp_path / f".out.partial-{dead}-abc"
    stale.mkdir()
    mine = tmp_path / f".out.partial-{os.getpid()}-abc"
    mine.mkdir()
    with RunFolder(tmp_path / "out", default="x", kind="run") as folder:
        (folder.path / "summary.json").write_text("{}")
    assert not stale.exists() and mine.exists()


def test_signals_become_interrupted_inside_the_block_only():
    before = signal.getsignal(signal.SIGTERM)
    with pytest.raises(Interrupted) as info, stop_on_signals():
        os.kill(os.getpid(), signal.SIGTERM)
    assert info.value.exit_code == 143
    assert signal.getsignal(signal.SIGTERM) == before


@pytest.mark.parametrize("text,fragment", [
    (None, "does not exist"), (b"\xff\xfe", "cannot be read"), (b"{", "is not valid JSON"),
    (b"[1, 2]", "holds a JSON list"), (b'{"a": 1}', "lacks the key 'case'"),
])
def test_read_json_object_errors_are_one_line(tmp_path, text, fragment):
    path = tmp_path / "summary.json"
    if text is not None:
        path.write_bytes(text)
    with pytest.raises(UserInputError, match=fragment) as info:
        read_json_object(path, "a summary.json", required=("case",))
    assert str(path) in str(info.value) and "\n" not in str(info.value)
    assert read_json_object(_earlier_run(tmp_path) / "summary.json", "x") == json.loads(
        '{"case": "earlier"}')


class _Pair(om.ExplicitComponent):
    def setup(self):
        self.add_input("x", val=1.0, units="m", desc="input")
        self.add_input("y", val=np.ones(3), units="m", desc="vector input")
        self.add_output("z", val=1.0, units="m", desc="output")
        self.add_discrete_output("tag", val="a", desc="discrete output")

    def compute(self, inputs, outputs, discrete_inputs=None, discrete_outputs=None):
        outputs["z"] = inputs["x"] + np.sum(inputs["y"])


def _model():
    """Nested groups whose paths share prefixes (``a.b`` beside ``a.bc``), an implicit
    component and discrete variables: the cases where prefix matching could go wrong."""
    prob = om.Problem(reports=False)
    a = prob.model.add_subsystem("a", om.Group())
    a.add_subsystem("b", _Pair())
    a.add_subsystem("bc", _Pair())
    inner = a.add_subsystem("b2", om.Group())
    inner.add_subsystem("c", _Pair())
    prob.model.add_subsystem("e", om.ExecComp("w = 2*v", v={"units": "m"}, w={"units": "m"}))
    prob.model.add_subsystem(
        "bal", om.BalanceComp("u", lhs_name="l", rhs_val=3.0, units="m", eq_units="m")
    )
    prob.model.connect("a.b.z", "a.bc.x")
    prob.model.connect("a.bc.z", "e.v")
    prob.model.connect("e.w", "bal.l")
    prob.setup()
    prob.final_setup()
    return prob


@pytest.mark.parametrize("inputs,outputs", [(True, True), (True, False), (False, True)])
def test_vars_exec_order_is_openmdaos(inputs, outputs):
    # exact equality, order included: the recorder stores this list as the variables' order
    model = _model().model
    ours = vars_exec_order(model, inputs=inputs, outputs=outputs)
    assert ours == model._get_vars_exec_order(inputs=inputs, outputs=outputs)
    assert len(ours) > 0
    comp = model.a.b
    assert vars_exec_order(comp, inputs=True, outputs=True) == \
        comp._get_vars_exec_order(inputs=True, outputs=True)


def test_recorder_reads_back_and_leaves_the_model_alone(tmp_path):
    prob = _model()
    path = tmp_path / "cases.sql"
    prob.add_recorder(Recorder(str(path), record_viewer_data=False))
    prob.recording_options["includes"] = ["*"]
    prob.setup()
    prob.run_model()
    prob.record("final")
    prob.cleanup()
    assert "_get_vars_exec_order" not in vars(prob.model)  # the shadowing is undone
    case = om.CaseReader(str(path)).get_case("final")
    # w = 2 (x + 3 + 3) with x = 1 and the two vector inputs of ones
    assert case.get_val("e.w") == pytest.approx(14.0, rel=1e-12)
    assert case.get_val("a.b.tag") == "a"
