#!/usr/bin/env bash
# Run the example on 2 ranks, then draw the deposit coloured by initial height.
set -euo pipefail
cd "$(dirname "$0")/../.."
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_rmaps_base_oversubscribe=1
py=python3
[ -x /usr/bin/python3 ] && py=/usr/bin/python3
mpiexec -n 2 build/gransph -options_file examples/column-collapse/input.opts "$@"
"$py" scripts/column_profile.py out/examples/column-collapse --spacing 0.002
"$py" scripts/plot_column.py out/examples/column-collapse --initial 0.2 0.1
