#!/usr/bin/env bash
# Runs a small design sweep two ways and checks they agree byte for byte:
# on this machine in one process, and as a 4-task Slurm job array (one
# shard per task, `sbatch --array`) whose shard files `airtens_lab merge`
# joins. Starts a real single-node Slurm (Debian's slurm-wlm and munge,
# installed if missing; see ../shared/reference/slurm-single-node.md) with
# its own configuration file, and stops it at the end.
#
#   scripts/slurm-sweep.sh [path/to/airtens_lab]
set -euo pipefail
cd "$(dirname "$0")/.."
lab="${1:-target/debug/airtens_lab}"
if [ ! -x "$lab" ]; then
    cargo build -p airtens_lab
fi
lab="$(realpath "$lab")"
sudo=""
if [ "$(id -u)" != 0 ]; then sudo="sudo -E"; fi
if ! command -v sbatch >/dev/null || ! command -v munged >/dev/null; then
    $sudo apt-get update -qq
    DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq slurm-wlm munge >/dev/null
fi

work="$(mktemp -d /tmp/airtens-slurm.XXXXXX)"
export SLURM_CONF="$work/slurm.conf"
cat > "$SLURM_CONF" <<CONF
ClusterName=airtens
SlurmctldHost=localhost
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
StateSaveLocation=$work/slurmctld
SlurmdSpoolDir=$work/slurmd
SlurmctldPidFile=$work/slurmctld.pid
SlurmdPidFile=$work/slurmd.pid
SlurmctldLogFile=$work/slurmctld.log
SlurmdLogFile=$work/slurmd.log
ReturnToService=2
NodeName=localhost CPUs=$(nproc) RealMemory=1000 State=UNKNOWN
PartitionName=debug Nodes=localhost Default=YES MaxTime=INFINITE State=UP
CONF
mkdir -p "$work/slurmctld" "$work/slurmd"
$sudo mkdir -p /run/munge /var/log/munge /var/lib/munge
[ -f /etc/munge/munge.key ] || $sudo /usr/sbin/mungekey -c
$sudo chown -R munge:munge /etc/munge /run/munge /var/lib/munge /var/log/munge
started_munge=""
if ! pgrep -x munged >/dev/null; then
    $sudo su -s /bin/sh munge -c /usr/sbin/munged
    started_munge=1
fi
stop() {
    for pidfile in "$work/slurmd.pid" "$work/slurmctld.pid"; do
        [ -f "$pidfile" ] || continue
        pid="$(cat "$pidfile")"
        $sudo kill "$pid" 2>/dev/null || true
        # Wait for it: slurmctld saves its state on the way out.
        for _ in $(seq 50); do
            $sudo kill -0 "$pid" 2>/dev/null || break
            sleep 0.2
        done
    done
    if [ -n "$started_munge" ]; then $sudo pkill -x munged || true; fi
    $sudo rm -rf "$work" || true
}
trap stop EXIT
$sudo slurmctld -f "$SLURM_CONF"
$sudo slurmd -f "$SLURM_CONF" -N localhost
up=""
for _ in $(seq 60); do
    if sinfo -h -o '%t' 2>/dev/null | grep -q idle; then up=1; break; fi
    sleep 1
done
sinfo
if [ -z "$up" ]; then
    echo "slurm sweep: the node did not come up; see $work/slurmctld.log and slurmd.log" >&2
    cat "$work"/slurm*.log >&2 || true
    exit 1
fi

# The sweep: 2 x 2 combinations, 12 s each, one run per shard.
sweep=(--dt 0.004 --design assets/kites/allround.kite.ron
    sweep --param steering.stroke=0.3:0.6:2 --param steering.max_speed=0.2:0.4:2
    --duration 12)
"$lab" --out "$work/local" "${sweep[@]}"

cat > "$work/job.sh" <<JOB
#!/bin/sh
cd "$PWD"
exec "$lab" --out "$work/shards" ${sweep[*]}
JOB
chmod +x "$work/job.sh"
mkdir -p "$work/shards"
# The line a user types on a real cluster, less the partition and account.
timeout 600 sbatch --wait --array=0-3 -o "$work/slurm-%A_%a.out" "$work/job.sh"
cat "$work"/slurm-*.out

"$lab" --out "$work/merged" merge "$work"/shards/sweep.shard-*-of-4.csv
cmp "$work/local/sweep.csv" "$work/merged/sweep.csv"
cmp "$work/local/sweep.png" "$work/merged/sweep.png"
echo "slurm sweep: 4 shards merged into exactly the local run's sweep.csv and sweep.png"
