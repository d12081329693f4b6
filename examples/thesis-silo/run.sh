#!/usr/bin/env bash
# The main job on 2 ranks, then the flow-rate, wall-stress and level-marker pictures.
set -euo pipefail
cd "$(dirname "$0")/../.."
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_rmaps_base_oversubscribe=1
py=python3
[ -x /usr/bin/python3 ] && py=/usr/bin/python3
mpiexec -n 2 build/gransph -options_file examples/thesis-silo/input.opts "$@"
"$py" scripts/plot_silo.py out/examples/thesis-silo
