"""The cohort workflow (docs/cohorts.md), run as a user runs it: the worked
example of docs/cohorts.md as it is written, then the same cohort through
the Slurm profile with stand-ins for sbatch and sacct. The summary is
checked against the subjects' own reports and against `vsdm check` of the
mapped meshes, not against itself.

Run by the ctest `workflow`, or by hand:
  VSDM_BINARY=build/cli/vsdm /usr/bin/python3 -m pytest workflow/tests
"""
import csv
import json
import os
import re
import shutil
import subprocess

import pytest

ROOT = os.environ.get("VSDM_SOURCE_DIR") or os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
COLUMNS = ["subject", "certified", "IT", "r_angle", "r_vol", "e_d", "seconds", "reason"]


def tool():
    path = os.path.abspath(os.environ.get("VSDM_BINARY") or os.path.join(ROOT, "build", "cli", "vsdm"))
    if not os.access(path, os.X_OK):
        pytest.fail("the vsdm tool is needed: set VSDM_BINARY (not found: %s)" % path)
    if not shutil.which("snakemake"):
        pytest.fail("snakemake is needed (Debian: apt-get install snakemake)")
    return path


def checkout(tmp_path):
    """A folder laid out as the repository root: workflow/ and build/cli/vsdm."""
    os.symlink(os.path.join(ROOT, "workflow"), tmp_path / "workflow")
    (tmp_path / "build" / "cli").mkdir(parents=True)
    os.symlink(tool(), tmp_path / "build" / "cli" / "vsdm")
    return tmp_path


def docs_example():
    text = open(os.path.join(ROOT, "docs", "cohorts.md")).read()
    m = re.search(r"<!-- the cohort example: run by workflow/tests/test_workflow.py -->\n```sh\n(.*?)```", text, re.S)
    assert m, "docs/cohorts.md has lost its worked example"
    return m.group(1)


def summary(path):
    with open(path) as f:
        rows = list(csv.reader(f, delimiter="\t"))
    assert rows[0] == COLUMNS
    assert all(len(r) == len(COLUMNS) for r in rows)
    return {r[0]: dict(zip(COLUMNS, r)) for r in rows[1:]}


def check_cohort(out, good=("sub-01", "sub-02"), bad="sub-03"):
    """The summary of a cohort of good subjects and one that is not a
    segmentation, checked against the subjects' reports and the tool."""
    rows = summary(out / "summary.tsv")
    assert sorted(rows) == sorted([*good, bad])
    for s in good:
        r = rows[s]
        report = json.loads((out / s / "map.json").read_text())
        t = report["table1"]
        assert r["certified"] == "yes" and r["reason"] == "", r
        assert report["certified"] and report["exit_code"] == 0
        assert int(r["IT"]) == t["it_after_v8"] == 0
        assert float(r["r_angle"]) == pytest.approx(t["after_v8"]["r_angle_percent"], abs=0.006)
        assert float(r["r_vol"]) == pytest.approx(t["after_v8"]["r_vol_percent"], abs=0.006)
        assert 0 < float(r["r_angle"]) <= 100 and 0 < float(r["r_vol"]) <= 100
        e_d = [float(x) for x in r["e_d"].split(",")]
        assert e_d == pytest.approx([e["e_d"] for e in t["e_d_model_units"]], rel=1e-3) and len(e_d) == 2
        statuses = [json.loads((out / s / "status" / (n + ".json")).read_text()) for n in ("mesh-image", "prepare", "map")]
        assert float(r["seconds"]) == pytest.approx(sum(x["seconds"] for x in statuses), abs=0.06)
        # the mapped mesh, certified again by the tool, independently of the report
        c = subprocess.run([tool(), "check", str(out / s / "mapped.mesh"), "--inner", "12", "--inner", "51"],
                           capture_output=True, text=True)
        assert c.returncode == 0 and "CERTIFIED" in c.stdout
        assert (out / s / "mapped.vtu").stat().st_size > 0
    row = rows[bad]
    assert row["certified"] == "no" and row["IT"] == row["r_angle"] == row["r_vol"] == row["e_d"] == "NA"
    assert row["reason"].startswith("mesh-image: exit 4: NOT WRITTEN: the image cannot be read: ")
    assert "a label image needs whole-number labels" in row["reason"]
    # its later steps were skipped with that reason, and nothing was mapped
    skipped = json.loads((out / bad / "status" / "map.json").read_text())
    assert skipped["skipped"] and "whole-number labels" in skipped["reason"]
    assert not (out / bad / "model.mesh").exists() and not (out / bad / "ready.mesh").exists()
    assert not (out / bad / "mapped.mesh").exists() and not (out / bad / "mapped.vtu").exists()
    return rows


