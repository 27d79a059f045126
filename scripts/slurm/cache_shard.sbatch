#!/usr/bin/env bash
# One task of a Slurm job array building a data file's levels of detail ahead (docs/DATA.md,
# "The level cache"): task K of N builds the K-th of N equal shares of the steps into the
# level cache, so that a long run is ready before anyone opens it.
#
#   sbatch --array=0-7 scripts/slurm/cache_shard.sbatch DATA.nc [cache options...]
#
# The atmoglobe binary is $ATMOGLOBE, else the one on PATH; the cache folder is
# $ATMOGLOBE_CACHE_DIR (a folder every node sees), else $XDG_CACHE_HOME/atmoglobe/levels.
# Levels already kept are not built again: resubmitting the array resumes.
#SBATCH --job-name=atmoglobe-cache
#SBATCH --ntasks=1
set -euo pipefail
if [ $# -lt 1 ] || [ -z "${SLURM_ARRAY_TASK_ID:-}" ]; then
  echo "cache_shard.sbatch: expected DATA [cache options], as a job array task (sbatch --array=0-N-1)" >&2
  exit 2
fi
data=$1
shift
exec "${ATMOGLOBE:-atmoglobe}" cache "$data" \
  --shard "$SLURM_ARRAY_TASK_ID/$SLURM_ARRAY_TASK_COUNT" "$@"
