#!/bin/bash
# A parameter study as a Slurm job array (docs/batches.md): array task i of n runs shard i/n of
# the manifest into its own directory; a job started after every task has ended merges them.
#
#   sbatch --array=0-15 examples/slurm-array.sh study.yaml out/study 16
#   sbatch --dependency=afterany:<array job id> --wrap \
#     "dmoc batch --merge out/study/shard-* --out out/study/all"
#
# n is an argument, not taken from the array, so that a task killed by its time limit or a
# preemption can be resubmitted alone and resumes where it stopped:
#   sbatch --array=7 examples/slurm-array.sh study.yaml out/study 16
# Each task uses its --cpus-per-task as dmoc batch --jobs threads. The output directory must be
# on a file system the merge job sees (home, scratch).
#SBATCH --job-name=dmoc-study
#SBATCH --cpus-per-task=4
#SBATCH --time=02:00:00
#SBATCH --output=%x-%A_%a.log
set -euo pipefail
usage="usage: sbatch --array=0-N examples/slurm-array.sh MANIFEST OUTDIR SHARDS"
manifest=${1:?$usage}
out=${2:?$usage}
shards=${3:?$usage}
task=${SLURM_ARRAY_TASK_ID:?$usage}
dmoc=${DMOC:-dmoc}
"$dmoc" batch "$manifest" --shard "$task/$shards" --jobs "${SLURM_CPUS_PER_TASK:-1}" \
  --out "$out/shard-$task"
