"""The examples in examples/ run as a user runs them and produce what they say."""
import os
import subprocess
import sys
from pathlib import Path

import dmoc
from conftest import ROOT


def test_mass_study_plots_the_study(tmp_path):
    png = tmp_path / "mass_study.png"
    env = dict(os.environ, PYTHONPATH=str(Path(dmoc.__file__).resolve().parents[1]))
    done = subprocess.run([sys.executable, "examples/mass_study.py", str(png)], cwd=ROOT, env=env,
                          capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    lines = [l for l in done.stdout.splitlines() if l.startswith("m = ")]
    assert len(lines) == 4
    # The J it prints is the module's for that mass.
    j10 = dmoc.load("problems/pd-2b.yaml", set={"parameters.m": 10}).solve(threads=1).J
    assert f"m =   10: J = {j10:.10g} " in done.stdout
