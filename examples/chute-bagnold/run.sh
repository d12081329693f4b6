#!/usr/bin/env bash
# A mu(I) layer of glass beads released on a rough plane at 25 degrees, periodic along the slope,
# run for 5 s on 2 ranks; then its velocity profile against the steady Bagnold flow.
set -euo pipefail
# shellcheck source=../env.sh
source "$(dirname "$0")/../env.sh"
mpiexec -n 2 build/gransph -options_file examples/chute-bagnold/input.opts
"$py" scripts/plot_chute.py out/examples/chute-bagnold
