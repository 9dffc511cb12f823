#!/usr/bin/env bash
# Waits for the latest submission of scripts/slurm/evaluate.sh into OUT (SPEC §9) and says how it
# ended: exit 0 with the merged table, or exit 1 naming each failed shard (its exit status and the
# end of its log) with the one command that re-runs only those; exit 124 at the timeout.
# Usage: wait.sh OUT [--timeout SECONDS]   (default: no timeout; EISP_SLURM_POLL: seconds per poll)
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
# shellcheck source=common.sh
source "$here/common.sh"

[ $# -ge 1 ] || slurm_die 2 "usage: wait.sh OUT [--timeout SECONDS]"
out=$(realpath -m "$1")
shift
timeout=0
while [ $# -gt 0 ]; do
  case $1 in
    --timeout) [[ ${2:-} =~ ^[0-9]+$ ]] || slurm_die 2 "--timeout needs seconds"; timeout=$2; shift 2 ;;
    *) slurm_die 2 "unknown option $1" ;;
  esac
done
meta="$out/slurm"
[ -r "$meta/jobs" ] || slurm_die 2 "$out holds no submission of evaluate.sh (no OUT/slurm/jobs)"
slurm_find_conf
poll=${EISP_SLURM_POLL:-2}
read -r array_id shard_list < <(slurm_job_field "$out" array)
merge_id=$(slurm_job_field "$out" merge)
shards=()
[ "$array_id" = none ] || read -ra shards <<<"$(slurm_expand_list "$shard_list")"

# 0 when job ID still has tasks pending or running, 1 when it left the queue, 2 when squeue failed.
queue_state() {
  local listing
  if ! listing=$(squeue -h -j "$1" -o %i 2>&1); then
    [[ $listing == *"Invalid job id"* ]] && return 1
    echo "wait: squeue failed: $listing" >&2
    return 2
  fi
  [ -n "$listing" ]
}
left_queue() {
  local rc=0
  queue_state "$1" || rc=$?
  ((rc == 1))
}

status_of() { cat "$meta/status/$1" 2>/dev/null || true; }

report_shard() {
  local i=$1 why=$2 log="$meta/logs/shard-$1.log"
  echo "shard $i failed ($why); log: $log"
  [ -r "$log" ] && tail -n 5 "$log" | sed 's/^/    /'
  return 0
}

give_up() {
  scancel "$merge_id" 2>/dev/null || true
  echo "the merge did not run: $out/table.md is not written"
  echo "re-run only the failed shards (and then the merge): bash $here/evaluate.sh $out --resubmit"
  exit 1
}

start=$SECONDS gone=0
declare -A told=()
while :; do
  merge_status=$(status_of merge)
  if [ -n "$merge_status" ]; then
    if [ "$merge_status" = 0 ]; then
      echo "merged $(cat "$meta/shards") shard(s) into $out (results.json, results.csv, table.md):"
      cat "$out/table.md"
      exit 0
    fi
    echo "merge job $merge_id failed (exit $merge_status); log: $meta/logs/merge.log"
    tail -n 10 "$meta/logs/merge.log" 2>/dev/null | sed 's/^/    /'
    exit 1
  fi

  failed=() unfinished=()
  for i in "${shards[@]}"; do
    s=$(status_of "shard-$i")
    if [ -z "$s" ]; then
      unfinished+=("$i")
    elif [ "$s" != 0 ]; then
      failed+=("$i")
      [ -n "${told[$i]:-}" ] || report_shard "$i" "exit $s"
      told[$i]=1
    fi
  done

  if [ "$array_id" = none ] || left_queue "$array_id"; then
    # Left the queue: a shard without a status file was killed or never ran. The status files of
    # the others may still be on their way through a shared file system, hence a few polls' grace.
    if ((${#unfinished[@]})) && ((++gone >= 5)); then
      for i in "${unfinished[@]}"; do report_shard "$i" "no exit status: killed, out of memory or never started"; done
      give_up
    fi
    if ((${#failed[@]})) && ((${#unfinished[@]} == 0)); then give_up; fi
    if ((${#unfinished[@]} == 0)) && left_queue "$merge_id" && ((++gone >= 5)) && [ -z "$(status_of merge)" ]; then
      echo "merge job $merge_id left the queue without an exit status (cancelled?); log: $meta/logs/merge.log"
      give_up
    fi
  fi

  if ((timeout > 0 && SECONDS - start >= timeout)); then
    echo "wait: still not done after $timeout s; queue now:" >&2
    squeue -j "${array_id/none/},$merge_id" >&2 2>/dev/null || true
    exit 124
  fi
  sleep "$poll"
done
