"""The case-field reference (``docs/case-reference.md``), generated from the schemas.

Every table of a case file is documented where it is validated: the :class:`Field` objects
of :data:`~t2t_mdao.config.mission_case.MISSION_SCHEMA` (with its ``[thermal]`` section,
:data:`~t2t_mdao.config.mission_case.THERMAL_SCHEMA`) and of
:data:`~t2t_mdao.config.sizing_case.SIZING_SCHEMA`, the thermal parameter dataclasses
(:class:`~t2t_mdao.components.thermal.parameters.ThermalParameters`) and the engine's
(:class:`~t2t_mdao.components.propulsion.turbofan.TurbofanParameters`), whose fields carry
their units, ranges and descriptions as metadata
(:func:`~t2t_mdao.components.parameters.param`, read with
:func:`~t2t_mdao.components.parameters.describe`). :func:`case_reference` turns them into one
Markdown page, so that the page cannot drift from the code (``tests/config/test_reference.py``
compares it with the committed file)::

    python -m t2t_mdao.config.reference            # print the page
    python -m t2t_mdao.config.reference --write    # write docs/case-reference.md

Units: a :class:`Field` has none of its own; the project's names carry them as a suffix
(``S_ref_m2``, ``bleed_T_max_K``, ``gas_pressure_Pa``, ...), which is what the units column
shows for the case-file fields. The parameter dataclasses declare theirs (OpenMDAO unit
strings; ``-``: dimensionless).
"""

import argparse
import dataclasses
import inspect
import math
from pathlib import Path

from t2t_mdao.components.parameters import describe, range_text
from t2t_mdao.components.propulsion.turbofan import TurbofanParameters
from t2t_mdao.components.thermal.parameters import ThermalParameters
from t2t_mdao.config.casefile import REQUIRED, Field
from t2t_mdao.config.mission_case import EXTRA_SECTIONS, MISSION_SCHEMA
from t2t_mdao.config.sizing_case import SIZING_SCHEMA

#: The modules the page names for the parameter dataclasses (where they are imported from).
THERMAL_MODULE = "t2t_mdao.components.thermal.parameters"
ENGINE_MODULE = "t2t_mdao.components.propulsion.turbofan"

#: Where ``--write`` puts the page: ``docs/`` of the repository.
REFERENCE_PATH = Path(__file__).resolve().parents[2] / "docs" / "case-reference.md"

#: Units by field-name suffix (the project's naming convention), longest suffix first.
UNIT_SUFFIXES = (("_m2", "m^2"), ("_mm", "mm"), ("_kg", "kg"), ("_Pa", "Pa"), ("_K", "K"),
                 ("_W", "W"), ("_m", "m"), ("_s", "s"))

HEADER = ("| field | type | default | allowed | units | description |\n"
          "|---|---|---|---|---|---|")

NONE = "-"


# ------------------------------------------------------------------------------------------
# formatting
# ------------------------------------------------------------------------------------------
def _cell(text):
    """Text safe inside a Markdown table cell (one line, no column breaks or emphasis)."""
    text = " ".join(str(text).split()).replace("``", "`")
    return text.replace("|", "\\|").replace("*", "\\*") or NONE


def _number(value):
    """A number as TOML writes it: the shortest exact form, floats with a point or exponent."""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, int):
        return str(value)
    if not math.isfinite(value):
        return repr(value)
    text = f"{value:.6g}"
    if float(text) != value:
        text = repr(value)
    if not any(c in text for c in ".e"):
        text += ".0"
    return text


def _value(value):
    """A default value in TOML syntax."""
    if isinstance(value, str):
        return f'`"{value}"`'
    if isinstance(value, (bool, int, float)):
        return f"`{_number(value)}`"
    if isinstance(value, list):
        return "`[" + ", ".join(_number(v) if not isinstance(v, str) else f'"{v}"'
                                for v in value) + "]`"
    if isinstance(value, dict):
        return "`{}`" if not value else f"`{value}`"
    return f"`{value!r}`"


def _type_name(kind):
    if isinstance(kind, tuple):
        return " or ".join(_type_name(k) for k in kind)
    if isinstance(kind, str):  # a postponed annotation
        return kind
    return {dict: "table", str: "string", bool: "bool", int: "int", float: "float",
            list: "list"}.get(kind, getattr(kind, "__name__", str(kind)))


def _range(lo, hi, name, lo_open=False, hi_open=False):
    """An allowed range as the messages write it (``0 < eta <= 1``), ``-`` if unbounded."""
    meta = {"lo": lo, "hi": hi, "lo_open": lo_open, "hi_open": hi_open}
    return range_text(meta, name) or NONE


def _units(name):
    return next((u for suffix, u in UNIT_SUFFIXES if name.endswith(suffix)), NONE)


def _row(name, kind, default, allowed, units, doc):
    return f"| `{name}` | {kind} | {default} | {_cell(allowed)} | {units} | {_cell(doc)} |"


