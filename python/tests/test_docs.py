"""docs/python.md's worked example, run as it is written, in an empty folder."""
import os
import re
import subprocess
import sys

import meshio

import vsdm

from conftest import ROOT, tool


def example_blocks():
    text = open(os.path.join(ROOT, "docs", "python.md")).read()
    m = re.search(r"<!-- the Python example: run by python/tests/test_docs.py -->\n```sh\n(.*?)```\s*```python\n(.*?)```",
                  text, re.S)
    assert m, "docs/python.md has lost its worked example"
    return m.group(1), m.group(2)


def test_the_worked_example_of_docs_python_md_runs(tmp_path):
    shell, python = example_blocks()
    (tmp_path / "build" / "cli").mkdir(parents=True)
    os.symlink(tool(), tmp_path / "build" / "cli" / "vsdm")
    r = subprocess.run(["bash", "-euo", "pipefail", "-c", shell], cwd=tmp_path, capture_output=True, text=True)
    assert r.returncode == 0, r.stdout + r.stderr
    env = dict(os.environ, PYTHONPATH=os.path.dirname(os.path.abspath(vsdm.__file__)))
    r = subprocess.run([sys.executable, "-c", python], cwd=tmp_path, capture_output=True, text=True, env=env)
    assert r.returncode == 0, r.stdout + r.stderr
    out = r.stdout
    assert "CERTIFIED: all" in out and "Table 1: IT 0," in out
    assert "0 flat, 0 inverted" in out
    # Every tet of the mirrored copy is reordered: as many as the phantom has.
    tets = re.search(r"vertices, (\d+) tets, labels", out)
    assert tets and "MAPPABLE: " in out and "%s tets reordered" % tets.group(1) in out
    assert "refused: the target dict" in out and "cube" in out
    m = meshio.read(str(tmp_path / "mapped.vtu"))
    assert "e_vol" in m.cell_data
