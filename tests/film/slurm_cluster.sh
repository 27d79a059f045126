#!/usr/bin/env bash
# Issue 15's cluster test: brings up a one-node Slurm cluster on this machine (munged,
# slurmctld and slurmd, configured in a temporary folder, on free ports, as the calling user),
# records a short stretch of the bundled path as a job array of 3 shards plus the dependent
# encode job (scripts/slurm/submit.sh, the scripts docs/RECORDING.md gives), and checks that
#   - every array task and the encode job completed,
#   - the array's frames are byte for byte the frames of a single-process run of the same
#     command (record is deterministic on one machine: docs/RECORDING.md),
#   - the film has the frames, size and frame rate asked for (ffprobe).
# Everything it started is stopped and the folder removed, pass or fail.
#
#   tests/film/slurm_cluster.sh ATMOGLOBE_BINARY REPOSITORY_ROOT
set -euo pipefail
atmo=$(realpath "$1")
root=$(realpath "$2")
fail() { echo "slurm_cluster: $*" >&2; exit 1; }
for tool in munged munge slurmctld slurmd sbatch squeue scontrol sinfo ffprobe python3; do
  command -v "$tool" >/dev/null || fail "$tool not found (scripts/deps.sh installs slurmctld, slurmd, slurm-client, munge, ffmpeg)"
done

work=$(mktemp -d "${TMPDIR:-/tmp}/atmo_slurm.XXXXXX")
export SLURM_CONF=$work/slurm.conf
stop() {
  if [ -f "$work/slurmctld.pid" ] || [ -f "$work/slurmd.pid" ]; then
    scontrol shutdown >/dev/null 2>&1 || true
    for _ in $(seq 50); do
      pgrep -F "$work/slurmctld.pid" >/dev/null 2>&1 || pgrep -F "$work/slurmd.pid" >/dev/null 2>&1 || break
      sleep 0.1
    done
    for p in slurmctld slurmd; do
      [ -f "$work/$p.pid" ] && kill "$(cat "$work/$p.pid")" 2>/dev/null || true
    done
  fi
  [ -f "$work/munge/munged.pid" ] && kill "$(cat "$work/munge/munged.pid")" 2>/dev/null || true
  if [ "${ATMO_KEEP_SLURM:-0}" = 1 ]; then echo "slurm_cluster: kept $work" >&2; else rm -rf "$work"; fi
}
trap stop EXIT

# munge: its own key, socket and files in the folder.
mkdir -p "$work/munge" "$work/state" "$work/spool"
chmod 700 "$work/munge"
head -c 1024 /dev/urandom > "$work/munge/munge.key"
chmod 400 "$work/munge/munge.key"
munged --force --socket="$work/munge/socket" --key-file="$work/munge/munge.key" \
  --log-file="$work/munge/munged.log" --pid-file="$work/munge/munged.pid" \
  --seed-file="$work/munge/munged.seed" || fail "munged did not start ($work/munge/munged.log)"
munge -S "$work/munge/socket" -n </dev/null | unmunge -S "$work/munge/socket" >/dev/null ||
  fail "munge cannot encode and decode a credential"

# Two free TCP ports for the controller and the node daemon.
read -r ctld_port node_port < <(python3 -c '
import socket
s = [socket.socket() for _ in range(2)]
for x in s: x.bind(("127.0.0.1", 0))
print(*[x.getsockname()[1] for x in s])')
host=$(hostname -s)
user=$(id -un)
cat > "$SLURM_CONF" <<CONF
ClusterName=atmotest
SlurmctldHost=$host
SlurmUser=$user
SlurmdUser=$user
SlurmctldPort=$ctld_port
SlurmdPort=$node_port
AuthType=auth/munge
AuthInfo=socket=$work/munge/socket
CredType=cred/munge
StateSaveLocation=$work/state
SlurmdSpoolDir=$work/spool
SlurmctldPidFile=$work/slurmctld.pid
SlurmdPidFile=$work/slurmd.pid
SlurmctldLogFile=$work/slurmctld.log
SlurmdLogFile=$work/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
MpiDefault=none
ReturnToService=2
MinJobAge=600
NodeName=$host CPUs=$(nproc) State=UNKNOWN
PartitionName=atmo Nodes=ALL Default=YES MaxTime=30 State=UP
CONF
slurmctld -f "$SLURM_CONF" || fail "slurmctld did not start ($work/slurmctld.log)"
slurmd -f "$SLURM_CONF" || fail "slurmd did not start ($work/slurmd.log)"
for i in $(seq 100); do
  [ "$(sinfo -h -o %T 2>/dev/null)" = idle ] && break
  [ "$i" = 100 ] && fail "the node never became idle: $(sinfo 2>&1 | tail -1)"
  sleep 0.2
done

# Six frames of the bundled path at 2 frames/s of film, on a small synthetic grid.
film_path=$root/assets/paths/isabel_eye.json
opts=(--grid 64x64x24 --size 96x54 --fps 2 --frames 0:6)
"$atmo" record "$film_path" "${opts[@]}" --out "$work/single" >"$work/single.log" 2>&1 ||
  fail "the single-process run failed: $(tail -1 "$work/single.log")"

read -r array encode < <(ATMOGLOBE=$atmo "$root/scripts/slurm/submit.sh" "$film_path" \
                           "$work/array" "$work/film.mp4" 3 "${opts[@]}")
[ -n "$encode" ] || fail "submit.sh printed no job ids"
echo "slurm_cluster: array job $array (3 tasks), encode job $encode"
for i in $(seq 600); do
  [ -z "$(squeue -h -j "$array,$encode" 2>/dev/null)" ] && break
  [ "$i" = 600 ] && fail "the jobs did not finish in 120 s: $(squeue 2>&1 | tail -3)"
  sleep 0.2
done
for job in "${array}_0" "${array}_1" "${array}_2" "$encode"; do
  state=$(scontrol -o show job "$job" | grep -o 'JobState=[A-Z_]*' | head -1)
  [ "$state" = JobState=COMPLETED ] ||
    fail "job $job: $state ($(cat "$work"/array/slurm-*.out 2>/dev/null | tail -3))"
done

# The array's frames are the single run's, byte for byte; no frame more or less.
single=$(cd "$work/single" && ls frame_*.png)
shards=$(cd "$work/array" && ls frame_*.png)
[ "$(echo "$single" | wc -l)" = 6 ] || fail "the single run wrote $(echo "$single" | wc -l) frames, expected 6"
[ "$single" = "$shards" ] || fail "the array wrote other frames than the single run: $shards"
for f in $single; do
  cmp -s "$work/single/$f" "$work/array/$f" || fail "$f differs between the array and the single run"
done
[ "$(ls "$work"/array/manifest_*.json | wc -l)" = 3 ] || fail "expected one manifest per shard"

# The film: 6 frames of 96x54 at 2 frames/s.
probe=$(ffprobe -v error -select_streams v:0 -count_frames \
        -show_entries stream=codec_name,width,height,r_frame_rate,nb_read_frames -of csv=p=0 "$work/film.mp4")
[ "$probe" = "h264,96,54,2/1,6" ] || fail "the film is '$probe', expected h264,96,54,2/1,6"
echo "slurm_cluster: 3 shards equal the single run (6 frames), film $probe"
