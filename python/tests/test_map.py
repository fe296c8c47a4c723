"""vsdm.map runs `vsdm map`'s pipeline and certificate: on the phantom it
returns, bit for bit, the points of the file the tool writes, and a report
that says what the tool's says; the certificate is checked again here from
the returned doubles, independently."""
import hashlib
import json

import numpy as np
import pytest

import vsdm
from conftest import BALL, run_tool


def digest(points, tets, labels):
    return hashlib.sha256(points.astype("<f8").tobytes() + tets.astype("<i4").tobytes() +
                          labels.astype("<i4").tobytes()).hexdigest()


def test_map_returns_the_tools_points_bit_for_bit(phantom, cli_map, py_map):
    mapped, report, _, _ = py_map
    cli_file, cli_report = cli_map
    p, t, l = vsdm.read_mesh(cli_file)
    assert mapped.dtype == np.float64 and mapped.shape == p.shape
    assert mapped.tobytes() == p.tobytes()
    _, tets, labels = vsdm.read_mesh(phantom)
    assert np.array_equal(t, tets) and np.array_equal(l, labels)
    # the same pipeline said the same
    assert report["certified"] and cli_report["certified"] and report["exit_code"] == 0
    assert report["table1"] == cli_report["table1"]
    assert [s["name"] for s in report["stages"]] == [s["name"] for s in cli_report["stages"]]
    for a, b in zip(report["stages"], cli_report["stages"]):
        assert a["census"] == b["census"] and a["moves"] == b["moves"], a["name"]
    assert report["inner_targets"] == cli_report["inner_targets"]
    assert report["certificate"]["lines"] == cli_report["certificate"]["lines"]


def test_the_certificate_is_of_the_returned_doubles(phantom, py_map):
    mapped, report, _, _ = py_map
    points, tets, labels = vsdm.read_mesh(phantom)
    assert report["certificate"]["of"] == "the returned arrays (binary64, bit for bit)"
    assert report["output"]["sha256"] == digest(mapped, tets, labels)
    assert report["input"]["model"]["sha256"] == digest(points, tets, labels)
    assert report["verdict"].startswith("CERTIFIED: all %d tets of the returned points" % len(tets))
    assert report["why"] == ""  # the reason a map did not certify: none
    # again, independently of the report: the exact census of the returned
    # doubles, and every boundary vertex on the unit sphere
    c = vsdm.census(mapped, tets)
    assert c["all_positive"] and c["positive"] == len(tets)
    faces = np.sort(tets[:, [[1, 2, 3], [0, 2, 3], [0, 1, 3], [0, 1, 2]]].reshape(-1, 3), axis=1)
    uniq, count = np.unique(faces, axis=0, return_counts=True)
    boundary = np.unique(uniq[count == 1])
    assert len(boundary) > 100
    assert np.max(np.abs(np.linalg.norm(mapped[boundary], axis=1) - 1)) < 1e-9
    # the per-tet fields of `vsdm map --vtu`
    assert report["cell_data"]["e_angle"].shape == (len(tets),)
    assert np.array_equal(report["cell_data"]["label"], labels.astype(float))
    assert set(np.unique(report["point_data"]["class"]).tolist()) == {0, 1, 2}
    assert np.array_equal(np.unique(report["point_data"]["class"][boundary]), [2])


def test_the_gil_is_released_while_map_runs(py_map):
    _, _, longest_pause, seconds = py_map
    assert seconds > 0.5
    assert longest_pause < 0.25 * seconds, (longest_pause, seconds)


def test_options_are_the_tools_with_its_messages(phantom):
    points, tets, labels = vsdm.read_mesh(phantom)
    with pytest.raises(vsdm.InputError) as e:
        vsdm.map(points, tets, labels, BALL, mu_v=2)
    cli = run_tool("map", phantom, "--target", "t.json", "-o", "x.mesh", "--mu-v", 2, check=False)
    assert cli.returncode == 2 and str(e.value) == "--mu-v expects a number in [0, 1], found '2'"
    assert str(e.value) in cli.stderr
    with pytest.raises(vsdm.InputError, match="--seed expects an integer"):
        vsdm.map(points, tets, labels, BALL, seed=1.5)
    with pytest.raises(vsdm.InputError, match=r"--final-corrections expects an integer in \[0, 100\], found '101'"):
        vsdm.map(points, tets, labels, BALL, final_corrections=101)
    with pytest.raises(TypeError, match="unexpected keyword argument 'sead'.*seed"):
        vsdm.map(points, tets, labels, BALL, sead=1)
    with pytest.raises(vsdm.InputError, match="quiet: expected True or False"):
        vsdm.map(points, tets, labels, BALL, quiet=1)


def test_unmappable_input_raises_input_error_with_the_tools_message(phantom, tmp_path):
    points, tets, labels = vsdm.read_mesh(phantom)
    missing = {"outer": BALL["outer"], "inner": [{"label": 99, "shape": "auto"}]}
    with pytest.raises(vsdm.InputError) as e:
        vsdm.map(points, tets, labels, missing, quiet=True)
    target = tmp_path / "t.json"
    target.write_text(json.dumps(missing))
    cli = run_tool("map", phantom, "--target", target, "-o", tmp_path / "o.mesh", "--quiet", check=False)
    assert cli.returncode == 3 and str(e.value) in cli.stderr and "99" in str(e.value)
    assert not (tmp_path / "o.mesh").exists()
    flipped = tets.copy()
    flipped[0] = flipped[0][[1, 0, 2, 3]]
    with pytest.raises(vsdm.InputError, match="vertex order is mixed"):
        vsdm.map(points, flipped, labels, BALL, quiet=True)


@pytest.mark.parametrize("target,message", [
    ({"outer": {"type": "cube"}}, "cube"),
    ({"outer": {"type": "sphere", "center": [0, 0, 0], "radius": -1}}, "radius"),
    ({"outer": {"type": "sphere", "center": [0, 0], "radius": 1}}, "center|three"),
    ({"outer": {"type": "sphere", "center": [0, 0, 0], "radius": float("nan")}}, "NaN|radius|number"),
    ([1, 2, 3], "target: expected a dict"),
])
def test_bad_targets_raise_input_error(phantom, target, message):
    points, tets, labels = vsdm.read_mesh(phantom)
    with pytest.raises(vsdm.InputError, match=message):
        vsdm.map(points, tets, labels, target, quiet=True)


def test_a_target_file_and_numpy_numbers_work_as_the_dict(phantom, tmp_path, capfd):
    """Same target given as a file, with numpy numbers in a dict: same result
    (sweeps=0 keeps it short: only the result's agreement matters here);
    without quiet, progress lines on stderr."""
    points, tets, labels = vsdm.read_mesh(phantom)
    target = tmp_path / "t.json"
    target.write_text(json.dumps(BALL))
    a, ra = vsdm.map(points, tets, labels, str(target), sweeps=0)
    progress = capfd.readouterr().err.splitlines()
    steps = {line.split()[3] for line in progress if line.startswith("vsdm.map: ")}
    assert {"v1", "v4", "v8"} <= steps, progress[:5]
    np_target = {"outer": {"type": "sphere", "center": np.zeros(3), "radius": np.float64(1)},
                 "inner": [{"label": np.int32(12), "shape": "auto"}, {"label": 51, "shape": "auto"}]}
    b, rb = vsdm.map(points, tets, labels, np_target, sweeps=np.int64(0), quiet=True)
    assert a.tobytes() == b.tobytes()
    assert ra["input"]["target"]["path"] == str(target) and rb["input"]["target"]["path"] == "the target dict"
    assert ra["options"]["preserving_sweeps"] == 0
