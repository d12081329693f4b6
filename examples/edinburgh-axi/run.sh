#!/usr/bin/env bash
# The Edinburgh silo on 2 ranks (about 32 minutes), then the flow-rate, wall-stress and
# level-marker pictures (six bands, as in the experiment's photographs).
set -euo pipefail
# shellcheck source=../env.sh
source "$(dirname "$0")/../env.sh"
mpiexec -n 2 build/gransph -options_file examples/edinburgh-axi/input.opts "$@"
"$py" scripts/plot_silo.py out/examples/edinburgh-axi --times 0 30 60 120 --bands 6
