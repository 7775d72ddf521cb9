#!/bin/bash
# The merge, run after every part succeeded (submit.sh: --dependency=afterok).
#SBATCH --job-name=vxt-merge
#SBATCH --ntasks=1
set -euo pipefail
parts=()
for ((i = 0; i < PART_COUNT; i++)); do parts+=("$PARTS_DIR/part-$i.vxtp"); done
"$VXT" merge "${parts[@]}" -o "$OUT"
