#!/usr/bin/env bash
# `eisp evaluate` as a SLURM job array (SPEC §9): one array task per shard (`--shard I/N`,
# `--jobs` from SLURM_CPUS_PER_TASK) writing OUT/shards/<i>/, and a merge job that runs after all
# of them succeeded (afterok) and writes OUT/results.json, results.csv and table.md, the same
# bytes as one `eisp evaluate` with the same options. docs/cluster.md says how to use it.
#
# Usage: evaluate.sh OUT [--shards N] [--partition P] [--account A] [--time T]
#                        [--cpus-per-task C] [--max-running K] [--wait] [--timeout S]
#                        [--] [eisp evaluate options...]
#        evaluate.sh OUT --resubmit [--partition P] ... [--wait]   (only the shards without results)
# Options of this script may stand anywhere after OUT; every other argument (and all after `--`)
# goes to `eisp evaluate` untouched. The eisp binary is $EISP, or build/eisp of this checkout.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
# shellcheck source=common.sh
source "$here/common.sh"

usage() {
  sed -n '7,13s/^# \{0,1\}//p' "$0" >&2
  exit 2
}

[ $# -ge 1 ] || usage
case $1 in -h | --help) usage ;; -*) slurm_die 2 "the first argument is OUT, the output directory (got $1)" ;; esac
out=$(realpath -m "$1")
shift

shards=8 shards_given=0 cpus=1 resubmit=0 wait=0 timeout=""
sbatch_opts=() eval_opts=()
need_value() { [ $# -ge 2 ] || slurm_die 2 "$1 needs a value"; }
while [ $# -gt 0 ]; do
  case $1 in
    --shards) need_value "$@"; shards=$2 shards_given=1; shift 2 ;;
    --partition | --account | --time)
      need_value "$@"; sbatch_opts+=("$1=$2"); shift 2 ;;
    --cpus-per-task) need_value "$@"; cpus=$2; shift 2 ;;
    --max-running) need_value "$@"; max_running=$2; shift 2 ;;
    --timeout) need_value "$@"; timeout=$2; shift 2 ;;
    --wait) wait=1; shift ;;
    --resubmit) resubmit=1; shift ;;
    --) shift; eval_opts+=("$@"); break ;;
    *) eval_opts+=("$1"); shift ;;
  esac
done

[[ $shards =~ ^[1-9][0-9]*$ ]] || slurm_die 2 "--shards: \"$shards\" is not a positive integer"
[[ $cpus =~ ^[1-9][0-9]*$ ]] || slurm_die 2 "--cpus-per-task: \"$cpus\" is not a positive integer"
[[ ${max_running:-1} =~ ^[1-9][0-9]*$ ]] || slurm_die 2 "--max-running: \"$max_running\" is not a positive integer"
for opt in "${eval_opts[@]}"; do
  case $opt in
    --shard | --shard=* | --out | --out=* | --jobs | --jobs=* | -j | -j*)
      slurm_die 2 "$opt: evaluate.sh sets --shard, --jobs (from --cpus-per-task) and --out itself" ;;
  esac
done

slurm_find_conf
command -v sbatch >/dev/null || slurm_die 2 "sbatch not found: run this on a SLURM login node (or start scripts/slurm/local-cluster.sh)"
meta="$out/slurm"

