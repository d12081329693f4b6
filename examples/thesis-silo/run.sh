#!/usr/bin/env bash
# The main job on 2 ranks, then the flow-rate, wall-stress and level-marker pictures.
set -euo pipefail
# shellcheck source=../env.sh
source "$(dirname "$0")/../env.sh"
mpiexec -n 2 build/gransph -options_file examples/thesis-silo/input.opts "$@"
"$py" scripts/plot_silo.py out/examples/thesis-silo
