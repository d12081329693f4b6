#!/usr/bin/env bash
# Checkpoint write time and file size per million particles.
#
#   scripts/checkpoint_bench.sh [RANKS] [DIR]
#
# Runs the plane-strain and 3D column inputs at a few resolutions for one step each, writing a
# checkpoint (and a snapshot) after it, and prints the time and size of each write scaled to one
# million particles. DIR (default: a temporary directory) must be on the file system you want to
# measure: on a cluster, the parallel file system the runs will use.
set -euo pipefail
cd "$(dirname "$0")/.."
ranks=${1:-2}
dir=${2:-$(mktemp -d)}
mkdir -p "$dir"
exe=build/gransph
export OMPI_ALLOW_RUN_AS_ROOT=${OMPI_ALLOW_RUN_AS_ROOT:-1} OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=${OMPI_ALLOW_RUN_AS_ROOT_CONFIRM:-1}

printf "%-18s %5s %10s %9s %9s %12s %12s %12s\n" input ranks particles ckpt_MB ckpt_s "MB/Mpart" "s/Mpart" "snap_MB/Mpart"
run() {
  local input=$1 dx=$2 name
  name=$(basename "$input" .opts)-$dx
  rm -rf "${dir:?}/$name"
  mpiexec -n "$ranks" --oversubscribe "$exe" -options_file "$input" -particle_spacing "$dx" \
    -time_max_steps 1 -checkpoint_every_steps 1 -snapshot_every_time 1e-9 -output_progress_every 1000000 \
    -output_dir "$dir/$name" > "$dir/$name.log"
  local n mb s snap
  n=$(sed -n 's/.*scene, \([0-9]*\) material + \([0-9]*\) wall.*/\1 \2/p' "$dir/$name.log" | awk '{print $1 + $2}')
  read -r mb s < <(sed -n 's/.*checkpoint at step 1: .* (\([0-9.e+]*\) MB, \([0-9.e+-]*\) s).*/\1 \2/p' "$dir/$name.log")
  snap=$(stat -c %s "$dir/$name/snapshots/snap_000000001.h5")
  awk -v i="$(basename "$input" .opts)" -v r="$ranks" -v n="$n" -v mb="$mb" -v s="$s" -v sn="$snap" 'BEGIN {
    printf "%-18s %5d %10d %9.2f %9.4f %12.1f %12.3f %12.1f\n", i, r, n, mb, s, mb * 1e6 / n, s * 1e6 / n, sn / n }'
}
run inputs/column-bui2008.opts 0.001
run inputs/column-bui2008.opts 0.0005
run inputs/column-bui2008.opts 0.00025
run inputs/column-bui2008.opts 0.00014
run inputs/column-pellets-3d.opts 0.01
run inputs/column-pellets-3d.opts 0.006
