#!/usr/bin/env bash
#SBATCH --job-name=voxbench-shard
#SBATCH --output=voxbench-shard-%A_%a.out
# One shard of a voxbench benchmark, as a task of a Slurm job array (1-based task ids):
#   sbatch --array=1-N [--cpus-per-task=C] scripts/slurm/voxbench-array.sbatch CONFIG PROBLEMS.db PARTS_DIR
# Task K runs `voxbench run CONFIG --problems PROBLEMS.db --shard K/N --out PARTS_DIR/part-K.db --resume`
# with one job per CPU Slurm gave it; a requeued or killed task resumes its own part. The
# voxbench binary is $VOXBENCH, else `voxbench` on PATH. scripts/slurm/submit chains it all.
set -euo pipefail
config="${1:?usage: sbatch --array=1-N voxbench-array.sbatch CONFIG PROBLEMS.db PARTS_DIR}"
problems="${2:?missing PROBLEMS.db}"
parts="${3:?missing PARTS_DIR}"
k="${SLURM_ARRAY_TASK_ID:?run as a job array: sbatch --array=1-N}"
n="${VOXBENCH_SHARDS:-${SLURM_ARRAY_TASK_COUNT:?run as a job array}}"
mkdir -p "$parts"
exec "${VOXBENCH:-voxbench}" run "$config" --problems "$problems" --shard "$k/$n" \
  --out "$parts/part-$k.db" --resume --jobs "${SLURM_CPUS_PER_TASK:-1}" --quiet
