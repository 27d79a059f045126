#!/usr/bin/env bash
# One task of a Slurm job array rendering a camera path (docs/RECORDING.md, "On a cluster"):
# task K of N renders the K-th of N equal shares of the film into one shared folder.
#
#   sbatch --array=0-7 scripts/slurm/record_shard.sbatch PATH.json DIR [record options...]
#
# The atmoglobe binary is $ATMOGLOBE (sbatch passes the submitting shell's environment), else
# the one on PATH. A task killed at its time limit leaves no partial frame; resubmitting the
# same array resumes (frames already whole are kept).
#SBATCH --job-name=atmoglobe-frames
#SBATCH --ntasks=1
set -euo pipefail
if [ $# -lt 2 ] || [ -z "${SLURM_ARRAY_TASK_ID:-}" ]; then
  echo "record_shard.sbatch: expected PATH.json DIR [record options], as a job array task (sbatch --array=0-N-1)" >&2
  exit 2
fi
path=$1 dir=$2
shift 2
exec "${ATMOGLOBE:-atmoglobe}" record "$path" --out "$dir" \
  --shard "$SLURM_ARRAY_TASK_ID/$SLURM_ARRAY_TASK_COUNT" "$@"
