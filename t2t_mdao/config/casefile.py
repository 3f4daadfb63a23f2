"""Case files: TOML read, validated against a declared schema, defaults filled in.

A schema is a dict of :class:`Field` (a leaf value) and nested dicts (sections). Validation
reports the first problem as a :class:`~t2t_mdao.errors.UserInputError` whose one-line
message names the dotted field and the allowed range, for example::

    case.toml: hx_sizing.eta_0 = 1.5 is out of range; allowed 0 < eta_0 <= 1

:func:`check_number` is the same check for a number of a data table (a CSV cell, a JSON
value), :func:`case_section` the ``[case]`` table every case file may hold (its ``name`` a
folder name).
"""

import copy
import math
import re
import tomllib
from pathlib import Path

from t2t_mdao.components.parameters import range_text
from t2t_mdao.errors import UserInputError

REQUIRED = object()


def short_name(name):
    """The last identifier of a dotted or spaced name, the name an allowed range is written
    with: ``"segment 3 mach_end"`` -> ``"mach_end"``, ``"hx_sizing.eta_0"`` -> ``"eta_0"``,
    ``"hx_sizing.pressure_Pa.2[1]"`` -> ``"pressure_Pa"`` (ids and indices are skipped)."""
    words = re.findall(r"[A-Za-z_]\w*", name)
    return words[-1] if words else name


def check_number(raw, name, where="", lo=None, hi=None, lo_open=False, hi_open=False):
    """A finite number inside its physical range, from a number or the text of a table cell.

    The one check of a number a user gives, with its one-line message
    ``<where><name> = <value> is out of range; allowed <lo> <= <short name> <= <hi>`` (or
    ``is empty``, ``is not a number``, ``is not finite``).

    Parameters
    ----------
    raw : str or float
        The value: the text of a CSV cell or a number (a TOML or JSON value).
    name : str
        What the value is, as the message names it (``"segment 3 mach_end"``,
        ``"hx_sizing.eta_0"``); its last identifier (:func:`short_name`) is the name in the
        range (``0 <= mach_end <= 0.95``).
    where : str
        Message prefix (a file name and a colon).
    lo, hi : float, optional
        Allowed range (``None``: unbounded on that side), inclusive unless ``lo_open`` /
        ``hi_open``.
    lo_open, hi_open : bool
        Exclude the bound itself.

    Returns
    -------
    float

    Raises
    ------
    UserInputError
        The value is empty, not a number, not finite or outside its range.
    """
    allowed = range_text(dict(lo=lo, hi=hi, lo_open=lo_open, hi_open=hi_open), short_name(name))
    tail = f"; allowed {allowed}" if allowed else ""
    if raw is None or (isinstance(raw, str) and not raw.strip()):
        raise UserInputError(f"{where}{name} is empty; expected a number{tail}")
    if isinstance(raw, bool) or not isinstance(raw, (str, int, float)):
        raise UserInputError(f"{where}{name} = {raw!r} is not a number{tail}")
    shown = raw.strip() if isinstance(raw, str) else repr(raw)
    try:
        value = float(raw)
    except ValueError:
        raise UserInputError(f"{where}{name} = {shown!r} is not a number{tail}") from None
    if not math.isfinite(value):
        raise UserInputError(f"{where}{name} = {shown} is not finite{tail}")
    lo_bad = lo is not None and (value <= lo if lo_open else value < lo)
    hi_bad = hi is not None and (value >= hi if hi_open else value > hi)
    if lo_bad or hi_bad:
        raise UserInputError(f"{where}{name} = {shown} is out of range; allowed {allowed}")
    return value


