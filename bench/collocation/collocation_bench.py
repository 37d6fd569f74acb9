#!/usr/bin/env python3
"""The lifted transcription's benchmark (issue 16 "Performance"), side by side in one run.

Section 1 (SM-1c, PD-2b, MP-3b): time to 1e-6 relative in J, re-simulated with IDAS, of
  - collocation: `solver.transcription=collocation` on the smallest control grid of a ladder
    whose re-simulated J is within 1e-6 of J* (one mesh interval per control interval,
    integrator rtol 1e-7 / atol 1e-9 for the re-simulation, as the shooting row);
  - shooting: L-BFGS at the bench's J-to-1e-6 settings (bench_driver.cc kJAccuracySettings);
  - the Radau baseline (minimal coordinates, control at the collocation points, exact
    Hessian): the smallest N of its ladder at which the NLP's and the re-simulated J are
    within 1e-6 of J* (the rule of dmoc_bench's section 2b).
  dmoc's times are whole solves (`dmoc_bench --case solve`: set-up, IPOPT, the final forward
  and backward solve of the outputs), IPOPT's part beside them; the baseline's is its
  OptimizeTNLP alone. Medians of 5 runs after a warm-up, wall and process CPU.
Section 2 (CH-N): `dmoc solve` with collocation and mesh refinement to 1e-7 from u = 0 and
  from two other constant starts (u = 1, u = -1; CH-32 and larger from u = 0 only, for the
  run's length), one run each: wall and CPU time, peak RSS,
  IPOPT iterations, the re-simulated J; for each CH-N the shooting path started from the
  collocation solution (`--init`, L-BFGS, its time limit) to see whether it stays there; the
  log-log slope of IPOPT's CPU time per iteration against N.

Usage: bench/collocation/collocation_bench.py BUILD_DIR [--chains 2 4 8 16 32 64]
         [--chain-limit SECONDS] [--out bench/results/collocation]
Writes OUT.json and OUT.md. Compare numbers within one run (the machine is shared).
"""
import argparse
import json
import math
import os
import subprocess
import sys
import tempfile
import time

J_STAR = {"sm-1c": 4.13084249758, "pd-2b": 4909.73876136, "mp-3b": 92.1475703132}
TARGET = 1e-6
COLLOCATION_LADDER = [5, 10, 15, 20, 30, 40, 60]
RADAU_LADDER = [5, 10, 15, 20, 25, 30, 40, 60, 80]
J_ACCURACY = ["solver.gradient_tolerance=1e-5", "solver.integrator.rtol=1e-7",
              "solver.integrator.atol=1e-9"]
RESIM = ["solver.integrator.rtol=1e-7", "solver.integrator.atol=1e-9"]
SHOOTING_EXTRA = {"pd-2b": ["solver.mesh_continuation_intervals=0"]}


def run_case(bench, src, kind, problem, intervals, sets, work, reps=5, timeout=600):
    result = os.path.join(work, "case.json")
    if os.path.exists(result):
        os.remove(result)
    argv = [bench, "--case", kind, "--problem", problem, "--intervals", str(intervals),
            "--source-dir", src, "--repetitions", str(reps), "--warmup", "1",
            "--budget", "20", "--result", result]
    if kind == "solve":
        argv += ["--method", "lbfgs", "--time-limit", "120"]
    for s in sets:
        argv += ["--set", s]
    try:
        subprocess.run(argv, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                       timeout=timeout, check=False)
        with open(result) as f:
            return json.load(f)
    except (subprocess.TimeoutExpired, OSError, ValueError) as e:
        return {"ok": False, "error": str(e)}


def rel(j, p):
    return (j - J_STAR[p]) / J_STAR[p] if j is not None else float("nan")


