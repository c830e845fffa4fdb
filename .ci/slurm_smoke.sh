#!/usr/bin/env bash
# CI: the smoke study's every kind of case through `--executor slurm` on a real one-node SLURM
# cluster on localhost. Installs Debian's slurm-wlm and munge if missing, starts munged,
# slurmctld and slurmd (no systemd here), runs `tools/snakemake-slurm` (Snakemake with the
# cluster profile) on a copy of the workflow in DIR (default: a new temporary folder) and stops
# the daemons by their PIDs, whatever happens. The tests then run the smoke study again locally
# in DIR: they must find every case SLURM ran done (none is run again) and run the rest.
# What goes through SLURM: every case rule (the drop test, the calibration's checkpointed
# rounds of tube cases, the space case) and one preliminary case (Figure 22's), and a tiny
# screen and a tiny search (their rounds' checkpoints too: tests/studies/designs/). The other
# cases only repeat those rules' path at about 4 s of SLURM job each (a Snakemake start per
# case, and the executor's status checks backing off by 10 s while no job ends), so they run
# locally in the tests: the preliminary grid's other 167 cases, and the tube cube's cases
# beyond the calibration's (Table 10's pairs, the calibrated pair, the held-out seeds: about
# 60 at smoke; with them CI took 1721 s of its 30 minutes on 2026-12-24). SLURM_SMOKE_TARGETS="FILE ..." sends those targets instead (`all`: the
# whole smoke study, 727 s here on 2026-12-23 against 257 s locally).
# Usage: .ci/slurm_smoke.sh [DIR]
set -euo pipefail
cd "$(dirname "$0")/.."
REPO=$PWD
say() { echo "slurm-smoke: $*"; }

if ! command -v slurmctld >/dev/null || ! command -v munged >/dev/null; then
  say "installing Debian packages slurm-wlm and munge"
  apt-get update -qq
  DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends slurm-wlm munge \
    >/dev/null
fi

# the job-step plugin strips SLURM_CONF, so the config must be at the default path
mkdir -p /etc/slurm /var/spool/slurmctld /var/spool/slurmd /var/log/slurm /run/munge
cat > /etc/slurm/slurm.conf <<CONF
ClusterName=sievedem
SlurmctldHost=localhost
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core_Memory
AccountingStorageType=accounting_storage/none
JobAcctGatherType=jobacct_gather/none
MpiDefault=none
ReturnToService=2
StateSaveLocation=/var/spool/slurmctld
SlurmdSpoolDir=/var/spool/slurmd
SlurmctldPidFile=/run/slurmctld.pid
SlurmdPidFile=/run/slurmd.pid
SlurmctldLogFile=/var/log/slurm/slurmctld.log
SlurmdLogFile=/var/log/slurm/slurmd.log
NodeName=localhost NodeAddr=127.0.0.1 CPUs=2 RealMemory=4000 State=UNKNOWN
PartitionName=main Nodes=localhost Default=YES MaxTime=INFINITE State=UP
CONF
[ -s /etc/munge/munge.key ] || { mkdir -p /etc/munge; dd if=/dev/urandom bs=1 count=1024 \
  of=/etc/munge/munge.key 2>/dev/null; }
chown -R munge:munge /etc/munge /run/munge /var/lib/munge /var/log/munge 2>/dev/null || true
chmod 0400 /etc/munge/munge.key

# this script owns the one-node cluster: no job of an earlier, interrupted run is recovered
rm -rf /var/spool/slurmctld/* /var/spool/slurmd/*
pids=()
stop() {
  for pid in "${pids[@]}"; do kill "$pid" 2>/dev/null || true; done
  # the SLURM executor plugin runs `scontrol show config` whenever Snakemake starts: with the
  # config left behind and no controller it waits 9 s for one, every time; without it, none
  rm -f /etc/slurm/slurm.conf
  say "stopped the daemons (${pids[*]}) and removed /etc/slurm/slurm.conf"
}
trap stop EXIT
runuser -u munge -- munged
pids+=("$(cat /run/munge/munged.pid)")
slurmctld
slurmd
for _ in $(seq 1 50); do
  [ -s /run/slurmctld.pid ] && [ -s /run/slurmd.pid ] && sinfo -h -o %t 2>/dev/null \
    | grep -qx idle && break
  sleep 0.2
done
pids+=("$(cat /run/slurmctld.pid)" "$(cat /run/slurmd.pid)")
sinfo -h -o %t | grep -qx idle || { say "the node did not come up"; exit 1; }
say "cluster up: $(sinfo -h -o '%P %D %c %m %t')"

work=${1:-$(mktemp -d)/wf}
mkdir -p "$work"
for part in Snakefile workflow config resources profiles; do cp -r "$REPO/$part" "$work/"; done
# one small design of each kind (a screen, a search), as the tests then read them again
cp "$REPO"/tests/studies/designs/*.yaml "$work/config/studies/"
cd "$work"
start=$(date +%s)
targets=${SLURM_SMOKE_TARGETS:-results/cubes/drop_test.nc results/cubes/calibration.nc \
  results/cubes/space.nc results/cubes/preliminary_snapshot.nc \
  results/studies/tiny_screen/sensitivity.csv results/studies/tiny_search/trials.csv}
# shellcheck disable=SC2086  (the targets are words)
"$REPO/tools/snakemake-slurm" $targets --config fidelity=smoke
say "smoke study through SLURM done in $(( $(date +%s) - start )) s in $work"
# the designs' files go again (their tests write them back): no other test sees two more studies
rm config/studies/tiny_screen.yaml config/studies/tiny_search.yaml
test -s runs/smoke/results/cubes/space.nc && test -s runs/smoke/results/cubes/drop_test.nc
