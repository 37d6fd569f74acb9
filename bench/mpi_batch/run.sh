#!/usr/bin/env bash
# The MPI batch against one machine's threads (docs/batches.md, "What scales how"): a manifest of
# 40 solves (bench/mpi_batch/manifest.yaml) run as
#   mpi        mpirun -n 2 dmoc batch --jobs 1          (2 ranks x 1 thread, mpirun's default
#                                                        binding: one core per rank)
#   mpi-free   mpirun -n 2 --bind-to none dmoc batch --jobs 1   (ranks free to move, as threads)
#   threads    dmoc batch --jobs 2                      (1 process x 2 threads)
# one after the other, REPEATS rounds, every run into a fresh directory. Per run: the wall time
# (mpirun's start-up included) and the CPU time of the whole process tree (user + system, bash's
# `time`); medians, and the ratios of the medians to `threads` next to the ideal ratio 1 (two
# workers either way). Checks that every run gives the same results.csv but for host, rank and
# times. Into bench/results/mpi-batch.md. A benchmark: never fails on speed; not run by ctest.
# Usage: bench/mpi_batch/run.sh [BUILD_DIR (default build)] [REPEATS (default 3)]
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
build=${1:-$root/build}
repeats=${2:-3}
dmoc=$build/apps/dmoc
mpirun=$(command -v mpirun) || { echo "mpi_batch: mpirun not found (openmpi-bin)" >&2; exit 2; }
[ -x "$dmoc" ] || { echo "mpi_batch: $dmoc not built" >&2; exit 2; }
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
ln -s "$root/problems" "$work/problems"
cp "$root/bench/mpi_batch/manifest.yaml" "$work/m.yaml"
mpi=("$mpirun" --allow-run-as-root --oversubscribe -n 2)
modes=(mpi mpi-free threads)
command_of() {
  case "$1" in
    mpi) echo "${mpi[*]} $dmoc batch $work/m.yaml --jobs 1" ;;
    mpi-free) echo "${mpi[*]} --bind-to none $dmoc batch $work/m.yaml --jobs 1" ;;
    threads) echo "$dmoc batch $work/m.yaml --jobs 2" ;;
  esac
}

# One run: "wall cpu" in seconds.
TIMEFORMAT='%R %U %S'
run() {
  local t
  t=$({ time $(command_of "$1") --out "$2" >/dev/null 2>"$2.log"; } 2>&1)
  awk '{ printf "%.3f %.3f", $1, $2 + $3 }' <<<"$t"
}
declare -A wall cpu
for ((r = 1; r <= repeats; r++)); do
  for m in "${modes[@]}"; do
    read -r w c <<<"$(run "$m" "$work/$m-$r")"
    wall[$m]+="$w "
    cpu[$m]+="$c "
    echo "round $r $m: wall $w s, cpu $c s" >&2
  done
done

# Same results: results.csv without wall_seconds (8), host (10), rank (11).
strip() { cut -d, -f1-7,9 "$1"; }
same=yes
for m in "${modes[@]}"; do
  for ((r = 1; r <= repeats; r++)); do
    cmp -s <(strip "$work/$m-$r/results.csv") <(strip "$work/threads-1/results.csv") || same=no
  done
done
jobs=$(($(wc -l <"$work/threads-1/results.csv") - 1))
statuses=$(cut -d, -f5 "$work/threads-1/results.csv" | tail -n +2 | sort | uniq -c | awk '{ printf "%s%s %s", (NR > 1 ? ", " : ""), $1, $2 }')
ranks() { cut -d, -f11 "$1" | tail -n +2 | sort | uniq -c | awk '{ printf "%s%s on rank %s", (NR > 1 ? ", " : ""), $1, $2 }'; }

median() { tr ' ' '\n' <<<"$1" | grep . | sort -g | awk '{ a[NR] = $1 } END { print (NR % 2) ? a[(NR + 1) / 2] : (a[NR / 2] + a[NR / 2 + 1]) / 2 }'; }
out=$root/bench/results/mpi-batch.md
{
  echo "# MPI batch: 2 ranks x 1 thread against 1 process x 2 threads"
  echo
  echo "Written by \`bench/mpi_batch/run.sh\` on $(date -u '+%Y-%m-%d %H:%M UTC'), $(nproc) cores, load"
  echo "average at the end $(cut -d' ' -f1-3 /proc/loadavg) (a shared machine: compare within this run)."
  echo "Manifest \`bench/mpi_batch/manifest.yaml\`: $jobs solves ($statuses in the first threads run). $repeats rounds, the three"
  echo "modes one after the other in each; every run into a fresh directory. All runs give the same"
  echo "results.csv but for host, rank and times: $same. Jobs per rank (round 1): mpi $(ranks "$work/mpi-1/results.csv");"
  echo "mpi-free $(ranks "$work/mpi-free-1/results.csv")."
  echo
  echo "| mode | command | wall (s), each round | median wall (s) | median CPU (s) | wall / threads | ideal |"
  echo "|---|---|---|---|---|---|---|"
  mt=$(median "${wall[threads]}")
  for m in "${modes[@]}"; do
    mw=$(median "${wall[$m]}")
    mc=$(median "${cpu[$m]}")
    cmd=$(command_of "$m" | sed "s|$work/||; s|$dmoc|dmoc|; s|$mpirun|mpirun|; s| --allow-run-as-root --oversubscribe||")
    printf '| %s | `%s` | %s | %.2f | %.2f | %.3f | 1.000 |\n' "$m" "$cmd" "${wall[$m]% }" "$mw" "$mc" \
      "$(awk -v a="$mw" -v b="$mt" 'BEGIN { print a / b }')"
  done
  echo
  echo "CPU is user + system time of the whole process tree (mpirun and its ranks included): the"
  echo "work is the same in every mode, so a difference in CPU is what MPI costs (start-up, polling);"
  echo "a difference in wall time beyond it is how the machine's scheduler shared the cores."
} >"$out"
cat "$out"
