"""The corpus table (Markdown) from the reports of run_corpus.sh.

    /usr/bin/python3 table.py OUT > OUT/table.md

One row per mesh of OUT/manifest.tsv: mesher, size after prepare, the inner
structures' share of the tets and their surface vertices, what prepare
changed, the map's wall and CPU time and peak memory (/usr/bin/time -v),
certified, IT (non-positive tets after v8), r_angle and r_vol after v8, e_d
per structure (model units).
"""

import json
import os
import re
import sys


def load(path):
    try:
        with open(path) as f:
            return json.load(f)
    except (OSError, ValueError):
        return None


def gnu_time(path):
    """(wall s, cpu s, peak MiB) from /usr/bin/time -v, or Nones."""
    try:
        text = open(path).read()
    except OSError:
        return None, None, None
    def field(name):
        m = re.search(re.escape(name) + r": (.*)", text)
        return m.group(1).strip() if m else None
    wall = field("Elapsed (wall clock) time (h:mm:ss or m:ss)")
    secs = None
    if wall:
        parts = [float(x) for x in wall.split(":")]
        secs = sum(p * 60 ** i for i, p in enumerate(reversed(parts)))
    cpu = sum(float(field(k) or 0) for k in ("User time (seconds)", "System time (seconds)"))
    peak = field("Maximum resident set size (kbytes)")
    return secs, cpu, (int(peak) / 1024 if peak else None)


def prepare_changes(prep):
    """What vsdm prepare changed: tets reordered, corners cut, tets relabelled, chord splits."""
    if not prep:
        return "-"
    parts = []
    reordered = (prep.get("orientation") or {}).get("reordered") or 0
    if reordered:
        parts.append(f"{reordered} reordered")
    corners = prep.get("corners") or {}
    if corners.get("kept"):
        n = corners["cut"]
        parts.append(f"{n} corner{'' if n == 1 else 's'} cut (+{corners['vertices_added']} v, +{corners['tets_added']} t)")
    relabelled = prep.get("relabelled") or []
    if relabelled:
        parts.append(f"{len(relabelled)} relabelled")
    ch = prep.get("chords") or {}
    if ch.get("vertices_added"):
        parts.append(f"+{ch['vertices_added']} v, +{ch['tets_added']} t")
    return "; ".join(parts) or "none"


def short_reason(verdict):
    """'94 non-positive tets' from a NOT CERTIFIED verdict line."""
    m = re.search(r"(\d+ non-positive tets)", verdict)
    return m.group(1) if m else verdict[:80]


def main():
    out = sys.argv[1]
    rows = []
    for line in open(os.path.join(out, "manifest.tsv")):
        name, mesher, _file, labels = line.rstrip("\n").split("\t")
        rep = load(os.path.join(out, "reports", name + ".map.json")) or {}
        chk = load(os.path.join(out, "reports", name + ".check.json")) or {}
        prep = load(os.path.join(out, "reports", name + ".prepare.json")) or {}
        topo = chk.get("topology") or {}
        tets = topo.get("tets")
        inner_tets = sum(s.get("tets", 0) for s in topo.get("structures", []))
        ims = [s.get("surface_vertices") for s in topo.get("structures", [])]
        changes = prepare_changes(prep)
        wall, cpu, peak = gnu_time(os.path.join(out, "reports", name + ".time"))
        t1 = rep.get("table1") or {}
        after = t1.get("after_v8") or {}
        if rep.get("refused"):
            why = (prep.get("refusal") or {}).get("reason", "")
            verdict = f"refused by {rep['refused']} (exit {rep.get('exit_code')}): {why}".rstrip(": ")
        elif rep.get("killed"):
            verdict = f"killed after {rep.get('timeout_s')} s"
        elif "certified" in rep:
            verdict = "yes" if rep["certified"] else "no: " + short_reason(rep.get("verdict", ""))
        else:
            verdict = "not run"
        def f(x, fmt):
            return format(x, fmt) if isinstance(x, (int, float)) else "-"
        ed = ", ".join(f(d.get("e_d"), ".3g") for d in t1.get("e_d_model_units", [])) or "-"
        rows.append([
            mesher, name, f(topo.get("vertices"), ","), f(tets, ","),
            f(100.0 * inner_tets / tets, ".1f") + " %" if tets and labels != "-" else "-",
            ", ".join(f(x, ",") for x in ims) or "-", changes, f(wall, ".0f"), f(cpu, ".0f"), f(peak, ".0f"),
            verdict, f(t1.get("it_after_v8"), "d"), f(after.get("r_angle_percent"), ".1f"),
            f(after.get("r_vol_percent"), ".1f"), ed])
    head = ["mesher", "mesh", "vertices", "tets", "inner share of tets", "IMS vertices", "prepare changed",
            "time (s)", "CPU (s)", "peak (MiB)", "certified", "IT", "r_angle %", "r_vol %", "e_d"]
    print("| " + " | ".join(head) + " |")
    print("|" + "---|" * len(head))
    for r in rows:
        print("| " + " | ".join(r) + " |")
    done = [r for r in rows if r[10] == "yes"]
    under5 = [r for r in done if r[7] != "-" and float(r[7]) < 300]
    print(f"\n{len(done)} of {len(rows)} meshes certified, from {len(set(r[0].split()[0] for r in done))} meshers; "
          f"{len(under5)} of them in under 5 minutes.")


if __name__ == "__main__":
    main()