@pytest.fixture(scope="module")
def local_run(tmp_path_factory):
    """docs/cohorts.md's example, run as it is written."""
    root = checkout(tmp_path_factory.mktemp("cohort"))
    r = subprocess.run(["bash", "-euo", "pipefail", "-c", docs_example()], cwd=root, capture_output=True, text=True)
    assert r.returncode == 0, r.stdout + r.stderr
    return root, r.stdout


def test_the_docs_example_maps_the_good_subjects_and_gives_the_bad_ones_reason(local_run):
    root, stdout = local_run
    out = root / "cohort" / "out"
    rows = check_cohort(out)
    # sub-02 is a NIfTI-1 image placed by its sform: meshed in world mm
    image = json.loads((out / "sub-02" / "mesh-image.json").read_text())["input"]
    assert image["format"] == "NIfTI-1" and image["affine_source"].startswith("sform")
    assert image["affine"][0] == [2.5, 0, 0, -44.5] and image["affine"][2] == [0, 0, 2.5, 7.25]
    # the prepare step is vsdm prepare, its report beside the model
    for s in ("sub-01", "sub-02"):
        prepared = json.loads((out / s / "prepare.json").read_text())
        assert prepared["command"] == "prepare" and prepared["exit_code"] == 0
        assert prepared["input"]["sha256"] == json.loads((out / s / "mesh-image.json").read_text())["output"]["sha256"]
    # the example's last command prints the summary
    assert "sub-03" in stdout and "whole-number labels" in stdout
    assert rows["sub-01"]["certified"] == "yes"


def test_a_second_run_redoes_nothing(local_run):
    root, _ = local_run
    r = subprocess.run(["snakemake", "-s", "workflow/Snakefile", "--cores", "1", "-n", "--config",
                        "images=cohort/images", "out=cohort/out", "inner=12,51"], cwd=root, capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    assert "Nothing to be done" in r.stdout + r.stderr


def test_the_slurm_profile_submits_each_step_with_its_resources(local_run, tmp_path):
    """A good and the bad subject of the cohort through
    workflow/profiles/slurm, sbatch and sacct replaced by stand-ins that run
    the job scripts here (each job is a Snakemake process of its own: a few
    seconds each)."""
    root, _ = local_run
    images = root / "cohort" / "two"
    images.mkdir()
    for s in ("sub-01", "sub-03"):
        os.symlink(root / "cohort" / "images" / (s + ".inr.gz"), images / (s + ".inr.gz"))
    (images / "sub-01.json").write_text("{}\n")  # a BIDS sidecar: not a subject
    fake = tmp_path / "slurm"
    fake.mkdir()
    # CI=true: Snakemake polls the job states every second, not every ten
    env = dict(os.environ, FAKE_SLURM_DIR=str(fake), CI="true",
               PATH=os.path.join(ROOT, "workflow", "tests", "fake_slurm") + os.pathsep + os.environ["PATH"])
    r = subprocess.run(["snakemake", "-s", "workflow/Snakefile", "--profile", "workflow/profiles/slurm", "--jobs", "2",
                        "--latency-wait", "5", "--config", "images=cohort/two", "out=cohort/slurm-out", "inner=12,51"],
                       cwd=root, capture_output=True, text=True, env=env, timeout=1200)
    assert r.returncode == 0, r.stdout + r.stderr
    rows = check_cohort(root / "cohort" / "slurm-out", ["sub-01"], "sub-03")
    local = summary(root / "cohort" / "out" / "summary.tsv")
    for s in rows:
        for c in COLUMNS:
            if c != "seconds":
                assert rows[s][c] == local[s][c].replace("cohort/images", "cohort/two"), (s, c)
    submitted = (fake / "sbatch.log").read_text().splitlines()
    assert len(submitted) == 6  # three steps of two subjects; target and summary are local
    expected = {"mesh_image": ("8000M", "60"), "prepare": ("4000M", "30"), "map": ("8000M", "120")}
    for rule, (mem, time) in expected.items():
        for s in rows:
            line = [l for l in submitted if "--job-name=vsdm-%s-%s " % (rule, s) in l]
            assert len(line) == 1, (rule, s)
            assert "--mem=%s " % mem in line[0] and "--time=%s " % time in line[0] and "--cpus-per-task=1 " in line[0]
    assert len(list((root / "logs" / "slurm").glob("map-sub-01-*.log"))) == 1
