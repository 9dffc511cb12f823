#!/usr/bin/env bash
# One array task of scripts/slurm/evaluate.sh (SPEC §9): shard SLURM_ARRAY_TASK_ID of N of an
# `eisp evaluate`, with --jobs from SLURM_CPUS_PER_TASK, into OUT/shards/<i>/.
# Usage (by sbatch): shard-task.sh OUT N EISP [evaluate options...]
# EISP_SLURM_BREAK_SHARD=i gives shard i an invalid option (to test failure handling).
set -uo pipefail
out=$1 count=$2 eisp=$3
shift 3
i=${SLURM_ARRAY_TASK_ID:?not run as a SLURM array task}
status="$out/slurm/status/shard-$i"
partial="$out/shards/$i.partial"

finish() {
  echo "$1" >"$status.tmp" && mv -f "$status.tmp" "$status"
  exit "$1"
}
# A time limit or scancel ends the task with SIGTERM first: record it.
trap 'echo "shard $i: terminated (time limit or scancel)" >&2; finish 143' TERM

options=("$@")
if [ "${EISP_SLURM_BREAK_SHARD:-}" = "$i" ]; then options+=(--no-such-option-for-shard-"$i"); fi
echo "shard $i/$count on $(hostname) (job ${SLURM_JOB_ID:-?}), $(date -u +%FT%TZ)"
rm -rf "$partial"
"$eisp" evaluate "${options[@]}" --shard "$i/$count" --jobs "${SLURM_CPUS_PER_TASK:-1}" --out "$partial" &
wait $!
rc=$?
if [ "$rc" -eq 0 ]; then
  rm -rf "${out:?}/shards/$i" && mv "$partial" "$out/shards/$i" || rc=1
fi
echo "shard $i/$count: exit $rc"
finish "$rc"
