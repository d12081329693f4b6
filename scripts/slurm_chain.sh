#!/usr/bin/env bash
# A long gransph run as a chain of SLURM jobs, each continuing from the last checkpoint.
#
#   sbatch scripts/slurm_chain.sh inputs/column-bui2008-checkpointed.opts [more gransph options]
#
# Each job runs until its time limit approaches: SLURM then sends SIGUSR1 (--signal below),
# gransph writes a checkpoint and exits cleanly, and the job resubmits itself with
# `-restart latest`. The chain stops when a job ends for any other reason (end time reached, at
# rest, an error) or after MAX_JOBS jobs. Adjust the #SBATCH lines to your cluster.
#
#SBATCH --job-name=gransph
#SBATCH --ntasks=64
#SBATCH --time=24:00:00
#SBATCH --signal=USR1@600
#SBATCH --open-mode=append
#SBATCH --output=gransph-%x.log
set -euo pipefail

opts=${1:?usage: sbatch scripts/slurm_chain.sh OPTIONS_FILE [gransph options]}
shift
extra=("$@")
: "${GRANSPH:=build/gransph}"
: "${MAX_JOBS:=50}"
job=${CHAIN_JOB:-1}

# The output directory: the last -output_dir on the command line, else the options file's.
outdir=$(awk '$1 == "-output_dir" {d = $2} END {print d}' "$opts")
for ((i = 0; i < ${#extra[@]}; ++i)); do
  [ "${extra[i]}" = -output_dir ] && outdir=${extra[i + 1]}
done
: "${outdir:=out}"

restart=()
if ls "$outdir"/checkpoint_*.h5 > /dev/null 2>&1; then
  restart=(-restart latest)
fi
echo "$(date -Is) job $job of at most $MAX_JOBS (SLURM job ${SLURM_JOB_ID:-none}): ${restart[*]:-fresh start}"

# --signal=USR1@600 makes SLURM signal the job steps (srun's tasks) 10 minutes before the limit;
# gransph then needs well under that to write its checkpoint (see doc/checkpoints.md).
# A checkpoint every 30 wall minutes also covers node failures.
set +e
srun "$GRANSPH" -options_file "$opts" "${extra[@]}" "${restart[@]}" -checkpoint_every_wall_minutes 30
rc=$?
set -e

reason=$(sed -n 's/^stop_reason: //p' "$outdir/summary.txt" 2> /dev/null || true)
echo "$(date -Is) job $job finished with exit code $rc: ${reason:-no summary}"
if [ $rc -eq 0 ] && [[ $reason == received* ]] && [ "$job" -lt "$MAX_JOBS" ]; then
  CHAIN_JOB=$((job + 1)) sbatch --export=ALL,CHAIN_JOB=$((job + 1)),GRANSPH="$GRANSPH",MAX_JOBS="$MAX_JOBS" \
    "$0" "$opts" "${extra[@]}"
fi
exit $rc
