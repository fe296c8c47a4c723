"""vsdm.prepare against independent evidence: the invariants of
docs/prepare.md recomputed here with fractions.Fraction determinants and
plain Python topology, on a mesh with known defects, and the tool's own
`vsdm prepare` run on the same file (same bytes written, same report)."""
import itertools
import json
import os
import re
import threading
import time
from collections import Counter
from fractions import Fraction

import numpy as np
import pytest

import vsdm
from conftest import run_tool

N = 8  # grid cells per side


def det(points, tet):
    """6 x the signed volume of a tet, exactly (the doubles as rationals)."""
    a, b, c, d = ([Fraction(float(x)) for x in points[v]] for v in tet)
    u = [b[i] - a[i] for i in range(3)]
    v = [c[i] - a[i] for i in range(3)]
    w = [d[i] - a[i] for i in range(3)]
    return (u[0] * (v[1] * w[2] - v[2] * w[1]) - u[1] * (v[0] * w[2] - v[2] * w[0])
            + u[2] * (v[0] * w[1] - v[1] * w[0]))


def defective_mesh(seed=3):
    """A jittered Kuhn cube (6 N^3 tets) with known defects for prepare:
    tets in a mixed vertex order; structure 12 a box of cells plus a one-tet
    island; structure 51 a box of cells whose first layer touches the outer
    boundary (x = 0)."""
    rng = np.random.default_rng(seed)
    g = np.stack(np.meshgrid(*[np.arange(N + 1)] * 3, indexing="ij"), -1).reshape(-1, 3).astype(float)
    inner = np.all((g > 0) & (g < N), axis=1)
    g[inner] += rng.uniform(-0.15, 0.15, (inner.sum(), 3))
    points = g * (np.pi / 7) + np.array([0.1, -1 / 3, 2.0 ** -20])
    vid = lambda i, j, k: (i * (N + 1) + j) * (N + 1) + k
    tets, labels = [], []
    for i, j, k in itertools.product(range(N), repeat=3):
        c = [vid(i + a, j + b, k + d) for a in (0, 1) for b in (0, 1) for d in (0, 1)]
        for n, (p1, p2, _) in enumerate(itertools.permutations((4, 2, 1))):
            tets.append([c[0], c[p1], c[p1 | p2], c[7]])
            if 2 <= i <= 3 and 2 <= j <= 3 and 2 <= k <= 3:
                labels.append(12)
            elif (i, j, k, n) == (6, 6, 6, 0):
                labels.append(12)  # the island
            elif i <= 2 and 5 <= j <= 6 and 5 <= k <= 6:
                labels.append(51)
            else:
                labels.append(1)
    tets = np.array(tets, dtype=np.int32)
    d = np.array([det(points, t) for t in tets])
    tets[d < 0] = tets[d < 0][:, [1, 0, 2, 3]]
    flip = rng.random(len(tets)) < 0.3  # a mixed order: prepare must make it consistent
    tets[flip] = tets[flip][:, [0, 1, 3, 2]]
    return points, tets, np.array(labels, dtype=np.int32)


def boundary_faces(tets):
    faces = Counter(tuple(sorted(f)) for t in tets.tolist() for f in itertools.combinations(t, 3))
    return {f for f, n in faces.items() if n == 1}


def structure_surface(tets, labels, labels_of):
    """The structure's surface (the faces of exactly one of its tets) and
    its tets."""
    inside = np.isin(labels, list(labels_of))
    faces = Counter(tuple(sorted(f)) for t in tets[inside].tolist() for f in itertools.combinations(t, 3))
    return {f for f, n in faces.items() if n == 1}, inside


def assert_genus0_ball_strictly_inside(tets, labels, labels_of, outer_vertices):
    surface, inside = structure_surface(tets, labels, labels_of)
    assert inside.any()
    edges = Counter(e for f in surface for e in itertools.combinations(f, 2))
    assert set(edges.values()) == {2}  # a closed 2-manifold: every edge in two triangles
    vertices = {v for f in surface for v in f}
    assert len(vertices) - len(edges) + len(surface) == 2  # Euler characteristic 2: genus 0 (one component below)
    # one component of surface triangles (through edges)
    parent = {f: f for f in surface}

    def find(f):
        while parent[f] != f:
            parent[f] = parent[parent[f]]
            f = parent[f]
        return f
    by_edge = {}
    for f in surface:
        for e in itertools.combinations(f, 2):
            if e in by_edge:
                parent[find(f)] = find(by_edge[e])
            by_edge[e] = f
    assert len({find(f) for f in surface}) == 1
    assert not vertices & outer_vertices  # strictly inside
    return vertices


def exact_label_volumes(points, tets, labels):
    vol = Counter()
    for t, l in zip(tets, labels.tolist()):
        vol[l] += abs(det(points, t))
    return vol


