#!/usr/bin/env bash
# Relax the slot on 2 ranks (the outlet then opens for 10 ms), then compare the relaxed vertical
# stress with Janssen's.
set -euo pipefail
cd "$(dirname "$0")/../.."
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_rmaps_base_oversubscribe=1
py=python3
[ -x /usr/bin/python3 ] && py=/usr/bin/python3
mpiexec -n 2 build/gransph -options_file examples/janssen-slot/input.opts "$@"
"$py" scripts/plot_janssen.py out/examples/janssen-slot --diameter 0.4 --fill 1.2 --mu 0.49 --spacing 0.02
