"""The ODE's coupling table is the whole truth about how its subsystems are coupled, and
what each subsystem's builder declares is in the ODE.

For each kind of ODE (no thermal subsystems, thermal with ram cooling air, thermal with fan
bleed) a one-node ODE is set up and every connection between two of its subsystems is read
back through OpenMDAO's public API: each entry of :func:`ode_couplings` must be made, and
every connection between subsystems must be an entry (or one of the kinds the table says it
leaves out).
"""

import re

import openmdao.api as om
import pytest

from t2t_mdao.config.data import cases_dir
from t2t_mdao.config.mission_case import load_mission_case, read_case_file
from t2t_mdao.mission.builders import mission_builders, turbofan_builder
from t2t_mdao.mission.ode import (
    AIRCRAFT_COUPLINGS,
    COOLING_AIR_COUPLINGS,
    THERMAL_COUPLINGS,
    T2TMissionODE,
    ode_couplings,
)
from t2t_mdao.mission.problem import hx_inputs
from t2t_mdao.mission.thermal import ThermalSystem

#: ODE subsystems whose outputs every subsystem reads (the flight condition).
FLIGHT_CONDITION = ("profile", "atmos", "dead_state")
#: ... and the bookkeeping that reads every subsystem's entropy generation.
EXERGY = re.compile(r"(exergy|exergy_\w+|fuel_exergy)$")
#: An exchanger, its fan or pumping power, or the pumping sum ...
EXCHANGER = re.compile(r"hx\d(_fan|_pumping)?$|hx_pumping$")
#: ... connected to its loop by its ports (``hx<id>_T_in``, ``hx<id>.T_out``, ...).
PORT = re.compile(r"hx\d[._]")


def _ode_problem(case_name, cooling_air=None):
    data = read_case_file(cases_dir() / f"{case_name}.toml")
    if cooling_air is not None:
        data["thermal"]["cooling_air"] = cooling_air
    case = load_mission_case(data)
    thermal = None
    if case.data["thermal"]["enabled"]:
        points, _, _ = hx_inputs(case)
        thermal = ThermalSystem(case, points)
    prob = om.Problem(reports=False)
    prob.model.add_subsystem("ode", T2TMissionODE(
        num_nodes=1, segment=case.segments[0], case=case, engine_builder=turbofan_builder,
        thermal=thermal), promotes=["*"])
    prob.setup()
    prob.final_setup()
    return prob, thermal


def _subsystem_connections(prob):
    """``{(source, target)}`` by promoted names, of connections between two ODE subsystems
    (not from an automatic independent variable: states, parameters, unconnected inputs)."""
    model = prob.model
    inputs = model.list_inputs(prom_name=True, out_stream=None, return_format="dict")
    outputs = model.list_outputs(prom_name=True, out_stream=None, return_format="dict")
    found = set()
    for abs_in, meta in inputs.items():
        src = model.get_source(abs_in)
        if src.startswith("_auto_ivc."):
            continue
        sub_src, sub_tgt = src.split(".")[1], abs_in.split(".")[1]
        if sub_src == sub_tgt:
            continue
        found.add((outputs[src]["prom_name"], meta["prom_name"], sub_src, sub_tgt))
    return found


@pytest.mark.parametrize("case_name, cooling_air", [("mission", None), ("baseline", "ram"),
                                                     ("baseline", "fan_bleed")])
def test_the_coupling_table_is_every_coupling_of_the_ode(case_name, cooling_air):
    prob, thermal = _ode_problem(case_name, cooling_air)
    table = ode_couplings(thermal)
    found = _subsystem_connections(prob)
    made = {(src, tgt) for src, tgt, _, _ in found}
    # every entry is made ...
    missing = [(src, tgt) for src, tgt, _ in table if (src, tgt) not in made]
    assert not missing, f"couplings of the table the ODE does not make: {missing}"
    # ... and the ODE makes no other coupling between its subsystems
    listed = {(src, tgt) for src, tgt, _ in table}
    unlisted = sorted(
        (src, tgt, a, b) for src, tgt, a, b in found
        if (src, tgt) not in listed and a not in FLIGHT_CONDITION and not EXERGY.match(b)
        and not ((EXCHANGER.match(a) or EXCHANGER.match(b)) and PORT.match(src + tgt)))
    assert not unlisted, f"couplings missing from the table in t2t_mdao/mission/ode.py: {unlisted}"


def test_every_coupling_says_what_flows():
    entries = AIRCRAFT_COUPLINGS + THERMAL_COUPLINGS + sum(COOLING_AIR_COUPLINGS.values(), ())
    for src, tgt, what in entries:
        assert re.match(r"[\w ,'-]+ -> [\w ,'-]+: \w", what), (src, tgt, what)


@pytest.mark.parametrize("case_name, cooling_air", [("mission", None), ("baseline", "ram")])
def test_every_builder_declares_what_the_ode_has(case_name, cooling_air):
    # the states, static parameters and recorded outputs each subsystem's builder declares
    # are variables of the set-up ODE, and no two builders declare the same name
    prob, thermal = _ode_problem(case_name, cooling_air)
    case = prob.model.ode.options["case"]
    model = prob.model
    outputs = {m["prom_name"] for m in model.list_outputs(
        prom_name=True, out_stream=None, return_format="dict").values()}
    inputs = {m["prom_name"] for m in model.list_inputs(
        prom_name=True, out_stream=None, return_format="dict").values()}
    declared = []
    for builder in mission_builders(case, turbofan_builder, thermal):
        for name, info in builder.states().items():
            assert info["rate_source"] in outputs, (builder.name, name)
            assert set(info["targets"]) <= inputs, (builder.name, name)
        assert set(builder.parameters()) <= inputs, builder.name
        missing = [n for n in builder.timeseries() if n not in outputs]
        assert not missing, (builder.name, missing)
        declared += list(builder.states()) + list(builder.parameters()) + list(
            builder.timeseries())
    assert len(declared) == len(set(declared))


def test_the_sizing_cases_fin_efficiency_and_material_reach_the_mission_exchangers():
    # a mission sized with the variable fin efficiency (and another core material) flies
    # exchangers that evaluate it per cell: their statics are b, t_f, phi_fin (t_f from the
    # design's dimensions, the others from the sizing), not the design point's eta_0
    from dataclasses import replace

    case = load_mission_case(read_case_file(cases_dir() / "integrated.toml"))
    points, settings, _ = hx_inputs(case)
    settings = replace(settings, fin_efficiency="variable", material="copper")
    thermal = ThermalSystem(case, points, settings)
    model = thermal._probe("1")
    assert model.options["fin_efficiency"] == "variable"
    assert model.options["material"] == "copper"
    params = thermal.parameters()
    assert "hx1_eta_0" not in params
    assert params["hx1_t_f"]["source"] == "pre_mission.design.hx1_t_f"
    assert params["hx1_phi_fin"]["source"] == "pre_mission.hx1.phi_fin"
    assert params["hx1_b"]["units"] == "m"
    # the default (and the shipped cases): the sizing's eta_0
    assert "hx1_eta_0" in ThermalSystem(case, points).parameters()
