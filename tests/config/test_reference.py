"""The case-field reference: ``docs/case-reference.md`` is the generated page, and complete."""

import dataclasses
import re
import subprocess
import sys
from pathlib import Path

import pytest

from t2t_mdao.components.propulsion.turbofan import TurbofanParameters
from t2t_mdao.components.thermal.parameters import ThermalParameters
from t2t_mdao.config.mission_case import EXTRA_SECTIONS, MISSION_SCHEMA
from t2t_mdao.config.reference import (
    REFERENCE_PATH,
    case_reference,
    parameter_fields,
    schema_fields,
)
from t2t_mdao.config.sizing_case import SIZING_SCHEMA

ROOT = Path(__file__).resolve().parents[2]


@pytest.fixture(scope="module")
def page():
    return case_reference()


def _sections(page):
    """``{section title: its text}`` of the page's ``###`` sections."""
    parts = re.split(r"^### `([^`]+)`\n", page, flags=re.MULTILINE)
    return dict(zip(parts[1::2], parts[2::2]))


def _documented(section_text):
    """Field names of a section's table rows."""
    return re.findall(r"^\| `([^`]+)` \|", section_text, flags=re.MULTILINE)


def test_committed_page_is_the_generated_one(page):
    # regenerate with `python -m t2t_mdao.config.reference --write`
    assert REFERENCE_PATH == ROOT / "docs" / "case-reference.md"
    stale = REFERENCE_PATH.read_text() != page
    assert not stale, ("docs/case-reference.md is out of date: "
                       "run `python -m t2t_mdao.config.reference --write`")


def _table_fields(schema, prefix):
    """``{(table, field)}`` of every leaf of a schema whose top table is ``prefix``."""
    out = set()
    for dotted in schema_fields(schema):
        table, _, name = f"{prefix}.{dotted}".rpartition(".")
        out.add((table.strip("."), name))
    return out


def test_every_schema_field_has_its_row(page):
    sections = _sections(page)
    expected = _table_fields(MISSION_SCHEMA, "") | _table_fields(SIZING_SCHEMA, "hx_sizing")
    for name, schema in EXTRA_SECTIONS.items():
        expected |= _table_fields(schema, name)
    documented = {(title.strip("[]"), name) for title, text in sections.items()
                  for name in _documented(text)}
    assert expected - documented == set()
    assert {t for t, _ in expected} == {t.strip("[]") for t in sections if t.startswith("[")}


def test_every_parameter_has_its_row(page):
    sections = _sections(page)
    expected = set(parameter_fields(ThermalParameters(), "thermal.parameters"))
    expected |= {f"engine.parameters.{f.name}" for f in dataclasses.fields(TurbofanParameters)}
    documented = {f"{title}.{name}" for title, text in sections.items()
                  if not title.startswith("[") for name in _documented(text)}
    assert expected == documented


def test_rows_carry_the_schema_values(page):
    sections = _sections(page)
    rows = {line.split(" | ")[0].strip("| `"): line for line in sections["[vehicle]"].splitlines()
            if line.startswith("| `")}
    assert rows["m_fuel_initial_kg"] == ("| `m_fuel_initial_kg` | float | `25000.0` | 0 < "
                                         "m_fuel_initial_kg <= 500000 | kg | fuel at the start "
                                         "of the mission, kg |")
    assert "| `name` | string | **required** |" in sections["[case]"]
    assert '"ram", "fan_bleed"' in sections["[thermal]"]
    engine = sections["engine.parameters"]
    assert "| `T4_max` | float | `1750.0` | 1200 <= T4_max <= 2100 | K |" in engine
    # a controller's defaults are its own, not PIParams's
    assert "| `Kp` | float | `0.005` |" in sections["thermal.parameters.aptms.lca.controller"]
    assert "| `Kp` | float | `0.5` |" in sections["thermal.parameters.ftms.vcs.controller"]


def _parameter_rows(page):
    """``{dotted name: [type, default, allowed, units, description]}`` of the parameter tables."""
    rows = {}
    for title, text in _sections(page).items():
        if title.startswith("["):
            continue
        for line in text.splitlines():
            if line.startswith("| `"):
                cells = [c.strip() for c in line.strip("|").split(" | ")]
                rows[f"{title}.{cells[0].strip('`')}"] = cells[1:]
    return rows


def test_parameter_rows_come_from_the_declarations(page):
    # every parameter row has units (or "-") and a description from its field's metadata
    rows = _parameter_rows(page)
    assert rows and all(len(r) == 5 for r in rows.values())
    for name, (_, _, allowed, units, doc) in rows.items():
        assert units and doc and doc != "-", name
        assert allowed == "-" or name.rsplit(".", 1)[1] in allowed, name
    air = "thermal.parameters.aptms.air_cycle"
    assert rows[f"{air}.N_design"][2:] == ["0 < N_design", "rpm", "design (and set-point) "
                                           "shaft speed of the map"]
    assert rows[f"{air}.eta_turbine"][2:4] == ["0 < eta_turbine <= 1", "-"]
    assert rows["thermal.parameters.aptms.ipp.cp_gas"][3] == "J/(kg\\*K)"
    assert rows["thermal.parameters.ftms.fuel.UA_tank"][2] == "0 <= UA_tank"
    assert rows["engine.parameters.LHV"][3] == "J/kg"
    # a controller's section says which one it is (its field's description)
    ipp = _sections(page)["thermal.parameters.aptms.ipp.controller"]
    assert ipp.startswith("\nPI on the IPP fuel flow (output kg/s)")


def test_module_prints_the_page(page):
    run = subprocess.run([sys.executable, "-m", "t2t_mdao.config.reference"],
                         capture_output=True, text=True, cwd=ROOT)
    assert run.returncode == 0, run.stderr
    assert run.stdout == page