# ------------------------------------------------------------------------------------------
# case-file schemas
# ------------------------------------------------------------------------------------------
#: Fields documented in a section of their own: dotted name -> that section's title.
SEE_BELOW = {"thermal.parameters": "Thermal parameters", "engine.parameters": "Engine parameters"}


def field_row(name, spec, section=""):
    """The table row of one :class:`Field` named ``name`` (its key in table ``section``)."""
    kind = "file path" if spec.path else _type_name(spec.kind)
    if spec.kind is list:
        kind = f"list of {_type_name(spec.item)}" if spec.item is not None else "list"
        if spec.length is not None:
            kind += f" ({spec.length} entries)"
    if spec.choices is not None:
        allowed = ", ".join(f'"{c}"' if isinstance(c, str) else _number(c)
                            for c in spec.choices)
    elif spec.pattern is not None:
        allowed = spec.rule
    else:
        allowed = _range(spec.lo, spec.hi, name, spec.lo_open, spec.hi_open)
    default = "**required**" if spec.default is REQUIRED else _value(spec.default)
    doc = spec.doc
    see = SEE_BELOW.get(f"{section}.{name}")
    if see is not None:
        doc += f"; see \"{see}\" below"
    return _row(name, kind, default, allowed, _units(name), doc)


def schema_fields(schema, prefix=""):
    """``{dotted name: Field}`` of every leaf of a (nested) schema."""
    out = {}
    for key, spec in schema.items():
        if isinstance(spec, dict):
            out.update(schema_fields(spec, f"{prefix}{key}."))
        else:
            out[f"{prefix}{key}"] = spec
    return out


def schema_sections(schema, prefix):
    """Markdown sections of a schema: one per table (``[prefix]`` and its sub-tables)."""
    leaves = {k: v for k, v in schema.items() if isinstance(v, Field)}
    parts = []
    if leaves:
        rows = [field_row(k, v, prefix) for k, v in leaves.items()]
        parts.append(f"### `[{prefix}]`\n\n{HEADER}\n" + "\n".join(rows) + "\n")
    for key, spec in schema.items():
        if isinstance(spec, dict):
            parts.extend(schema_sections(spec, f"{prefix}.{key}" if prefix else key))
    return parts


# ------------------------------------------------------------------------------------------
# parameter dataclasses
# ------------------------------------------------------------------------------------------
def _class_doc(cls):
    """A class docstring as one paragraph per paragraph (reST double backticks made single)."""
    doc = inspect.getdoc(cls) or ""
    paragraphs = [" ".join(p.split()) for p in doc.split("\n\n") if p.strip()]
    return "\n\n".join(p.replace("``", "`") for p in paragraphs)


def parameter_row(name, kind, d):
    """The table row of one parameter: ``d`` is its :func:`describe` entry."""
    return _row(name, _type_name(kind), _value(d["default"]),
                _range(d["lo"], d["hi"], name, d["lo_open"], d["hi_open"]),
                _cell(d["units"] or NONE), d["doc"])


def parameter_sections(obj, prefix, seen=None, doc=""):
    """Markdown sections of a parameter dataclass instance and of the dataclasses inside it.

    Defaults are the instance's values (a controller's gains differ from one controller to
    the next); units, ranges and descriptions are the fields' metadata (:func:`describe`);
    ``doc`` is the description of the field that holds ``obj`` (its section's first line).
    """
    seen = {} if seen is None else seen
    cls = type(obj)
    kinds = {f.name: f.type for f in dataclasses.fields(obj)}
    rows, nested = [], []
    for name, d in describe(obj).items():
        if dataclasses.is_dataclass(d["default"]):
            nested.append((name, d["default"], d["doc"]))
            continue
        rows.append(parameter_row(name, kinds[name], d))
    if cls.__name__ in seen:
        intro = f"A `{cls.__name__}`: see `{seen[cls.__name__]}`."
    else:
        seen[cls.__name__] = prefix
        intro = f"`{cls.__name__}` (`{THERMAL_MODULE}`): {_class_doc(cls)}"
    if doc and not _class_doc(cls).lower().startswith(doc.lower()):
        intro = f"{doc[0].upper()}{doc[1:]}.\n\n{intro}"  # which controller this one is
    parts = []
    if rows:
        parts.append(f"### `{prefix}`\n\n{intro}\n\n{HEADER}\n" + "\n".join(rows) + "\n")
    else:
        parts.append(f"### `{prefix}`\n\n{intro}\n")
    for name, value, field_doc in nested:
        parts.extend(parameter_sections(value, f"{prefix}.{name}", seen, field_doc))
    return parts


def parameter_fields(obj, prefix):
    """Dotted names of every leaf parameter of a parameter dataclass instance."""
    out = []
    for f in dataclasses.fields(obj):
        value = getattr(obj, f.name)
        if dataclasses.is_dataclass(value):
            out.extend(parameter_fields(value, f"{prefix}.{f.name}"))
        else:
            out.append(f"{prefix}.{f.name}")
    return out


