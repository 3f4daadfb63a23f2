"""Declared parameters (components/parameters.py): every field of the thermal and engine
parameter dataclasses carries units, a description and a range that its default satisfies,
and an override outside the range is refused with a message naming the field."""

import dataclasses

import pytest
from openmdao.utils.units import valid_units

from t2t_mdao.components.parameters import (
    METADATA_KEYS,
    POSITIVE,
    check,
    describe,
    param,
    range_text,
)
from t2t_mdao.components.propulsion.turbofan import TurbofanParameters
from t2t_mdao.components.thermal.parameters import IppParams, ThermalParameters


def _fields(obj, where):
    """``(dotted owner, field, value)`` of every field of a parameter dataclass, recursively."""
    for f in dataclasses.fields(obj):
        value = getattr(obj, f.name)
        yield where, f, value
        if dataclasses.is_dataclass(value):
            yield from _fields(value, f"{where}.{f.name}")


ALL = (list(_fields(ThermalParameters(), "ThermalParameters"))
       + list(_fields(TurbofanParameters(), "engine")))
IDS = [f"{where}.{f.name}" for where, f, _ in ALL]


def _units_ok(units):
    try:
        return valid_units(units)
    except Exception:  # a malformed expression raises instead of returning False
        return False


@pytest.mark.parametrize(("where", "f", "value"), ALL, ids=IDS)
def test_every_field_is_declared(where, f, value):
    assert set(METADATA_KEYS) <= set(f.metadata), "declare it with param(...)"
    meta = f.metadata
    assert isinstance(meta["doc"], str) and meta["doc"].strip()
    assert "\n" not in meta["doc"]
    assert meta["units"] is None or _units_ok(meta["units"]), meta["units"]
    if dataclasses.is_dataclass(value):
        assert meta["lo"] is None and meta["hi"] is None and meta["units"] is None


@pytest.mark.parametrize(("where", "f", "value"), ALL, ids=IDS)
def test_defaults_lie_in_their_ranges(where, f, value):
    assert check(value, f, where) is value
    if f.metadata["lo"] is not None or f.metadata["hi"] is not None:
        assert isinstance(value, (int, float)) and not isinstance(value, bool)


#: The numbers without a physical range of their own: a controller's bias, feed-forward gain
#: and output limits (in its output's units; validate checks hi > lo) and the mission time of
#: the ACA set-point step.
UNBOUNDED = {"bias", "Kff", "lo", "hi", "t_step"}


def test_every_number_has_a_range_or_is_listed():
    unranged = {f.name for _, f, v in ALL if not dataclasses.is_dataclass(v)
                and f.metadata["lo"] is None and f.metadata["hi"] is None
                and not isinstance(v, str)}
    assert unranged == UNBOUNDED


def test_out_of_range_override_names_field_and_range():
    with pytest.raises(ValueError, match=r"^ThermalParameters\.aptms\.ipp\.N_max = -5\.0 is out "
                                         r"of range; allowed 0 < N_max$"):
        ThermalParameters.from_dict({"aptms": {"ipp": {"N_max": -5}}})
    with pytest.raises(ValueError, match=r"ThermalParameters\.ftms\.vcs\.eta_carnot = 1\.5 is "
                                         r"out of range; allowed 0 < eta_carnot <= 1"):
        ThermalParameters.from_dict({"ftms": {"vcs": {"eta_carnot": 1.5}}})
    with pytest.raises(ValueError, match=r"aptms\.lca\.controller\.Ki = -0\.1 is out of range; "
                                         r"allowed 0 <= Ki"):
        ThermalParameters.from_dict({"aptms": {"lca": {"controller": {"Ki": -0.1}}}})
    with pytest.raises(ValueError, match=r"aptms\.cabin\.cockpit_fraction = 1\.0 is out of "
                                         r"range; allowed 0 < cockpit_fraction < 1"):
        ThermalParameters.from_dict({"aptms": {"cabin": {"cockpit_fraction": 1}}})
    with pytest.raises(ValueError, match=r"aptms\.ipp\.J_eff = nan must be a finite number"):
        ThermalParameters.from_dict({"aptms": {"ipp": {"J_eff": float("nan")}}})
    with pytest.raises(ValueError, match=r"aptms\.n_engines = 0 is out of range; allowed "
                                         r"1 <= n_engines <= 16"):
        ThermalParameters.from_dict({"aptms": {"n_engines": 0}})
    # the edges of a closed range are allowed
    p = ThermalParameters.from_dict({"ftms": {"fuel": {"UA_tank": 0.0, "eta_pump": 1.0}}})
    assert (p.ftms.fuel.UA_tank, p.ftms.fuel.eta_pump) == (0.0, 1.0)
    # the engine's overrides go through the same check
    with pytest.raises(ValueError, match=r"^engine\.e_fan = 1\.2 is out of range; allowed "
                                         r"0\.5 <= e_fan <= 1$"):
        TurbofanParameters.from_mapping({"e_fan": 1.2})
    with pytest.raises(ValueError, match=r"engine\.BPR = 'x' must be a finite number"):
        TurbofanParameters.from_mapping({"BPR": "x"})


def test_wrong_units_are_caught_where_declared():
    for bad in ("kg/sec", "m^2", "degrees K"):
        with pytest.raises(ValueError, match="not units OpenMDAO understands"):
            param(1.0, bad, "a parameter")
    with pytest.raises(ValueError, match="empty range"):
        param(1.0, None, "a parameter", lo=2.0, hi=1.0)


def test_range_text_and_describe():
    assert range_text({"lo": 0.0, "lo_open": True}, "x") == "0 < x"
    assert range_text({"lo": 0.5, "hi": 1.0}, "e") == "0.5 <= e <= 1"
    assert range_text({"hi": 1e6, "hi_open": True}, "F") == "F < 1e+06"
    assert range_text({"lo": 1.0 / 3.0}, "r") == f"{1.0 / 3.0!r} <= r"
    assert range_text({}, "x") == ""
    rows = describe(IppParams)
    assert rows["J_eff"] == dict(default=0.5, units="kg*m**2",
                                 doc="effective polar inertia of the shaft", **POSITIVE,
                                 hi=None, hi_open=False)
    # of a class, a nested default is built by its factory; of an instance, it is its value
    assert rows["controller"]["default"] == IppParams().controller
    assert describe(ThermalParameters())["aptms"]["default"] == ThermalParameters().aptms
    engine = TurbofanParameters.describe()
    assert engine["OPR"] == dict(default=30.0, units=None, doc=engine["OPR"]["doc"], lo=5.0,
                                 hi=60.0, lo_open=False, hi_open=False)
