#!/usr/bin/env bash
# Make a snapshot series (a short Bui column on 2 ranks), then let ParaView open it
# (test_snapshot_paraview.py). Skipped (77) without pvpython.
set -u
exe=$1
src=$2
pvpython=${3:-pvpython}
command -v "$pvpython" > /dev/null || { echo "no pvpython: skipped"; exit 77; }
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_rmaps_base_oversubscribe=1
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
mpiexec -n 2 "$exe" -options_file "$src/inputs/column-bui2008.opts" -particle_spacing 0.005 -time_max_steps 60 \
  -snapshot_every_time 0.001 -output_dir "$work/run" > "$work/run.log" 2>&1 || { cat "$work/run.log"; exit 1; }
"$pvpython" "$src/tests/test_snapshot_paraview.py" "$work/run"
