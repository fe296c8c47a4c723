"""docs/pictures/make_pictures.py, the one command that makes the pictures of
README.md: it runs the tool's demo, draws three PNGs under 300 KB, the same
bytes as those committed (the demo and the drawing are deterministic), and
draws nothing from a demo that did not certify."""
import json
import os
import shutil
import subprocess
import sys

from PIL import Image

import vsdm
from conftest import ROOT, tool

SCRIPT = os.path.join(ROOT, "docs", "pictures", "make_pictures.py")
PICTURES = ("sections_labels.png", "sections_quality.png", "distortion_histograms.png")


def run(*args):
    env = dict(os.environ, PYTHONPATH=os.path.dirname(os.path.abspath(vsdm.__file__)))
    return subprocess.run([sys.executable, SCRIPT, "--vsdm", tool(), *map(str, args)], capture_output=True, text=True,
                          env=env)


def test_the_pictures_are_made_by_one_command_and_are_the_committed_ones(tmp_path):
    demo = tmp_path / "demo"
    r = run("--out", tmp_path, "--demo", demo)
    assert r.returncode == 0, r.stdout + r.stderr
    assert json.loads((demo / "report.json").read_text())["certified"]
    for name in PICTURES:
        made = tmp_path / name
        assert 10_000 < made.stat().st_size < 300_000, name
        w, h = Image.open(made).size
        assert w >= 900 and h >= 400, (name, w, h)
        committed = os.path.join(ROOT, "docs", "pictures", name)
        assert made.read_bytes() == open(committed, "rb").read(), (
            "%s differs from the committed picture: run the command of docs/pictures/README.md" % name)


def test_nothing_is_drawn_from_a_map_that_did_not_certify(tmp_path):
    demo = tmp_path / "demo"
    demo.mkdir()
    (demo / "report.json").write_text(json.dumps({"certified": False}))
    r = run("--out", tmp_path, "--demo", demo)
    assert r.returncode == 1 and "not certified: nothing drawn" in r.stderr
    assert not any((tmp_path / p).exists() for p in PICTURES)
