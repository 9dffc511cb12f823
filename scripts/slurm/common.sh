# shellcheck shell=bash
# Shared by evaluate.sh and wait.sh (sourced): the layout of OUT and finding the cluster.
# OUT/shards/<i>/          results of shard i (only once it succeeded: written as <i>.partial first)
# OUT/slurm/shards         the shard count N
# OUT/slurm/evaluate-args  the `eisp evaluate` options, NUL-separated
# OUT/slurm/eisp           the eisp binary the jobs run
# OUT/slurm/jobs           "array ID SHARD-LIST" and "merge ID" of the latest submission
# OUT/slurm/status/<name>  exit status of shard-<i> and merge, written as each task ends
# OUT/slurm/logs/<name>.log

slurm_die() {
  echo "$(basename "$0"): error: $2" >&2
  exit "$1"
}

# Client commands read SLURM_CONF; without it and without a system slurm.conf, use the local
# cluster of local-cluster.sh when one is configured.
slurm_find_conf() {
  [ -n "${SLURM_CONF:-}" ] && return 0
  [ -e /etc/slurm/slurm.conf ] && return 0
  local local_conf="${EISP_SLURM_DIR:-/tmp/eisp-slurm}/slurm.conf"
  if [ -e "$local_conf" ]; then export SLURM_CONF="$local_conf"; fi
  return 0
}

# Prints a command line with SLURM_CONF in front when it is not the system's.
slurm_cmd_text() {
  if [ -n "${SLURM_CONF:-}" ] && [ "$SLURM_CONF" != /etc/slurm/slurm.conf ]; then
    echo "SLURM_CONF=$SLURM_CONF $*"
  else
    echo "$*"
  fi
}

# The value of KEY in OUT/slurm/jobs ("array" -> "ID LIST", "merge" -> "ID").
slurm_job_field() {
  sed -n "s/^$2 //p" "$1/slurm/jobs" 2>/dev/null
}

# Expands "1-3,7" into "1 2 3 7".
slurm_expand_list() {
  local part parts range indices=()
  IFS=, read -ra parts <<<"$1"
  for part in "${parts[@]}"; do
    if [[ $part == *-* ]]; then
      mapfile -t range < <(seq "${part%-*}" "${part#*-}")
      indices+=("${range[@]}")
    else
      indices+=("$part")
    fi
  done
  echo "${indices[*]}"
}
