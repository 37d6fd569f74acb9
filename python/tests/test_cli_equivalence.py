"""The module gives the command line's results digit for digit: J, summary.json (all but the
wall time), trajectory.csv's values, and the files Result.write produces, byte for byte."""
import json
import os

import numpy as np
import pytest

import dmoc
from conftest import cli_solve, read_csv, run_cli

# Measured, so it differs between any two runs.
VOLATILE = {"wall_seconds"}


def without_volatile(summary):
    return {k: v for k, v in summary.items() if k not in VOLATILE}


def assert_same_as_cli(r, cli_summary, cli_csv, tmp_path):
    assert r.J == cli_summary["J"]
    assert r.J_running == cli_summary["J_running"]
    assert r.J_terminal == cli_summary["J_terminal"]
    assert r.converged == cli_summary["converged"]
    assert r.stop_reason == cli_summary["stop_reason"]
    assert r.iterations == cli_summary["iterations"]
    assert without_volatile(r.summary) == without_volatile(cli_summary)
    csv = read_csv(cli_csv)
    assert list(r.trajectory) == list(csv) == r.columns
    for column, values in csv.items():
        np.testing.assert_array_equal(r.trajectory[column], np.array(values), err_msg=column)
    written = r.write(str(tmp_path / "py"))
    assert written == [str(tmp_path / "py" / "trajectory.csv"), str(tmp_path / "py" / "summary.json")]
    assert (tmp_path / "py" / "trajectory.csv").read_bytes() == cli_csv.read_bytes()


@pytest.mark.parametrize("file", ["problems/pd-2b.yaml", "problems/mp-3b.yaml"])
def test_solve_is_the_command_lines_solve(file, tmp_path):
    cli_summary, cli_csv = cli_solve(tmp_path, file, "--threads", "1")
    r = dmoc.load(file).solve(threads=1)
    assert r.converged
    assert_same_as_cli(r, cli_summary, cli_csv, tmp_path)
    assert np.array_equal(r.controls, np.array(cli_summary["control"]["coefficients"]))
    # The iteration history: iteration 0 is the initial point, the last the final iterate.
    h = r.history
    assert list(h["iteration"]) == list(range(r.iterations + 1))
    assert h["cost"].shape == h["relative_gradient_norm"].shape == (r.iterations + 1,)
    assert h["cost"][-1] < h["cost"][0]
    assert h["relative_gradient_norm"][-1] <= r.summary["solver"]["gradient_tolerance"] or \
        "cost change" in r.message


def test_overrides_are_the_command_lines_set(tmp_path):
    cli_summary, cli_csv = cli_solve(tmp_path, "problems/pd-2b.yaml", "--threads", "1",
                                     "--set", "parameters.m=5", "--set", "control.intervals=40")
    p = dmoc.load("problems/pd-2b.yaml", set={"parameters.m": 5, "control.intervals": 40})
    assert p.overrides == ["parameters.m=5", "control.intervals=40"]
    assert_same_as_cli(p.solve(threads=1), cli_summary, cli_csv, tmp_path)
    # The list form is the same.
    q = dmoc.load("problems/pd-2b.yaml", set=["parameters.m=5", "control.intervals=40"])
    assert q.solve(threads=1).J == cli_summary["J"]


def test_simulate_replays_the_solve_and_matches_the_command_line(tmp_path):
    p = dmoc.load("problems/pd-2b.yaml")
    r = p.solve(threads=1)
    # The exact control of the solve reports the solve's J to the last digit (README).
    s = p.simulate(controls=r)
    assert s.stop_reason == "SIMULATION" and s.J == r.J
    assert p.simulate(controls=r.controls).J == r.J
    # The initial guess, and a solve's summary.json as --controls, against the command line.
    r.write(str(tmp_path / "solve"))
    for controls, args in [(None, []), (str(tmp_path / "solve" / "summary.json"),
                                        ["--controls", tmp_path / "solve" / "summary.json"])]:
        out = tmp_path / "sim"
        done = run_cli("simulate", "problems/pd-2b.yaml", "--out", out, *args)
        assert done.returncode == 0, done.stderr
        cli = json.loads((out / "summary.json").read_text())
        s = p.simulate(controls=controls)
        assert s.J == cli["J"]
        assert without_volatile(s.summary)["J"] == cli["J"]
        s.write(str(tmp_path / "pysim"))
        assert (tmp_path / "pysim" / "trajectory.csv").read_bytes() == \
            (out / "trajectory.csv").read_bytes()


def test_reference_is_the_command_lines_reference(tmp_path):
    out = tmp_path / "ref"
    done = run_cli("reference", "problems/pd-2b.yaml", "--out", out, "--quiet")
    assert done.returncode == 0, done.stderr
    cli = json.loads((out / "summary.json").read_text())
    r = dmoc.load("problems/pd-2b.yaml").reference()
    assert r.command == "reference" and r.controls is None
    assert r.J == cli["J"]
    r.write(str(tmp_path / "py"))
    assert (tmp_path / "py" / "trajectory.csv").read_bytes() == (out / "trajectory.csv").read_bytes()


def test_check_prints_the_command_lines_report():
    done = run_cli("check", "problems/pd-2b.yaml")
    assert done.returncode == 0, done.stderr
    assert dmoc.load("problems/pd-2b.yaml").check() == done.stdout


def test_batch_runs_the_command_lines_batch(tmp_path):
    manifest = tmp_path / "study.txt"
    file = os.path.abspath("problems/pd-2b.yaml")
    manifest.write_text("".join(f"{file} --set parameters.m={m}\n" for m in (5, 10)))
    rows = dmoc.batch(str(manifest), jobs=2, out=str(tmp_path / "batch"))
    assert [row["status"] for row in rows] == ["ok", "ok"]
    for row, m in zip(rows, (5, 10)):
        solo = dmoc.load("problems/pd-2b.yaml", set={"parameters.m": m}).solve(threads=1)
        assert float(row["J"]) == solo.J  # results.csv writes the shortest exact text
    # A re-run skips the finished jobs and lists the same rows.
    assert dmoc.batch(str(manifest), jobs=1, out=str(tmp_path / "batch")) == rows
    # Two shards run the two jobs between them, with the same J.
    shards = [dmoc.batch(str(manifest), out=str(tmp_path / f"shard{i}"), shard=f"{i}/2")
              for i in range(2)]
    by_job = {row["job"]: row["J"] for shard in shards for row in shard}
    assert by_job == {row["job"]: row["J"] for row in rows}
