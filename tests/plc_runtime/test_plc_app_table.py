"""test_plc_app_table.py -- the task table belongs to the application: the runtime's sources
and its library libplc.a name none of the programs of tasks/tasks.cfg (they come only from
that file), plc_runtime/ includes nothing of robot/, and the parsers' error record
(common/parse_error.h) is a leaf both may include."""
import os
import pathlib
import re

REPO = pathlib.Path(__file__).resolve().parents[2]
BUILD = REPO / os.environ.get("BUILD", "build")


def app_programs():
    """The program names the application's table lists (programs = A, B C)."""
    names = []
    for line in (REPO / "tasks" / "tasks.cfg").read_text().splitlines():
        line = re.split(r"[#;]", line, maxsplit=1)[0]
        key, sep, value = line.partition("=")
        if sep and key.strip() == "programs":
            names += [n for n in re.split(r"[,\s]+", value) if n]
    return names


def word(name):
    return re.compile(r"(?<![A-Za-z0-9_])" + re.escape(name) + r"(?![A-Za-z0-9_])")


def test_table_lists_figure_8_1_programs():
    # Thesis Figure 8.1: eight programs in class #1 (plus Axis_03, the 4th axis of issue 8),
    # one each in #3 and #5; ParamCheck (the parameter set's validation) in #8.
    assert app_programs() == ["AxisConfig", "Main1", "Axis_00", "Axis_01", "Axis_02",
                              "Axis_03", "Jacobian1", "Initial", "ErrorHandling", "NeWmoving",
                              "NewDynamic", "ParamCheck"]


def test_runtime_sources_name_no_application_program():
    sources = sorted((REPO / "plc_runtime").glob("*.[ch]"))
    assert sources
    found = [(src.name, n) for src in sources for n in app_programs()
             if word(n).search(src.read_text())]
    assert found == []


def test_runtime_library_names_no_application_program():
    lib = BUILD / "lib" / "libplc.a"
    assert lib.exists(), f"{lib} not built"
    data = lib.read_bytes()
    found = [n for n in app_programs()
             if re.search(rb"(?<![A-Za-z0-9_])" + re.escape(n.encode()) + rb"(?![A-Za-z0-9_])",
                          data)]
    assert found == []


def includes(path):
    return re.findall(r'^\s*#\s*include\s*([<"][^>"]+[>"])', path.read_text(), re.M)


def test_runtime_does_not_include_robot():
    bad = [(src.name, inc) for src in sorted((REPO / "plc_runtime").glob("*.[ch]"))
           for inc in includes(src) if inc.startswith('"robot/')]
    assert bad == []


def test_parse_error_header_is_a_leaf():
    incs = includes(REPO / "common" / "parse_error.h")
    assert incs and all(inc.startswith("<") for inc in incs), incs
