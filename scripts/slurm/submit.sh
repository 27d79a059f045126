#!/usr/bin/env bash
# Renders a camera path on a Slurm cluster: a job array of TASKS shards into DIR, then one job,
# dependent on the whole array succeeding, that encodes DIR into FILM.mp4. Prints the two job
# ids ("ARRAY ENCODE"). Options after TASKS go to every shard (size, data, layers, --frames...).
#
#   scripts/slurm/submit.sh PATH.json DIR FILM.mp4 TASKS [record options...]
#
# Extra sbatch options (partition, time limit, account) come from $ATMO_SBATCH, e.g.
# ATMO_SBATCH="--partition=gpu --time=02:00:00". docs/RECORDING.md, "On a cluster".
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
if [ $# -lt 4 ] || ! [[ $4 =~ ^[1-9][0-9]*$ ]]; then
  echo "submit.sh: expected PATH.json DIR FILM.mp4 TASKS (a whole number of array tasks, 1 or more) [record options]" >&2
  exit 2
fi
path=$1 dir=$2 film=$3 tasks=$4
shift 4
[ -f "$path" ] || { echo "submit.sh: $path: no such camera path file" >&2; exit 2; }
mkdir -p "$dir"
# shellcheck disable=SC2086  # ATMO_SBATCH is a list of options
array=$(sbatch --parsable ${ATMO_SBATCH:-} --array=0-$((tasks - 1)) -o "$dir/slurm-%A_%a.out" \
        "$here/record_shard.sbatch" "$path" "$dir" "$@")
array=${array%%;*}  # (--parsable prints "id;cluster" on a federation)
# shellcheck disable=SC2086
encode=$(sbatch --parsable ${ATMO_SBATCH:-} --dependency="afterok:$array" --kill-on-invalid-dep=yes \
         -o "$dir/slurm-%j-encode.out" "$here/record_encode.sbatch" "$dir" "$film")
echo "${array} ${encode%%;*}"
