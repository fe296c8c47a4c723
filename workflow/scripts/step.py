#!/usr/bin/env python3
"""One step of one subject of workflow/Snakefile: runs a vsdm command and
writes a status file, whatever the command does, so that a failed subject
is a row of the summary and never stops the cohort (docs/cohorts.md).

  step.py --status S.json --step NAME [--after PREV.json] [--report R.json]
          [--mem-mb M] [--runtime MIN] [--log L] -- vsdm COMMAND ARGS...

The status is JSON: step, ok (exit 0), exit_code, seconds, reason (one
line: the tool's own message when it failed, the verdict of its --report
when it wrote one), command. With --after, the
command runs only when the previous step's status is ok; otherwise this
step is skipped with the previous reason. The command runs under the
step's limits: its address space at --mem-mb and its wall time at
--runtime minutes (less a minute for the bookkeeping), so exceeding them
is a reason in the row rather than a job the cluster kills. Only the
Python standard library is used.
"""
import argparse
import json
import os
import re
import resource
import subprocess
import sys
import tempfile
import time


def write_json(path, value):
    """Atomically: a temporary file in the same folder, then a rename."""
    folder = os.path.dirname(os.path.abspath(path))
    os.makedirs(folder, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=folder, prefix=".tmp-")
    with os.fdopen(fd, "w") as f:
        json.dump(value, f, indent=1)
        f.write("\n")
    os.replace(tmp, path)


# The tool's progress lines ("vsdm map:   12.3 s v4 ...", "vsdm mesh-image:
# [    0.4 s,   12 MB] ..."), which are not reasons.
PROGRESS = re.compile(r"^vsdm [\w-]+: +\[? *[\d.]+ s")


def reason_of(code, stdout, stderr, report):
    """The tool's message: the verdict of its report when it wrote one, else
    its last message on stderr ("vsdm COMMAND: ..."), else its last line."""
    if report and os.path.exists(report):
        try:
            with open(report) as f:
                verdict = json.load(f).get("verdict")
            if verdict:
                return "exit %d: %s" % (code, verdict)
        except (OSError, ValueError):
            pass
    named = [l.strip() for l in stderr.splitlines() if l.startswith("vsdm ") and not PROGRESS.match(l)]
    lines = [l.strip() for l in (stderr + "\n" + stdout).splitlines() if l.strip()]
    text = named[-1] if named else (lines[-1] if lines else "no output")
    return "exit %d: %s" % (code, text)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--status", required=True)
    ap.add_argument("--step", required=True)
    ap.add_argument("--after")
    ap.add_argument("--mem-mb", type=int, default=0)
    ap.add_argument("--runtime", type=float, default=0, help="minutes")
    ap.add_argument("--log")
    ap.add_argument("--report", help="the command's JSON report: its verdict is the reason of a failure")
    ap.add_argument("command", nargs=argparse.REMAINDER)
    a = ap.parse_args()
    command = a.command[1:] if a.command[:1] == ["--"] else a.command
    status = {"step": a.step, "ok": False, "exit_code": None, "seconds": 0.0, "reason": "", "command": command}

    if a.after:
        with open(a.after) as f:
            before = json.load(f)
        if not before.get("ok"):
            status["reason"] = before.get("reason", "the previous step failed")
            status["skipped"] = True
            write_json(a.status, status)
            return 0

    def limits():
        if a.mem_mb > 0:
            resource.setrlimit(resource.RLIMIT_AS, (a.mem_mb << 20, a.mem_mb << 20))

    if a.report and os.path.exists(a.report):
        os.remove(a.report)  # a report left by an earlier run is not this run's
    timeout = max(60.0, a.runtime * 60 - 60) if a.runtime > 0 else None
    t0 = time.monotonic()
    try:
        r = subprocess.run(command, capture_output=True, text=True, preexec_fn=limits, timeout=timeout)
        code, out, err = r.returncode, r.stdout, r.stderr
    except subprocess.TimeoutExpired as e:
        code, out, err = None, e.stdout or "", e.stderr or ""
        out, err = (x.decode(errors="replace") if isinstance(x, bytes) else x for x in (out, err))
    except OSError as e:
        code, out, err = None, "", str(e)
        status["reason"] = "cannot run %s: %s" % (command[0] if command else "?", e)
    status["seconds"] = round(time.monotonic() - t0, 3)
    status["exit_code"] = code
    if a.log:
        os.makedirs(os.path.dirname(os.path.abspath(a.log)), exist_ok=True)
        with open(a.log, "w") as f:
            f.write("$ %s\n%s\n--- stderr ---\n%s" % (" ".join(command), out, err))
    if code == 0:
        status["ok"] = True
    elif not status["reason"]:
        if code is None:
            status["reason"] = "time limit: still running after %.0f s (runtime %g min)" % (timeout, a.runtime)
        elif code < 0:
            status["reason"] = "killed by signal %d" % -code
        else:
            status["reason"] = reason_of(code, out, err, a.report)
            if a.mem_mb > 0 and ("bad_alloc" in err or "memory" in err.lower()):
                status["reason"] += " (memory limit %d MB)" % a.mem_mb
    write_json(a.status, status)
    return 0


if __name__ == "__main__":
    sys.exit(main())
