"""The surfaces of a labelled tet mesh, as input for other tet meshers.

    /usr/bin/python3 surfaces.py MESH PREFIX --inner L [--inner L]...

Reads MESH (any format meshio reads with per-tet labels: MEDIT refs, Gmsh
physical tags, ...), takes its outer boundary and the surface of each
--inner label (the faces between its tets and the others), and writes
  PREFIX.poly     a TetGen piecewise linear complex: every surface's vertices
                  and triangles, and one region point per label (label as
                  the region attribute, for `tetgen -A`);
  PREFIX_k.stl    surface k (0: the boundary, then the --inner labels in
                  order), for Gmsh;
  PREFIX.geo      a Gmsh script merging those STL files and making one
                  volume per label (Physical Volume = the label).
The surfaces are those of a valid mesh (closed, disjoint, nested), so both
meshers fill the same regions with the same labels. Outer label: the most
common label of the tets that are in no --inner label.
"""

import argparse
import sys

import meshio
import numpy as np


def tets_and_labels(path):
    m = meshio.read(path)
    for i, block in enumerate(m.cells):
        if block.type == "tetra":
            for key in ("medit:ref", "gmsh:physical", "tetgen:ref", "cell_tags"):
                if key in m.cell_data:
                    return m.points, block.data.astype(np.int64), np.asarray(m.cell_data[key][i]).astype(np.int64)
            sys.exit(f"{path}: no per-tet labels")
    sys.exit(f"{path}: no tetrahedra")


def surface(tets, inside):
    """Faces of tets with inside[t] whose other side is outside (or nothing)."""
    faces = np.concatenate([tets[:, [1, 2, 3]], tets[:, [0, 3, 2]], tets[:, [0, 1, 3]], tets[:, [0, 2, 1]]])
    owner = np.tile(np.arange(len(tets)), 4)
    key = np.sort(faces, axis=1)
    order = np.lexsort((key[:, 2], key[:, 1], key[:, 0]))
    key, faces, owner = key[order], faces[order], owner[order]
    same_next = np.all(key[1:] == key[:-1], axis=1)
    paired = np.zeros(len(key), dtype=bool)
    paired[1:] |= same_next
    paired[:-1] |= same_next
    keep = np.zeros(len(key), dtype=bool)
    # Unpaired faces of inside tets (the boundary), and paired faces whose
    # two tets are on different sides.
    keep[~paired] = inside[owner[~paired]]
    idx = np.nonzero(same_next)[0]
    a, b = owner[idx], owner[idx + 1]
    differ = inside[a] != inside[b]
    keep[idx[differ & inside[a]]] = True
    keep[idx[differ & inside[b]] + 1] = True
    return faces[keep]


def write_stl(path, points, tris):
    with open(path, "w") as f:
        f.write("solid s\n")
        for t in tris:
            p = points[t]
            n = np.cross(p[1] - p[0], p[2] - p[0])
            n = n / (np.linalg.norm(n) or 1.0)
            f.write(f"facet normal {n[0]:.9g} {n[1]:.9g} {n[2]:.9g}\nouter loop\n")
            for q in p:
                f.write(f"vertex {q[0]!r} {q[1]!r} {q[2]!r}\n")
            f.write("endloop\nendfacet\n")
        f.write("endsolid s\n")


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("mesh")
    ap.add_argument("prefix")
    ap.add_argument("--inner", type=int, action="append", default=[])
    a = ap.parse_args()
    points, tets, labels = tets_and_labels(a.mesh)
    surfaces = [surface(tets, np.ones(len(tets), dtype=bool))]
    for lab in a.inner:
        if not np.any(labels == lab):
            sys.exit(f"{a.mesh}: no tet has label {lab}")
        surfaces.append(surface(tets, labels == lab))
    rest = ~np.isin(labels, a.inner)
    outer_label = int(np.bincount(labels[rest] - labels[rest].min()).argmax() + labels[rest].min())
    region_labels = [outer_label] + a.inner
    # One point strictly inside each region: the centroid of its tet whose
    # four vertices are farthest from... simply its largest tet's centroid.
    vol = np.abs(np.einsum("ij,ij->i", np.cross(points[tets[:, 1]] - points[tets[:, 0]],
                                                points[tets[:, 2]] - points[tets[:, 0]]),
                           points[tets[:, 3]] - points[tets[:, 0]]))
    region_points = []
    for lab in region_labels:
        sel = np.nonzero((labels == lab) if lab != outer_label else rest)[0]
        t = sel[np.argmax(vol[sel])]
        region_points.append(points[tets[t]].mean(axis=0))

    used = np.unique(np.concatenate([s.ravel() for s in surfaces]))
    new_id = -np.ones(len(points), dtype=np.int64)
    new_id[used] = np.arange(len(used))
    with open(a.prefix + ".poly", "w") as f:
        f.write(f"# surfaces of {a.mesh}: boundary and labels {a.inner}\n{len(used)} 3 0 0\n")
        for i, v in enumerate(used):
            p = points[v]
            f.write(f"{i + 1} {p[0]!r} {p[1]!r} {p[2]!r}\n")
        total = sum(len(s) for s in surfaces)
        f.write(f"{total} 1\n")
        for k, s in enumerate(surfaces):
            for t in s:
                f.write(f"1 0 {k + 1}\n3 {new_id[t[0]] + 1} {new_id[t[1]] + 1} {new_id[t[2]] + 1}\n")
        f.write("0\n")
        f.write(f"{len(region_labels)}\n")
        for i, (lab, p) in enumerate(zip(region_labels, region_points)):
            f.write(f"{i + 1} {p[0]!r} {p[1]!r} {p[2]!r} {lab} -1\n")
    for k, s in enumerate(surfaces):
        write_stl(f"{a.prefix}_{k}.stl", points, s)
    name = a.prefix.rsplit("/", 1)[-1]
    with open(a.prefix + ".geo", "w") as f:
        f.write(f"// surfaces of {a.mesh}; volumes: label {outer_label} between the boundary and the inner surfaces\n")
        for k in range(len(surfaces)):
            f.write(f'Merge "{name}_{k}.stl";\n')
        for k in range(len(surfaces)):
            f.write(f"Surface Loop({k + 1}) = {{{k + 1}}};\n")
        holes = ", ".join(str(k + 1) for k in range(1, len(surfaces)))
        f.write(f"Volume(1) = {{1{', ' + holes if holes else ''}}};\n")
        f.write(f"Physical Volume({outer_label}) = {{1}};\n")
        for k, lab in enumerate(a.inner):
            f.write(f"Volume({k + 2}) = {{{k + 2}}};\nPhysical Volume({lab}) = {{{k + 2}}};\n")
    print(f"{a.prefix}: {len(used)} surface vertices; " +
          ", ".join(f"surface {k} ({'boundary' if k == 0 else 'label %d' % a.inner[k - 1]}): {len(s)} triangles"
                    for k, s in enumerate(surfaces)))


if __name__ == "__main__":
    main()
