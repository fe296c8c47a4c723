"""Fixtures of the Python module's tests (run by the ctest `python`, or by hand:
PYTHONPATH=build/python VSDM_BINARY=build/cli/vsdm /usr/bin/python3 -m pytest python/tests).

The tool itself is the reference: the module must say what `vsdm check` and
`vsdm map` say on the same input.
"""
import json
import os
import subprocess

import pytest

import vsdm

ROOT = os.environ.get("VSDM_SOURCE_DIR") or os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
BALL = {"outer": {"type": "sphere", "center": [0, 0, 0], "radius": 1},
        "inner": [{"label": 12, "shape": "auto"}, {"label": 51, "shape": "auto"}]}


def tool():
    path = os.path.abspath(os.environ.get("VSDM_BINARY") or os.path.join(ROOT, "build", "cli", "vsdm"))
    if not os.access(path, os.X_OK):
        pytest.fail("the vsdm tool is needed beside the module: set VSDM_BINARY (not found: %s)" % path)
    return path


def run_tool(*args, check=True):
    """Runs `vsdm ARGS...`; returns the CompletedProcess (text)."""
    r = subprocess.run([tool(), *map(str, args)], capture_output=True, text=True)
    if check and r.returncode != 0:
        pytest.fail("vsdm %s: exit %d\n%s%s" % (" ".join(map(str, args)), r.returncode, r.stdout, r.stderr))
    return r


@pytest.fixture(scope="session")
def phantom(tmp_path_factory):
    """The tool's phantom (about 5000 tets, putamina 12 and 51), as a file."""
    path = tmp_path_factory.mktemp("phantom") / "phantom.mesh"
    run_tool("phantom", path, "--quiet")
    return str(path)


@pytest.fixture(scope="session")
def cli_map(phantom, tmp_path_factory):
    """`vsdm map` of the phantom onto the unit ball with two automatic
    ellipsoids, seed 1: (the mapped file, its JSON report)."""
    d = tmp_path_factory.mktemp("cli_map")
    target = d / "target.json"
    target.write_text(json.dumps(BALL))
    out, report = d / "mapped.mesh", d / "report.json"
    run_tool("map", phantom, "--target", target, "-o", out, "--report", report, "--seed", 1, "--quiet")
    return str(out), json.loads(report.read_text())


@pytest.fixture(scope="session")
def py_map(phantom):
    """vsdm.map of the same phantom, same target and seed, in a thread while
    this thread keeps running Python: (points, report, longest pause of this
    thread in s, seconds of the call)."""
    import threading
    import time
    points, tets, labels = vsdm.read_mesh(phantom)
    result = {}

    def work():
        t0 = time.monotonic()
        result["out"] = vsdm.map(points, tets, labels, BALL, seed=1, quiet=True)
        result["seconds"] = time.monotonic() - t0

    th = threading.Thread(target=work)
    last, longest = time.monotonic(), 0.0
    th.start()
    while th.is_alive():
        sum(range(1000))  # Python work: it needs the GIL
        now = time.monotonic()
        longest, last = max(longest, now - last), now
    th.join()
    mapped, report = result["out"]
    return mapped, report, longest, result["seconds"]