# A new submission: records N, the options and the binary in OUT/slurm/ for the jobs and --resubmit.
prepare_new() {
  [ ! -e "$meta" ] || slurm_die 2 "$out already holds a submission (OUT/slurm/); use --resubmit or another OUT"
  [ ! -e "$out/results.json" ] || slurm_die 2 "$out already holds results.json"
  local eisp=${EISP:-$here/../../build/eisp}
  [ -x "$eisp" ] || slurm_die 2 "eisp binary not found at $eisp (build it: bash scripts/build.sh, or set EISP)"
  mkdir -p "$meta/logs" "$meta/status" "$out/shards"
  realpath "$eisp" >"$meta/eisp"
  echo "$shards" >"$meta/shards"
  if ((${#eval_opts[@]})); then printf '%s\0' "${eval_opts[@]}" >"$meta/evaluate-args"; else : >"$meta/evaluate-args"; fi
  shard_list="1-$shards"
}

# A resubmission: the shards of OUT without results, with the options recorded at submission.
prepare_resubmit() {
  [ -r "$meta/shards" ] || slurm_die 2 "$out holds no submission to resubmit (no OUT/slurm/shards)"
  [ ! -e "$out/table.md" ] || slurm_die 2 "nothing to resubmit: $out/table.md is merged already"
  ((${#eval_opts[@]} == 0)) || slurm_die 2 "--resubmit reuses the recorded evaluate options; drop ${eval_opts[0]}"
  ((shards_given == 0)) || slurm_die 2 "--resubmit keeps the shard count of the submission; drop --shards"
  shards=$(cat "$meta/shards")
  local id queued
  for id in $(slurm_job_field "$out" array | cut -d' ' -f1) $(slurm_job_field "$out" merge); do
    [ "$id" = none ] && continue
    queued=$(squeue -h -j "$id" -o %i 2>/dev/null || true)
    [ -z "$queued" ] || slurm_die 2 "job $id of the last submission is still queued; wait for it or scancel it"
  done
  local missing=() i
  for ((i = 1; i <= shards; i++)); do [ -s "$out/shards/$i/results.json" ] || missing+=("$i"); done
  shard_list=$(IFS=,; echo "${missing[*]}")
  for i in "${missing[@]}"; do rm -f "$meta/status/shard-$i"; done
  rm -f "$meta/status/merge"
}

# N must fit the cluster's array indices (MaxArraySize, 1001 unless configured).
check_array_limit() {
  local size
  size=$(scontrol show config 2>/dev/null | sed -n 's/^MaxArraySize *= *//p')
  ((shards < ${size:-1001})) || slurm_die 2 "--shards $shards is above this cluster's array limit (MaxArraySize ${size:-1001})"
}

# sbatch refused a job (its message is above): cancel what this run submitted; a new submission
# leaves OUT as it found it, so that the corrected command can run.
refused() {
  [ -z "${array_id:-}" ] || scancel "$array_id" 2>/dev/null || true
  if ((!resubmit)); then
    rm -rf "$meta"
    rmdir "$out/shards" 2>/dev/null || true
  fi
  slurm_die 1 "sbatch refused the $1 job; nothing is queued"
}

submit() {
  local eisp list_arg merge_id dependency=() recorded=()
  eisp=$(cat "$meta/eisp")
  [ -s "$meta/evaluate-args" ] && mapfile -d '' recorded <"$meta/evaluate-args"
  if [ -n "$shard_list" ]; then
    list_arg=$shard_list${max_running:+%$max_running}
    array_id=$(sbatch --parsable --job-name=eisp-shard --array="$list_arg" --cpus-per-task="$cpus" \
      "${sbatch_opts[@]}" --output="$meta/logs/shard-%a.log" \
      "$here/shard-task.sh" "$out" "$shards" "$eisp" "${recorded[@]}") || refused array
    array_id=${array_id%%;*}
    dependency=(--dependency="afterok:$array_id" --kill-on-invalid-dep=yes)
    echo "submitted shards $shard_list of $shards as array job $array_id (logs: $meta/logs/shard-<i>.log)"
  fi
  merge_id=$(sbatch --parsable --job-name=eisp-merge "${dependency[@]}" --cpus-per-task=1 "${sbatch_opts[@]}" \
    --output="$meta/logs/merge.log" "$here/merge-task.sh" "$out" "$shards" "$eisp") || refused merge
  merge_id=${merge_id%%;*}
  printf 'array %s %s\nmerge %s\n' "${array_id:-none}" "${shard_list:-none}" "$merge_id" >"$meta/jobs"
  echo "submitted merge as job $merge_id (runs once every shard succeeded; writes $out/table.md)"
  echo "follow: $(slurm_cmd_text squeue -j "${array_id:+$array_id,}$merge_id")"
  echo "        $(slurm_cmd_text sacct -j "${array_id:+$array_id,}$merge_id") (where accounting is enabled)"
  echo "wait:   bash $here/wait.sh $out"
}

array_id=""
if ((resubmit)); then
  prepare_resubmit
else
  check_array_limit
  prepare_new
fi
submit
if ((wait)); then exec bash "$here/wait.sh" "$out" ${timeout:+--timeout "$timeout"}; fi
