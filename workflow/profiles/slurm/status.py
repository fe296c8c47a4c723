#!/usr/bin/env python3
"""Snakemake's --cluster-status for Slurm: prints running, success or
failed for a job id (sbatch --parsable prints "ID" or "ID;CLUSTER"), as
sacct reports the job. Only the Python standard library is used."""
import subprocess
import sys
import time

RUNNING = {"PENDING", "CONFIGURING", "COMPLETING", "RUNNING", "SUSPENDED", "REQUEUED", "RESIZING", "STAGE_OUT"}


def state(job):
    """The job's state, as sacct gives it (the allocation's line), or ''."""
    out = subprocess.run(["sacct", "-j", job, "-X", "-n", "-P", "-o", "State"], capture_output=True, text=True)
    lines = [l.strip() for l in out.stdout.splitlines() if l.strip()]
    return lines[0].split()[0] if lines else ""


def main(argv):
    job = argv[1].split(";")[0]
    s = ""
    for attempt in range(5):  # sacct may not know a job that just started
        s = state(job)
        if s:
            break
        time.sleep(2 * (attempt + 1))
    if not s or s in RUNNING:
        print("running")
    elif s == "COMPLETED":
        print("success")
    else:
        print("failed")  # FAILED, TIMEOUT, OUT_OF_MEMORY, CANCELLED, NODE_FAIL, PREEMPTED, BOOT_FAIL, DEADLINE
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