def small_problems(bench, src, work):
    rows = {}
    for p in ["sm-1c", "pd-2b", "mp-3b"]:
        row = {"collocation_ladder": [], "radau_ladder": []}
        for n in COLLOCATION_LADDER:
            j = run_case(bench, src, "solve", p, n, ["solver.transcription=collocation"] + RESIM, work)
            entry = {"N": n, "ok": j.get("ok", False), "J": j.get("J"),
                     "err": rel(j.get("J"), p) if j.get("ok") else None,
                     "iterations": j.get("iterations"),
                     "seconds": j.get("solve_seconds", {}).get("median"),
                     "cpu_seconds": j.get("solve_seconds", {}).get("cpu_median"),
                     "collocation": j.get("collocation")}
            row["collocation_ladder"].append(entry)
            print(f"collocation {p} N={n}: err {entry['err']}, {entry['seconds']} s", file=sys.stderr)
            if entry["ok"] and abs(entry["err"]) <= TARGET:
                row["collocation"] = entry
                break
        sets = ["control.intervals=20"] + J_ACCURACY + SHOOTING_EXTRA.get(p, [])
        j = run_case(bench, src, "solve", p, 20, sets, work)
        row["shooting"] = {"N": 20, "ok": j.get("ok", False), "J": j.get("J"),
                           "err": rel(j.get("J"), p) if j.get("ok") else None,
                           "iterations": j.get("iterations"),
                           "seconds": j.get("solve_seconds", {}).get("median"),
                           "cpu_seconds": j.get("solve_seconds", {}).get("cpu_median")}
        for n in RADAU_LADDER:
            j = run_case(bench, src, "radau", p, n, [], work)
            entry = {"N": n, "ok": j.get("ok", False), "J": j.get("J"),
                     "err": rel(j.get("J"), p) if j.get("ok") else None,
                     "err_sim": rel(j.get("J_simulated"), p) if j.get("ok") else None,
                     "iterations": j.get("iterations"),
                     "seconds": j.get("seconds", {}).get("median"),
                     "cpu_seconds": j.get("cpu_seconds")}
            row["radau_ladder"].append(entry)
            if entry["ok"] and abs(entry["err"]) <= TARGET and abs(entry["err_sim"]) <= TARGET:
                row["radau"] = entry
                break
        rows[p] = row
    return rows


def timed(argv, timeout):
    """Runs argv under /usr/bin/time; (returncode, wall, cpu, peak RSS MiB)."""
    fd, tfile = tempfile.mkstemp()
    os.close(fd)
    start = time.monotonic()
    try:
        rc = subprocess.run(["/usr/bin/time", "-f", "%U %S %M", "-o", tfile] + argv,
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                            timeout=timeout).returncode
    except subprocess.TimeoutExpired:
        return None, timeout, None, None
    wall = time.monotonic() - start
    with open(tfile) as f:
        fields = f.read().split()[-3:]
    os.remove(tfile)
    return rc, wall, float(fields[0]) + float(fields[1]), float(fields[2]) / 1024.0


def chain_runs(dmoc, src, work, links, limit, shoot_limit, big_from):
    rows = []
    for n in links:
        f = os.path.join(src, "problems", f"ch-{n}.yaml")
        for start in (["0", "1", "-1"] if n <= big_from else ["0"]):
            out = os.path.join(work, f"ch-{n}-{start}")
            argv = [dmoc, "solve", f, "--quiet", "--threads", "1", "--out", out,
                    "--set", "solver.transcription=collocation",
                    "--set", "solver.collocation_refinement_tolerance=1e-7",
                    "--set", f"solver.time_limit={limit}",
                    "--set", f"control.initial_guess={start}"]
            rc, wall, cpu, rss = timed(argv, limit + 120)
            row = {"N": n, "start": start, "rc": rc, "seconds": wall, "cpu_seconds": cpu,
                   "peak_rss_mb": rss}
            try:
                with open(os.path.join(out, "summary.json")) as fh:
                    s = json.load(fh)
                c = s["collocation"]
                row.update({"J": s["J"], "stop": s["stop_reason"], "nlp_cost": c["nlp_cost"],
                            "iterations": sum(p["iterations"] for p in c["mesh_passes"]),
                            "passes": [[p["intervals"], p["iterations"], p["seconds"]]
                                       for p in c["mesh_passes"]],
                            "ipopt_seconds": c["ipopt_seconds"],
                            "ipopt_cpu_seconds": c["ipopt_cpu_seconds"], "variables": c["variables"],
                            "refinement": c["refinement"]})
            except (OSError, KeyError, ValueError) as e:
                row["error"] = str(e)
            print(f"CH-{n} start {start}: {row.get('J')} in {wall:.1f} s", file=sys.stderr)
            rows.append(row)
            if start == "0" and "J" in row:
                shoot = os.path.join(work, f"ch-{n}-shoot")
                argv = [dmoc, "solve", f, "--quiet", "--threads", "1", "--out", shoot,
                        "--init", os.path.join(out, "summary.json"),
                        "--set", f"solver.time_limit={shoot_limit}"]
                rc2, wall2, cpu2, rss2 = timed(argv, shoot_limit + 120)
                try:
                    with open(os.path.join(shoot, "summary.json")) as fh:
                        s2 = json.load(fh)
                    row["shooting_from_collocation"] = {"J": s2["J"], "stop": s2["stop_reason"],
                                                        "iterations": s2["iterations"],
                                                        "seconds": wall2}
                except (OSError, KeyError, ValueError) as e:
                    row["shooting_from_collocation"] = {"error": str(e)}
    return rows