class Field:
    """A leaf of a case-file schema.

    Parameters
    ----------
    kind : type or tuple of types
        Allowed Python type(s) (``float`` also accepts ``int``).
    default : object
        Value used when the field is absent; ``REQUIRED`` if it must be given.
    lo, hi : float, optional
        Allowed range (inclusive unless ``lo_open``/``hi_open``).
    choices : sequence, optional
        Allowed values.
    length : int, optional
        For lists: the required length (items are checked against ``item`` kind and range).
    item : type, optional
        Kind of the items of a list.
    doc : str
        What the field means (with units).
    path : bool
        The field names a file, relative to the folder of the case file that gives it.
    pattern : str, optional
        For texts: a regular expression the whole value must match.
    rule : str
        The pattern in words, for messages and the case-field reference.
    """

    def __init__(self, kind, default=REQUIRED, lo=None, hi=None, lo_open=False, hi_open=False,
                 choices=None, length=None, item=None, doc="", path=False, pattern=None,
                 rule=""):
        self.kind = kind
        self.default = default
        self.lo, self.hi, self.lo_open, self.hi_open = lo, hi, lo_open, hi_open
        self.choices = tuple(choices) if choices is not None else None
        self.length = length
        self.item = item
        self.doc = doc
        self.path = path
        self.pattern = re.compile(pattern) if pattern is not None else None
        self.rule = rule

    def range_text(self, name):
        """Human-readable allowed range of this field."""
        if self.choices is not None:
            return "allowed: " + ", ".join(repr(c) for c in self.choices)
        if self.pattern is not None:
            return f"allowed: {self.rule}"
        meta = dict(lo=self.lo, hi=self.hi, lo_open=self.lo_open, hi_open=self.hi_open)
        text = range_text(meta, short_name(name))
        if not text:
            kind = self.item if self.kind is list else self.kind
            names = kind.__name__ if isinstance(kind, type) else "/".join(k.__name__ for k in kind)
            return f"expected {'a list of ' if self.kind is list else ''}{names}"
        return f"allowed {text}"

    def _check_scalar(self, value, kind, name, where):
        if kind is float and isinstance(value, int) and not isinstance(value, bool):
            value = float(value)
        ok_types = kind if isinstance(kind, tuple) else (kind,)
        if isinstance(value, bool) and bool not in ok_types:
            ok = False
        else:
            ok = isinstance(value, ok_types)
        if not ok:
            raise UserInputError(f"{where}{name} = {value!r} has the wrong type; "
                                 f"{self.range_text(name)}")
        if self.choices is not None and value not in self.choices:
            raise UserInputError(f"{where}{name} = {value!r} is not allowed; "
                                 f"{self.range_text(name)}")
        if self.pattern is not None and not self.pattern.fullmatch(value):
            raise UserInputError(f"{where}{name} = {value!r} is not allowed; "
                                 f"{self.range_text(name)}")
        if isinstance(value, (int, float)) and not isinstance(value, bool):
            check_number(value, name, where, self.lo, self.hi, self.lo_open, self.hi_open)
        return value

    def validate(self, value, name, where=""):
        """Return the checked (and int->float converted) value or raise UserInputError."""
        if self.kind is list:
            if not isinstance(value, list):
                raise UserInputError(f"{where}{name} = {value!r} must be a list; "
                                     f"{self.range_text(name)}")
            if self.length is not None and len(value) != self.length:
                raise UserInputError(f"{where}{name} must have {self.length} entries, "
                                     f"got {len(value)}")
            return [self._check_scalar(v, self.item, f"{name}[{i}]", where)
                    for i, v in enumerate(value)]
        return self._check_scalar(value, self.kind, name, where)


#: What a case name may be: it names the output folder ``reports/<case name>/``, so it is a
#: single, portable folder name (no separator, no ``..``, not absolute, not hidden).
CASE_NAME_PATTERN = r"[A-Za-z0-9][A-Za-z0-9._-]{0,99}"
CASE_NAME_RULE = ("1 to 100 characters: ASCII letters, digits, '.', '_' and '-', starting "
                  "with a letter or digit (a folder name)")


def case_section(name_default=REQUIRED):
    """Schema of the ``[case]`` table of a case file (mission or sizing).

    Parameters
    ----------
    name_default : str or REQUIRED
        Default of ``case.name`` (a mission case must give it).

    Returns
    -------
    dict
        ``{"name": Field, "description": Field}``.
    """
    return {
        "name": Field(str, name_default, pattern=CASE_NAME_PATTERN, rule=CASE_NAME_RULE,
                      doc="case name, used for the output folder"),
        "description": Field(str, "", doc="free text"),
    }


def validate(schema, data, prefix="", where="", allow_extra=False):
    """Validate ``data`` against ``schema``; return a new dict with defaults filled in.

    Parameters
    ----------
    schema : dict
        Field or nested-dict schema.
    data : dict
        Parsed case file (or a section of it).
    prefix : str
        Dotted name of the section, for messages.
    where : str
        Message prefix (for example the file name and a colon).
    allow_extra : bool
        Accept keys the schema does not know (they are passed through unchanged).
    """
    if not isinstance(data, dict):
        raise UserInputError(f"{where}{prefix.rstrip('.') or 'case'} must be a table")
    out = {}
    for key in data:
        if key not in schema and not allow_extra:
            known = ", ".join(sorted(schema))
            raise UserInputError(f"{where}{prefix}{key} is not a known field; allowed: {known}")
    for key, spec in schema.items():
        name = f"{prefix}{key}"
        if isinstance(spec, dict):
            out[key] = validate(spec, data.get(key, {}), prefix=f"{name}.", where=where)
        elif key in data:
            out[key] = spec.validate(data[key], name, where)
        elif spec.default is REQUIRED:
            raise UserInputError(f"{where}{name} is missing; {spec.range_text(name)}")
        else:
            out[key] = copy.deepcopy(spec.default)
    for key in data:
        if key not in schema:
            out[key] = data[key]
    return out


