"""Hand-made structure defects of issue 12, made by relabelling tets of a mesh.

    /usr/bin/python3 defects.py MESH LABEL KIND OUT

MESH is a labelled tet mesh (any format meshio reads with per-tet labels)
whose structure LABEL is valid; KIND says which tets outside the structure
(never on the outer boundary, never touching another structure) take LABEL:

  island       one tet sharing no vertex with the structure (a one-tet island)
  vertex       one tet sharing exactly one vertex with it (pinched at a vertex)
  edge         one tet sharing exactly one edge of it (pinched at an edge: an
               edge of four surface triangles)
  boundary     the shortest face-connected chain of tets from the structure
               to a tet with a vertex on the outer boundary (touching it)
  handle       a face-connected chain of tets leaving the structure at one
               face and coming back at a far one, as far from its surface as
               the chain can (a handle: genus 1)

The tet chosen is the candidate nearest the structure's centroid (ties by
id), so the same input gives the same defect. Writes MEDIT version 2 with
shortest round-trip decimals; the tets, vertices and other labels are those
of MESH. Prints what it relabelled.
"""

import heapq
import sys

import os
import numpy as np

from surfaces import tets_and_labels

FACES = ((1, 2, 3), (0, 3, 2), (0, 1, 3), (0, 2, 1))


def face_neighbours(tets):
    """For each tet, the ids of the tets sharing a face with it."""
    faces = np.concatenate([np.sort(tets[:, list(f)], axis=1) for f in FACES])
    owner = np.tile(np.arange(len(tets)), 4)
    order = np.lexsort((faces[:, 2], faces[:, 1], faces[:, 0]))
    faces, owner = faces[order], owner[order]
    same = np.nonzero(np.all(faces[1:] == faces[:-1], axis=1))[0]
    nbrs = [[] for _ in range(len(tets))]
    for i in same:
        a, b = owner[i], owner[i + 1]
        nbrs[a].append(b)
        nbrs[b].append(a)
    boundary = np.zeros(tets.max() + 1, dtype=bool)
    paired = np.zeros(len(faces), dtype=bool)
    paired[same] = True
    paired[same + 1] = True
    boundary[faces[~paired].ravel()] = True
    return nbrs, boundary


def shortest_chain(nbrs, allowed, sources, is_goal, cost):
    """Dijkstra over face neighbours within `allowed`: the chain of tets from
    one of `sources` to the first tet with is_goal, each tet costing cost[t]."""
    dist = {s: cost[s] for s in sources}
    prev = {}
    heap = [(cost[s], s) for s in sorted(sources)]
    heapq.heapify(heap)
    while heap:
        d, t = heapq.heappop(heap)
        if d > dist[t]:
            continue
        if is_goal(t):
            chain = [t]
            while chain[-1] in prev:
                chain.append(prev[chain[-1]])
            return chain[::-1]
        for n in nbrs[t]:
            if allowed[n] and d + cost[n] < dist.get(n, np.inf):
                dist[n] = d + cost[n]
                prev[n] = t
                heapq.heappush(heap, (dist[n], n))
    sys.exit("defects: no chain found")


def main():
    if len(sys.argv) != 5:
        sys.exit(__doc__)
    path, label, kind, out = sys.argv[1], int(sys.argv[2]), sys.argv[3], sys.argv[4]
    points, tets, labels = tets_and_labels(path)
    nbrs, on_boundary = face_neighbours(tets)
    inside = labels == label
    if not inside.any():
        sys.exit(f"defects: no tet has label {label}")
    in_structure = np.zeros(len(points), dtype=bool)
    in_structure[tets[inside].ravel()] = True
    outer_label = np.bincount(labels[~inside]).argmax()
    others = np.zeros(len(points), dtype=bool)
    others[tets[labels != outer_label].ravel()] = True
    others &= ~in_structure
    # Candidates: outer-label tets touching neither the boundary nor another structure.
    free = (labels == outer_label) & ~on_boundary[tets].any(axis=1) & ~others[tets].any(axis=1)
    shared = in_structure[tets].sum(axis=1)
    centre = points[tets[inside].ravel()].mean(axis=0)
    dist = np.linalg.norm(points[tets].mean(axis=1) - centre, axis=1)

    def nearest(mask):
        ids = np.nonzero(mask)[0]
        if len(ids) == 0:
            sys.exit(f"defects: no candidate tet for {kind}")
        return [int(ids[np.lexsort((ids, dist[ids]))[0]])]

    if kind == "island":
        chosen = nearest(free & (shared == 0))
    elif kind == "vertex":
        chosen = nearest(free & (shared == 1))
    elif kind == "edge":
        # Two shared vertices always span an edge of the structure's surface
        # when both lie on one structure tet; a tet sharing two vertices that
        # no structure tet joins would make two vertex pinches instead.
        edges = set()
        for t in tets[inside]:
            for i in range(4):
                for j in range(i + 1, 4):
                    edges.add((min(t[i], t[j]), max(t[i], t[j])))
        mask = free & (shared == 2)
        for t in np.nonzero(mask)[0]:
            a, b = sorted(v for v in tets[t] if in_structure[v])
            mask[t] = (a, b) in edges
        chosen = nearest(mask)
    elif kind in ("boundary", "handle"):
        walk = (labels == outer_label) & ~others[tets].any(axis=1)
        touching = [t for t in np.nonzero(walk)[0] if any(inside[n] for n in nbrs[t])]
        start = nearest(np.isin(np.arange(len(tets)), touching) & ~on_boundary[tets].any(axis=1))[0]
        if kind == "boundary":
            chosen = shortest_chain(nbrs, walk, [start], lambda t: on_boundary[tets[t]].any(), np.ones(len(tets)))
        else:
            # Far end: the touching tet farthest from the start; tets near the
            # structure's surface cost more, so the chain leaves it and comes back.
            pts = points[tets].mean(axis=1)
            far = max(touching, key=lambda t: (np.linalg.norm(pts[t] - pts[start]), -t))
            cost = 1.0 + 20.0 * (shared > 0)
            walk &= ~on_boundary[tets].any(axis=1)
            chosen = shortest_chain(nbrs, walk, [start], lambda t: t == far, cost)
    else:
        sys.exit(f"defects: unknown kind {kind}")
    labels = labels.copy()
    labels[chosen] = label
    with open(out + ".tmp", "w") as f:
        f.write("MeshVersionFormatted 2\n\nDimension 3\n\nVertices\n%d\n" % len(points))
        for p in points:
            f.write("%r %r %r 0\n" % (float(p[0]), float(p[1]), float(p[2])))
        f.write("\nTetrahedra\n%d\n" % len(tets))
        for t, l in zip(tets, labels):
            f.write("%d %d %d %d %d\n" % (t[0] + 1, t[1] + 1, t[2] + 1, t[3] + 1, l))
        f.write("\nEnd\n")
    os.replace(out + ".tmp", out)
    print(f"defects: {kind}: {len(chosen)} tets relabelled {label}: {chosen[:20]}")


if __name__ == "__main__":
    main()
