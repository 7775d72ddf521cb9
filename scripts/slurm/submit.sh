#!/bin/bash
# Bake a volume on a Slurm cluster: N array tasks bake the parts, a dependent
# job merges them into OUT (the bytes a one-machine `vxt bake` writes).
# usage: scripts/slurm/submit.sh N SOURCE OUT.vxt PARTS_DIR [bake flags...]
#   e.g. scripts/slurm/submit.sh 64 /shared/wdas.nhdr /shared/wdas.vxt /shared/parts --scale 0.05 --cells 44
# SOURCE, OUT and PARTS_DIR must be on storage every node sees; VXT (default:
# the vxt beside this script's build) likewise.  Extra sbatch flags: SBATCH_ARGS.
# Prints the two job ids.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
[ $# -ge 4 ] || { echo "usage: $0 N SOURCE OUT.vxt PARTS_DIR [bake flags...]" >&2; exit 2; }
n=$1 source=$2 out=$3 parts=$4
shift 4
[[ "$n" =~ ^[0-9]+$ ]] && [ "$n" -ge 1 ] && [ "$n" -le 65536 ] || { echo "$0: N = '$n': expected 1 .. 65536" >&2; exit 2; }
mkdir -p "$parts"
export VXT=${VXT:-$here/../../build/vxt} SOURCE=$source OUT=$out PARTS_DIR=$parts PART_COUNT=$n BAKE_ARGS="$*"
[ -x "$VXT" ] || { echo "$0: $VXT is not executable (set VXT)" >&2; exit 1; }
# shellcheck disable=SC2086 # SBATCH_ARGS is a list of flags
array=$(sbatch --parsable --export=ALL --array="0-$((n - 1))" --output="$parts/part-%a.log" ${SBATCH_ARGS:-} \
  "$here/bake-part.sbatch")
# shellcheck disable=SC2086
merge=$(sbatch --parsable --export=ALL --dependency="afterok:${array%%;*}" --output="$parts/merge.log" \
  ${SBATCH_ARGS:-} "$here/merge.sbatch")
echo "parts: job ${array%%;*} (array 0-$((n - 1))), merge: job ${merge%%;*}"
