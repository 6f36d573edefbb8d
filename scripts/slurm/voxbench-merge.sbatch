#!/usr/bin/env bash
#SBATCH --job-name=voxbench-merge
#SBATCH --output=voxbench-merge-%j.out
# The merge after a voxbench job array:
#   sbatch --dependency=afterok:ARRAY_JOB scripts/slurm/voxbench-merge.sbatch PARTS_DIR OUT.db
set -euo pipefail
parts="${1:?usage: voxbench-merge.sbatch PARTS_DIR OUT.db}"
out="${2:?missing OUT.db}"
exec "${VOXBENCH:-voxbench}" merge "$parts"/part-*.db --out "$out"
