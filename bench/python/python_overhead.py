"""Python overhead per solve against `dmoc solve` (docs/python.md §6).

    PYTHONPATH=build/python /usr/bin/python3 bench/python/python_overhead.py [--rounds N]

from the repository root, after a Release build. Interleaves, N rounds (default 15) after one
warm-up round each:
  cli     `dmoc solve FILE --quiet --threads 1 --out DIR` as a process (wall time), and the
          solve's own time inside it (summary.json wall_seconds: SolveLoaded's clock);
  python  dmoc.load(FILE), p.solve(threads=1) (wall time around the call, and the same
          SolveLoaded clock, Result.wall_seconds), then the results read (trajectory, summary,
          history) and Result.write(DIR).
The overhead of the module per solve is p.solve()'s wall time minus the C++ solve's own time
inside it (the worker thread, the GIL, the Result), taken per round; the table gives medians
and the ratio to the solve. Two solves in two Python threads against one after the other show
that the GIL is released (ideal ratio 0.5 on two idle cores). Writes
bench/results/python-overhead.{json,md}. A benchmark: it compares, it never fails.
"""
import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile
import threading
import time

import dmoc

FILE = "problems/pd-2b.yaml"
DMOC = os.environ.get("DMOC_EXE", "build/apps/dmoc")


def cli_round(out):
    t0 = time.perf_counter()
    subprocess.run([DMOC, "solve", FILE, "--quiet", "--threads", "1", "--out", out], check=True,
                   stdout=subprocess.DEVNULL)
    wall = time.perf_counter() - t0
    with open(os.path.join(out, "summary.json")) as f:
        summary = json.load(f)
    return {"process": wall, "solve": summary["wall_seconds"], "J": summary["J"]}


def python_round(out):
    t0 = time.perf_counter()
    p = dmoc.load(FILE)
    t1 = time.perf_counter()
    r = p.solve(threads=1)
    t2 = time.perf_counter()
    r.trajectory, r.summary, r.history
    t3 = time.perf_counter()
    r.write(out)
    t4 = time.perf_counter()
    return {"load": t1 - t0, "call": t2 - t1, "solve": r.wall_seconds, "overhead": t2 - t1 - r.wall_seconds,
            "results": t3 - t2, "write": t4 - t3, "total": t4 - t0, "J": r.J}


def threads_round(masses):
    problems = [dmoc.load(FILE, set={"parameters.m": m}) for m in masses]
    t0 = time.perf_counter()
    alone = [p.solve(threads=1).J for p in problems]
    t1 = time.perf_counter()
    together = [None] * len(problems)
    workers = [threading.Thread(target=lambda k=k: together.__setitem__(k, problems[k].solve(threads=1).J))
               for k in range(len(problems))]
    for w in workers:
        w.start()
    for w in workers:
        w.join()
    t2 = time.perf_counter()
    return {"one_by_one": t1 - t0, "two_threads": t2 - t1, "same_J": alone == together}


def median(rows, key):
    return statistics.median(row[key] for row in rows)


def markdown(result):
    cli, py, th = result["cli"], result["python"], result["threads"]
    solve = median(py, "solve")
    lines = [
        "# Python overhead per solve (bench/python/python_overhead.py)",
        "",
        f"PD-2b (`{FILE}`), {result['rounds']} interleaved rounds after a warm-up, medians; "
        f"load average {result['load_before']:.2f} before, {result['load_after']:.2f} after; "
        f"{result['cores']} cores.",
        "",
        "| quantity | seconds | / solve |",
        "|---|---|---|",
        f"| solve in C++ (SolveLoaded's clock), Python | {solve:.4f} | 1 |",
        f"| solve in C++ (SolveLoaded's clock), `dmoc solve` | {median(cli, 'solve'):.4f} | "
        f"{median(cli, 'solve') / solve:.3f} |",
        f"| **`p.solve()` overhead** (call wall - C++ solve, per round) | "
        f"{median(py, 'overhead'):.5f} | **{median(py, 'overhead') / solve:.2%}** |",
        f"| `dmoc.load()` | {median(py, 'load'):.4f} | {median(py, 'load') / solve:.2%} |",
        f"| reading `trajectory`, `summary`, `history` | {median(py, 'results'):.5f} | "
        f"{median(py, 'results') / solve:.2%} |",
        f"| `Result.write()` (trajectory.csv, summary.json) | {median(py, 'write'):.4f} | "
        f"{median(py, 'write') / solve:.2%} |",
        f"| Python load + solve + results + write | {median(py, 'total'):.4f} | "
        f"{median(py, 'total') / solve:.3f} |",
        f"| `dmoc solve` process (start, load, solve, write) | {median(cli, 'process'):.4f} | "
        f"{median(cli, 'process') / solve:.3f} |",
        "",
        f"Same J in every round, CLI and Python: {result['same_J']}.",
        "",
        "Two PD-2b solves (m = 5, 10) in two Python threads against one after the other "
        f"(median of {len(th)}): {median(th, 'two_threads'):.3f} s against "
        f"{median(th, 'one_by_one'):.3f} s, ratio "
        f"{median(th, 'two_threads') / median(th, 'one_by_one'):.2f} (ideal 0.50 on 2 idle "
        f"cores; 1.00 if the GIL were held); same J: {all(r['same_J'] for r in th)}.",
    ]
    return "\n".join(lines) + "\n"


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--rounds", type=int, default=15)
    parser.add_argument("--out", default="bench/results/python-overhead")
    args = parser.parse_args()
    load_before = os.getloadavg()[0]
    cli, py, th = [], [], []
    with tempfile.TemporaryDirectory() as tmp:
        cli_round(os.path.join(tmp, "cli"))
        python_round(os.path.join(tmp, "py"))
        for _ in range(args.rounds):
            cli.append(cli_round(os.path.join(tmp, "cli")))
            py.append(python_round(os.path.join(tmp, "py")))
        for _ in range(5):
            th.append(threads_round([5.0, 10.0]))
    result = {"file": FILE, "rounds": args.rounds, "cores": os.cpu_count(),
              "load_before": load_before, "load_after": os.getloadavg()[0],
              "same_J": len({r["J"] for r in cli + py}) == 1, "cli": cli, "python": py,
              "threads": th}
    with open(args.out + ".json", "w") as f:
        json.dump(result, f, indent=1)
    text = markdown(result)
    with open(args.out + ".md", "w") as f:
        f.write(text)
    sys.stdout.write(text)


if __name__ == "__main__":
    main()
