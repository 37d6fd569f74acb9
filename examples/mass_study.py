"""A parameter study in a few lines: PD-2b (the pendulum swung to rest at -90 degrees) for
several rod masses, each solve starting from the file as it is with `parameters.m` changed;
the optimal J against m and the optimal torques u(t) in one figure.

    PYTHONPATH=build/python /usr/bin/python3 examples/mass_study.py [OUT.png]

(from the repository root; default out/mass_study.png).
"""
import os
import sys

import matplotlib

matplotlib.use("Agg")  # files only, no display needed
import matplotlib.pyplot as plt  # noqa: E402

import dmoc  # noqa: E402

MASSES = [2, 5, 10, 20]


def study(masses):
    """{m: Result} of the solves of PD-2b with parameters.m = m."""
    results = {}
    for m in masses:
        r = dmoc.load("problems/pd-2b.yaml", set={"parameters.m": m}).solve(threads=1)
        if not r.converged:
            raise RuntimeError(f"m = {m}: {r.stop_reason}: {r.message}")
        results[m] = r
    return results


def plot(results, path):
    fig, (left, right) = plt.subplots(1, 2, figsize=(10, 4), constrained_layout=True)
    masses = sorted(results)
    left.plot(masses, [results[m].J for m in masses], "o-")
    left.set_xlabel("rod mass m [kg]")
    left.set_ylabel("optimal J")
    left.set_title("PD-2b: cost against mass")
    for m in masses:
        tr = results[m].trajectory
        right.plot(tr["t"], tr["u"], label=f"m = {m} kg")
    right.set_xlabel("t [s]")
    right.set_ylabel("u [N m]")
    right.set_title("optimal torque")
    right.legend()
    fig.savefig(path, dpi=100)
    plt.close(fig)


def main(argv):
    path = argv[1] if len(argv) > 1 else os.path.join("out", "mass_study.png")
    os.makedirs(os.path.dirname(os.path.abspath(path)), exist_ok=True)
    results = study(MASSES)
    for m in MASSES:
        r = results[m]
        print(f"m = {m:4g}: J = {r.J:.10g} after {r.iterations} iterations ({r.stop_reason})")
    plot(results, path)
    print(f"wrote {path}")


if __name__ == "__main__":
    main(sys.argv)