def slope(rows):
    pts = [(r["N"], r["ipopt_cpu_seconds"] / r["iterations"]) for r in rows
           if r.get("start") == "0" and r.get("iterations") and r.get("ipopt_cpu_seconds")]
    if len(pts) < 2:
        return None, pts
    xs = [math.log(p[0]) for p in pts]
    ys = [math.log(p[1]) for p in pts]
    mx, my = sum(xs) / len(xs), sum(ys) / len(ys)
    b = sum((x - mx) * (y - my) for x, y in zip(xs, ys)) / sum((x - mx) ** 2 for x in xs)
    return b, pts


def fmt(x, spec):
    return "–" if x is None or (isinstance(x, float) and math.isnan(x)) else format(x, spec)


def markdown(res):
    m = res["meta"]
    out = ["# The lifted transcription against shooting and the Radau baseline", "",
           "Generated by `bench/collocation/collocation_bench.py` (what it measures: its "
           "docstring; findings: docs/lifted-transcription.md §7).", "",
           f"| | |\n|---|---|\n| git revision | {m['git']} |\n| date (UTC) | {m['date']} |\n"
           f"| load average | start {m['load_start']}, end {m['load_end']} |\n"
           f"| total run time | {m['seconds']:.0f} s |", "",
           "## 1. Time to 1e-6 in J (re-simulated): SM-1c, PD-2b, MP-3b", "",
           "| problem | collocation N | err J | iter | collocation [ms] (cpu) | of which IPOPT [ms] "
           "| shooting err J | shooting [ms] (cpu) | Radau N | Radau err J (NLP / sim.) | "
           "Radau [ms] (cpu) | collocation / Radau (wall, cpu) | shooting / Radau (wall, cpu) |",
           "|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for p, r in res["small"].items():
        c, s, b = r.get("collocation"), r.get("shooting"), r.get("radau")
        if not c or not b:
            out.append(f"| {p} | not reached | | | | | | | | | | | |")
            continue
        ip = c["collocation"]["ipopt_seconds"] if c.get("collocation") else None
        out.append(
            f"| {p.upper()} | {c['N']} | {c['err']:.1e} | {c['iterations']} | "
            f"{1e3*c['seconds']:.1f} ({1e3*c['cpu_seconds']:.1f}) | {fmt(ip and 1e3*ip, '.1f')} | "
            f"{fmt(s.get('err'), '.1e')} | {fmt(s.get('seconds') and 1e3*s['seconds'], '.1f')} "
            f"({fmt(s.get('cpu_seconds') and 1e3*s['cpu_seconds'], '.1f')}) | {b['N']} | "
            f"{b['err']:.1e} / {b['err_sim']:.1e} | {1e3*b['seconds']:.1f} ({1e3*b['cpu_seconds']:.1f}) | "
            f"{c['seconds']/b['seconds']:.1f}, {c['cpu_seconds']/b['cpu_seconds']:.1f} | "
            f"{fmt(s.get('seconds') and s['seconds']/b['seconds'], '.1f')}, "
            f"{fmt(s.get('cpu_seconds') and s['cpu_seconds']/b['cpu_seconds'], '.1f')} |")
    out += ["", "Every collocation grid tried:", "",
            "| problem | N | err J | iter | [ms] (cpu) | IPOPT [ms] |", "|---|---|---|---|---|---|"]
    for p, r in res["small"].items():
        for e in r["collocation_ladder"]:
            ip = e["collocation"]["ipopt_seconds"] if e.get("collocation") else None
            out.append(f"| {p.upper()} | {e['N']} | {fmt(e['err'], '.1e')} | {e['iterations']} | "
                       f"{fmt(e['seconds'] and 1e3*e['seconds'], '.1f')} "
                       f"({fmt(e['cpu_seconds'] and 1e3*e['cpu_seconds'], '.1f')}) | "
                       f"{fmt(ip and 1e3*ip, '.1f')} |")
    out += ["", "## 2. Chains: collocation with mesh refinement to 1e-7, three starts", "",
            "| CH-N | start | J (re-simulated) | end | IPOPT iterations | mesh passes (intervals, "
            "iterations, s) | variables | wall [s] | cpu [s] | IPOPT wall [s] | IPOPT cpu / iteration [s] | "
            "peak RSS [MB] | shooting from it: J, end, iterations |",
            "|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for r in res["chains"]:
        sh = r.get("shooting_from_collocation", {})
        sh_txt = (f"{sh['J']:.10g}, {sh['stop']}, {sh['iterations']}" if "J" in sh else
                  sh.get("error", "–"))
        if r["start"] != "0":
            sh_txt = ""
        per = (r["ipopt_cpu_seconds"] / r["iterations"]
               if r.get("iterations") and r.get("ipopt_cpu_seconds") else None)
        passes = "; ".join(f"{a}, {b}, {c:.1f}" for a, b, c in r.get("passes", []))
        out.append(f"| {r['N']} | {r['start']} | {fmt(r.get('J'), '.10g')} | {r.get('stop', r.get('error', '–'))} | "
                   f"{r.get('iterations', '–')} | {passes} | {r.get('variables', '–')} | "
                   f"{fmt(r.get('seconds'), '.1f')} | {fmt(r.get('cpu_seconds'), '.1f')} | "
                   f"{fmt(r.get('ipopt_seconds'), '.1f')} | {fmt(per, '.3f')} | "
                   f"{fmt(r.get('peak_rss_mb'), '.0f')} | {sh_txt} |")
    b, pts = res["slope"]
    out += ["", f"Log-log slope of IPOPT's CPU time per iteration against N (start u = 0, "
            f"points {', '.join(f'CH-{n}: {t:.3f} s' for n, t in pts)}): "
            f"{fmt(b, '.2f')} (issue target <= 1.2).", ""]
    return "\n".join(out)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("build")
    ap.add_argument("--chains", type=int, nargs="*", default=[2, 4, 8, 16, 32, 64])
    ap.add_argument("--chain-limit", type=float, default=600.0)
    ap.add_argument("--shooting-limit", type=float, default=300.0)
    ap.add_argument("--three-starts-up-to", type=int, default=16,
                    help="larger chains are solved from u = 0 only")
    ap.add_argument("--skip-small", action="store_true")
    ap.add_argument("--out", default="bench/results/collocation")
    a = ap.parse_args()
    src = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
    bench = os.path.join(a.build, "bench", "harness", "dmoc_bench")
    dmoc = os.path.join(a.build, "apps", "dmoc")
    t0 = time.monotonic()
    meta = {"git": subprocess.run(["git", "-C", src, "rev-parse", "--short=12", "HEAD"],
                                  capture_output=True, text=True).stdout.strip(),
            "date": time.strftime("%Y-%m-%dT%H:%M:%SZ", time.gmtime()),
            "load_start": " ".join(f"{x:.2f}" for x in os.getloadavg())}
    with tempfile.TemporaryDirectory(prefix="dmoc_colloc.") as work:
        small = {} if a.skip_small else small_problems(bench, src, work)
        chains = chain_runs(dmoc, src, work, a.chains, a.chain_limit, a.shooting_limit,
                            a.three_starts_up_to)
    meta["load_end"] = " ".join(f"{x:.2f}" for x in os.getloadavg())
    meta["seconds"] = time.monotonic() - t0
    res = {"meta": meta, "small": small, "chains": chains, "slope": slope(chains)}
    with open(a.out + ".json", "w") as f:
        json.dump(res, f, indent=1)
    with open(a.out + ".md", "w") as f:
        f.write(markdown(res))
    print(f"wrote {a.out}.json, {a.out}.md", file=sys.stderr)


if __name__ == "__main__":
    main()
