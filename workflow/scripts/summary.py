#!/usr/bin/env python3
"""The summary of a cohort (docs/cohorts.md): one row per subject, from the
status files of workflow/scripts/step.py and the reports of vsdm map.

  summary.py OUT SUMMARY.tsv SUBJECT...

Columns (tab-separated, a header line first):
  subject    the image's file name without its extension
  certified  yes: vsdm map certified the mapped mesh it wrote; no otherwise
  IT         inverted and degenerate tets after v8 (the paper's Table 1)
  r_angle    Table 1's r_angle after v8, in percent
  r_vol      Table 1's r_vol after v8, in percent
  e_d        Table 1's e_d per structure, in the model's units (mm for
             mesh-image models), comma-separated in the order of `inner`
  seconds    wall time of the subject's three steps
  reason     empty when certified; else the step that failed and the tool's
             message (or the map's verdict)
A subject whose map did not run has NA in IT, r_angle, r_vol and e_d.
Only the Python standard library is used.
"""
import json
import os
import sys
import tempfile

STEPS = ("mesh-image", "prepare", "map")
COLUMNS = ("subject", "certified", "IT", "r_angle", "r_vol", "e_d", "seconds", "reason")


def load(path):
    try:
        with open(path) as f:
            return json.load(f)
    except (OSError, ValueError):
        return None


def one_line(text):
    return " ".join(str(text).split())


def row(out, subject):
    folder = os.path.join(out, subject)
    statuses = [(s, load(os.path.join(folder, "status", s + ".json"))) for s in STEPS]
    seconds = sum((st or {}).get("seconds") or 0 for _, st in statuses)
    r = {"subject": subject, "certified": "no", "IT": "NA", "r_angle": "NA", "r_vol": "NA", "e_d": "NA",
         "seconds": "%.1f" % seconds, "reason": ""}
    failed = next(((s, st) for s, st in statuses if not (st and st.get("ok"))), None)
    report = load(os.path.join(folder, "map.json")) if statuses[-1][1] and not statuses[-1][1].get("skipped") else None
    if report and "table1" in report:
        t = report["table1"]
        r["IT"] = str(t["it_after_v8"])
        r["r_angle"] = "%.2f" % t["after_v8"]["r_angle_percent"]
        r["r_vol"] = "%.2f" % t["after_v8"]["r_vol_percent"]
        r["e_d"] = ",".join("%.4g" % e["e_d"] for e in t["e_d_model_units"]) or "NA"
        r["certified"] = "yes" if report.get("certified") and report.get("exit_code") == 0 else "no"
    if r["certified"] == "no":
        if failed is None:
            r["reason"] = "map: " + one_line(report.get("verdict", "not certified") if report else "no report")
        else:
            name, st = failed
            # a skipped step carries the reason of the step that failed
            origin = next((s for s, x in statuses if x and not x.get("ok") and not x.get("skipped")), name)
            r["reason"] = origin + ": " + one_line((st or {}).get("reason") or "no status (the job did not finish)")
    return r


def main(argv):
    if len(argv) < 3:
        sys.stderr.write(__doc__)
        return 2
    out, path, subjects = argv[1], argv[2], argv[3:]
    lines = ["\t".join(COLUMNS)]
    for s in subjects:
        r = row(out, s)
        lines.append("\t".join(one_line(r[c]).replace("\t", " ") for c in COLUMNS))
    folder = os.path.dirname(os.path.abspath(path))
    fd, tmp = tempfile.mkstemp(dir=folder, prefix=".tmp-")
    with os.fdopen(fd, "w") as f:
        f.write("\n".join(lines) + "\n")
    os.replace(tmp, path)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
