#!/usr/bin/env bash
# One experiment grid on a Slurm cluster: a job array whose task I runs shard I of N
# (`cuv sweep --shard I/N`), then a job that waits for the whole array and merges the shards
# (`cuv sweep --merge`) into the outputs one run gives (summary.csv, table.md,
# comparison.md, plots: the same bytes).
#
# Submit from the repository root (this script re-submits itself for the two steps):
#   scenarios/slurm/sweep.sbatch scenarios/fig11_ospa_static.json 40 [OUT_ROOT]
# SCENARIO: the scenario file; N: the number of shards (array tasks); OUT_ROOT (default
# out/slurm/<file stem>): shard I writes OUT_ROOT/shard-I, the merge OUT_ROOT/merged.
# Each task runs `cuv sweep -j $SLURM_CPUS_PER_TASK`. A task that failed or was preempted is
# resubmitted alone, and reuses its finished trials; then the merge by hand:
#   sbatch --array=I --export=ALL,SWEEP_STEP=shard scenarios/slurm/sweep.sbatch SCENARIO N OUT_ROOT
#   sbatch --export=ALL,SWEEP_STEP=merge scenarios/slurm/sweep.sbatch SCENARIO N OUT_ROOT
# Environment:
#   CUV              the cuv binary (default build/release/harness/cli/cuv)
#   SWEEP_SBATCH     extra sbatch options for both steps (e.g. "--partition=short --account=lab")
#   SWEEP_TIME       time limit of one array task (default 02:00:00)
#   SWEEP_CPUS       CPUs per array task (default 2)
#SBATCH --job-name=cuv-sweep
#SBATCH --output=%x-%A_%a.log
set -euo pipefail

usage() { echo "usage: $0 SCENARIO N [OUT_ROOT]" >&2; exit 2; }
cuv="${CUV:-build/release/harness/cli/cuv}"

case "${SWEEP_STEP:-submit}" in
  submit)
    if [ $# -lt 2 ] || [ $# -gt 3 ]; then usage; fi
    scenario="$1"; shards="$2"
    [ -f "$scenario" ] || { echo "$0: $scenario: no such scenario file" >&2; exit 2; }
    [[ "$shards" =~ ^[1-9][0-9]*$ ]] || { echo "$0: N must be a positive integer, got \"$shards\"" >&2; exit 2; }
    [ -x "$cuv" ] || { echo "$0: $cuv: not an executable (build cuv or set CUV)" >&2; exit 2; }
    out="${3:-out/slurm/$(basename "$scenario" .json)}"
    mkdir -p "$out"
    # shellcheck disable=SC2086  # SWEEP_SBATCH is a list of options
    array=$(sbatch --parsable ${SWEEP_SBATCH:-} --array="0-$((shards - 1))" --cpus-per-task="${SWEEP_CPUS:-2}" \
      --time="${SWEEP_TIME:-02:00:00}" --export=ALL,SWEEP_STEP=shard,CUV="$cuv" "$0" "$scenario" "$shards" "$out")
    # shellcheck disable=SC2086
    merge=$(sbatch --parsable ${SWEEP_SBATCH:-} --dependency="afterok:${array%%;*}" --cpus-per-task=1 --time=00:30:00 \
      --export=ALL,SWEEP_STEP=merge,CUV="$cuv" "$0" "$scenario" "$shards" "$out")
    echo "array job $array ($shards shards into $out/shard-*), merge job $merge (into $out/merged)"
    ;;
  shard)
    scenario="$1"; shards="$2"; out="$3"
    "$cuv" sweep "$scenario" --shard "${SLURM_ARRAY_TASK_ID}/$shards" -j "${SLURM_CPUS_PER_TASK:-1}" \
      --out "$out/shard-${SLURM_ARRAY_TASK_ID}" --quiet
    ;;
  merge)
    shards="$2"; out="$3"
    dirs=()
    for ((i = 0; i < shards; ++i)); do dirs+=("$out/shard-$i"); done
    "$cuv" sweep --merge "${dirs[@]}" --out "$out/merged" --quiet
    ;;
  *) echo "$0: unknown SWEEP_STEP \"$SWEEP_STEP\"" >&2; exit 2 ;;
esac
