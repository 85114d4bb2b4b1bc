"""test_delta_kinematics.py -- `delta fk`, `delta ik`, `delta jac`: their JSON form, that
each argument reaches the library in its place (one MODEL.md vector through each command),
17-digit output, and the exit statuses and messages of refused requests. The kinematics
(all vectors to 1e-9, round trips, the Jacobian against differences of IK, which arm is
unreachable where) is checked in C by tests/kinematics."""
import json


def test_fk_json_and_arguments(delta, vectors):
    # an asymmetric vector: swapped or dropped arguments would not give its p
    v = vectors["kinematics"][0]
    r = delta("fk", *v["theta"])
    assert r.returncode == 0, r.stderr
    out = json.loads(r.stdout)
    assert list(out) == ["p"] and len(out["p"]) == 3
    assert max(abs(a - b) for a, b in zip(out["p"], v["p"])) < 1e-9  # MODEL.md's tolerance


def test_ik_json_and_arguments(delta, vectors):
    v = vectors["kinematics"][0]
    r = delta("ik", *v["p"])
    assert r.returncode == 0, r.stderr
    out = json.loads(r.stdout)
    assert list(out) == ["theta"] and len(out["theta"]) == 3
    assert max(abs(a - b) for a, b in zip(out["theta"], v["theta"])) < 1e-9


def test_full_precision_output(delta, vectors):
    # 17 significant digits (%.17g): every printed number is exactly the double the
    # library computed, so a round trip through the text loses nothing.
    p = vectors["kinematics"][2]["p"]
    line = delta("ik", *p).stdout
    texts = line.split("[")[1].split("]")[0].split(",")
    assert all("%.17g" % float(t) == t for t in texts)


def test_jac_json_and_arguments(delta, vectors):
    # X Y Z give theta (as ik), VX VY VZ only the rates, AX AY AZ only the accelerations
    v = vectors["kinematics"][1]
    keys = {"theta", "dtheta", "ddtheta"}
    rest = json.loads(delta("jac", *v["p"], 0, 0, 0, 0, 0, 0).stdout)
    assert set(rest) == keys and all(len(x) == 3 for x in rest.values())
    assert rest["theta"] == json.loads(delta("ik", *v["p"]).stdout)["theta"]
    assert rest["dtheta"] == [0, 0, 0] and rest["ddtheta"] == [0, 0, 0]
    moving = json.loads(delta("jac", *v["p"], 0.3, -0.2, 0.1, 0, 0, 0).stdout)
    pushed = json.loads(delta("jac", *v["p"], 0.3, -0.2, 0.1, 1, 2, -3).stdout)
    assert moving["theta"] == pushed["theta"] == rest["theta"]
    assert moving["dtheta"] == pushed["dtheta"] != [0, 0, 0]
    assert moving["ddtheta"] != pushed["ddtheta"]


def test_unreachable_names_the_arm(delta):
    r = delta("ik", 0, -0.7, 1.5)
    assert r.returncode == 2
    assert r.stdout == ""
    assert r.stderr == "delta: inverse kinematics: arm 1 unreachable\n"


def test_outside_limits_names_the_arm(delta):
    for cmd, extra in (("ik", ()), ("jac", (0,) * 6)):
        r = delta(cmd, 0, -0.45, 0, *extra)  # reachable, theta ~ -0.83 < ThetaMin
        assert r.returncode == 2 and r.stdout == ""
        assert len(r.stderr.strip().splitlines()) == 1
        assert "arm 1 outside the arm angle limits" in r.stderr


def test_huge_numbers_give_a_status_not_nan(delta):
    # the library's overflow statuses reach the command line: exit 2, one line, no "nan"
    for args in (("ik", 0, -1e200, 0), ("jac", 0, -1e200, 0, 0, 0, 0, 0, 0, 0),
                 ("jac", 0, -0.7, 0, 1e300, 1e300, 0, 0, 0, 0)):
        r = delta(*args)
        assert r.returncode == 2 and r.stdout == "", args
        assert len(r.stderr.strip().splitlines()) == 1
        assert "nan" not in r.stderr.lower()


def test_fk_without_solution(delta):
    r = delta("fk", 3, 0, 0)  # arm 1 folded back under the base: no pose
    assert r.returncode == 2 and r.stdout == ""
    assert "unreachable" in r.stderr and len(r.stderr.strip().splitlines()) == 1


def test_bad_arguments(delta):
    for args in [("ik", 0, 0), ("ik", "x", 0, 0), ("fk", 0, 0, "nan"), ("fk", 0, 0, "1e999"),
                 ("jac", 1, 2, 3), ("nonsense",), (), ("ik", 0, -0.7, 0, "--bogus"),
                 ("ik", 0, -0.7, 0, "--params"), ("fk", 0, 0, 0, "--friction"),
                 ("ik", 0, -0.7, 0, "--friction"), ("jac", 0, -0.7, 0, 0, 0, 0, 0, 0, 0,
                                                    "--friction")]:
        r = delta(*args)
        assert r.returncode == 1, args
        assert "usage" in r.stderr, args
    r = delta("ik", "x", 0, 0)
    assert "X" in r.stderr and "'x'" in r.stderr


def test_subnormal_is_a_number(delta):
    # strtod's underflow flag is no error: 1e-320 parses (and acts as 0 here)
    r = delta("fk", "1e-320", 0, 0)
    assert r.returncode == 0, r.stderr
    assert json.loads(r.stdout)["p"] == json.loads(delta("fk", 0, 0, 0).stdout)["p"]
