#!/usr/bin/env bash
# Refined walls beyond every material particle's reach are dropped (doc/adaptive.md, "Walls in
# the zones"), and dropping them changes nothing: the Edinburgh axisymmetric input on a Ø 2 m,
# 2 m fill version of its silo, with the default removal depth (the stream falls through the
# whole floor shell, past the outlet's side walls), discharged for 1.2 s, with and without
# -refine_drop_deep_walls: the material's final state and the flow-rate series must be the same
# byte for byte, and the run that drops must have dropped some.
#   deep_walls.sh EXE SRC
set -u
exe=$1
src=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
run() {
  mpiexec -n 2 --oversubscribe "$exe" -options_file "$src/inputs/edinburgh-axi.opts" -silo_diameter 2.0 -silo_height 2.4 \
    -silo_fill_height 2.0 -silo_removal_depth 0 -time_end 1.5 -checkpoint_every_wall_minutes 0 \
    -checkpoint_at_end false -output_progress_every 1000000 -output_dir "$work/$1" -refine_drop_deep_walls "$2" \
    > "$work/$1.log" 2>&1 || { cat "$work/$1.log"; exit 1; }
}
run drop true
run keep false
grep "refinement:" "$work/drop.log" "$work/keep.log"
dropped=$(sed -n 's/.*(\([0-9]*\) refined walls beyond every reach dropped).*/\1/p' "$work/drop.log")
[ -n "$dropped" ] && [ "$dropped" -gt 0 ] || { echo "FAIL: no refined wall was dropped"; exit 1; }
grep -q "beyond every reach dropped" "$work/keep.log" && { echo "FAIL: walls dropped with -refine_drop_deep_walls false"; exit 1; }
grep "^silo: discharged" "$work/drop.log" "$work/keep.log"
grep -q "^silo: discharged 0 kg" "$work/drop.log" && { echo "FAIL: nothing was discharged"; exit 1; }
# The material's rows (kind 0), the rank column left out, in id order.
material() { awk -F, 'NR > 1 && $2 == 0' "$1" | sed 's/,[^,]*$//' | sort -t, -k1,1n; }
material "$work/drop/particles_final.csv" > "$work/drop.material"
material "$work/keep/particles_final.csv" > "$work/keep.material"
n=$(wc -l < "$work/drop.material")
[ "$n" -gt 1000 ] || { echo "FAIL: only $n material rows"; exit 1; }
cmp "$work/drop.material" "$work/keep.material" || { echo "FAIL: dropping $dropped walls changed the material's state"; exit 1; }
cmp "$work/drop/silo.csv" "$work/keep/silo.csv" || { echo "FAIL: dropping $dropped walls changed silo.csv"; exit 1; }
echo "ok   $dropped refined walls dropped; the $n material particles and silo.csv byte-identical"
