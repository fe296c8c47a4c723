"""A labelled image of the HuBMAP CCF left kidney (VH_M_Kidney_L.glb): what
the capsule wraps gets label 1 and each renal pyramid a..i label 11..19
(inside the kidney, at least MARGIN voxels from its outside and from the
pyramids before it), voxels of SIZE mm (default 0.5).

    /usr/bin/python3 kidney_image.py KIDNEY.glb OUT.inr.gz [--size MM] [--pad VOXELS]
                                     [--pyramids abc...] [--margin VOXELS]

The surfaces are open as shipped (the capsule has 36 boundary edges, each
pyramid a small hole; ../shared/data/SOURCES.md), so inside is decided by
rays rather than by a closed surface. Along each axis, the grid line
through a voxel's centre crosses the surface some number of times; a line
whose crossings are odd in number passed through a hole and does not vote.
- A pyramid: a voxel is inside when an odd number of crossings lie before
  it on the line (parity), and inside the pyramid when more of the voting
  axes say so than not.
- The capsule is a membrane, two sheets, so that most lines cross it four
  times and parity gives the membrane: a voxel is in the kidney when it lies
  between its line's first and last crossing on at least two axes of three
  (a line through the hilum's dent spans it, the others do not); then the
  cavities are filled and the largest piece is kept.
A hole smaller than the voxels is then closed, and a pinhole changes a
voxel only where two axes pass through holes.

The glTF reader takes what the file has: one triangle list per mesh (mode
4), float32 positions in metres and unsigned indices, no node transforms
(SOURCES.md). It refuses anything else rather than guessing.
"""

import argparse
import json
import struct
import sys

import numpy as np
from scipy import ndimage

from inr import write_inr

COMPONENT = {5121: np.uint8, 5123: np.uint16, 5125: np.uint32, 5126: np.float32}


def read_glb(path):
    """{mesh name: (points (n, 3) float64 in metres, triangles (m, 3))}."""
    try:
        with open(path, "rb") as f:
            data = f.read()
    except OSError as e:
        sys.exit(f"kidney_image: {path}: cannot read: {e.strerror}")
    if len(data) < 12:
        sys.exit(f"kidney_image: {path}: not a binary glTF 2.0 file (only {len(data)} bytes)")
    magic, version, length = struct.unpack("<4sII", data[:12])
    if magic != b"glTF" or version != 2 or length != len(data):
        sys.exit(f"kidney_image: {path}: not a binary glTF 2.0 file of {len(data)} bytes")
    offset, doc, binary = 12, None, None
    while offset < length:
        size, kind = struct.unpack("<II", data[offset:offset + 8])
        chunk = data[offset + 8:offset + 8 + size]
        if kind == 0x4E4F534A:
            doc = json.loads(chunk)
        elif kind == 0x004E4942:
            binary = chunk
        offset += 8 + size
    if doc is None or binary is None:
        sys.exit(f"kidney_image: {path}: needs a JSON and a BIN chunk")

    def accessor(i):
        a = doc["accessors"][i]
        view = doc["bufferViews"][a["bufferView"]]
        dtype = np.dtype(COMPONENT[a["componentType"]])
        width = {"SCALAR": 1, "VEC3": 3}[a["type"]]
        start = view.get("byteOffset", 0) + a.get("byteOffset", 0)
        stride = view.get("byteStride", dtype.itemsize * width)
        if stride != dtype.itemsize * width:
            sys.exit(f"kidney_image: {path}: accessor {i} is interleaved (stride {stride})")
        return np.frombuffer(binary, dtype=dtype, count=a["count"] * width, offset=start).reshape(a["count"], width)

    for node in doc["nodes"]:
        if any(k in node for k in ("matrix", "translation", "rotation", "scale")):
            sys.exit(f"kidney_image: {path}: node {node.get('name')} has a transform; this reader takes none")
    meshes = {}
    for m in doc["meshes"]:
        points, tris = [], []
        base = 0
        for p in m["primitives"]:
            if p.get("mode", 4) != 4 or "indices" not in p:
                sys.exit(f"kidney_image: {path}: mesh {m['name']} is not an indexed triangle list")
            pts = accessor(p["attributes"]["POSITION"]).astype(np.float64)
            idx = accessor(p["indices"]).astype(np.int64).reshape(-1, 3)
            points.append(pts)
            tris.append(idx + base)
            base += len(pts)
        meshes[m["name"]] = (np.concatenate(points), np.concatenate(tris))
    return meshes


