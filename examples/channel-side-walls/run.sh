#!/usr/bin/env bash
# Run the pellet column in its channel on 2 ranks three ways: rough front and back walls (the
# input), frictionless front and back walls, and plane strain; then print each deposit.
set -euo pipefail
# shellcheck source=../env.sh
source "$(dirname "$0")/../env.sh"
out=out/examples/channel-side-walls
run() {
  local name=$1
  shift
  mpiexec -n 2 build/gransph -options_file examples/channel-side-walls/input.opts -output_dir "$out/$name" \
    -output_progress_every 100000 "$@" | grep "^done:"
}
run rough
run smooth-sides -wall_side_condition free_slip
run plane-strain -scene_dim 2
printf '%-14s %10s %10s\n' case run-out height
for name in rough smooth-sides plane-strain; do
  awk -F': ' -v n="$name" '/^runout_m/ {r = $2} /^final_height_m/ {h = $2}
    END {printf "%-14s %8.3f m %8.3f m\n", n, r, h}' "$out/$name/summary.txt"
done
