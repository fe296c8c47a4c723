"""vsdm.read_mesh and vsdm.write_mesh against meshio (Debian python3-meshio),
the format hub of Python mesh users: files meshio writes read bit for bit,
and meshio reads what vsdm writes bit for bit."""
import base64
import itertools
import os
import struct
import zlib

import meshio
import numpy as np
import pytest

import vsdm
from conftest import ROOT, run_tool


def awkward_mesh(seed=7):
    """A tet mesh whose coordinates use every bit of binary64: a jittered
    Kuhn cube (6 n^3 tets) scaled by irrational-looking factors, labels
    split by a plane."""
    rng = np.random.default_rng(seed)
    n = 4
    g = np.stack(np.meshgrid(*[np.arange(n + 1)] * 3, indexing="ij"), -1).reshape(-1, 3).astype(float)
    inner = np.all((g > 0) & (g < n), axis=1)
    g[inner] += rng.uniform(-0.2, 0.2, (inner.sum(), 3))
    points = g * np.array([np.pi / 3, np.e / 7, 1 / 3]) + np.array([1e-3 / 3, -2.0 ** -30, 12345.678])
    vid = lambda i, j, k: (i * (n + 1) + j) * (n + 1) + k
    tets = []
    for i in range(n):
        for j in range(n):
            for k in range(n):
                c = [vid(i + a, j + b, k + d) for a in (0, 1) for b in (0, 1) for d in (0, 1)]
                # the six tets of the Kuhn triangulation: paths from corner 0
                # to corner 7 that add one coordinate bit at a time
                for p1, p2, _ in itertools.permutations((4, 2, 1)):
                    tets.append([c[0], c[p1], c[p1 | p2], c[7]])
    tets = np.array(tets, dtype=np.int32)
    # orient each tet positive (numpy is fine here: the jitter is mild)
    d = np.einsum("ij,ij->i", np.cross(points[tets[:, 1]] - points[tets[:, 0]], points[tets[:, 2]] - points[tets[:, 0]]),
                  points[tets[:, 3]] - points[tets[:, 0]])
    tets[d < 0] = tets[d < 0][:, [1, 0, 2, 3]]
    labels = np.where(points[tets].mean(axis=1)[:, 0] < points[:, 0].mean(), 1, 2).astype(np.int32)
    return points, tets, labels


def test_awkward_mesh_is_what_it_claims():
    points, tets, labels = awkward_mesh()
    c = vsdm.census(points, tets)
    assert c["positive"] == len(tets) == 6 * 4 ** 3
    assert set(labels.tolist()) == {1, 2}
    # the coordinates are not short decimals
    assert len(repr(points[7, 0])) > 15


@pytest.mark.parametrize("ext,fmt,kw,label_key", [
    (".mesh", "medit", {}, "medit:ref"),
    (".msh", "gmsh22", {"binary": False}, "gmsh:physical"),
    (".vtk", "vtk42", {"binary": False}, "label"),
])
def test_meshio_writes_vsdm_reads_bit_for_bit(tmp_path, ext, fmt, kw, label_key):
    points, tets, labels = awkward_mesh()
    cell_data = {label_key: [labels]}
    if fmt == "gmsh22":
        cell_data["gmsh:geometrical"] = [labels]
    path = str(tmp_path / ("m" + ext))
    meshio.write(path, meshio.Mesh(points, [("tetra", tets)], cell_data=cell_data), file_format=fmt, **kw)
    p, t, l = vsdm.read_mesh(path)
    assert p.dtype == np.float64 and p.shape == points.shape
    assert t.dtype == np.int32 and t.shape == tets.shape
    assert l.dtype == np.int32 and l.shape == labels.shape
    assert p.tobytes() == points.tobytes()  # bit for bit
    assert np.array_equal(t, tets) and np.array_equal(l, labels)


