#!/usr/bin/env python3
"""DS-1 multi-start: dmoc design problems/ds-1.yaml from several start designs on either assembly
branch (B above or below the base line O2-O4: the coupler's and rocker's first-assembly guesses
mirrored about it), each with --method ipopt; prints every run and the best maximum deviation.

Usage: scripts/ds1_multistart.py [--dmoc build/apps/dmoc] [--out out/ds1-multistart]
"""
import argparse
import itertools
import json
import os
import subprocess

ABOVE = {"coupler": "[3.805300, -11.287668, 1.405677]", "rocker": "[7.395761, -10.774638, 2.019769]"}
# Mirrored about y = b6 = -16.18 (the base line of the start design, b4 = 0).
BELOW = {"coupler": "[3.805300, -21.072332, -1.405677]", "rocker": "[7.395761, -21.585362, -2.019769]"}


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--dmoc", default="build/apps/dmoc")
    ap.add_argument("--out", default="out/ds1-multistart")
    ap.add_argument("--method", default="ipopt")
    args = ap.parse_args()
    best = None
    starts = itertools.product([("above", ABOVE), ("below", BELOW)], [5, 12], [0.5, 1.5, 2.5])
    for (branch, guess), b7, b8 in starts:
        name = f"{branch}_b7_{b7}_b8_{b8}"
        out = os.path.join(args.out, name)
        cmd = [args.dmoc, "design", "problems/ds-1.yaml", "--quiet", "--method", args.method,
               "--out", out, "--set", f"design.variables.b7.start={b7}",
               "--set", f"design.variables.b8.start={b8}"]
        for body, g in guess.items():
            cmd += ["--set", f"design.bodies.{body}.guess={g}"]
        r = subprocess.run(cmd, capture_output=True, text=True)
        if r.returncode != 0 or not os.path.exists(os.path.join(out, "summary.json")):
            print(f"{name:28s} exit {r.returncode}: {r.stderr.strip()}")
            continue
        s = json.load(open(os.path.join(out, "summary.json")))
        print(f"{name:28s} max deviation {s['cost']:.5e}  ({s['stop_reason']})")
        if s["converged"] and (best is None or s["cost"] < best[1]):
            best = (name, s["cost"], s["design"])
    if best:
        print(f"best: {best[0]}: max deviation {best[1]:.5e}")
        print("  " + " ".join(f"{k}={v:.6g}" for k, v in best[2].items()))


if __name__ == "__main__":
    main()
