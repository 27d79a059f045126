#!/usr/bin/env bash
# After a record_shard.sbatch array: joins the folder's frames into an MP4
# (docs/RECORDING.md, "On a cluster"). Submit it dependent on the array, so it runs only when
# every task succeeded:
#
#   sbatch --dependency=afterok:ARRAY_JOB_ID scripts/slurm/record_encode.sbatch DIR FILM.mp4 [options]
#SBATCH --job-name=atmoglobe-encode
#SBATCH --ntasks=1
set -euo pipefail
if [ $# -lt 2 ]; then
  echo "record_encode.sbatch: expected DIR FILM.mp4 [record --encode options]" >&2
  exit 2
fi
dir=$1 film=$2
shift 2
exec "${ATMOGLOBE:-atmoglobe}" record --encode "$dir" --out "$film" "$@"
