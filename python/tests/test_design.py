"""Design files from Python: dmoc.load gives a DesignProblem whose solve is `dmoc design`'s,
digit for digit (summary.json but the wall time, analyses.csv byte for byte)."""
import json

import numpy as np
import pytest

import dmoc
from conftest import run_cli

FILE = "problems/ds-1.yaml"


def test_design_solve_is_the_command_lines_design(tmp_path):
    out = tmp_path / "cli"
    done = run_cli("design", FILE, "--out", out, "--quiet")
    assert done.returncode == 0, done.stderr
    cli = json.loads((out / "summary.json").read_text())
    d = dmoc.load(FILE)
    assert isinstance(d, dmoc.DesignProblem) and d.variables == list(cli["design"])
    r = d.solve()
    assert r.converged and r.stop_reason == cli["stop_reason"]
    assert r.cost == cli["cost"]
    assert r.design == cli["design"]
    strip = lambda s: {k: v for k, v in s.items() if k != "wall_seconds"}  # noqa: E731
    assert strip(r.summary) == strip(cli)
    files = r.write(str(tmp_path / "py"))
    assert files == [str(tmp_path / "py" / "summary.json"), str(tmp_path / "py" / "analyses.csv")]
    assert (tmp_path / "py" / "analyses.csv").read_bytes() == (out / "analyses.csv").read_bytes()
    header = (out / "analyses.csv").read_text().splitlines()[0].split(",")
    assert list(r.analyses) == header
    assert r.analyses["alpha"].shape == (len((out / "analyses.csv").read_text().splitlines()) - 1,)
    assert np.all(np.diff(r.analyses["alpha"]) > 0)


def test_design_check_and_errors():
    done = run_cli("check", FILE)
    assert done.returncode == 0, done.stderr
    assert dmoc.load(FILE).check() == done.stdout
    with pytest.raises(dmoc.InputError) as e:
        dmoc.load(FILE).solve(method="newton")
    assert str(e.value) == "--method newton: expected gradient_projection or ipopt"
    message = run_cli("design", FILE, "--method", "newton").stderr.strip().removeprefix("error: ")
    assert str(e.value) == message
