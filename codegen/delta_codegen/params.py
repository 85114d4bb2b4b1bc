"""params.py -- the parameter schema (codegen/robot_param.schema) read once: its kinds and
fields in order, and one SymPy symbol per field so that generated C reads it as P->name at
run time and an HMI edit needs no regeneration. param_files.py writes the C of the schema."""
import csv
import math
import os
import re
from dataclasses import dataclass

import sympy as sp

SCHEMA = os.path.normpath(os.path.join(os.path.dirname(__file__), "..", "robot_param.schema"))
GRAVITY = sp.Rational(981, 100)  # m/s^2 along -y (DELTA_GRAVITY in generated/delta_param.h)

KIND_COLUMNS = ["kind", "rule"]
FIELD_COLUMNS = ["section", "name", "kind", "unit", "default", "help", "doc"]


@dataclass(frozen=True)
class Kind:
    name: str   # LENGTH -> enum value PARAM_LENGTH
    rule: str


@dataclass(frozen=True)
class Field:
    section: str
    name: str
    kind: str
    unit: str
    default: str  # the C literal, copied verbatim
    help: str
    doc: str


class SchemaError(ValueError):
    """A schema row that cannot be used: names the file, the line and what is wrong."""


def _tables(path):
    """{table name: [(line number, row)]} of the [name] blocks; the first row is the header."""
    tables, cur = {}, None
    with open(path, encoding="utf-8", newline="") as f:
        for lineno, line in enumerate(f, 1):
            text = line.strip()
            if not text or text.startswith("#"):
                continue
            m = re.fullmatch(r"\[(\w+)\]", text)
            if m:
                cur = tables.setdefault(m.group(1), [])
                continue
            if cur is None:
                raise SchemaError("%s:%d: a row before the first [table] line" % (path, lineno))
            cur.append((lineno, next(csv.reader([line]))))
    return tables


def _rows(path, tables, name, columns):
    rows = tables.get(name)
    if not rows:
        raise SchemaError("%s: no [%s] table" % (path, name))
    (lineno, header), body = rows[0], rows[1:]
    if header != columns:
        raise SchemaError("%s:%d: [%s] header must be %s, not %s"
                          % (path, lineno, name, ",".join(columns), ",".join(header)))
    for lineno, row in body:
        if len(row) != len(columns):
            raise SchemaError("%s:%d: %d columns, [%s] has %d"
                              % (path, lineno, len(row), name, len(columns)))
    return body


def _check_field(path, lineno, f, kinds, seen):
    where = "%s:%d: field %s" % (path, lineno, f.name or "(no name)")
    if not re.fullmatch(r"[A-Za-z_]\w*", f.name):
        raise SchemaError(where + ": the name is not a C identifier")
    if f.name in seen:
        raise SchemaError(where + ": listed twice (first on line %d)" % seen[f.name])
    if f.kind not in kinds:
        raise SchemaError(where + ": unknown kind %r (kinds: %s)" % (f.kind, ", ".join(kinds)))
    if not re.fullmatch(r"\w+", f.section):
        raise SchemaError(where + ": section %r is not one word" % f.section)
    if not re.fullmatch(r"-?(\d+\.\d*|\.\d+)([eE][-+]?\d+)?", f.default) or \
            not math.isfinite(float(f.default)):
        raise SchemaError(where + ": default %r is not a finite C double literal "
                                  "(e.g. 0.200, 1.0e-4)" % f.default)
    for col in ("unit", "help", "doc"):
        if '"' in getattr(f, col) or "*/" in getattr(f, col) or "\\" in getattr(f, col):
            raise SchemaError(where + ": %s may not hold a quote, backslash or */" % col)


def load(path=SCHEMA):
    """(kinds, fields) of the schema at path, in file order; SchemaError names a bad row."""
    tables = _tables(path)
    kinds = {}
    for lineno, row in _rows(path, tables, "kinds", KIND_COLUMNS):
        k = Kind(*row)
        if not re.fullmatch(r"[A-Z][A-Z0-9_]*", k.name) or k.name in kinds:
            raise SchemaError("%s:%d: kind %r is not a new upper-case name"
                              % (path, lineno, k.name))
        kinds[k.name] = k
    fields, seen = [], {}
    for lineno, row in _rows(path, tables, "fields", FIELD_COLUMNS):
        f = Field(*row)
        _check_field(path, lineno, f, kinds, seen)
        seen[f.name] = lineno
        fields.append(f)
    return list(kinds.values()), fields


KINDS, SCHEMA_FIELDS = load()
FIELDS = [f.name for f in SCHEMA_FIELDS]
P = {name: sp.Symbol(name, real=True) for name in FIELDS}


def c_name(symbol):
    """The C expression of a parameter symbol, or None when it is not a parameter."""
    if symbol.name in P and P[symbol.name] == symbol:
        return "P->" + symbol.name
    return None
