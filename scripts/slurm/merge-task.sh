#!/usr/bin/env bash
# The merge job of scripts/slurm/evaluate.sh (SPEC §9): `eisp merge` of OUT/shards/1..N into OUT
# (results.json, results.csv, table.md). Refuses, naming them, when shard results are missing.
# Usage (by sbatch, after every shard succeeded): merge-task.sh OUT N EISP
set -uo pipefail
out=$1 count=$2 eisp=$3
status="$out/slurm/status/merge"

finish() {
  if [ -d "$out/slurm/status" ]; then echo "$1" >"$status.tmp" && mv -f "$status.tmp" "$status"; fi
  exit "$1"
}

missing=() dirs=()
for ((i = 1; i <= count; i++)); do
  dirs+=("$out/shards/$i")
  [ -s "$out/shards/$i/results.json" ] || missing+=("$i")
done
if ((${#missing[@]})); then
  echo "merge: refusing to merge: no results for shard(s) ${missing[*]} of $count in $out/shards" >&2
  finish 1
fi
"$eisp" merge "${dirs[@]}" --out "$out"
finish $?
