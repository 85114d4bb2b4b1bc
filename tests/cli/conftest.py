"""conftest.py -- shared fixtures of the CLI tests: the built delta tool, the MODEL.md
test vectors (from $MODEL_VECTORS as tests/run_tests.sh sets it, else the spec's
shared/vectors/model-vectors.json beside the repository, else the committed copy), and the
reference moves as arguments (the C tests' tests/support/reference.h, for the CLI).

The CLI tests check parsing, output format and exit statuses; the physics behind the
numbers is checked once, in C (tests/kinematics, tests/path, tests/dynamics, tests/params)."""
import json
import os
import pathlib
import subprocess

import pytest

REPO = pathlib.Path(__file__).resolve().parents[2]
SHARED_VECTORS = REPO.parent / "shared" / "vectors" / "model-vectors.json"
VECTORS_COPY = REPO / "tests" / "cli" / "model-vectors.json"

# MODEL.md's home (0, -0.6545, 0) as typed on a command line, the two reference targets
# and their accelerations [m, m/s²], the cycle time of task class #1 [s].
HOME = (0.0, -0.6545, 0.0)
TARGET1, ACC1 = (-0.1, -0.75, 0.3), 80
TARGET2, ACC2 = (0.3, -0.8, 0.0), 160
CYCLE = 4e-4


@pytest.fixture(scope="session")
def delta():
    """Runs build/bin/delta with the given arguments; returns the CompletedProcess."""
    exe = os.environ.get("DELTA_BIN", str(REPO / "build" / "bin" / "delta"))
    assert os.access(exe, os.X_OK), f"delta not built: {exe}"

    def run(*args):
        return subprocess.run([exe, *map(str, args)], capture_output=True, text=True,
                              timeout=60)
    return run


@pytest.fixture(scope="session")
def vectors():
    path = os.environ.get("MODEL_VECTORS")
    if not path:
        path = SHARED_VECTORS if SHARED_VECTORS.exists() else VECTORS_COPY
    with open(path) as f:
        return json.load(f)