def crossings(tri_pts, axis, origin, size, shape):
    """Per grid line along `axis` (the voxel centres of the other two axes),
    the sorted coordinates where it crosses the triangles, as (line ids,
    coordinates), and the lines' count."""
    u, v = [a for a in range(3) if a != axis]
    nu, nv = shape[u], shape[v]
    ids, coords = [], []
    for t in tri_pts:
        pu, pv, pw = t[:, u], t[:, v], t[:, axis]
        # The centres (origin + (i + 0.5) size) inside the triangle's box.
        i0 = max(int(np.ceil((pu.min() - origin[u]) / size - 0.5)), 0)
        i1 = min(int(np.floor((pu.max() - origin[u]) / size - 0.5)), nu - 1)
        j0 = max(int(np.ceil((pv.min() - origin[v]) / size - 0.5)), 0)
        j1 = min(int(np.floor((pv.max() - origin[v]) / size - 0.5)), nv - 1)
        if i0 > i1 or j0 > j1:
            continue
        ci = origin[u] + (np.arange(i0, i1 + 1) + 0.5) * size
        cj = origin[v] + (np.arange(j0, j1 + 1) + 0.5) * size
        gu, gv = np.meshgrid(ci, cj, indexing="ij")
        d = (pu[1] - pu[0]) * (pv[2] - pv[0]) - (pu[2] - pu[0]) * (pv[1] - pv[0])
        if d == 0:
            continue  # seen edge on: the neighbours' crossings stand for it
        # Barycentric coordinates, half-open (l0 > 0, l1 >= 0, l2 >= 0). A
        # line exactly through a shared edge or vertex (rare in binary64)
        # may count zero or two crossings there: its parity is then wrong on
        # that axis alone, and the other two axes outvote it.
        l1 = ((gu - pu[0]) * (pv[2] - pv[0]) - (pu[2] - pu[0]) * (gv - pv[0])) / d
        l2 = ((pu[1] - pu[0]) * (gv - pv[0]) - (gu - pu[0]) * (pv[1] - pv[0])) / d
        l0 = 1 - l1 - l2
        inside = (l0 > 0) & (l1 >= 0) & (l2 >= 0)
        if not inside.any():
            continue
        w = l0 * pw[0] + l1 * pw[1] + l2 * pw[2]
        ii, jj = np.nonzero(inside)
        ids.append((ii + i0) * nv + (jj + j0))
        coords.append(w[inside])
    if not ids:
        return np.zeros(0, np.int64), np.zeros(0), nu * nv
    ids, coords = np.concatenate(ids), np.concatenate(coords)
    order = np.lexsort((coords, ids))
    return ids[order], coords[order], nu * nv


def inside_votes(points, tris, origin, size, shape, span=False):
    """(inside votes, outside votes) per voxel [x, y, z], from the three axes.
    With span, inside a line means between its first and last crossing."""
    tri_pts = points[tris]
    yes = np.zeros(shape, np.int8)
    no = np.zeros(shape, np.int8)
    for axis in range(3):
        u, v = [a for a in range(3) if a != axis]
        ids, coords, nlines = crossings(tri_pts, axis, origin, size, shape)
        centres = origin[axis] + (np.arange(shape[axis]) + 0.5) * size
        counts = np.bincount(ids, minlength=nlines)
        starts = np.concatenate([[0], np.cumsum(counts)])
        inside_line = np.zeros((nlines, shape[axis]), bool)
        voting = counts % 2 == 0
        for line in np.nonzero(counts)[0]:
            if not voting[line]:
                continue
            c = coords[starts[line]:starts[line + 1]]
            if span:
                inside_line[line] = (centres > c[0]) & (centres < c[-1])
            else:
                inside_line[line] = np.searchsorted(c, centres) % 2 == 1
        # lines are (u, v) with u slowest; put them back on the grid.
        grid = inside_line.reshape(shape[u], shape[v], shape[axis])
        vote = voting.reshape(shape[u], shape[v])[:, :, None]
        perm = np.argsort([u, v, axis])
        grid = np.transpose(grid, perm)
        vote = np.broadcast_to(np.transpose(vote, perm), shape)
        yes += (grid & vote).astype(np.int8)
        no += (~grid & vote).astype(np.int8)
    return yes, no


