"""The registry of shared variables (components/variables.py) covers every coupling of the
mission ODE, and the components declare those variables with its units and descriptions.

A one-node ODE of the baseline case (both sources of cooling air) is set up and every
input and output promoted to a shared name is read back through OpenMDAO's public API.
"""

import numpy as np
import openmdao.api as om
import pytest
from openmdao.utils.units import simplify_unit, valid_units

from t2t_mdao.components.variables import (
    SHARED_VARIABLES,
    Var,
    add_shared_input,
    add_shared_output,
)
from t2t_mdao.config.data import cases_dir
from t2t_mdao.config.mission_case import load_mission_case, read_case_file
from t2t_mdao.mission.builders import turbofan_builder
from t2t_mdao.mission.ode import (
    AIRCRAFT_COUPLINGS,
    COOLING_AIR_COUPLINGS,
    THERMAL_COUPLINGS,
    T2TMissionODE,
)
from t2t_mdao.mission.problem import hx_inputs
from t2t_mdao.mission.thermal import ThermalSystem

ENTRIES = AIRCRAFT_COUPLINGS + THERMAL_COUPLINGS + sum(COOLING_AIR_COUPLINGS.values(), ())
#: Names of the coupling tables; an unpromoted target (``bleed.W_bleed``) by its own name.
TABLE_NAMES = {name for src, tgt, _ in ENTRIES for name in (src, tgt)}
#: The flight condition every subsystem reads.
FLIGHT_CONDITION = ("T_amb", "P_amb", "mach", "rho", "V", "T0", "h")
#: ODE subsystems that are not ours: dymos' atmosphere (its own units and descriptions).
NOT_OURS = ("atmos",)
#: Declared outside components/ (the mission layer's sum of the exchangers' pumping powers,
#: an ``om.AddSubtractComp`` of t2t_mdao/mission/thermal.py): units checked, not the
#: description.


def _registry_name(name):
    """The registry name of a promoted or table name (``bleed.W_bleed`` -> ``W_bleed``)."""
    return name.rsplit(".", 1)[-1] if "." in name and name in TABLE_NAMES else name


def _units(units):
    return None if units is None else simplify_unit(units)


def test_every_coupling_name_is_registered_and_both_ends_share_units():
    missing = sorted(n for n in TABLE_NAMES if _registry_name(n) not in SHARED_VARIABLES)
    assert not missing, f"coupling names missing from SHARED_VARIABLES: {missing}"
    for src, tgt, what in ENTRIES:
        a, b = (SHARED_VARIABLES[_registry_name(n)] for n in (src, tgt))
        assert a.units == b.units, (src, a.units, tgt, b.units, what)


def test_the_flight_condition_is_registered():
    assert set(FLIGHT_CONDITION) <= set(SHARED_VARIABLES)


def test_every_entry_has_valid_units_and_a_description():
    for name, var in SHARED_VARIABLES.items():
        assert isinstance(var, Var), name
        assert var.units is None or valid_units(var.units), (name, var.units)
        assert var.desc and var.desc == var.desc.strip(), name


def _ode_problem(cooling_air):
    data = read_case_file(cases_dir() / "baseline.toml")
    data["thermal"]["cooling_air"] = cooling_air
    case = load_mission_case(data)
    points, _, _ = hx_inputs(case)
    prob = om.Problem(reports=False)
    prob.model.add_subsystem("ode", T2TMissionODE(
        num_nodes=1, segment=case.segments[0], case=case, engine_builder=turbofan_builder,
        thermal=ThermalSystem(case, points)), promotes=["*"])
    prob.setup()
    prob.final_setup()
    return prob


@pytest.mark.parametrize("cooling_air", ["ram", "fan_bleed"])
def test_the_ode_declares_shared_variables_as_registered(cooling_air):
    model = _ode_problem(cooling_air).model
    kw = dict(units=True, desc=True, prom_name=True, return_format="dict", out_stream=None)
    variables = {**model.list_inputs(**kw), **model.list_outputs(**kw)}
    wrong_units, wrong_desc, shared, own_name = [], [], set(), 0
    for path, meta in variables.items():
        name = _registry_name(meta["prom_name"])
        subsystem = path.split(".")[1]
        if name not in SHARED_VARIABLES or subsystem in NOT_OURS:
            continue
        shared.add(name)
        var = SHARED_VARIABLES[name]
        if _units(meta["units"]) != _units(var.units):
            wrong_units.append((path, meta["units"], var.units))
        # a generic element's port promoted to a shared name (an exchanger's T_cold_in, a
        # controller's y) keeps its own description; a variable declared under the shared
        # name has the registry's
        if path.rsplit(".", 1)[-1] == name:
            own_name += 1
            if meta["desc"] != var.desc:
                wrong_desc.append((path, meta["desc"]))
    assert not wrong_units, f"units other than the registry's: {wrong_units}"
    assert not wrong_desc, f"descriptions other than the registry's: {wrong_desc}"
    # every registered name is a variable of the ODE (and the check ran)
    assert shared == set(SHARED_VARIABLES), set(SHARED_VARIABLES) - shared
    assert own_name > 50


class _Declares(om.ExplicitComponent):
    """A component that only declares: ``calls`` is ``[(helper, args, kw)]``."""

    def initialize(self):
        self.options.declare("calls", types=list)

    def setup(self):
        for helper, args, kw in self.options["calls"]:
            helper(self, *args, **kw)


def test_the_helpers_declare_with_the_registry_and_pass_the_rest_through():
    prob = om.Problem(reports=False)
    comp = prob.model.add_subsystem("c", _Declares(calls=[
        (add_shared_input, ("T_amb", 250.0 * np.ones(3)), {"tags": ["x"]}),
        (add_shared_output, ("thrust_req", np.ones(3)), {"ref": 1e4, "lower": 0.0}),
        (add_shared_input, ("mach",), {"val": 0.5, "shape": (2,)}),
    ]))
    prob.setup()
    meta = comp.get_io_metadata(metadata_keys=("units", "desc", "shape", "tags", "val",
                                               "ref", "lower"))
    assert _units(meta["T_amb"]["units"]) == _units(SHARED_VARIABLES["T_amb"].units)
    assert meta["T_amb"]["desc"] == SHARED_VARIABLES["T_amb"].desc
    assert "x" in meta["T_amb"]["tags"]
    np.testing.assert_array_equal(meta["T_amb"]["val"], 250.0)
    assert meta["thrust_req"]["units"] == "N" and meta["thrust_req"]["ref"] == 1e4
    np.testing.assert_array_equal(meta["thrust_req"]["lower"], 0.0)
    assert meta["mach"]["units"] is None and meta["mach"]["shape"] == (2,)


@pytest.mark.parametrize("helper", [add_shared_input, add_shared_output])
def test_the_helpers_refuse_an_unknown_name(helper):
    comp = om.ExplicitComponent()
    with pytest.raises(KeyError, match="T_not_shared"):
        helper(comp, "T_not_shared", 1.0)


@pytest.mark.parametrize("helper", [add_shared_input, add_shared_output])
def test_the_helpers_take_units_and_descriptions_from_the_registry_only(helper):
    comp = om.ExplicitComponent()
    with pytest.raises(TypeError, match="units"):
        helper(comp, "T_amb", 288.15, units="degC")