@pytest.mark.parametrize("fmt,kw", [
    ("vtu", {"binary": False}),
    ("vtu", {"binary": True, "compression": None}),
    ("vtu", {"binary": True, "compression": None, "header_type": "UInt64"}),
    ("vtu", {"binary": True, "compression": "zlib"}),
    ("vtu", {"binary": True, "compression": "zlib", "header_type": "UInt64"}),
    ("gmsh22", {"binary": True}),
    ("gmsh", {"binary": False}),
    ("gmsh", {"binary": True}),
])
def test_meshio_vtu_and_gmsh_files_read_bit_for_bit(tmp_path, fmt, kw):
    """meshio's VTU writer (ASCII, base64, zlib; UInt32 and UInt64 headers)
    and its Gmsh writers (2.2 binary, 4.1 ASCII and binary): the tets and
    labels, and every bit of the coordinates where the file holds binary64,
    as given and as meshio reads them back. The tets go in one cell block
    per label. meshio's Gmsh 4.1 writer takes one block only (more need
    gmsh:dim_tags, and then it writes entities that its $Entities lacks,
    which meshio's reader cannot read either) and drops the labels: every
    tet in entity 1, which is what vsdm and meshio read."""
    points, tets, labels = awkward_mesh()
    if fmt == "gmsh":
        tets, labels = tets[np.argsort(labels, kind="stable")], np.ones(len(labels), np.int32)
    blocks = [("tetra", tets[labels == k]) for k in np.unique(labels)]
    per_block = [np.full(len(b), k, np.int32) for k, (_, b) in zip(np.unique(labels), blocks)]
    if fmt == "vtu":
        cell_data = {"label": per_block, "quality": [np.linspace(0, 1, len(b)) for _, b in blocks]}
    else:
        cell_data = {"gmsh:physical": per_block, "gmsh:geometrical": per_block}
    path = str(tmp_path / ("m.vtu" if fmt == "vtu" else "m.msh"))
    meshio.write(path, meshio.Mesh(points, blocks, cell_data=cell_data), file_format=fmt, **kw)
    p, t, l = vsdm.read_mesh(path)
    assert np.array_equal(t, np.concatenate([b for _, b in blocks]))
    assert np.array_equal(l, np.sort(labels))
    m = meshio.read(path)
    assert p.tobytes() == m.points.tobytes()  # what meshio reads, bit for bit
    if kw.get("binary"):
        assert p.tobytes() == points.tobytes()  # binary64 in the file: every bit
    else:
        # meshio writes ASCII VTU with 12 significant digits, Gmsh with 17
        assert np.allclose(p, points, rtol=1e-11, atol=0) and (fmt == "vtu" or p.tobytes() == points.tobytes())


@pytest.mark.parametrize("ext", [".mesh", ".msh", ".vtk", ".vtu"])
def test_vsdm_writes_meshio_reads_bit_for_bit(tmp_path, ext):
    points, tets, labels = awkward_mesh()
    path = str(tmp_path / ("m" + ext))
    e_vol = np.linspace(0, 1, len(tets)) / 3
    vsdm.write_mesh(path, points, tets, labels, cell_data={"e_vol": e_vol} if ext in (".vtk", ".vtu") else None)
    m = meshio.read(path)
    assert m.points.tobytes() == points.tobytes()
    assert np.array_equal(m.cells_dict["tetra"], tets)
    key = {".mesh": "medit:ref", ".msh": "gmsh:physical", ".vtk": "label", ".vtu": "label"}[ext]
    assert np.array_equal(np.ravel(m.cell_data_dict[key]["tetra"]), labels)
    if ext in (".vtk", ".vtu"):
        assert np.ravel(m.cell_data_dict["e_vol"]["tetra"]).tobytes() == e_vol.tobytes()


def test_read_mesh_matches_the_tool(tmp_path):
    """The same file read by the module and converted by the tool."""
    points, tets, labels = awkward_mesh()
    a = str(tmp_path / "a.msh")
    vsdm.write_mesh(a, points, tets, labels)
    run_tool("convert", a, tmp_path / "b.mesh")
    p, t, l = vsdm.read_mesh(str(tmp_path / "b.mesh"))
    assert p.tobytes() == points.tobytes() and np.array_equal(t, tets) and np.array_equal(l, labels)


def test_unreadable_files_raise_file_error_with_the_tools_message(tmp_path):
    with pytest.raises(vsdm.FileError) as e:
        vsdm.read_mesh(str(tmp_path / "missing.mesh"))
    assert isinstance(e.value, OSError) and isinstance(e.value, vsdm.Error)
    assert e.value.path == str(tmp_path / "missing.mesh")
    bad = tmp_path / "bad.mesh"
    bad.write_text("MeshVersionFormatted 2\nDimension 3\nVertices\n2\n0 0 0 1\n0 0 x 1\nEnd\n")
    with pytest.raises(vsdm.FileError) as e:
        vsdm.read_mesh(str(bad))
    assert e.value.line == 6 and str(e.value).startswith(str(bad) + ":6: ")
    cli = run_tool("check", bad, check=False)
    assert cli.returncode == 4 and str(e.value) in cli.stderr


def test_write_mesh_refuses_arrays_readers_would_refuse_and_writes_nothing(tmp_path):
    points, tets, labels = awkward_mesh()
    path = tmp_path / "out.mesh"
    bad = tets.copy()
    bad[3, 2] = len(points)
    with pytest.raises(vsdm.InputError, match="tet 3 names vertex 125"):
        vsdm.write_mesh(str(path), points, bad, labels)
    nan = points.copy()
    nan[5, 1] = np.nan
    with pytest.raises(vsdm.InputError, match="vertex 5 has a non-finite coordinate"):
        vsdm.write_mesh(str(path), nan, tets, labels)
    with pytest.raises(vsdm.InputError, match="not a supported|extension|\\.xyz"):
        vsdm.write_mesh(str(tmp_path / "out.xyz"), points, tets, labels)
    with pytest.raises(vsdm.FileError):
        vsdm.write_mesh(str(tmp_path / "no" / "such" / "dir" / "out.mesh"), points, tets, labels)
    assert os.listdir(tmp_path) == []


