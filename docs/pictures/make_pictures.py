#!/usr/bin/env python3
"""The pictures of README.md and docs/pictures/README.md, made by the tool
from its demo:

  PYTHONPATH=build/python /usr/bin/python3 docs/pictures/make_pictures.py

runs `build/cli/vsdm demo --keep DIR` (the built-in phantom, about 5000
tets, mapped by `vsdm map` onto the unit ball holding two automatic
ellipsoids, seed 1; the map is certified or nothing is drawn), reads what it
wrote with the Python module vsdm (the meshes, bit for bit) and meshio (the
per-tet fields of mapped.vtu), and writes three PNGs into docs/pictures/:

  sections_labels.png        cross-sections of the model and of the mapped
                             mesh, by label, with the targets' outlines
  sections_quality.png       the same sections by tet quality: mean ratio
                             of the model and of the map, e_angle of the map
  distortion_histograms.png  per-tet e_angle and e_vol (Eq. 10) after v8,
                             with the thresholds of r_angle and r_vol, and
                             the mean ratio of model and map

Options: --vsdm BINARY (default build/cli/vsdm), --out FOLDER (default the
folder of this script), --demo DIR (use that demo folder, keep it).
Needs python3-matplotlib, python3-numpy, python3-meshio and the module.
"""
import argparse
import io
import json
import os
import subprocess
import sys
import tempfile

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import meshio  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.collections import PolyCollection  # noqa: E402
from matplotlib.patches import Patch  # noqa: E402
from PIL import Image  # noqa: E402  (python3-pil, which matplotlib needs)

import vsdm  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
LABEL_COLOURS = {1: "#d9cbb3", 12: "#3d7dca", 51: "#e07b39"}
LABEL_NAMES = {1: "label 1 (bulk)", 12: "label 12 (left putamen)", 51: "label 51 (right putamen)"}
EDGES = dict(edgecolors="#00000040", linewidths=0.25)


def mean_ratio(points, tets):
    """The mean ratio of each tet, 12 (3 |V|)^(2/3) / (sum of its six
    squared edge lengths): 1 for the regular tet, towards 0 for flat ones."""
    p = points[tets]
    v = np.abs(np.einsum("ij,ij->i", np.cross(p[:, 1] - p[:, 0], p[:, 2] - p[:, 0]), p[:, 3] - p[:, 0])) / 6
    l2 = sum(np.sum((p[:, a] - p[:, b]) ** 2, axis=1) for a, b in ((0, 1), (0, 2), (0, 3), (1, 2), (1, 3), (2, 3)))
    return 12 * (3 * v) ** (2 / 3) / l2


def section(points, tets, z0):
    """The cross-section of the mesh by the plane z = z0: for every tet the
    plane crosses, its polygon (3 or 4 points in x, y) and the tet's id."""
    s = points[tets][:, :, 2] - z0
    s = np.where(s == 0, 1e-300, s)  # a vertex on the plane counts as above it
    crossed = np.flatnonzero((s.min(axis=1) < 0) & (s.max(axis=1) > 0))
    polys = []
    for t in crossed:
        p, d = points[tets[t]], s[t]
        q = [p[i] + (p[j] - p[i]) * (d[i] / (d[i] - d[j]))
             for i in range(4) for j in range(i + 1, 4) if (d[i] < 0) != (d[j] < 0)]
        q = np.array(q)[:, :2]
        c = q.mean(axis=0)
        polys.append(q[np.argsort(np.arctan2(q[:, 1] - c[1], q[:, 0] - c[0]))])
    return polys, crossed


def ellipsoid_level(e, x, y, z0):
    """(x - c)^T R diag(1/a^2) R^T (x - c) on the plane z = z0 (R's columns
    are the axes' directions, as in the report)."""
    c, a, r = np.array(e["center"]), np.array(e["axes"]), np.array(e["rotation"])
    d = np.stack([x - c[0], y - c[1], np.full_like(x, z0 - c[2])], axis=-1)
    local = d @ r  # coordinates along the axes
    return np.sum((local / a) ** 2, axis=-1)


def draw_section(ax, polys, colours, title, xlabel):
    ax.add_collection(PolyCollection(polys, facecolors=colours, **EDGES))
    ax.autoscale_view()
    ax.set_aspect("equal")
    ax.set_title(title, fontsize=10)
    ax.set_xlabel(xlabel)
    ax.set_ylabel(xlabel.replace("x", "y"))


