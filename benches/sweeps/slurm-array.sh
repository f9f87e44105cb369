#!/usr/bin/env bash
# A sweep as a SLURM job array: array task i runs shard i of K (`--shard i/K`),
# and a job that waits for all of them merges the shards into OUT (`ilgap
# merge`), which then holds what one process writes.
#
#   bash benches/sweeps/slurm-array.sh [--linear|--walker] PRESET|CONFIG.json OUT K [options...]
#
# submits both jobs (edit the #SBATCH lines for your cluster). The run is
# `ilgap sweep` (the tabular sweeps), or with --linear `ilgap linear sweep`,
# with --walker `ilgap walker experiment` (the walker grid; give it a longer
# --time); the options after K are that command's. Every task runs with
# --resume, so a task that was killed, timed out or requeued continues where
# it stopped when it runs again (`sbatch --array=i` with the same arguments),
# and the merge refuses to run on incomplete shards. OUT must be on a file
# system that every node sees. On PBS, use PBS_ARRAY_INDEX the same way.
#SBATCH --job-name=ilgap-sweep
#SBATCH --cpus-per-task=2
#SBATCH --time=02:00:00
#SBATCH --output=ilgap-sweep-%A_%a.log
set -euo pipefail

kind=()
command=(sweep)
case ${1:-} in
  --linear) kind=("$1") command=(linear sweep) && shift ;;
  --walker) kind=("$1") command=(walker experiment) && shift ;;
esac
if (($# < 3)); then
  echo "usage: $0 [--linear|--walker] PRESET|CONFIG.json OUT K [options...]" >&2
  exit 2
fi
config=$1 out=$2 shards=$3
shift 3
shard_dir() { echo "$out/shards/shard-$1-of-$shards"; }

if [[ -n ${SLURM_ARRAY_TASK_ID:-} ]]; then
  # One array task: one shard, on the cores SLURM gave it.
  exec "$ILGAP" "${command[@]}" "$config" --shard "$SLURM_ARRAY_TASK_ID/$shards" --resume \
    --quiet --threads "${SLURM_CPUS_PER_TASK:-1}" --out "$(shard_dir "$SLURM_ARRAY_TASK_ID")" "$@"
elif [[ ${ILGAP_SLURM_STEP:-} == merge ]]; then
  dirs=()
  for ((i = 0; i < shards; ++i)); do dirs+=("$(shard_dir "$i")"); done
  exec "$ILGAP" merge --threads "${SLURM_CPUS_PER_TASK:-1}" --out "$out" "${dirs[@]}"
else
  # Submission, on the login node: absolute paths, since jobs start elsewhere.
  root=$(cd "$(dirname "$0")/../.." && pwd)
  ilgap=${ILGAP:-$root/build/ilgap}
  [[ -f $config ]] && config=$(realpath "$config")
  out=$(realpath -m "$out")
  array=$(sbatch --parsable --array="0-$((shards - 1))" --export="ALL,ILGAP=$ilgap" \
    "$0" "${kind[@]}" "$config" "$out" "$shards" "$@")
  merge=$(sbatch --parsable --dependency="afterok:${array%%;*}" --cpus-per-task=1 \
    --job-name=ilgap-merge --export="ALL,ILGAP=$ilgap,ILGAP_SLURM_STEP=merge" \
    "$0" "${kind[@]}" "$config" "$out" "$shards")
  echo "submitted shards as job array $array and the merge as job $merge; results in $out"
fi
