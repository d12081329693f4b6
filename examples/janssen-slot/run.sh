#!/usr/bin/env bash
# Relax the slot on 2 ranks (the outlet then opens for 10 ms), then compare the relaxed vertical
# stress with Janssen's.
set -euo pipefail
# shellcheck source=../env.sh
source "$(dirname "$0")/../env.sh"
mpiexec -n 2 build/gransph -options_file examples/janssen-slot/input.opts "$@"
"$py" scripts/plot_janssen.py out/examples/janssen-slot --diameter 0.4 --fill 1.2 --mu 0.49 --spacing 0.02
