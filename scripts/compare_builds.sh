#!/usr/bin/env bash
# Bitwise comparison of two gransph binaries on a set of short runs that together take every
# stage of a step: plane strain, 3D, axisymmetric and the quarter model (mirror ghosts), the three
# kernels, continuity and summation density, the elastic and Drucker-Prager laws, artificial
# stress, the stress filter, the pressure-noise pass, no-slip, free-slip and Coulomb walls with
# shear-free wall pairs, dynamic relaxation (with fill lifts and wall slip), silo outflow, ring
# splitting, refinement zones (one rate) and rebalancing on 2 ranks.
#
#   bash scripts/compare_builds.sh OLD_BINARY NEW_BINARY [WORK_DIR]
#
# For each case both binaries run on 2 ranks; the final checkpoints must hold identical
# datasets and clock attributes, and series.csv must be identical apart from its wall-time
# column. Prints one line per case and exits non-zero if any differs. Used to show that a
# restructure leaves the results bit-identical.
#
# GCC contracts a*b + c into one fused multiply-add wherever its inliner and scheduler see the
# pattern (-ffp-contract=fast, its default for C++), so moving code between functions changes
# results in the last bits. For a bitwise check, build both sides with
#   cmake -S . -B build-nc -DCMAKE_CXX_FLAGS=-ffp-contract=off
# where every operation is the one the source writes; on default builds a difference of round-off
# size (a relative 1e-16 .. 1e-12 after a few hundred steps) is what contraction alone gives.
set -euo pipefail
old=$(realpath "$1")
new=$(realpath "$2")
work=${3:-/tmp/gransph-compare}
cd "$(dirname "$0")/.."
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_rmaps_base_oversubscribe=1
py=python3
[ -x /usr/bin/python3 ] && py=/usr/bin/python3
rm -rf "$work"
mkdir -p "$work"

cases=(
  "column2d|-options_file inputs/column-bui2008.opts -particle_spacing 0.004 -time_max_steps 400"
  "column2d-cubic-summation|-options_file inputs/column-bui2008.opts -particle_spacing 0.004 -time_max_steps 300 -kernel_type cubic -density_method summation -stress_filter_every 20 -output_pressure_noise -wall_condition free_slip"
  "column2d-quintic-normalised|-options_file inputs/column-bui2008.opts -particle_spacing 0.005 -time_max_steps 200 -kernel_type quintic -density_method normalised_summation"
  "column3d-coulomb|-options_file inputs/column-pellets-3d.opts -particle_spacing 0.02 -time_max_steps 150"
  "rings-elastic|-options_file inputs/stability/rings.opts -particle_spacing 0.002 -time_max_steps 200 -snapshot_every_time 0"
  "silo2d-relax-slip|-options_file inputs/silo-plane-strain-wall-slip.opts -particle_spacing 0.04 -time_end 0.3"
  "silo2d-filled|-options_file inputs/silo-plane-strain-filled.opts -particle_spacing 0.04 -relax_fill_layers 4 -time_end 0.1"
  "silo2d-flow|-options_file inputs/silo-plane-strain.opts -particle_spacing 0.04 -time_end 0.8 -silo_particles_interval 0"
  "thesis-axi|-options_file inputs/thesis-silo-3d.opts -particle_spacing 0.15 -time_end 2.5 -silo_particles_interval 0"
  "edinburgh-quarter|-options_file inputs/edinburgh-3d-coarse.opts -particle_spacing 0.16 -time_end 0.6 -silo_particles_interval 0"
  "thesis-axi-zones|-options_file inputs/thesis-silo-3d.opts -particle_spacing 0.15 -refine_radii_outlet 1.5,0.75 -time_end 2.2 -silo_particles_interval 0"
)

status=0
for c in "${cases[@]}"; do
  name=${c%%|*}
  args=${c#*|}
  for which in old new; do
    bin=$old
    [ "$which" = new ] && bin=$new
    dir="$work/$name/$which"
    # shellcheck disable=SC2086
    if ! mpiexec -n 2 "$bin" $args -output_dir "$dir" -checkpoint_at_end -output_progress_every 100000 \
         > "$work/$name.$which.log" 2>&1; then
      echo "$name: $which binary failed (see $work/$name.$which.log)"
      status=1
      continue 2
    fi
  done
  if "$py" - "$work/$name/old" "$work/$name/new" <<'EOF'
import glob, os, sys
import h5py
import numpy as np

a, b = sys.argv[1], sys.argv[2]
def last(d):
    files = sorted(glob.glob(os.path.join(d, "checkpoint_*.h5")))
    if not files:
        sys.exit(f"no checkpoint in {d}")
    return files[-1]
fa, fb = last(a), last(b)
if os.path.basename(fa) != os.path.basename(fb):
    sys.exit(f"different final steps: {os.path.basename(fa)} vs {os.path.basename(fb)}")
with h5py.File(fa, "r") as ha, h5py.File(fb, "r") as hb:
    # A dataset only one build writes (a particle array added since) must hold one value
    # throughout: the default it takes in every run that does not use it.
    for h, other in ((ha, hb), (hb, ha)):
        for k in sorted(set(h.keys()) - set(other.keys())):
            x = np.asarray(h[k])
            if x.size and np.any(x != x.flat[0]):
                sys.exit(f"dataset {k} is written by one build only and is not constant")
            print(f"  (dataset {k} written by one build only, constant {x.flat[0] if x.size else '-'})")
    worst, where = 0.0, ""
    for k in sorted(set(ha.keys()) & set(hb.keys())):
        x, y = np.asarray(ha[k]), np.asarray(hb[k])
        if x.shape != y.shape:
            sys.exit(f"dataset {k} differs in shape")
        if x.tobytes() != y.tobytes():
            # Largest difference relative to the dataset's range: round-off or a real change?
            scale = max(np.max(np.abs(x)), 1e-300)
            rel = float(np.max(np.abs(x.astype(float) - y.astype(float)))) / scale
            if rel >= worst:
                worst, where = rel, k
    if where:
        sys.exit(f"datasets differ: largest relative difference {worst:.2e} (in {where})")
    # particle_layout names the arrays: the datasets were compared one by one above.
    skip = {"version", "git", "options", "written_unix_time", "code_git", "code_version", "particle_layout"}
    for k in ha.attrs:
        if k in skip or k not in hb.attrs:
            continue
        x, y = ha.attrs[k], hb.attrs[k]
        if isinstance(x, h5py.Empty) or isinstance(y, h5py.Empty):
            same = isinstance(x, h5py.Empty) and isinstance(y, h5py.Empty)
        else:
            same = np.asarray(x).tobytes() == np.asarray(y).tobytes()
        if not same:
            sys.exit(f"attribute {k} differs: {x} vs {y}")
def series(d):
    rows = open(os.path.join(d, "series.csv")).read().splitlines()
    head = rows[0].split(",")
    drop = [i for i, h in enumerate(head) if "wall" in h]
    return [[v for i, v in enumerate(r.split(",")) if i not in drop] for r in rows]
if series(a) != series(b):
    sys.exit("series.csv differs")
print(os.path.basename(fa))
EOF
  then echo "$name: identical"; else echo "$name: DIFFERS"; status=1; fi
done
exit $status