def read_toml(path):
    """Parse a TOML case file; any problem becomes a one-line :class:`UserInputError`."""
    path = Path(path)
    check_readable(path, "case file")
    try:
        with open(path, "rb") as fh:
            return tomllib.load(fh)
    except tomllib.TOMLDecodeError as exc:
        raise UserInputError(f"{path}: malformed TOML: {one_line(exc)}") from None
    except UnicodeDecodeError as exc:
        raise UserInputError(f"{path}: is not UTF-8 text ({unicode_error_text(exc)})") from None
    except OSError as exc:
        raise UserInputError(f"{path}: cannot be read ({one_line(exc.strerror or exc)})") \
            from None


def one_line(text):
    """``text`` (an exception's message) on one line: whitespace runs become one space."""
    return " ".join(str(text).split())


def unicode_error_text(exc):
    """Where a file stops being UTF-8: ``byte 0xff at offset 12: invalid start byte``."""
    bad = exc.object[exc.start:exc.start + 1]
    return f"byte 0x{bad.hex()} at offset {exc.start}: {exc.reason}"


def check_readable(path, what):
    """Raise a one-line :class:`UserInputError` unless ``path`` is a file (``what``: what it
    should be, e.g. ``"case file"`` or ``"data file"``)."""
    path = Path(path)
    if path.is_dir():
        raise UserInputError(f"{what} '{path}' is a folder, not a file")
    if not path.is_file():
        raise UserInputError(f"{what} '{path}' does not exist")


#: Key of a case file naming the case file it builds on.
INCLUDE_KEY = "include"


def merge_tables(base, override):
    """``base`` with ``override`` on top: tables merged key by key, other values replaced."""
    out = dict(base)
    for key, value in override.items():
        if isinstance(value, dict) and isinstance(out.get(key), dict):
            out[key] = merge_tables(out[key], value)
        else:
            out[key] = value
    return out


def _absolute_paths(schema, data, base_dir):
    """``data`` with every relative file path of a ``path`` field made absolute."""
    out = dict(data)
    for key, value in data.items():
        sub = schema.get(key) if isinstance(schema, dict) else None
        if isinstance(sub, dict) and isinstance(value, dict):
            out[key] = _absolute_paths(sub, value, base_dir)
        elif isinstance(sub, Field) and sub.path and isinstance(value, str) \
                and not Path(value).is_absolute():
            out[key] = str(Path(base_dir) / value)
    return out


def resolve_includes(raw, base_dir, schema, where="", chain=()):
    """A case file's content on top of the case file it includes (``include = "other.toml"``,
    relative to its folder), recursively.

    Tables merge key by key, any other value of the including file replaces the included
    one's. File paths keep their meaning: those of an included file in another folder are made
    absolute. An include that is not a file, or a chain that comes back to a file it has
    passed, is a :class:`UserInputError`.
    """
    if INCLUDE_KEY not in raw:
        return raw
    name = raw[INCLUDE_KEY]
    if not isinstance(name, str) or not name:
        raise UserInputError(f"{where}include = {name!r} is not allowed; expected the path of a "
                             f"case file")
    path = resolve_path(name, base_dir, "include", where).resolve()
    if path in chain:
        raise UserInputError(f"{where}include = '{name}' is not allowed: "
                             f"{' -> '.join(p.name for p in chain + (path,))} is a cycle")
    parent = resolve_includes(read_toml(path), path.parent, schema, f"{path}: ", chain + (path,))
    if path.parent != Path(base_dir).resolve():
        parent = _absolute_paths(schema, parent, path.parent)
    return merge_tables(parent, {k: v for k, v in raw.items() if k != INCLUDE_KEY})


def resolve_path(value, base_dir, field, where=""):
    """Resolve a file named in a case file relative to the case file's folder."""
    p = Path(value)
    if not p.is_absolute():
        p = Path(base_dir) / p
    if p.is_dir():
        raise UserInputError(f"{where}{field} = '{value}' names a folder; expected a file")
    if not p.is_file():
        raise UserInputError(f"{where}{field} = '{value}' names a file that does not exist")
    return p
