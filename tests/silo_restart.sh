#!/usr/bin/env bash
# A silo discharge interrupted by a checkpoint and restarted (on another rank count) ends in the
# same state as the uninterrupted run: particles, discharged mass and the flow diagnostics.
set -u
exe=$1
src=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
opts=(-options_file "$src/inputs/silo-plane-strain.opts" -particle_spacing 0.04 -silo_open_time 0.05
      -silo_particles_interval 0 -output_progress_every 100000)
mpiexec -n 2 "$exe" "${opts[@]}" -time_max_steps 2400 -output_dir "$work/straight" > "$work/a.log" 2>&1 || { cat "$work/a.log"; exit 1; }
mpiexec -n 2 "$exe" "${opts[@]}" -time_max_steps 1200 -output_dir "$work/split" > "$work/b.log" 2>&1 || { cat "$work/b.log"; exit 1; }
mpiexec -n 1 "$exe" "${opts[@]}" -time_max_steps 2400 -output_dir "$work/split" -restart latest > "$work/c.log" 2>&1 || { cat "$work/c.log"; exit 1; }
fail=0
strip() { rev "$1" | cut -d, -f2- | rev; }   # all columns but the last (rank)
if ! diff -q <(strip "$work/straight/particles_final.csv") <(strip "$work/split/particles_final.csv") > /dev/null; then
  echo "FAIL: final particles differ after restart"; fail=1
fi
for f in discharged_mass_kg residual_mass_kg; do
  a=$(grep "^$f:" "$work/straight/summary.txt"); b=$(grep "^$f:" "$work/split/summary.txt")
  [ "$a" = "$b" ] || { echo "FAIL: $a vs $b"; fail=1; }
done
if ! diff -q <(cut -d, -f1-2 "$work/straight/silo.csv") <(cut -d, -f1-2 "$work/split/silo.csv") > /dev/null; then
  echo "FAIL: silo.csv differs"; diff <(cut -d, -f1-2 "$work/straight/silo.csv") <(cut -d, -f1-2 "$work/split/silo.csv") | head; fail=1
fi
# Mass balance at every output: discharged + in silo = initial, to round-off.
awk -F, 'NR == 2 { m0 = $2 + $4 } NR > 1 { e = ($2 + $4 - m0) / m0; if (e < 0) e = -e; if (e > 1e-12) bad = 1 }
         END { exit bad }' "$work/straight/silo.csv" || { echo "FAIL: mass balance broken in silo.csv"; fail=1; }
grep -q "^discharged_mass_kg: [1-9]" "$work/straight/summary.txt" || { echo "FAIL: nothing was discharged"; fail=1; }
[ $fail -eq 0 ] && echo "ok: restarted silo discharge identical to the straight run ($(grep discharged_mass_kg "$work/straight/summary.txt"))"
exit $fail
