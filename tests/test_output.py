"""Output files: the recorder's linear-time variable listing against OpenMDAO's own."""

import numpy as np
import openmdao.api as om
import pytest

from t2t_mdao.output import Recorder, vars_exec_order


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