def draw_values(ax, polys, values, norm, cmap, title, xlabel):
    pc = PolyCollection(polys, array=values, cmap=cmap, norm=norm, edgecolors="face", linewidths=0.1)
    ax.add_collection(pc)
    ax.autoscale_view()
    ax.set_aspect("equal")
    ax.set_title(title, fontsize=10)
    ax.set_xlabel(xlabel)
    ax.set_ylabel(xlabel.replace("x", "y"))
    return pc


def save(fig, path):
    """A PNG of 256 colours (plots need no more; it keeps the files small)."""
    buf = io.BytesIO()
    fig.savefig(buf, dpi=100, format="png")
    plt.close(fig)
    buf.seek(0)
    Image.open(buf).convert("RGB").quantize(256, method=Image.Quantize.MEDIANCUT).save(path, optimize=True)
    print("wrote %s (%d KB)" % (path, os.path.getsize(path) // 1024))


def main(argv):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--vsdm", default=os.path.join(ROOT, "build", "cli", "vsdm"))
    ap.add_argument("--out", default=HERE)
    ap.add_argument("--demo", help="a folder of `vsdm demo --keep` (made when missing, and kept)")
    a = ap.parse_args(argv[1:])
    os.makedirs(a.out, exist_ok=True)
    if a.demo:
        return draw(a.vsdm, a.demo, a.out)
    with tempfile.TemporaryDirectory(prefix="vsdm-pictures-") as demo:
        return draw(a.vsdm, demo, a.out)


def draw(binary, demo, out):
    """The demo in `demo` (made there when missing), the pictures in `out`."""
    if not os.path.exists(os.path.join(demo, "report.json")):
        r = subprocess.run([binary, "demo", "--keep", demo], capture_output=True, text=True)
        if r.returncode != 0:
            sys.stderr.write(r.stdout + r.stderr + "make_pictures: the demo did not certify: nothing drawn\n")
            return 1
    report = json.load(open(os.path.join(demo, "report.json")))
    if not report["certified"]:
        sys.stderr.write("make_pictures: %s/report.json is not certified: nothing drawn\n" % demo)
        return 1
    model, tets, labels = vsdm.read_mesh(os.path.join(demo, "phantom.mesh"))
    mapped, mtets, mlabels = vsdm.read_mesh(os.path.join(demo, "mapped.mesh"))
    assert np.array_equal(tets, mtets) and np.array_equal(labels, mlabels)
    fields = meshio.read(os.path.join(demo, "mapped.vtu")).cell_data_dict
    e_angle = np.ravel(fields["e_angle"]["tetra"])
    e_vol = np.ravel(fields["e_vol"]["tetra"])
    n = len(tets)
    caption = "vsdm demo: phantom (%d tets) -> vsdm map onto the unit ball, seed %d; %s" % (
        n, report["options"]["seed"], "certified" if report["certified"] else "NOT certified")

    # The planes: through the putamina of the model (the mean z of their
    # tets' centroids, mm), through the centres of their targets in the map.
    structure = np.isin(labels, [12, 51])
    z_model = float(model[tets[structure]].mean(axis=(0, 1))[2])
    z_map = float(np.mean([t["ellipsoid"]["center"][2] for t in report["inner_targets"]]))
    sm, im = section(model, tets, z_model)
    sp, ip = section(mapped, tets, z_map)

    # 1. By label, with the targets' outlines on the map's section.
    fig, axes = plt.subplots(1, 2, figsize=(10, 5.4))
    draw_section(axes[0], sm, [LABEL_COLOURS[l] for l in labels[im]],
                 "the model (vsdm phantom), section z = %.1f mm" % z_model, "x [mm]")
    draw_section(axes[1], sp, [LABEL_COLOURS[l] for l in labels[ip]],
                 "the certified map, section z = %.3f" % z_map, "x (target units)")
    g = np.linspace(-1.05, 1.05, 400)
    gx, gy = np.meshgrid(g, g)
    axes[1].contour(gx, gy, gx ** 2 + gy ** 2 + z_map ** 2, levels=[1], colors="k", linewidths=0.8, linestyles="--")
    for t in report["inner_targets"]:
        axes[1].contour(gx, gy, ellipsoid_level(t["ellipsoid"], gx, gy, z_map), levels=[1], colors="k",
                        linewidths=0.8, linestyles="--")
    handles = [Patch(facecolor=LABEL_COLOURS[l], edgecolor="#555", label=LABEL_NAMES[l]) for l in (1, 12, 51)]
    handles.append(plt.Line2D([], [], color="k", lw=0.8, ls="--", label="targets: unit sphere, inner ellipsoids"))
    fig.legend(handles=handles, loc="lower center", ncol=4, fontsize=8.5, frameon=False)
    fig.suptitle("Cross-sections by label: every tet the plane cuts (%s)" % caption, fontsize=10)
    fig.tight_layout(rect=(0, 0.06, 1, 0.97))
    save(fig, os.path.join(out, "sections_labels.png"))

    # 2. By quality: mean ratio of the model and of the map, e_angle of the map.
    q_model, q_map = mean_ratio(model, tets), mean_ratio(mapped, tets)
    fig, axes = plt.subplots(1, 3, figsize=(14, 5.0), layout="constrained")
    norm = matplotlib.colors.Normalize(0, 1)
    # Discrete colour steps: values can be read off the bar.
    steps = plt.get_cmap("viridis", 10)
    pc = draw_values(axes[0], sm, q_model[im], norm, steps, "model: mean ratio (the colours of the map's)", "x [mm]")
    draw_values(axes[1], sp, q_map[ip], norm, steps, "map: mean ratio", "x (target units)")
    fig.colorbar(pc, ax=axes[1], shrink=0.8, label="mean ratio (1: regular tet, 0: flat)")
    threshold = report["table1"]["after_v8"]["angle_threshold_rad"]
    top = 0.05 * np.ceil(float(np.quantile(e_angle, 0.99)) / 0.05)
    pa = draw_values(axes[2], sp, e_angle[ip], matplotlib.colors.Normalize(0, top),
                     plt.get_cmap("magma_r", int(round(top / 0.05))),
                     "map: e_angle after v8", "x (target units)")
    bar = fig.colorbar(pa, ax=axes[2], shrink=0.8, extend="max",
                       label="e_angle [rad]; blue line: r_angle's threshold %.3f" % threshold)
    bar.ax.axhline(threshold, color="#1f77b4", lw=2)
    fig.suptitle("The same sections by tet quality (%s)" % caption, fontsize=10)
    save(fig, os.path.join(out, "sections_quality.png"))

    # 3. Histograms of the per-tet distortions after v8 and of the mean ratio.
    t1 = report["table1"]["after_v8"]
    fig, axes = plt.subplots(1, 3, figsize=(14, 4.3))
    axes[0].hist(e_angle, bins=60, color="#4c72b0")
    axes[0].axvline(t1["angle_threshold_rad"], color="k", ls="--", lw=1)
    axes[0].set_title("e_angle after v8: r_angle = %.1f %% below %.3f rad" % (t1["r_angle_percent"],
                                                                                t1["angle_threshold_rad"]), fontsize=10)
    axes[0].set_xlabel("e_angle [rad]: mean |change| of a tet's 12 face angles")
    axes[0].set_ylabel("tets")
    scaled = e_vol * n
    right = max(1.5, float(np.quantile(scaled, 0.995)))
    axes[1].hist(scaled, bins=np.linspace(0, right, 60), color="#dd8452",
                 label="%d tets beyond %.2f, not drawn" % (np.count_nonzero(scaled > right), right))
    axes[1].legend(fontsize=8.5)
    axes[1].axvline(t1["vol_threshold"] * n, color="k", ls="--", lw=1)
    axes[1].set_title("e_vol after v8: r_vol = %.1f %% below 0.3 / N" % t1["r_vol_percent"], fontsize=10)
    axes[1].set_xlabel("e_vol x N (Eq. 10; 1/N: the mean volume share, N = %d)" % n)
    axes[1].set_ylabel("tets")
    bins = np.linspace(0, 1, 41)
    axes[2].hist(q_model, bins=bins, alpha=0.6, label="model (min %.2g)" % q_model.min(), color="#55a868")
    axes[2].hist(q_map, bins=bins, alpha=0.6, label="map (min %.2g)" % q_map.min(), color="#8172b3")
    axes[2].set_title("mean ratio of every tet", fontsize=10)
    axes[2].set_xlabel("mean ratio (1: regular tet)")
    axes[2].set_ylabel("tets")
    axes[2].legend(fontsize=8.5)
    fig.suptitle("Per-tet distortion of the map and tet quality (%s)" % caption, fontsize=10)
    fig.tight_layout(rect=(0, 0, 1, 0.94))
    save(fig, os.path.join(out, "distortion_histograms.png"))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
