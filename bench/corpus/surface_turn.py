#!/usr/bin/env python3
"""How far a map turned each constrained surface, against the model.

    /usr/bin/python3 bench/corpus/surface_turn.py MODEL.mesh MAPPED.mesh

MODEL is the prepared model and MAPPED the output of `vsdm map` (the same
tets, medit .mesh). For the outer surface (triangles on one tet) and for the
interface of each pair of labels (triangles between tets of two labels), it
takes each surface vertex's direction from the surface's centroid, in the
model and in the map, and prints the rotation that best carries the model's
directions onto the mapped ones (least squares, Kabsch) and its angle, with
the median angle left after it.

vSDM maps each surface "from where it lies among its tets" (steps v1 and
v5): the outer and inner maps should turn by about the same rotation, or the
shell between them is twisted and its tets invert. On a TetGen head with the
brain inside, v5 had turned the brain 87 degrees against 1.5 for the head's
surface (docs/benchmarks.md, stop 19).

Needs meshio and numpy (Debian python3-meshio, python3-numpy).
"""
import sys

import meshio
import numpy as np


def tets_and_labels(m):
    tets, labels = [], []
    for block, lab in zip(m.cells, m.cell_data["medit:ref"]):
        if block.type == "tetra":
            tets.append(block.data)
            labels.append(lab)
    if not tets:
        sys.exit("surface_turn: no tetrahedra in the mesh")
    return np.vstack(tets), np.concatenate(labels)


def surfaces(tets, labels):
    """{name: vertex ids} for the outer surface and each label interface."""
    faces = {}
    for t, lab in zip(tets, labels):
        for f in ((t[1], t[2], t[3]), (t[0], t[2], t[3]), (t[0], t[1], t[3]), (t[0], t[1], t[2])):
            faces.setdefault(tuple(sorted(f)), []).append(int(lab))
    out = {}
    for f, labs in faces.items():
        if len(labs) == 1:
            out.setdefault("outer surface", set()).update(f)
        elif labs[0] != labs[1]:
            a, b = sorted(labs)
            out.setdefault(f"interface of labels {a} and {b}", set()).update(f)
    return {k: np.array(sorted(v)) for k, v in out.items()}


def directions(p):
    """Unit directions from the centroid (a vertex at the centroid: zero)."""
    d = p - p.mean(axis=0)
    n = np.linalg.norm(d, axis=1)
    n[n == 0] = 1.0
    return d / n[:, None]


def main():
    if len(sys.argv) != 3:
        sys.exit("usage: surface_turn.py MODEL.mesh MAPPED.mesh")
    model = meshio.read(sys.argv[1], file_format="medit")
    mapped = meshio.read(sys.argv[2], file_format="medit")
    tets, labels = tets_and_labels(model)
    tets2, _ = tets_and_labels(mapped)
    if tets.shape != tets2.shape or not np.array_equal(tets, tets2):
        sys.exit("surface_turn: the two meshes do not have the same tets")
    for name, vs in sorted(surfaces(tets, labels).items()):
        a = directions(model.points[vs])
        b = directions(mapped.points[vs])
        u, _, vt = np.linalg.svd(a.T @ b)
        r = u @ vt
        if np.linalg.det(r) < 0:  # a reflection: the nearest rotation instead
            u[:, -1] = -u[:, -1]
            r = u @ vt
        angle = np.degrees(np.arccos(np.clip((np.trace(r) - 1) / 2, -1, 1)))
        left = np.degrees(np.arccos(np.clip(np.sum((a @ r) * b, axis=1), -1, 1)))
        print(f"{name}: {len(vs)} vertices, turned {angle:.1f} degrees; "
              f"median angle left after that rotation {np.median(left):.1f} degrees")


if __name__ == "__main__":
    main()
