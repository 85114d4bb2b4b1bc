"""test_param_schema.py -- the parameter schema (codegen/robot_param.schema) is the one
source of the fields: the generated struct, field table and defaults follow it row for row,
and a bad row is refused with its file, line and reason (codegen/delta_codegen/params.py)."""
import pathlib
import re
import sys

import pytest

REPO = pathlib.Path(__file__).resolve().parents[2]
sys.path.insert(0, str(REPO / "codegen"))

from delta_codegen import params  # noqa: E402

GOOD_KINDS = "[kinds]\nkind,rule\nLENGTH,\"m, > 0\"\n"
HEADER = "[fields]\nsection,name,kind,unit,default,help,doc\n"


def test_generated_param_files_follow_the_schema():
    kinds, fields = params.load()
    h = (REPO / "generated" / "delta_param.h").read_text()
    c = (REPO / "generated" / "delta_param.c").read_text()
    struct = re.search(r"typedef struct RobotParameter \{(.*?)\} RobotParameter;", h, re.S)
    assert re.findall(r"double (\w+);", struct.group(1)) == [f.name for f in fields]
    assert re.findall(r"^    PARAM_(\w+)", h, re.M) == [k.name for k in kinds]
    rows = re.findall(r'^    \{"(\w+)", "(\w+)", offsetof\(RobotParameter, (\w+)\), PARAM_(\w+), '
                      r'"([^"]*)", "([^"]*)"\},$', c, re.M)
    assert rows == [(f.section, f.name, f.name, f.kind, f.unit, f.help) for f in fields]
    # MODEL.md values: the schema's literal text, verbatim, so the same bits
    assert re.findall(r"^    p->(\w+) = ([^;]+);$", c, re.M) == [(f.name, f.default)
                                                               for f in fields]


@pytest.mark.parametrize("row, reason", [
    ("geometry,l3,LENGTH,m,0.8,forearm,\ngeometry,l3,LENGTH,m,0.8,again,", "listed twice"),
    ("geometry,l3,WIDTH,m,0.8,forearm,", "unknown kind 'WIDTH'"),
    ("geometry,l3,LENGTH,m,0.8e,forearm,", "not a finite C double literal"),
    ("geometry,l3,LENGTH,m,inf,forearm,", "not a finite C double literal"),
    ("geometry,3l,LENGTH,m,0.8,forearm,", "not a C identifier"),
    ("geometry,l3,LENGTH,m,0.8,fore\"arm,", "may not hold a quote"),
    ("geometry,l3,LENGTH,m,0.8,forearm", "6 columns, [fields] has 7"),
])
def test_bad_rows_are_refused_with_line_and_reason(tmp_path, row, reason):
    path = tmp_path / "bad.schema"
    path.write_text(GOOD_KINDS + HEADER + row + "\n")
    with pytest.raises(params.SchemaError) as err:
        params.load(str(path))
    assert reason in str(err.value)
    assert "%s:" % path in str(err.value)  # where: file and line


def test_missing_table_and_wrong_header(tmp_path):
    path = tmp_path / "bad.schema"
    path.write_text(GOOD_KINDS)
    with pytest.raises(params.SchemaError, match=r"no \[fields\] table"):
        params.load(str(path))
    path.write_text(GOOD_KINDS + "[fields]\nname,section\n")
    with pytest.raises(params.SchemaError, match=r":5: \[fields\] header must be"):
        params.load(str(path))
