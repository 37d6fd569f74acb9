#!/usr/bin/env bash
# The MPI batch against one machine's threads (docs/batches.md, "What scales how"): a manifest of
# 40 solves run as `mpirun -n 2 dmoc batch --jobs 1` (2 ranks x 1 thread) and as
# `dmoc batch --jobs 2` (1 process x 2 threads), alternately, REPEATS times each, every run into
# a fresh directory; the wall times (mpirun's start-up included), their medians and the ratio
# MPI / threads, next to the ideal ratio (1: the same two workers), into
# bench/results/mpi-batch.md. Also checks that both give the same results.csv but for host,
# rank and times. A benchmark: it never passes or fails on speed, and ctest does not run it.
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
manifest=$root/bench/mpi_batch/manifest.yaml
cp "$manifest" "$work/m.yaml"

now() { date +%s.%N; }
since() { awk -v a="$(now)" -v b="$1" 'BEGIN { printf "%.3f", a - b }'; }
declare -a t_mpi t_threads
for ((r = 1; r <= repeats; r++)); do
  start=$(now)
  "$mpirun" --allow-run-as-root --oversubscribe -n 2 "$dmoc" batch "$work/m.yaml" --jobs 1 \
    --out "$work/mpi-$r" >/dev/null 2>"$work/mpi-$r.log"
  t_mpi+=("$(since "$start")")
  start=$(now)
  "$dmoc" batch "$work/m.yaml" --jobs 2 --out "$work/threads-$r" >/dev/null 2>"$work/threads-$r.log"
  t_threads+=("$(since "$start")")
  echo "run $r: mpi ${t_mpi[-1]} s, threads ${t_threads[-1]} s" >&2
done

# Same results: results.csv without wall_seconds (8), host (10), rank (11).
strip() { cut -d, -f1-7,9 "$1"; }
same=yes
for ((r = 1; r <= repeats; r++)); do
  cmp -s <(strip "$work/mpi-$r/results.csv") <(strip "$work/threads-1/results.csv") || same=no
  cmp -s <(strip "$work/threads-$r/results.csv") <(strip "$work/threads-1/results.csv") || same=no
done
jobs=$(($(wc -l <"$work/threads-1/results.csv") - 1))
ok=$(grep -c ',ok,' "$work/threads-1/results.csv" || true)
per_rank=$(cut -d, -f11 "$work/mpi-1/results.csv" | tail -n +2 | sort | uniq -c | awk '{printf "rank %s: %s jobs; ", $2, $1}')
work_s=$(tail -n +2 "$work/threads-1/results.csv" | cut -d, -f8 | awk '{ s += $1 } END { print s }')

median() { printf '%s\n' "$@" | sort -g | awk '{a[NR]=$1} END {print (NR % 2) ? a[(NR+1)/2] : (a[NR/2]+a[NR/2+1])/2}'; }
m_mpi=$(median "${t_mpi[@]}")
m_threads=$(median "${t_threads[@]}")
ratio=$(awk -v a="$m_mpi" -v b="$m_threads" 'BEGIN { print a / b }')
out=$root/bench/results/mpi-batch.md
{
  echo "# MPI batch: 2 ranks x 1 thread against 1 process x 2 threads"
  echo
  echo "Written by \`bench/mpi_batch/run.sh\` on $(date -u '+%Y-%m-%d %H:%M UTC'), $(nproc) cores,"
  echo "load average at the end $(cut -d' ' -f1-3 /proc/loadavg) (the machine is shared: compare within this run)."
  echo "Manifest \`bench/mpi_batch/manifest.yaml\`: $jobs solves, $ok ok; the sum of the jobs' wall"
  echo "times in one threads run is $(printf '%.1f' "$work_s") s. $repeats runs of each, alternating; every run into a fresh directory."
  echo "Both give the same results.csv but for host, rank and times: $same. MPI run 1: $per_rank"
  echo
  echo "| run | mpirun -n 2 dmoc batch --jobs 1 (s) | dmoc batch --jobs 2 (s) |"
  echo "|---|---|---|"
  for ((r = 0; r < repeats; r++)); do
    printf '| %d | %.2f | %.2f |\n' $((r + 1)) "${t_mpi[$r]}" "${t_threads[$r]}"
  done
  printf '| median | %.2f | %.2f |\n' "$m_mpi" "$m_threads"
  echo
  printf 'Ratio of the medians, MPI / threads: **%.3f**; ideal **1.000** (two workers either way;\n' "$ratio"
  echo "what MPI adds is mpirun's start-up and a round trip to rank 0 per job). Target: within 10 %."
} >"$out"
cat "$out"