@pytest.fixture(scope="module")
def prepared(tmp_path_factory):
    d = tmp_path_factory.mktemp("prepare")
    points, tets, labels = defective_mesh()
    vsdm.write_mesh(str(d / "in.mesh"), points, tets, labels)
    report = vsdm.prepare(d / "in.mesh", d / "py.mesh", inner=[12, 51], max_relabel_share=0.5, quiet=True,
                          report=d / "py.json")
    return d, (points, tets, labels), report


def test_prepare_repairs_the_known_defects(prepared):
    d, (points, tets, labels), r = prepared
    assert r["exit_code"] == 0 and r["verdict"].startswith("MAPPABLE")
    assert r["orientation"]["inconsistent"] and 0 < r["orientation"]["reordered"] < len(tets)
    causes = Counter((x["old_label"], x["cause"]) for x in r["relabelled"])
    # structure 51: every tet of the first cell layer has a vertex at x = 0
    # (each Kuhn tet holds its cell's corner 0): 4 cells x 6 tets, forced.
    assert causes[(51, "outer_contact")] == 24
    assert causes[(12, "cut")] >= 1  # the island leaves
    assert r["relabelled_applied"]
    assert json.loads((d / "py.json").read_text())["verdict"] == r["verdict"]


def test_prepare_keeps_the_invariants_exactly(prepared):
    d, (points, tets, labels), r = prepared
    p, t, l = vsdm.read_mesh(str(d / "py.mesh"))
    n = len(points)
    # old vertices keep their ids and bits; new ones are appended
    assert p[:n].tobytes() == points.tobytes() and len(p) > n
    # every tet strictly positive, by exact rational determinants
    dets = [det(p, x) for x in t]
    assert min(dets) > 0
    # the boundary keeps its triangles
    assert boundary_faces(t) == boundary_faces(tets)
    # the total volume is exactly the input's (its tets with the order repaired)
    assert sum(dets) == sum(abs(det(points, x)) for x in tets)
    # each label's volume is exactly the input's with the reported relabelling applied
    relabelled = labels.copy()
    for x in r["relabelled"]:
        assert relabelled[x["tet"]] == x["old_label"]
        relabelled[x["tet"]] = x["new_label"]
    assert exact_label_volumes(p, t, l) == exact_label_volumes(points, tets, relabelled)
    # every structure a genus-0 ball strictly inside, touching no other
    outer = {v for f in boundary_faces(t) for v in f}
    s12 = assert_genus0_ball_strictly_inside(t, l, {12}, outer)
    s51 = assert_genus0_ball_strictly_inside(t, l, {51}, outer)
    assert not s12 & s51
    # every tet has a free vertex: one on no surface
    constrained = outer | s12 | s51
    assert all(not set(x) <= constrained for x in t.tolist())


def test_prepare_is_the_tools_job(prepared, tmp_path):
    d, _, r = prepared
    cli = run_tool("prepare", d / "in.mesh", tmp_path / "cli.mesh", "--inner", 12, "--inner", 51,
                   "--max-relabel-share", 0.5, "--report", tmp_path / "cli.json")
    assert (tmp_path / "cli.mesh").read_bytes() == (d / "py.mesh").read_bytes()
    c = json.loads((tmp_path / "cli.json").read_text())

    def timeless(x):
        if isinstance(x, dict):
            return {k: timeless(v) for k, v in x.items() if k not in ("seconds", "peak_rss_mib", "ms", "text")}
        if isinstance(x, list):
            return [timeless(v) for v in x]
        return x.replace(str(tmp_path / "cli.mesh"), "OUT") if isinstance(x, str) else x
    py = {k: v for k, v in r.items()}
    py["output"] = dict(py["output"], path=str(tmp_path / "cli.mesh"))
    assert timeless(py) == timeless(c)
    # the terminal report says the same, but for the times, the memory and the output's name
    strip = lambda text, out: [re.sub(r"[\d.]+ (s|MB)\b", "X", ln.replace(out, "OUT")) for ln in text.splitlines()]
    assert strip(r["text"], str(d / "py.mesh")) == strip(cli.stdout, str(tmp_path / "cli.mesh"))
    assert len(r["text"].splitlines()) > 20


def test_a_refusal_is_a_report_and_writes_nothing(prepared, tmp_path):
    d, (points, tets, labels), _ = prepared
    out = tmp_path / "out.mesh"
    r = vsdm.prepare(d / "in.mesh", out, inner=[12, 51], quiet=True)  # the default budget, 1 %
    assert r["exit_code"] == 3 and r["refusal"]["code"] == "structure_repair"
    assert not r["relabelled_applied"] and r["relabelled"]
    r = vsdm.prepare(d / "in.mesh", out, inner=[99], quiet=True)
    assert r["exit_code"] == 3 and r["refusal"]["code"] == "missing_label"
    cli = run_tool("prepare", d / "in.mesh", out, "--inner", 99, check=False)
    assert cli.returncode == 3 and r["verdict"] in cli.stderr
    assert not out.exists()


