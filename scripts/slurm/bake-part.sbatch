#!/bin/bash
# One part of a bake, as a Slurm job-array task: task I bakes part I of N.
# Submitted by submit.sh (sbatch --array=0-(N-1)); reads VXT, SOURCE, PARTS_DIR,
# PART_COUNT and BAKE_ARGS from the environment sbatch exports.
#SBATCH --job-name=vxt-part
#SBATCH --ntasks=1
set -euo pipefail
i=${SLURM_ARRAY_TASK_ID:?not run as a job-array task}
# shellcheck disable=SC2086 # BAKE_ARGS is a list of flags
"$VXT" bake "$SOURCE" --part "$i/$PART_COUNT" -o "$PARTS_DIR/part-$i.vxtp" --threads "${SLURM_CPUS_PER_TASK:-1}" \
  $BAKE_ARGS
