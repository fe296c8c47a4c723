#!/usr/bin/env python3
"""The quality floors of issue 13 on every certified map of a corpus run.

    python3 bench/corpus/quality_table.py OUT

OUT is a folder written by run_corpus.sh (OUT/manifest.tsv, OUT/reports/).
Reads the quality section of each map report (the output read back, against
the prepared model: docs/quality.md) and prints a Markdown table to stdout:
the smallest volume share and how many tets are below 1/100, the smallest
mean ratio beside the model's, the smallest area share of a mapped surface
triangle, whether the float32 copy certifies, whether every floor is met,
and r_angle / r_vol after v8 and after v9. Standard library only.
"""
import json
import os
import sys


def main(argv):
    if len(argv) != 2:
        sys.stderr.write("usage: python3 bench/corpus/quality_table.py OUT\n")
        return 2
    out = argv[1]
    manifest = os.path.join(out, "manifest.tsv")
    if not os.path.exists(manifest):
        sys.stderr.write("quality_table: %s not found (is %s a run_corpus.sh folder?)\n" % (manifest, out))
        return 2
    names = [line.split("\t")[0] for line in open(manifest) if line.strip()]
    print("| mesh | tets | min volume share (below 0.01) | min mean ratio (model) | min area share "
          "| float32 certifies | all floors | r_angle / r_vol after v8 -> after v9 |")
    print("|---|---|---|---|---|---|---|---|")
    certified = met = 0
    for name in names:
        path = os.path.join(out, "reports", name + ".map.json")
        if not os.path.exists(path):
            continue
        r = json.load(open(path))
        if not r.get("certified"):
            continue
        certified += 1
        q, t = r["quality"], r["table1"]
        floors, share = q["floors"], q["volume_share_ratio"]
        below = sum(b["count"] for b in share["below"] if b["threshold"] == 0.01)
        area = min((s["area_share_ratio"]["min"] for s in q["surfaces"]), default=float("nan"))
        ok = all(floors[k] for k in ("volume_share_met", "area_share_met", "mean_ratio_met", "float32_certifies"))
        met += ok
        print("| %s | %s | %.3g (%d) | %.3g (%.3g) | %.3g | %s | %s | %.1f / %.1f -> %.1f / %.1f |" % (
            name, format(q["mapped"]["mean_ratio"]["count"], ","), share["min"], below,
            q["mapped"]["mean_ratio"]["min"], q["model_mean_ratio"]["min"], area,
            "yes" if floors["float32_certifies"] else "no", "yes" if ok else "NO",
            t["after_v8"]["r_angle_percent"], t["after_v8"]["r_vol_percent"],
            t["final"]["r_angle_percent"], t["final"]["r_vol_percent"]))
    print()
    print("%d certified maps; %d meet every floor of issue 13." % (certified, met))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