@pytest.mark.parametrize("points,tets,labels,message", [
    (np.zeros((4, 2)), [[0, 1, 2, 3]], [1], "points: expected an \\(n, 3\\) array of float64, found shape \\(4, 2\\)"),
    (np.zeros((4, 3)), [[0, 1, 2, 3.0]], [1], "tets: .* found dtype float64"),
    (np.zeros((4, 3)), [[0, 1, 2]], [1], "tets: .* found shape \\(1, 3\\)"),
    (np.zeros((4, 3)), [[0, 1, 2, 3]], [1, 2], "labels: expected one label per tet \\(1\\), found 2"),
    (np.zeros((4, 3)), [[0, 1, 2, 3]], [2 ** 40], "labels: value 1099511627776 .* does not fit int32"),
    (np.zeros((4, 3), dtype=np.longdouble), [[0, 1, 2, 3]], [1], "points: expected float64, found float128"),
    (["a", "b"], [[0, 1, 2, 3]], [1], "points: expected an \\(n, 3\\) array of float64"),
])
def test_arrays_of_the_wrong_shape_or_type_raise_input_error(tmp_path, points, tets, labels, message):
    with pytest.raises(vsdm.InputError, match=message) as e:
        vsdm.write_mesh(str(tmp_path / "x.mesh"), points, tets, labels)
    assert isinstance(e.value, ValueError)
    assert not (tmp_path / "x.mesh").exists()


def refused_with_no_output(tmp_path, bad, message):
    """`vsdm convert BAD out.mesh` and `vsdm prepare BAD out.mesh` exit 4
    with the message and write nothing; vsdm.read_mesh raises FileError with
    the same message."""
    with pytest.raises(vsdm.FileError) as e:
        vsdm.read_mesh(str(bad))
    assert message in str(e.value) and e.value.path == str(bad)
    for command in ("convert", "prepare"):
        out = tmp_path / (command + ".mesh")
        r = run_tool(command, bad, out, check=False)
        assert r.returncode == 4 and message in r.stdout + r.stderr, r.stdout + r.stderr
        assert not out.exists()
    with pytest.raises(vsdm.FileError):
        vsdm.prepare(bad, tmp_path / "py.mesh", quiet=True)
    assert not (tmp_path / "py.mesh").exists()


def test_a_vtu_with_a_wrong_offset_is_refused_and_nothing_is_written(tmp_path):
    """VTK's own appended raw file (tests/io/mesh/fixtures/, written by
    vtkXMLUnstructuredGridWriter) with the points' offset moved by 8 bytes."""
    good = open(os.path.join(ROOT, "tests", "io", "mesh", "fixtures", "vtk_appended_raw.vtu"), "rb").read()
    at = good.index(b'offset="', good.index(b'Name="Points"')) + 8
    end = good.index(b'"', at)
    offset = int(good[at:end])
    bad = tmp_path / "bad.vtu"
    bad.write_bytes(good[:at] + str(offset + 8).encode() + good[end:])
    refused_with_no_output(tmp_path, bad, "DataArray 'Points' (offset %d): its header announces" % (offset + 8))


def test_a_compressed_block_that_does_not_inflate_is_refused_and_nothing_is_written(tmp_path):
    """meshio's zlib VTU with one byte of the points' compressed block changed."""
    points, tets, labels = awkward_mesh()
    path = tmp_path / "good.vtu"
    meshio.write(str(path), meshio.Mesh(points, [("tetra", tets)], cell_data={"label": [labels]}),
                 file_format="vtu", binary=True, compression="zlib")
    text = path.read_text()
    at = text.index(">", text.index('Name="Points"')) + 1
    end = text.index("<", at)
    data = text[at:end].strip()
    # UInt32 header of one block (4 numbers, 16 bytes: 24 base64 characters), then the block
    header, block = base64.b64decode(data[:24]), bytearray(base64.b64decode(data[24:]))
    assert struct.unpack("<4I", header)[0] == 1 and zlib.decompress(bytes(block)) == points.tobytes()
    block[len(block) // 2] ^= 0x55
    with pytest.raises(zlib.error):
        zlib.decompress(bytes(block))  # zlib itself refuses it
    bad = tmp_path / "bad.vtu"
    bad.write_text(text[:at] + data[:24] + base64.b64encode(bytes(block)).decode() + text[end:])
    os.remove(path)
    refused_with_no_output(tmp_path, bad, "compressed block 1 of 1")
