"""Declared model parameters: one mechanism for every parameter dataclass of the model.

A parameter is a field of a (frozen) dataclass declared with :func:`param`: its default and,
as the field's metadata, its units, a one-line description and its allowed range. The same
metadata serves three purposes:

* validation: :func:`check` tests one value (a case file's override) against its field and
  raises a one-line ``ValueError`` naming the dotted field and the allowed range, e.g.
  ``ThermalParameters.aptms.ipp.N_max = -5.0 is out of range; allowed 0 < N_max``;
* documentation: :func:`describe` gives ``{name: row}`` of a dataclass for the generated
  case-field reference (``docs/case-reference.md``);
* tests: every field of every parameter family carries the same keys (:data:`METADATA_KEYS`).

Used by :class:`~t2t_mdao.components.propulsion.turbofan.TurbofanParameters` and by the
thermal parameters (:mod:`~t2t_mdao.components.thermal.parameters`).

Functions
---------
param
    A ``dataclasses.field`` with the parameter's metadata.
range_text
    The allowed range of a field as text (``0 < eta <= 1``).
number_text
    A number (a range bound) as the messages write it.
check
    A value checked against a field's metadata (returns it or raises ``ValueError``).
describe
    ``{name: {'default', 'units', 'doc', 'lo', 'hi', 'lo_open', 'hi_open'}}`` of a dataclass.

:data:`POSITIVE`, :data:`NON_NEGATIVE`, :data:`EFFICIENCY` and :data:`FRACTION` are the usual
ranges as keyword arguments of :func:`param`.
"""

import dataclasses
import math

#: The metadata keys of every field declared with :func:`param`.
METADATA_KEYS = ("units", "doc", "lo", "hi", "lo_open", "hi_open")

#: Keyword arguments of :func:`param` for the usual ranges: ``param(0.8, None, "...",
#: **EFFICIENCY)``.
POSITIVE = dict(lo=0.0, lo_open=True)  # 0 < x: masses, flows, capacities, time constants, K
NON_NEGATIVE = dict(lo=0.0)  # 0 <= x: losses, conductances, pressure drops (0: none)
EFFICIENCY = dict(lo=0.0, hi=1.0, lo_open=True)  # 0 < x <= 1
FRACTION = dict(lo=0.0, hi=1.0)  # 0 <= x <= 1


def param(default=dataclasses.MISSING, units=None, doc="", lo=None, hi=None, lo_open=False,
          hi_open=False, default_factory=None):
    """A dataclass field with the metadata of a model parameter.

    Parameters
    ----------
    default : object
        The default value (give either ``default`` or ``default_factory``).
    units : str or None
        Units as OpenMDAO spells them (``"K"``, ``"kg/s"``, ``"J/(kg*K)"``, ``"rpm"``);
        ``None`` for a dimensionless value, a text or a nested dataclass. Checked with
        :func:`openmdao.utils.units.valid_units` when the class is defined.
    doc : str
        One-line description.
    lo, hi : float or None
        Allowed range (``None``: unbounded on that side); inclusive unless ``lo_open`` /
        ``hi_open``.
    lo_open, hi_open : bool
        Exclude the bound itself (``lo=0.0, lo_open=True``: strictly positive).
    default_factory : callable or None
        Builds the default (a nested dataclass, a mutable value).

    Returns
    -------
    dataclasses.Field
    """
    if units is not None:
        from openmdao.utils.units import valid_units
        try:
            ok = valid_units(units)
        except Exception:  # a malformed expression such as "m^2" raises instead
            ok = False
        if not ok:
            raise ValueError(f"units {units!r} are not units OpenMDAO understands ({doc!r})")
    if lo is not None and hi is not None and not lo < hi:
        raise ValueError(f"empty range lo = {lo!r}, hi = {hi!r} ({doc!r})")
    metadata = {"units": units, "doc": doc, "lo": lo, "hi": hi, "lo_open": lo_open,
                "hi_open": hi_open}
    if default_factory is not None:
        return dataclasses.field(default_factory=default_factory, metadata=metadata)
    return dataclasses.field(default=default, metadata=metadata)


def number_text(value):
    """A number as the messages write it: short (``1e+06``) where that is exact, else in full."""
    text = f"{value:g}"
    return text if float(text) == value else repr(value)


def range_text(meta, name):
    """The allowed range of a field (its metadata ``meta``) as text, ``""`` if unbounded."""
    lo, hi = meta.get("lo"), meta.get("hi")
    if lo is None and hi is None:
        return ""
    text = f"{number_text(lo)} {'<' if meta.get('lo_open') else '<='} " if lo is not None else ""
    text += name
    if hi is not None:
        text += f" {'<' if meta.get('hi_open') else '<='} {number_text(hi)}"
    return text


def _is_number(value):
    return isinstance(value, (int, float)) and not isinstance(value, bool)


def check(value, f, where):
    """Check ``value`` against the metadata of dataclass field ``f``.

    A field whose default is a number (or that declares a range) takes a finite number
    inside its range; other fields (texts, switches, nested dataclasses) are not checked
    here.

    Parameters
    ----------
    value : object
        The value to check.
    f : dataclasses.Field
        The field (declared with :func:`param`).
    where : str
        Dotted name of the dataclass the field belongs to (``"ThermalParameters.aptms"``).

    Returns
    -------
    object
        ``value`` unchanged.

    Raises
    ------
    ValueError
        One line naming the dotted field, the value and the allowed range.
    """
    meta = f.metadata
    lo, hi = meta.get("lo"), meta.get("hi")
    numeric = _is_number(f.default) or lo is not None or hi is not None
    if not numeric:
        return value
    name = f"{where}.{f.name}"
    if not _is_number(value) or not math.isfinite(value):
        raise ValueError(f"{name} = {value!r} must be a finite number")
    lo_bad = lo is not None and (value <= lo if meta.get("lo_open") else value < lo)
    hi_bad = hi is not None and (value >= hi if meta.get("hi_open") else value > hi)
    if lo_bad or hi_bad:
        raise ValueError(f"{name} = {value!r} is out of range; allowed "
                         f"{range_text(meta, f.name)}")
    return value


def describe(cls_or_obj):
    """``{name: {'default', 'units', 'doc', 'lo', 'hi', 'lo_open', 'hi_open'}}`` of a dataclass.

    Of a class, ``default`` is the field's default (built by its factory if it has one); of an
    instance, it is the instance's value (the controllers' gains differ from one instance of
    the same class to the next).
    """
    rows = {}
    for f in dataclasses.fields(cls_or_obj):
        if not isinstance(cls_or_obj, type):
            default = getattr(cls_or_obj, f.name)
        elif f.default_factory is not dataclasses.MISSING:
            default = f.default_factory()
        else:
            default = f.default
        rows[f.name] = dict(default=default, **{k: f.metadata.get(k) for k in METADATA_KEYS})
    return rows
