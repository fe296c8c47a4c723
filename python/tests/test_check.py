"""vsdm.check says what `vsdm check --json` says."""
import json

import numpy as np
import pytest

import vsdm
from conftest import run_tool


def without_timings(report):
    r = dict(report)
    r.pop("timings_ms", None)
    r.pop("text", None)
    return r


def test_check_of_a_file_is_the_tools_report(phantom, tmp_path):
    cli_json = tmp_path / "check.json"
    cli = run_tool("check", phantom, "--inner", 12, "--inner", 51, "--json", cli_json)
    r = vsdm.check(phantom, inner=[12, 51])
    assert without_timings(r) == without_timings(json.loads(cli_json.read_text()))
    assert r["certified"] and r["exit_code"] == 0 and r["verdict"].startswith("CERTIFIED")
    assert r["verdict"] in cli.stdout and r["verdict"] in r["text"]
    assert r["topology"] == json.loads(cli_json.read_text())["topology"]


def test_check_of_arrays_agrees_with_the_check_of_the_file(phantom):
    points, tets, labels = vsdm.read_mesh(phantom)
    f = vsdm.check(phantom, inner=[[12], [51]])
    a = vsdm.check(points, tets, labels, inner=[12, 51])
    for key in ("validation", "topology", "census", "certified", "verdict", "exit_code"):
        assert a[key] == f[key], key
    assert a["input"]["format"] == "arrays"
    import hashlib
    digest = hashlib.sha256(points.astype("<f8").tobytes() + tets.astype("<i4").tobytes() +
                            labels.astype("<i4").tobytes()).hexdigest()
    assert a["input"]["files"] == [{"path": "the arrays given", "sha256": digest}]


def test_inverted_tets_are_reported_not_raised(phantom):
    points, tets, labels = vsdm.read_mesh(phantom)
    mirrored = tets[:, [1, 0, 2, 3]]  # every tet inverted: a consistently mirrored mesh
    r = vsdm.check(points, mirrored, labels)
    assert r["exit_code"] == 1 and not r["certified"] and "mirrored" in r["verdict"]
    assert r["census"]["negative"] == len(tets) and r["census"]["mirrored"]
    # one vertex pushed through the opposite face of a tet of its ball
    # inverts that tet (and maybe others): the census names them
    t = tets[0]
    moved = points.copy()
    a, b, c, d = points[t]
    moved[t[3]] = d - 2.5 * (d - (a + b + c) / 3)
    r = vsdm.check(moved, tets, labels)
    assert r["exit_code"] in (1, 3) and not r["certified"]
    assert 0 in r["census"]["negative_ids"]


def test_an_invalid_mesh_is_reported_with_its_issues(tmp_path):
    points = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1], [5, 5, 5]], float)
    tets = np.array([[0, 1, 2, 3], [0, 1, 2, 9]], np.int32)
    r = vsdm.check(points, tets, [1, 1])
    assert r["exit_code"] == 3 and not r["certified"]
    codes = {i["code"] for i in r["validation"]["issues"]}
    assert "index_out_of_range" in codes
    assert r["census"] is None  # the tool does not run the census on such a mesh either


def test_an_unreadable_file_raises_file_error_with_the_tools_message(tmp_path):
    bad = tmp_path / "bad.vtk"
    bad.write_text("# vtk DataFile Version 4.2\nx\nASCII\nDATASET POLYDATA\n")
    with pytest.raises(vsdm.FileError) as e:
        vsdm.check(str(bad))
    cli = run_tool("check", bad, check=False)
    assert cli.returncode == 4 and str(e.value) in cli.stdout
    with pytest.raises(vsdm.FileError):
        vsdm.check(tmp_path / "missing.mesh")  # a pathlib.Path works too


def test_inner_takes_labels_and_label_sets_of_any_integer_type(phantom):
    ref = vsdm.check(phantom, inner=[12, 51])["topology"]
    assert vsdm.check(phantom, inner=[np.int64(12), [np.uint8(51)]])["topology"] == ref
    assert vsdm.check(phantom, inner=np.array([12, 51]))["topology"] == ref
    one = vsdm.check(phantom, inner=np.int32(12))
    assert one["certified"] and len(one["topology"]["structures"]) == 1


@pytest.mark.parametrize("inner", [[[]], "12", [12.5], [2 ** 40], [True], 3.0])
def test_bad_inner_raises_input_error(phantom, inner):
    with pytest.raises(vsdm.InputError, match="inner"):
        vsdm.check(phantom, inner=inner)


def test_bad_arguments_raise_input_error(phantom):
    with pytest.raises(vsdm.InputError, match="takes no tets"):
        vsdm.check(phantom, np.zeros((1, 4), np.int32))
    with pytest.raises(vsdm.InputError, match="max_ids"):
        vsdm.check(phantom, max_ids=-1)
