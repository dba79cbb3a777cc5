#!/bin/bash
# tests/slurm/slurm.sh BIN - `softlevel sweep --slurm` on a real one-node
# Slurm (make test-slurm; root; not part of make test):
#
#   1. installs Debian's slurm-wlm and munge if missing;
#   2. starts munged, slurmctld and slurmd on this host, every file (key,
#      socket, slurm.conf, state, spool, logs) in a temporary directory and
#      the ports away from the defaults, so nothing of the system's is used;
#   3. a 2 x 2 sweep: --slurm writes sweep.sbatch, `sbatch --wait` runs the
#      array, collect; then the same sweep locally (GNU parallel, 2 jobs):
#      the two sweep.csv agree in everything but wall_s;
#   4. resume: one run's summary.json removed, --slurm --resume writes an
#      array of that run only, which runs and brings the table back;
#   5. a sweep directory and job name with a space, quotes, $(touch ...) and
#      '#': submitted, run in that directory under that name,
#      nothing planted runs.
#
# The daemons it started are stopped by their pids on exit.
set -u
BIN=$1
REPO=$(cd "$(dirname "$0")/../.." && pwd)
fail() { echo "slurm.sh: $*" >&2; [ -n "${T:-}" ] && tail -n 20 "$T"/log/*.log >&2; exit 1; }
[ "$(id -u)" = 0 ] || { echo "slurm.sh: run as root (make test-slurm)" >&2; exit 1; }
for p in slurm-wlm munge; do
  dpkg -s $p >/dev/null 2>&1 || missing="${missing:-} $p"
done
if [ -n "${missing:-}" ]; then
  echo "slurm.sh: installing$missing"
  apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq \
    --no-install-recommends $missing >/dev/null || exit 1
fi

T=$(mktemp -d /tmp/sl_test_slurm_XXXXXX)
chmod 755 "$T"
pids=()
cleanup() {
  for p in "${pids[@]}"; do kill "$p" 2>/dev/null; done
  for p in "${pids[@]}"; do wait "$p" 2>/dev/null; done
  rm -rf "$T"
}
trap cleanup EXIT
mkdir -p "$T/munge" "$T/state" "$T/spool" "$T/log"
chmod 700 "$T/munge"

# ------------------------------------------------------------- munge
dd if=/dev/urandom of="$T/munge/munge.key" bs=1024 count=1 status=none
chmod 400 "$T/munge/munge.key"
munged --foreground --force --socket="$T/munge/munge.sock" --key-file="$T/munge/munge.key" \
  --pid-file="$T/munge/munged.pid" --log-file="$T/log/munged.log" \
  --seed-file="$T/munge/seed" >/dev/null 2>&1 &
pids+=($!)
for _ in $(seq 100); do [ -S "$T/munge/munge.sock" ] && break; sleep 0.1; done
[ -S "$T/munge/munge.sock" ] || fail "munged did not start"

# ------------------------------------------------------------- slurm
host=$(hostname -s)
cpus=$(nproc)
export SLURM_CONF="$T/slurm.conf"
cat > "$SLURM_CONF" <<EOF
# one-node test cluster written by tests/slurm/slurm.sh
ClusterName=softlevel-test
SlurmctldHost=$host
SlurmctldPort=16917
SlurmdPort=16918
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
AuthInfo=socket=$T/munge/munge.sock
CredType=cred/munge
StateSaveLocation=$T/state
SlurmdSpoolDir=$T/spool
SlurmctldPidFile=$T/slurmctld.pid
SlurmdPidFile=$T/slurmd.pid
SlurmctldLogFile=$T/log/slurmctld.log
SlurmdLogFile=$T/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
SchedulerType=sched/builtin
JobCompType=jobcomp/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
MpiDefault=none
ReturnToService=2
SlurmdTimeout=30
MaxArraySize=1001
NodeName=$host CPUs=$cpus State=UNKNOWN
PartitionName=test Nodes=$host Default=YES MaxTime=INFINITE State=UP
EOF
slurmctld -D -i -f "$SLURM_CONF" >"$T/log/slurmctld.out" 2>&1 &
pids+=($!)
slurmd -D -f "$SLURM_CONF" >"$T/log/slurmd.out" 2>&1 &
pids+=($!)
for _ in $(seq 300); do
  sinfo -h -o %t 2>/dev/null | grep -Eq '^idle' && break
  sleep 0.1
done
sinfo -h -o %t 2>/dev/null | grep -Eq '^idle' || fail "the Slurm node did not come up: $(sinfo 2>&1)"

# ------------------------------------------------------------- the sweep
cd "$T" || exit 1
sed 's/^cells *=.*/cells = 512/' "$REPO/inputs/paper_fig5.deck" > base.deck
cat > study.ini <<'EOF'
[sweep]
base = base.deck
substrate.mu = 6.3 kPa, 41 kPa
film.h2 = log(70 nm, 210 nm, 2)
EOF
"$BIN" sweep study.ini -o slurm_sw --slurm --jobs 2 > s1.out || fail "sweep --slurm: $(cat s1.out)"
grep -qx '#SBATCH --array=1-4%2' slurm_sw/sweep.sbatch || fail "array line: $(grep array slurm_sw/sweep.sbatch)"
sbatch --wait slurm_sw/sweep.sbatch > sb1.out 2>&1 || fail "sbatch: $(cat sb1.out)"
ls slurm_sw/logs/slurm-*_[1-4].out >/dev/null 2>&1 || fail "no per-task Slurm logs"
"$BIN" collect slurm_sw > c1.out || fail "collect: $(cat c1.out)"

"$BIN" sweep study.ini -o local_sw --jobs 2 > l1.out || fail "local sweep: $(cat l1.out)"
"$BIN" collect local_sw > c2.out || fail "collect local: $(cat c2.out)"
cut -d, -f5 --complement slurm_sw/sweep.csv > a.csv
cut -d, -f5 --complement local_sw/sweep.csv > b.csv
diff a.csv b.csv > d.txt || fail "Slurm and local sweep.csv differ: $(head d.txt)"
[ "$(wc -l < a.csv)" -eq $((1 + 4 * 7)) ] || fail "sweep.csv rows: $(wc -l < a.csv)"

# ------------------------------------------------------------- resume
"$BIN" sweep study.ini -o slurm_sw --slurm --resume > s2.out || fail "resume: $(cat s2.out)"
grep -qF "nothing" s2.out || grep -qF "every run is done" s2.out || fail "resume of a done sweep: $(cat s2.out)"
rm slurm_sw/runs/0003/summary.json
"$BIN" sweep study.ini -o slurm_sw --slurm --resume --jobs 2 > s3.out || fail "resume: $(cat s3.out)"
grep -qx '#SBATCH --array=3%2' slurm_sw/sweep.sbatch || fail "resume array: $(grep array slurm_sw/sweep.sbatch)"
sbatch --wait slurm_sw/sweep.sbatch > sb2.out 2>&1 || fail "sbatch (resume): $(cat sb2.out)"
"$BIN" collect slurm_sw > c3.out || fail "collect after resume: $(cat c3.out)"
cut -d, -f5 --complement slurm_sw/sweep.csv > a.csv
diff a.csv b.csv > d.txt || fail "after resume, Slurm and local sweep.csv differ: $(head d.txt)"

# ------------------------------------------------------------- hostile names
# a sweep directory and a sweep file (the job name) with a space, quotes,
# $(...) and '#' (and a backslash in the name: the directory may have none,
# see sbatch_safe in src/sweep.c): sbatch reads --chdir and --job-name whole,
# the task runs in that directory, and nothing planted runs
hd=$'h d"q\'$(touch X1)#x`touch X3`'
hn=$'n a\'m"e$(touch X2)#z\\y'
printf '%s\n' '[sweep]' 'base = base.deck' 'substrate.mu = 6.3 kPa' > "$hn.ini"
"$BIN" sweep "$hn.ini" -o "$hd" --slurm > s4.out 2>&1 || fail "hostile names: $(cat s4.out)"
job=$(sbatch --parsable --wait "$hd/sweep.sbatch" 2> sb3.err) ||
  fail "sbatch (hostile): exit $?, job '$job': $(cat sb3.err) $(cat "$hd"/logs/* 2>&1)"
grep -q '"status":[[:space:]]*"ok"' "$hd/runs/0001/summary.json" || fail "hostile names: run 0001 not ok"
ls "$hd"/logs/slurm-*_1.out >/dev/null 2>&1 || fail "hostile names: no Slurm log in the --chdir"
scontrol show job "${job%%;*}" 2>/dev/null | grep -qF "JobName=$hn" ||
  fail "hostile names: job name: $(scontrol show job "${job%%;*}" 2>&1 | grep -o 'JobName=.*')"
[ -z "$(find "$T" -name 'X[0-9]')" ] || fail "hostile names: a planted command ran"
echo "slurm.sh: Slurm job array = local sweep (4 runs, $(($(wc -l < a.csv) - 1)) rows); resume reran 1; hostile names held"
exit 0
