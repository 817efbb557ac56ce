#!/usr/bin/env bash
# `testbed sweep --emit slurm` for real: starts a single-node Slurm on this machine (munged,
# slurmctld and slurmd, with every key, socket, state, spool, log and pid file in a temp dir and
# free ports, so nothing clashes with a system Slurm or MUNGE), submits a 3-run sweep with
# `sbatch --wait`, collects it, and requires its summary.csv to equal byte for byte that of a local
# `testbed sweep` of the same spec. The daemons it started are always stopped (trap).
# Exit 0 pass, 1 fail, 77 skip (CTest SKIP_RETURN_CODE): not root, Slurm or MUNGE not installed
# (tools/install-deps installs slurm-wlm and munge), `testbed run` missing, or the daemons not up
# within 30 s. KEEP=1 keeps the temp dir.
# Usage: tests/sweep_slurm_test.sh TESTBED_BINARY SOURCE_DIR [SPEC.yaml]
set -euo pipefail

if [[ $# -lt 2 || $# -gt 3 ]]; then
  echo "usage: $0 TESTBED_BINARY SOURCE_DIR [SPEC.yaml]" >&2
  exit 2
fi
testbed=$1
source_dir=$2
say() { echo "sweep_slurm_test: $*" >&2; }
skip() { say "SKIP: $*"; exit 77; }
fail() { say "FAIL: $*"; exit 1; }

[[ $EUID -eq 0 ]] || skip "needs root (slurmd starts the jobs as their user)"
for tool in munged mungekey slurmctld slurmd sbatch sinfo squeue scancel; do
  command -v "$tool" >/dev/null 2>&1 ||
    skip "'$tool' not found: tools/install-deps installs slurm-wlm and munge"
done
[[ -x $testbed ]] || fail "$testbed is not executable"
"$testbed" run --help >/dev/null 2>&1 || skip "$testbed has no 'run' command"

tmp=$(mktemp -d /tmp/sweep_slurm_test.XXXXXX)
chmod 755 "$tmp"  # munged wants every folder above its socket searchable
export SLURM_CONF=$tmp/slurm.conf
daemons=()  # children of this script, never waited for before cleanup: their pids stay theirs
waiter=     # the background sbatch --wait while it runs
cleanup() {
  set +e
  [[ -n $waiter ]] && kill "$waiter" 2>/dev/null
  if [[ ${#daemons[@]} -gt 0 ]]; then
    timeout 10 scancel --full --quiet --user=root >/dev/null 2>&1
    kill "${daemons[@]}" 2>/dev/null
    for _ in $(seq 1 50); do
      alive=0
      for pid in "${daemons[@]}"; do
        # still running: exists and is not a zombie (an ended child waiting to be reaped)
        if kill -0 "$pid" 2>/dev/null && [[ $(ps -o stat= -p "$pid") != Z* ]]; then alive=1; fi
      done
      [[ $alive -eq 0 ]] && break
      sleep 0.1
    done
    kill -KILL "${daemons[@]}" 2>/dev/null
    wait "${daemons[@]}" 2>/dev/null
  fi
  if [[ -n ${KEEP:-} ]]; then say "kept $tmp"; else rm -rf "$tmp"; fi
}
trap cleanup EXIT
trap 'say "interrupted"; exit 1' INT TERM

start=$SECONDS
# MUNGE: a fresh key, its own socket.
mungekey --create --keyfile="$tmp/munge.key" >/dev/null 2>&1 || fail "mungekey --create failed"
munged --foreground --force --socket="$tmp/munge.sock" --key-file="$tmp/munge.key" \
  --pid-file="$tmp/munged.pid" --seed-file="$tmp/munged.seed" --log-file="$tmp/munged.log" \
  >"$tmp/munged.out" 2>&1 &
daemons+=($!)
for _ in $(seq 1 100); do [[ -S $tmp/munge.sock ]] && break; sleep 0.1; done
[[ -S $tmp/munge.sock ]] || { cat "$tmp/munged.out" >&2; skip "munged did not come up"; }

# Slurm: one node, this machine, ports nobody listens on.
host=$(hostname -s)
free_ports='import socket
s = [socket.socket() for _ in range(2)]
for x in s: x.bind(("127.0.0.1", 0))
print(*[x.getsockname()[1] for x in s])'
read -r ctld_port slurmd_port < <(python3 -c "$free_ports" 2>/dev/null ||
  echo "$((20000 + RANDOM % 20000)) $((40000 + RANDOM % 20000))")
mkdir -p "$tmp/state" "$tmp/spool"
cat >"$SLURM_CONF" <<EOF
ClusterName=sweeptest
SlurmctldHost=$host(127.0.0.1)
SlurmctldPort=$ctld_port
SlurmdPort=$slurmd_port
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
AuthInfo=socket=$tmp/munge.sock
CredType=cred/munge
StateSaveLocation=$tmp/state
SlurmdSpoolDir=$tmp/spool
SlurmctldPidFile=$tmp/slurmctld.pid
SlurmdPidFile=$tmp/slurmd.pid
SlurmctldLogFile=$tmp/slurmctld.log
SlurmdLogFile=$tmp/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
MpiDefault=none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
ReturnToService=2
MailProg=/bin/true
NodeName=$host NodeAddr=127.0.0.1 CPUs=$(nproc) RealMemory=100 State=UNKNOWN
PartitionName=debug Nodes=$host Default=YES MaxTime=INFINITE State=UP
EOF
slurmctld -D -c >"$tmp/slurmctld.out" 2>&1 &
daemons+=($!)
slurmd -D -N "$host" >"$tmp/slurmd.out" 2>&1 &
daemons+=($!)
state=
for _ in $(seq 1 30); do
  state=$(sinfo -h -n "$host" -o %t 2>/dev/null || true)
  [[ $state == idle ]] && break
  sleep 1
done
if [[ $state != idle ]]; then
  tail -n 5 "$tmp"/slurm{ctld,d}.{out,log} >&2 2>/dev/null || true
  skip "the Slurm node is not idle after 30 s (state '${state:-none}')"
fi
say "munged, slurmctld and slurmd up in $((SECONDS - start)) s"

# 3 runs of 3 s of the restaurant loop at 320x240, or the sweep spec given as the third argument
# (e.g. scenarios/sweeps/three_scenarios.yaml: 3 scenarios x 5 seeds, a few minutes).
if [[ -n "${3:-}" ]]; then
  # The copy's relative paths ("../scenarios/...") made absolute against the spec's folder.
  sed "s|\.\./|$(cd "$(dirname "$3")/.." && pwd)/|g" "$3" >"$tmp/spec.yaml"
else
  cat >"$tmp/spec.yaml" <<EOF
name: slurm-test
scenarios: [$source_dir/scenarios/restaurant_loop.yaml]
seeds: [1, 2, 3]
duration: 3
threads: 1
set: {sim.camera.width: 320, sim.camera.height: 240, particles: 5}
EOF
fi

t=$SECONDS
# Exit 3 (an expectation failed) is a result to compare, not a failure of the sweep, for a given
# spec; the built-in one must pass.
ok_codes=" 0 "
[[ -n "${3:-}" ]] && ok_codes=" 0 3 "
code=0
"$testbed" sweep "$tmp/spec.yaml" --out "$tmp/local" --jobs 2 >"$tmp/local.out" 2>&1 || code=$?
[[ $ok_codes == *" $code "* ]] || { cat "$tmp/local.out" >&2; fail "the local sweep exits $code"; }
say "local sweep: $((SECONDS - t)) s"

t=$SECONDS
"$testbed" sweep "$tmp/spec.yaml" --out "$tmp/slurm" --emit slurm >"$tmp/emit.out" 2>&1 ||
  { cat "$tmp/emit.out" >&2; fail "--emit slurm failed"; }
runs=$(wc -l <"$tmp/slurm/jobs.txt")
grep -q "^#SBATCH --array=0-$((runs - 1))\$" "$tmp/slurm/sweep.sbatch" ||
  fail "sweep.sbatch has no --array=0-$((runs - 1))"
# In the background so that a signal reaches the trap at once (bash defers traps during a
# foreground command).
(cd "$tmp" && exec timeout $((90 + 60 * runs)) sbatch --wait --quiet "$tmp/slurm/sweep.sbatch") &
waiter=$!
status=0
wait "$waiter" || status=$?
waiter=
[[ $status -eq 0 ]] ||
  { cat "$tmp"/slurm/runs/slurm-*.out >&2 2>/dev/null || true; fail "sbatch --wait failed"; }
say "Slurm array ($runs tasks): $((SECONDS - t)) s"
code=0
"$testbed" sweep --collect "$tmp/slurm" >"$tmp/collect.out" 2>&1 || code=$?
[[ $ok_codes == *" $code "* ]] ||
  { cat "$tmp/collect.out" >&2; fail "--collect of the Slurm sweep exits $code"; }

cmp "$tmp/local/summary.csv" "$tmp/slurm/summary.csv" ||
  { diff "$tmp/local/summary.csv" "$tmp/slurm/summary.csv" >&2; fail "summary.csv differs"; }
if [[ -z "${3:-}" ]]; then
  [[ $(grep -c ',passed,0,' "$tmp/slurm/summary.csv") -eq $runs ]] || fail "not $runs passed runs"
fi
cat "$tmp/slurm/summary.csv" >&2
say "PASS: identical summary.csv ($runs runs) in $((SECONDS - start)) s"
