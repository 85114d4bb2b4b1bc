"""test_delta_id.py -- `delta id`: its JSON form, that the twelve numbers and --friction
reach the exact model in their places (a MODEL.md vector with and one without friction),
--params, and the exit statuses of bad requests. The model itself (all 7 vectors to 1e-9,
the friction curve, the power balance, every status) is checked in C by tests/dynamics."""
import json

RTOL = 1e-9  # MODEL.md: vectors match to 1e-9 relative (to the vector's largest torque)


def _args(v):
    return [repr(x) for x in v["theta"] + v["dtheta"] + v["ddtheta"]]


def _matches(out, want):
    scale = max(abs(x) for x in want)
    return len(out) == 4 and all(abs(g - w) <= RTOL * scale for g, w in zip(out, want))


def test_json_and_arguments(delta, vectors):
    # one vector with friction and one without, each of all-nonzero inputs where it has
    # them: a swapped argument or a dropped flag would not reproduce it
    for friction in (False, True):
        v = next(x for x in vectors["inverse_dynamics"] if x["friction"] == friction
                 and any(x["ddtheta"]))
        extra = ["--friction"] if friction else []
        r = delta("id", *_args(v), *extra)
        assert r.returncode == 0, r.stderr
        out = json.loads(r.stdout)
        assert list(out) == ["tau"]
        assert _matches(out["tau"], v["tau"]), (out, v["tau"])
        # and the other flag setting does not (friction moves the moving axes)
        other = json.loads(delta("id", *_args(v), *(["--friction"] if not friction
                                                     else [])).stdout)["tau"]
        assert not _matches(other, v["tau"])


def test_full_precision_output(delta):
    out = delta("id", *["0"] * 12).stdout
    texts = out.split("[")[1].split("]")[0].split(",")
    assert len(texts) == 4 and all("%.17g" % float(t) == t for t in texts)


def test_bad_arguments_exit_1(delta):
    assert delta("id", "0", "0", "0").returncode == 1
    r = delta("id", *["0"] * 11, "nan")
    assert r.returncode == 1 and "A4" in r.stderr
    assert delta("id", *["0"] * 12, "--bogus").returncode == 1
    assert delta("id", *["0"] * 11, "x").returncode == 1


def test_no_answer_exits_2(delta):
    # a finite but absurd speed overflows: a status, one line, exit 2
    r = delta("id", *["0"] * 4, *["1e200"] * 4, *["0"] * 4)
    assert r.returncode == 2
    assert r.stdout == ""
    assert len(r.stderr.strip().splitlines()) == 1


def test_params_file(delta, tmp_path):
    # --params is honoured: a heavier payload changes the torques; a missing file is exit 1
    rest = ["0"] * 12
    base = json.loads(delta("id", *rest).stdout)["tau"]
    f = tmp_path / "heavy.params"
    f.write_text("[masses]\nMassLoad = 1.1\n")
    r = delta("id", *rest, "--params", f)
    assert r.returncode == 0, r.stderr
    assert json.loads(r.stdout)["tau"] != base
    assert delta("id", *rest, "--params", tmp_path / "missing.params").returncode == 1