def largest_piece(mask):
    """The largest face-connected piece of mask, and how many pieces it had."""
    parts, pieces = ndimage.label(mask)
    if pieces > 1:
        mask = parts == 1 + int(np.argmax(np.bincount(parts.ravel())[1:]))
    return mask, pieces


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("glb")
    ap.add_argument("out")
    ap.add_argument("--size", type=float, default=0.5, help="voxel size in mm (default 0.5)")
    ap.add_argument("--pad", type=int, default=8, help="voxels of background on each side (default 8)")
    ap.add_argument("--pyramids", default="abcdefghi", help="which renal pyramids become structures (default all nine)")
    ap.add_argument("--margin", type=int, default=2,
                    help="voxels of kidney kept between a pyramid and the outside, and between two pyramids (default 2)")
    a = ap.parse_args()
    if not a.size > 0:
        sys.exit(f"kidney_image: --size must be positive (got {a.size})")
    if a.pad < 0 or a.margin < 0:
        sys.exit(f"kidney_image: --pad and --margin must be 0 or more (got {a.pad} and {a.margin})")
    if not a.pyramids or any(c not in "abcdefghi" for c in a.pyramids) or len(set(a.pyramids)) != len(a.pyramids):
        sys.exit(f"kidney_image: --pyramids takes letters a to i, each at most once (got '{a.pyramids}')")
    meshes = read_glb(a.glb)
    capsule = "VH_M_kidney_capsule_L"
    if capsule not in meshes:
        sys.exit(f"kidney_image: {a.glb}: no mesh {capsule}")
    pts, tris = meshes[capsule]
    pts = pts * 1000.0  # metres -> mm
    lo, hi = pts.min(axis=0), pts.max(axis=0)
    origin = lo - a.pad * a.size
    shape = tuple(int(np.ceil((hi[k] - lo[k]) / a.size)) + 2 * a.pad for k in range(3))
    ml = a.size ** 3 / 1000
    print(f"kidney_image: capsule {len(pts)} points, {len(tris)} triangles, box {np.round(hi - lo, 2)} mm, "
          f"grid {shape[0]} x {shape[1]} x {shape[2]} of {a.size} mm")
    # The capsule is a membrane: two sheets, so most grid lines cross it four
    # times, and parity gives the membrane. The kidney is what it wraps: on
    # each line, between the first and the last crossing; two axes of three
    # must agree (a line through the hilum's dent spans it, the others not).
    yes, no = inside_votes(pts, tris, origin, a.size, shape, span=True)
    kidney = yes >= 2
    kidney, n = largest_piece(ndimage.binary_fill_holes(kidney))
    labels = kidney.astype(np.uint8)
    print(f"kidney_image: kidney {int(kidney.sum())} voxels ({kidney.sum() * ml:.1f} mL; {n} pieces, the largest kept)")
    # Each pyramid inside the kidney, at least `margin` voxels from its
    # outside and from the pyramids before it (structures strictly inside,
    # not touching each other: what vsdm map needs, made here rather than
    # left to vsdm prepare).
    cross = ndimage.generate_binary_structure(3, 1)
    core = ndimage.binary_erosion(kidney, cross, iterations=a.margin) if a.margin > 0 else kidney
    near = np.zeros(shape, bool)  # within margin voxels of an earlier pyramid
    for k, letter in enumerate(a.pyramids):
        name = f"VH_M_renal_pyramid_L_{letter}"
        if name not in meshes:
            sys.exit(f"kidney_image: {a.glb}: no mesh {name}")
        p, t = meshes[name]
        y, n = inside_votes(p * 1000.0, t, origin, a.size, shape)
        inside = y > n
        mask, pieces = largest_piece(inside & core & ~near)
        if not mask.any():
            sys.exit(f"kidney_image: pyramid {letter}: no voxel left inside the kidney, {a.margin} voxels from its "
                     "outside and from the other pyramids (a smaller --margin or a smaller --size may leave some)")
        labels[mask] = 11 + k
        print(f"kidney_image: pyramid {letter} -> label {11 + k}: {int(mask.sum())} voxels ({mask.sum() * ml:.2f} mL); "
              f"left out {int((inside & ~core).sum())} near or outside the kidney's surface, "
              f"{int((inside & core & near).sum())} near an earlier pyramid, {max(pieces - 1, 0)} small pieces")
        # Dilation distributes over union: the earlier pyramids' margin grows by this one's.
        near |= ndimage.binary_dilation(mask, cross, iterations=a.margin) if a.margin > 0 else mask
    # INRIMAGE voxels are [z, y, x].
    write_inr(a.out, np.transpose(labels, (2, 1, 0)), (a.size, a.size, a.size))
    print(f"kidney_image: wrote {a.out}")


if __name__ == "__main__":
    main()
