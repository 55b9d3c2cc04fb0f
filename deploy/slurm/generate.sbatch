#!/bin/bash
# A Slurm job array that generates one dataset in N disjoint shards, one per array task:
#   sbatch --array=0-15 deploy/slurm/generate.sbatch a9-gantry /scratch/$USER/a9
# Each task writes OUT/shard-<I>; read them together with `radcam inspect OUT/shard-*` (every
# radcam reader takes a list of folders). A task that was pre-empted resumes when resubmitted.
#SBATCH --job-name=radcam-generate
#SBATCH --cpus-per-task=2
#SBATCH --mem=4G
#SBATCH --time=04:00:00
#SBATCH --output=radcam-generate-%A_%a.log
set -euo pipefail
scenario="${1:?usage: sbatch --array=0-N generate.sbatch SCENARIO OUT [radcam generate options]}"
out="${2:?usage: sbatch --array=0-N generate.sbatch SCENARIO OUT [radcam generate options]}"
shift 2
radcam="${RADCAM:-radcam}"
# --shard auto reads SLURM_ARRAY_TASK_ID, SLURM_ARRAY_TASK_COUNT and SLURM_ARRAY_TASK_MIN.
exec "$radcam" generate --scenario "$scenario" --out "$out/shard-${SLURM_ARRAY_TASK_ID}" \
  --shard auto "$@"
