#!/usr/bin/env bash
# Two hoppers at the same wall friction (phi_w = 20 deg, mu_w = 0.364) on 2 ranks: a steep one
# (15 deg) that discharges in mass flow and a flat one (55 deg) in funnel flow. Each is classified
# as scripts/hopper_regime.py does, and plot_silo.py draws its level markers.
set -euo pipefail
# shellcheck source=../env.sh
source "$(dirname "$0")/../env.sh"
for case in "mass 15" "funnel 55"; do
  set -- $case
  out=out/examples/hopper-regime/$1
  mpiexec -n 2 build/gransph -options_file examples/hopper-regime/input.opts \
    -silo_hopper_half_angle "$2" -wall_friction 0.364 -output_dir "$out"
  "$py" scripts/hopper_regime.py --classify "$out" cone "$2"
  "$py" scripts/plot_silo.py "$out" --times 4 8
done
# A third run: the flat hopper again, but lined (the hopper's own walls smooth, phi_w = 5 deg,
# under the same rough vertical walls): Jenike's limit follows the hopper's friction, 52.5 deg.
out=out/examples/hopper-regime/lined
mpiexec -n 2 build/gransph -options_file examples/hopper-regime/input.opts -silo_hopper_half_angle 45 \
  -wall_friction 0.364 -wall_hopper_condition coulomb -wall_hopper_friction 0.0875 -output_dir "$out"
"$py" scripts/hopper_regime.py --classify "$out" cone 45
