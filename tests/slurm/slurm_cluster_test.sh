#!/usr/bin/env bash
# End-to-end test of cluster runs (SPEC §9) on a real single-node SLURM: starts its own
# local-cluster.sh cluster, runs scripts/slurm/evaluate.sh with 4 array shards and checks that the
# merged results.json, results.csv and table.md are the bytes of one `eisp evaluate`; then a run
# whose shard 3 gets an invalid option must name that shard, never merge, and recover with
# `--resubmit`; then stops the cluster and checks its daemons are gone. No SLURM, no pass.
# Usage: slurm_cluster_test.sh EISP_BINARY WORK_DIR   (as root: the cluster installs and runs as root)
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
# The `eisp evaluate` options of every run below.
EVAL_OPTS=(--cases "$here/cases.json" --scenarios 3 --policies eisp,eisp-adaptive,greedy)

eisp=$(realpath "$1") work=$(realpath -m "$2")
slurm="$here/../../scripts/slurm"
export EISP="$eisp"
# A cluster of its own (state, ports), beside any local cluster someone is trying out.
EISP_SLURM_DIR=$(mktemp -d /tmp/eisp-slurm-test.XXXXXX)
export EISP_SLURM_DIR EISP_SLURM_PORT=${EISP_SLURM_TEST_PORT:-6917}
export SLURM_CONF="$EISP_SLURM_DIR/slurm.conf" EISP_SLURM_POLL=1

fail() {
  echo "slurm cluster test: FAIL: $*" >&2
  exit 1
}
cleanup() {
  local rc=$?
  bash "$slurm/local-cluster.sh" stop >/dev/null 2>&1 || true
  if ((rc == 0)); then rm -rf "$EISP_SLURM_DIR"; else echo "cluster state kept in $EISP_SLURM_DIR" >&2; fi
}
trap cleanup EXIT

rm -rf "$work" && mkdir -p "$work"
bash "$slurm/local-cluster.sh" start || fail "the local SLURM cluster did not start (its logs are above)"
daemon_pids=$(cat "$EISP_SLURM_DIR/munge/munged.pid" "$EISP_SLURM_DIR/run/slurmctld.pid" "$EISP_SLURM_DIR/run/slurmd.pid")

"$eisp" evaluate "${EVAL_OPTS[@]}" --out "$work/single" >/dev/null 2>"$work/single.log" ||
  fail "single-process eisp evaluate failed: $(cat "$work/single.log")"

# Four shards, merged: the same bytes as the single run.
bash "$slurm/evaluate.sh" "$work/ok" --shards 4 "${EVAL_OPTS[@]}" --wait --timeout 90 >"$work/ok.out" 2>&1 ||
  fail "the 4-shard run did not finish: $(cat "$work/ok.out")"
for f in results.json results.csv table.md; do
  cmp "$work/single/$f" "$work/ok/$f" || fail "$f of the 4-shard run differs from the single run"
done
for i in 1 2 3 4; do
  grep -q "shard $i/4, 1 job(s)" "$work/ok/slurm/logs/shard-$i.log" ||
    fail "shard-$i.log does not show \`eisp evaluate --shard $i/4 --jobs 1\` run by SLURM"
done
rows=$(grep -c '"case":' "$work/ok/results.json")
# A row per (scenario, policy): 2 cases x 3 scenarios x 3 policies.
[ "$rows" -eq 18 ] || fail "merged results.json holds $rows rows, want 2 cases x 3 scenarios x 3 policies"

# Shard 3 fails: the merge never runs, the output names shard 3 and how to re-run it.
cpus=$(($(nproc) >= 2 ? 2 : 1))
rc=0
EISP_SLURM_BREAK_SHARD=3 bash "$slurm/evaluate.sh" "$work/bad" --shards 4 --cpus-per-task "$cpus" "${EVAL_OPTS[@]}" \
  --wait --timeout 90 >"$work/bad.out" 2>&1 || rc=$?
cat "$work/bad.out"
[ "$rc" -eq 1 ] || fail "a run with a failing shard exited $rc, want 1"
grep -q '^shard 3 failed (exit 2)' "$work/bad.out" || fail "the output does not name shard 3 as failed"
grep -q -- '--no-such-option-for-shard-3' "$work/bad.out" || fail "the output does not show shard 3's error"
! grep -q '^shard [124] failed' "$work/bad.out" || fail "a shard that succeeded is reported as failed"
grep -q "evaluate.sh $work/bad --resubmit" "$work/bad.out" || fail "the output does not give the re-run command"
[ ! -e "$work/bad/table.md" ] && [ ! -e "$work/bad/results.json" ] || fail "a failed run left merged results"
[ ! -e "$work/bad/slurm/status/merge" ] || fail "the merge job ran although shard 3 failed"
grep -q "shard 1/4, $cpus job(s)" "$work/bad/slurm/logs/shard-1.log" ||
  fail "--cpus-per-task $cpus did not reach eisp evaluate --jobs"

# The merge refuses to run without every shard.
rc=0
bash "$slurm/merge-task.sh" "$work/bad" 4 "$eisp" >"$work/merge.out" 2>&1 || rc=$?
[ "$rc" -ne 0 ] && grep -q 'no results for shard(s) 3 of 4' "$work/merge.out" ||
  fail "merge with shard 3 missing did not refuse: $(cat "$work/merge.out")"
[ ! -e "$work/bad/table.md" ] || fail "the refused merge wrote table.md"

# The documented re-run: only shard 3, then the merge, and the same bytes as the single run.
bash "$slurm/evaluate.sh" "$work/bad" --resubmit --wait --timeout 90 >"$work/resubmit.out" 2>&1 ||
  fail "--resubmit did not finish: $(cat "$work/resubmit.out")"
grep -q '^submitted shards 3 of 4 ' "$work/resubmit.out" || fail "--resubmit did not submit exactly shard 3"
for f in results.json results.csv table.md; do
  cmp "$work/single/$f" "$work/bad/$f" || fail "$f after --resubmit differs from the single run"
done

bash "$slurm/local-cluster.sh" stop || fail "local-cluster.sh stop failed"
# A daemon that exited but is not reaped yet (state Z) is gone.
for pid in $daemon_pids; do
  state=$(sed 's/^.*) //; s/ .*//' "/proc/$pid/stat" 2>/dev/null || true)
  [ -z "$state" ] || [ "$state" = Z ] || fail "daemon $pid ($(cat "/proc/$pid/comm")) still runs after stop"
done
! bash "$slurm/local-cluster.sh" status >/dev/null || fail "status reports a running cluster after stop"
echo "slurm cluster test: PASS (4 shards merged byte-identical; failed shard 3 named and resubmitted)"
