"""Errors: the command line's message, its culprit as attributes, and the two kinds kept apart
(InputError = exit code 2, NumericalError = exit code 1)."""
import pytest

import dmoc
from conftest import run_cli


def cli_error(*args):
    """The command line's error line without 'error: ', and its exit code."""
    done = run_cli(*args)
    return done.stderr.strip().splitlines()[-1].removeprefix("error: "), done.returncode


def test_a_missing_file_is_an_input_error_with_the_command_lines_message(tmp_path):
    missing = str(tmp_path / "missing.yaml")
    message, code = cli_error("check", missing)
    assert code == 2
    with pytest.raises(dmoc.InputError) as e:
        dmoc.load(missing)
    assert str(e.value) == message
    assert e.value.file == missing
    assert isinstance(e.value, ValueError) and isinstance(e.value, dmoc.Error)


def test_a_misspelt_set_path_is_the_command_lines_error():
    message, code = cli_error("check", "problems/pd-2b.yaml", "--set", "parameters.mm=5")
    assert code == 2 and "did you mean 'm'" in message
    with pytest.raises(dmoc.InputError) as e:
        dmoc.load("problems/pd-2b.yaml", set={"parameters.mm": 5})
    assert str(e.value) == message
    assert e.value.file == "problems/pd-2b.yaml"
    assert e.value.field == "--set parameters.mm=5"


def test_a_bad_value_names_its_path():
    message, code = cli_error("check", "problems/pd-2b.yaml", "--set", "bodies.rod.mass=-1")
    assert code == 2
    with pytest.raises(dmoc.InputError) as e:
        dmoc.load("problems/pd-2b.yaml", set={"bodies.rod.mass": -1})
    assert str(e.value) == message == \
        "problems/pd-2b.yaml: bodies.rod.mass: must be positive, got -1"
    assert (e.value.file, e.value.field, e.value.problem) == \
        ("problems/pd-2b.yaml", "bodies.rod.mass", "must be positive, got -1")


def test_a_bad_file_is_refused_like_the_command_line(tmp_path):
    bad = tmp_path / "bad.yaml"
    bad.write_text(open("problems/pd-2b.yaml").read().replace("tf: 1", "tf: -1"))
    message, code = cli_error("check", str(bad))
    assert code == 2
    with pytest.raises(dmoc.InputError) as e:
        dmoc.load(str(bad))
    assert str(e.value) == message


def test_arguments_are_checked():
    p = dmoc.load("problems/pd-2b.yaml")
    with pytest.raises(dmoc.InputError, match="threads: must be at least 1, got 0"):
        p.solve(threads=0)
    with pytest.raises(dmoc.InputError, match="init: 3 control coefficients, the problem has"):
        p.solve(init=[1.0, 2.0, 3.0])
    with pytest.raises(dmoc.InputError, match="controls: 2 control coefficients"):
        p.simulate(controls=[1.0, 2.0])


def test_non_convergence_is_a_result_or_on_request_a_numerical_error(tmp_path):
    p = dmoc.load("problems/pd-2b.yaml", set={"solver.max_iterations": 1})
    r = p.solve(threads=1)
    assert not r.converged and r.stop_reason == "NO_CONVERGENCE"
    with pytest.raises(dmoc.NumericalError) as e:
        p.solve(threads=1, require_convergence=True)
    assert not isinstance(e.value, dmoc.InputError)
    assert e.value.stop_reason == "NO_CONVERGENCE"
    assert e.value.result.J == r.J
    assert str(e.value).startswith("problems/pd-2b.yaml: the optimiser did not converge")
    # The command line: exit code 1 for the same run, with the same message.
    message, code = cli_error("solve", "problems/pd-2b.yaml", "--set", "solver.max_iterations=1",
                              "--quiet", "--out", tmp_path / "cli")
    assert code == 1 and message == str(e.value)