def test_corner_cut_is_the_tools_option_and_cuts_nothing_within_the_budget(prepared, tmp_path):
    d, _, r = prepared
    assert r["options"]["corner_cut"] is True and r["options"]["corner_fraction"] == 0.25
    assert r["corners"] is None  # the repair fit the budget: nothing was tried
    off = vsdm.prepare(d / "in.mesh", tmp_path / "off.mesh", inner=[12, 51], max_relabel_share=0.5, quiet=True,
                       corner_cut=False)
    assert off["options"]["corner_cut"] is False and off["options"]["corner_fraction"] is None
    assert (tmp_path / "off.mesh").read_bytes() == (d / "py.mesh").read_bytes()
    # Over the budget, structure 51 touches the boundary along faces: no
    # vertex to cut, the refusal says so.
    refused = vsdm.prepare(d / "in.mesh", tmp_path / "no.mesh", inner=[12, 51], quiet=True)
    assert refused["corners"]["cut"] == 0 and refused["corners"]["edge_contacts"] > 0
    assert not refused["corners"]["kept"] and refused["exit_code"] == 3


@pytest.mark.parametrize("kwargs,option", [
    ({"max_relabel_share": 2}, ["--max-relabel-share", "2"]),
    ({"chords": "sideways"}, ["--chords", "sideways"]),
    ({"max_ids": -1}, ["--max-ids", "-1"]),
])
def test_bad_options_raise_input_error_with_the_tools_message(prepared, tmp_path, kwargs, option):
    d = prepared[0]
    with pytest.raises(vsdm.InputError) as e:
        vsdm.prepare(d / "in.mesh", tmp_path / "o.mesh", **kwargs)
    cli = run_tool("prepare", d / "in.mesh", tmp_path / "o.mesh", *option, check=False)
    assert cli.returncode == 2 and str(e.value) in cli.stderr and str(e.value)
    assert not (tmp_path / "o.mesh").exists()


def test_files_that_cannot_be_read_or_written_raise_file_error(prepared, tmp_path):
    d = prepared[0]
    with pytest.raises(vsdm.FileError) as e:
        vsdm.prepare(tmp_path / "missing.mesh", tmp_path / "o.mesh")
    assert e.value.path == str(tmp_path / "missing.mesh")
    bad = tmp_path / "bad.mesh"
    bad.write_text("MeshVersionFormatted 2\nDimension 3\nVertices\n1\n0 0 zero 1\nEnd\n")
    with pytest.raises(vsdm.FileError) as e:
        vsdm.prepare(bad, tmp_path / "o.mesh")
    cli = run_tool("prepare", bad, tmp_path / "o.mesh", check=False)
    assert e.value.line == 5 and cli.returncode == 4 and str(e.value) in cli.stderr
    with pytest.raises(vsdm.FileError):
        vsdm.prepare(d / "in.mesh", tmp_path / "no" / "dir" / "o.mesh", inner=[12, 51], max_relabel_share=0.5,
                     quiet=True)
    with pytest.raises(vsdm.InputError, match="overwrite the input"):
        vsdm.prepare(d / "in.mesh", d / "in.mesh")
    with pytest.raises(TypeError):
        vsdm.prepare(d / "in.mesh", tmp_path / "o.mesh", budget=0.5)
    assert sorted(os.listdir(tmp_path)) == ["bad.mesh"]


def test_prepare_releases_the_gil(tmp_path):
    """A cube of 162,000 tets (about a second of prepare): this thread keeps
    running Python meanwhile."""
    run_tool("generate", "cube", tmp_path / "cube.mesh", "--n", 30)
    result = {}

    def work():
        t0 = time.monotonic()
        result["r"] = vsdm.prepare(tmp_path / "cube.mesh", tmp_path / "ready.mesh", quiet=True)
        result["seconds"] = time.monotonic() - t0

    th = threading.Thread(target=work)
    last, longest = time.monotonic(), 0.0
    th.start()
    while th.is_alive():
        sum(range(1000))
        now = time.monotonic()
        longest, last = max(longest, now - last), now
    th.join()
    assert result["r"]["exit_code"] == 0
    assert result["seconds"] > 0.3 and longest < result["seconds"] / 3


def test_blunt_tips_is_the_tools_default_and_false_is_keep_tips(prepared, tmp_path):
    d, _, r = prepared
    assert r["options"]["blunt_share"] == 0.1  # on unless asked
    kept = vsdm.prepare(d / "in.mesh", tmp_path / "kept.mesh", inner=[12, 51], max_relabel_share=0.5, quiet=True,
                        blunt_tips=False)
    assert kept["options"]["blunt_share"] == 0
    run_tool("prepare", d / "in.mesh", tmp_path / "cli.mesh", "--inner", 12, "--inner", 51,
             "--max-relabel-share", 0.5, "--keep-tips")
    assert (tmp_path / "cli.mesh").read_bytes() == (tmp_path / "kept.mesh").read_bytes()