def engine_section():
    """The ``engine.parameters`` table from :meth:`TurbofanParameters.describe`."""
    kinds = {f.name: f.type for f in dataclasses.fields(TurbofanParameters)}
    rows = [parameter_row(name, kinds[name], d)
            for name, d in TurbofanParameters.describe().items()]
    intro = (f"`TurbofanParameters` (`{ENGINE_MODULE}`): "
             f"{_class_doc(TurbofanParameters)}")
    return f"### `engine.parameters`\n\n{intro}\n\n{HEADER}\n" + "\n".join(rows) + "\n"


# ------------------------------------------------------------------------------------------
# the page
# ------------------------------------------------------------------------------------------
TITLE = """\
# Case-file reference

Generated by `python -m t2t_mdao.config.reference --write` from the schemas of
`t2t_mdao/config/` and the parameter dataclasses of `components/`: do not edit it by hand
(`tests/config/test_reference.py` fails when it is out of date). Every field is optional
unless its default says **required**; a value outside its type or allowed range stops the
run with a one-line message naming the field. `allowed` ranges are inclusive unless written
with `<`. Units of the case-file fields come from the field name's suffix (`_kg`, `_K`, `_Pa`,
`_W`, `_s`, `_m`, `_mm`, `_m2`) where the description does not give them; the parameter
dataclasses (thermal and engine parameters) declare theirs, as OpenMDAO writes them (`-`:
dimensionless, or for a controller's gains and limits the units of its output and measurement).
"""

MISSION_INTRO = """\
## Mission cases

`cases/mission.toml`, `baseline.toml`, `integrated.toml`, `optimize_*.toml`: read by `t2t run`
and `t2t optimize` (`t2t_mdao.config.mission_case.load_mission_case`, `MISSION_SCHEMA`). Data
files (`file path` fields) are named relative to the case file. A case builds on another with
a top-level `include = "other.toml"` (relative to the including file): every field of that
case, then the including file's own fields on top, tables merged field by field; the included
file's paths keep their folder.
"""

SIZING_INTRO = """\
## Sizing cases

`cases/hx_sizing.toml`: read by `t2t size-hx` and by every mission case (`hx.sizing_case`)
(`t2t_mdao.config.sizing_case.load_sizing_case`, `SIZING_SCHEMA`). A `[case]` table is
accepted: its `name` (default `"hx_sizing"`) follows the rule of a mission case's `case.name`,
its `description` is free text. Data files are named relative to the case file; every bound
and start of the bounds table lies inside the physical range of its variable
(`t2t_mdao.components.hx.geometry.DESIGN_RANGES`). A sizing case builds on another with
`include = "other.toml"`, as a mission case does.
"""

THERMAL_INTRO = """\
## Thermal parameters

`thermal.parameters` of a thermal mission case: nested tables overriding the generic
parameters of the APTMS and FTMS (`components/thermal/parameters.py`), for example
`parameters = { aptms = { aca = { T_set_after = 300.0 } } }` in `[thermal]`, or a table
`[thermal.parameters.aptms.aca]`. An unknown name, a value of the wrong kind or a value
outside its range stops the run; each class's `validate` checks what involves more than one
field (a controller's `hi` > `lo`, only the IPP's controller has a feed-forward `Kff`). Units,
ranges and descriptions are the fields' declarations in that file
(`t2t_mdao.components.parameters.param`); a controller's gains, bias and limits are in the
units of its own output and measurement (given in its section's first line).
"""

ENGINE_INTRO = """\
## Engine parameters

`engine.parameters` of a mission case (a table overriding the cycle parameters of one
turbofan), also the `[engine.parameters]` table of an engine file such as `cases/engine.toml`
(`t2t_mdao.components.propulsion.turbofan.load_engine_parameters`). An unknown name or a
value outside its range stops the run.
"""


def case_reference():
    """The case-field reference: Markdown, one section per table, one row per field."""
    parts = [TITLE, MISSION_INTRO]
    for key, section in MISSION_SCHEMA.items():
        parts.extend(schema_sections(section, key))
    for name, schema in EXTRA_SECTIONS.items():
        parts.extend(schema_sections(schema, name))
    parts.append(SIZING_INTRO)
    parts.extend(schema_sections(SIZING_SCHEMA, "hx_sizing"))
    parts.append(THERMAL_INTRO)
    parts.extend(parameter_sections(ThermalParameters(), "thermal.parameters"))
    parts.append(ENGINE_INTRO)
    parts.append(engine_section())
    return "\n".join(parts)


def main(argv=None):
    parser = argparse.ArgumentParser(prog="python -m t2t_mdao.config.reference",
                                     description="Print the case-field reference (Markdown).")
    parser.add_argument("--write", action="store_true",
                        help=f"write it to {REFERENCE_PATH.relative_to(REFERENCE_PATH.parents[1])}"
                             " instead")
    args = parser.parse_args(argv)
    text = case_reference()
    if args.write:
        REFERENCE_PATH.parent.mkdir(parents=True, exist_ok=True)
        REFERENCE_PATH.write_text(text)
        print(f"wrote {REFERENCE_PATH}")
    else:
        print(text, end="")


if __name__ == "__main__":
    main()
