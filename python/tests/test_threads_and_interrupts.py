"""Solves release the GIL and run side by side in Python threads with the J they have alone;
Ctrl-C (SIGINT) and an exception in the iteration callback stop a solve at once."""
import os
import signal
import threading

import pytest

import dmoc

MASSES = (5.0, 10.0)


def solve(m, **kwargs):
    return dmoc.load("problems/pd-2b.yaml", set={"parameters.m": m}).solve(threads=1, **kwargs)


def test_two_solves_in_two_threads_at_once_give_the_j_of_one_by_one():
    alone = [solve(m).J for m in MASSES]
    # Both solves wait for each other at their first iteration: they are under way at once.
    # No timeout (no wall clock): a solve that fails before the barrier aborts it below.
    meet = threading.Barrier(len(MASSES))
    met = []

    def at_first_iteration(record):
        if record["iteration"] == 1:
            met.append(meet.wait())

    together = [None] * len(MASSES)
    errors = []

    def run(k):
        try:
            together[k] = solve(MASSES[k], callback=at_first_iteration).J
        except Exception as e:  # noqa: BLE001 - reported below
            errors.append(e)
            meet.abort()  # the other thread's wait raises instead of waiting for ever

    threads = [threading.Thread(target=run, args=(k,)) for k in range(len(MASSES))]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert not errors
    assert sorted(met) == list(range(len(MASSES)))
    assert together == alone


def test_the_same_problem_solves_in_two_threads_at_once():
    p = dmoc.load("problems/pd-2b.yaml")
    alone = p.solve(threads=1).J
    results = [None, None]
    threads = [threading.Thread(target=lambda k=k: results.__setitem__(k, p.solve(threads=1).J))
               for k in range(2)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert results == [alone, alone]


@pytest.fixture(scope="module")
def mp3b():
    return dmoc.load("problems/mp-3b.yaml")


def test_sigint_stops_a_solve_with_keyboard_interrupt(mp3b):
    """A real SIGINT, sent by the callback of iteration 2: the handler solve installs sets the
    solver's stop flag at once, so no evaluation follows, and Python's handler then raises."""
    seen = []

    def ctrl_c_at_2(record):
        seen.append(record["iteration"])
        if record["iteration"] == 2:
            os.kill(os.getpid(), signal.SIGINT)

    with pytest.raises(KeyboardInterrupt):
        mp3b.solve(threads=1, callback=ctrl_c_at_2)
    assert seen == [0, 1, 2]
    # The problem is still usable, and Python's own handler is back.
    assert mp3b.simulate().stop_reason == "SIMULATION"
    assert signal.getsignal(signal.SIGINT) is signal.default_int_handler


def test_an_exception_in_the_callback_stops_the_solve_and_is_raised(mp3b):
    seen = []

    class Stop(Exception):
        pass

    def stop_at_3(record):
        seen.append(record["iteration"])
        if record["iteration"] == 3:
            raise Stop("enough")

    with pytest.raises(Stop, match="enough"):
        mp3b.solve(threads=1, callback=stop_at_3)
    assert seen == [0, 1, 2, 3]


def test_a_keyboard_interrupt_from_another_thread_stops_promptly(mp3b):
    """SIGINT from a timer thread while the main thread is solving: the solve ends with
    KeyboardInterrupt long before its 94 iterations, within a few evaluations of the signal."""
    seen = []
    sent = []

    def record(r):
        seen.append(r["iteration"])
        if r["iteration"] == 1 and not sent:
            sent.append(True)
            threading.Thread(target=os.kill, args=(os.getpid(), signal.SIGINT)).start()

    with pytest.raises(KeyboardInterrupt):
        mp3b.solve(threads=1, callback=record)
    assert len(seen) < 30, seen
