#!/usr/bin/env bash
# Run the example on 2 ranks, then draw the deposit coloured by initial height.
set -euo pipefail
# shellcheck source=../env.sh
source "$(dirname "$0")/../env.sh"
mpiexec -n 2 build/gransph -options_file examples/column-collapse/input.opts "$@"
"$py" scripts/column_profile.py out/examples/column-collapse --spacing 0.002
"$py" scripts/plot_column.py out/examples/column-collapse --initial 0.2 0.1
