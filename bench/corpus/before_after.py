"""Before/after figures of a vsdm change on given meshes, in one run:

    /usr/bin/python3 before_after.py OUT BEFORE_VSDM AFTER_VSDM MESH:LABELS... [--timeout S]

For each mesh (MESH:12,51 names its inner labels; MESH: none) and each tool
(the one before the change, then the one after), runs `vsdm map MESH
--target T -o OUT/...` under /usr/bin/time -v, killed after S seconds
(default 1500), and prints a Markdown table: wall and CPU time, peak memory,
how the run ended, the seconds of v3 and v7 (every attempt) from the report
or, for a run killed, the step it was in, and the longest silence on stderr
(the largest gap between two progress lines, and the step it came before),
and Table 1's r_angle and r_vol after v8.
"""

import argparse
import json
import os
import re
import subprocess


def gnu_time(text):
    def field(name):
        m = re.search(re.escape(name) + r": (.*)", text)
        return m.group(1).strip() if m else None
    wall = field("Elapsed (wall clock) time (h:mm:ss or m:ss)")
    secs = sum(float(p) * 60 ** i for i, p in enumerate(reversed(wall.split(":")))) if wall else None
    cpu = sum(float(field(k) or 0) for k in ("User time (seconds)", "System time (seconds)"))
    peak = field("Maximum resident set size (kbytes)")
    return secs, cpu, int(peak) / 1024 if peak else None


def silence(log):
    """(longest gap in s, the step of the line after it, the last step seen)."""
    best, step, last_t, last_step = 0.0, "-", 0.0, "-"
    for line in log.splitlines():
        m = re.match(r"vsdm map:\s+([0-9.]+) s (\S+)", line)
        if not m:
            continue
        t, s = float(m.group(1)), m.group(2)
        if t - last_t > best:
            best, step = t - last_t, s
        last_t, last_step = t, s
    return best, step, last_step, last_t


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("out")
    ap.add_argument("before")
    ap.add_argument("after")
    ap.add_argument("meshes", nargs="+")
    ap.add_argument("--timeout", type=int, default=1500)
    a = ap.parse_args()
    os.makedirs(a.out, exist_ok=True)
    print("| mesh | vsdm | wall (s) | CPU (s) | peak (MiB) | ended | v3 (s) | v7 (s) | longest silence | r_angle % | r_vol % |")
    print("|---|---|---|---|---|---|---|---|---|---|---|")
    for spec in a.meshes:
        mesh, _, labels = spec.partition(":")
        name = os.path.splitext(os.path.basename(mesh))[0]
        inner = [{"label": int(l), "shape": "auto"} for l in labels.split(",") if l]
        target = os.path.join(a.out, name + ".target.json")
        with open(target, "w") as f:
            json.dump({"outer": {"type": "sphere", "center": [0, 0, 0], "radius": 1}, "inner": inner}, f)
        for tag, tool in (("before", a.before), ("after", a.after)):
            base = os.path.join(a.out, f"{name}.{tag}")
            for ext in (".json", ".time"):
                if os.path.exists(base + ext):
                    os.remove(base + ext)
            cmd = ["timeout", str(a.timeout), "/usr/bin/time", "-v", "-o", base + ".time", tool, "map", mesh,
                   "--target", target, "-o", base + ".mesh", "--report", base + ".json"]
            p = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
            with open(base + ".log", "w") as f:
                f.write(p.stderr + p.stdout)
            wall, cpu, peak = gnu_time(open(base + ".time").read()) if os.path.exists(base + ".time") else (None, None, None)
            gap, gap_step, last_step, last_t = silence(p.stderr)
            rep = None
            if os.path.exists(base + ".json"):
                rep = json.load(open(base + ".json"))
            if rep is None:
                ended = f"killed after {a.timeout} s, in the step after {last_step} (last line at {last_t:.0f} s)"
                wall = wall or a.timeout
                if wall - last_t > gap:  # silent from the last line to the kill
                    gap, gap_step = wall - last_t, "the kill"
                v3 = v7 = "-"
                ra = rv = None
            else:
                ra = rep["table1"]["after_v8"]["r_angle_percent"]
                rv = rep["table1"]["after_v8"]["r_vol_percent"]
                ended = "certified" if rep["certified"] else f"not certified ({rep['table1']['it_after_v8']} tets left)"
                st = rep["stages"]
                v3 = ", ".join(f"{s['seconds']:.1f}" for s in st if s["name"] == "v3")
                v7 = ", ".join(f"{s['seconds']:.1f}" for s in st if s["name"] == "v7" and s["seconds"] > 0.01)
            def f(x):
                return f"{x:.0f}" if isinstance(x, (int, float)) else "-"
            def f1(x):
                return f"{x:.1f}" if isinstance(x, (int, float)) else "-"
            print(f"| {name} | {tag} | {f(wall)} | {f(cpu)} | {f(peak)} | {ended} | {v3} | {v7} | "
                  f"{gap:.0f} s, before {gap_step} | {f1(ra)} | {f1(rv)} |", flush=True)


if __name__ == "__main__":
    main()
