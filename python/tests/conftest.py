"""Shared fixtures: the dmoc executable of this build (DMOC_EXE, set by ctest) run on the same
files as the module, from the repository root (ctest's working directory)."""
import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "build" / "python"))  # when run by hand without PYTHONPATH


def dmoc_exe():
    return os.environ.get("DMOC_EXE", str(ROOT / "build" / "apps" / "dmoc"))


def run_cli(*args):
    """dmoc ARGS from the repository root: the CompletedProcess (text)."""
    return subprocess.run([dmoc_exe(), *map(str, args)], cwd=ROOT, capture_output=True,
                          text=True)


def read_csv(path):
    """trajectory.csv as {column: [float]} (Python's float reads fmt's shortest text exactly)."""
    lines = Path(path).read_text().splitlines()
    columns = lines[0].split(",")
    rows = [[float(x) for x in line.split(",")] for line in lines[1:]]
    return {c: [row[i] for row in rows] for i, c in enumerate(columns)}


def cli_solve(tmp_path, file, *args):
    """`dmoc solve FILE --out DIR --quiet ARGS`: (summary dict, trajectory.csv path)."""
    out = tmp_path / "cli"
    done = run_cli("solve", file, "--out", out, "--quiet", *args)
    assert done.returncode == 0, done.stderr
    return json.loads((out / "summary.json").read_text()), out / "trajectory.csv"


@pytest.fixture(autouse=True)
def _from_root(monkeypatch):
    monkeypatch.chdir(ROOT)
