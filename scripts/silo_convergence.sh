#!/usr/bin/env bash
# Discharge-rate convergence: the plane-strain silo (inputs/silo-plane-strain.opts) at three
# spacings, 3 s of flow each on 2 ranks; prints the mean flow rate between 1 and 3 s after
# opening against the Beverloo slot prediction.
set -euo pipefail
cd "$(dirname "$0")/.."
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_rmaps_base_oversubscribe=1
py=python3; [ -x /usr/bin/python3 ] && py=/usr/bin/python3
for dx in 0.04 0.02 0.01; do
  out=runs/silo-convergence-dx$dx
  /usr/bin/time -f "%e s wall" mpiexec -n 2 build/gransph -options_file inputs/silo-plane-strain.opts \
    -particle_spacing $dx -time_end 3.2 -silo_particles_interval 0 -output_dir $out -output_progress_every 1000000 | tail -1
  $py - "$out" "$dx" <<'PY'
import csv, sys
run, dx = sys.argv[1], sys.argv[2]
rows = [r for r in csv.DictReader(open(run + "/silo.csv")) if 1.2 <= float(r["time"]) <= 3.2]
w = sum(float(r["flow_rate"]) for r in rows) / len(rows)
s = dict(l.strip().split(": ", 1) for l in open(run + "/summary.txt") if ": " in l)
print(f"dx = {dx} m: mean W (1-3 s after opening) = {w:.1f} kg/s per m, Beverloo slot {float(s['beverloo_kg_s']):.1f}, "
      f"ratio {w / float(s['beverloo_kg_s']):.3f}")
PY
done
