#!/usr/bin/env bash
# The end of a discharge tells a jam from a dead heap: a plane-strain silo whose slot is 3
# particles wide arches over it and stops with the arch named in the stop reason; with a slot
# 10 particles wide it empties down to a dead heap beside a clear outlet.
set -u
exe=$1
src=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
fail=0
opts=(-options_file "$src/inputs/silo-plane-strain.opts" -particle_spacing 0.04 -silo_particles_interval 0
      -time_end 20 -output_progress_every 1000000)
"$exe" "${opts[@]}" -silo_outlet_width 0.12 -output_dir "$work/narrow" > "$work/narrow.log" 2>&1 || { cat "$work/narrow.log"; exit 1; }
"$exe" "${opts[@]}" -silo_outlet_width 0.4 -output_dir "$work/wide" > "$work/wide.log" 2>&1 || { cat "$work/wide.log"; exit 1; }
if grep -q "^stop_reason: flow stopped: material arches over the outlet" "$work/narrow/summary.txt" \
   && ! grep -q "^particles_over_open_outlet: 0$" "$work/narrow/summary.txt"; then
  echo "ok   narrow slot: $(grep stop_reason "$work/narrow/summary.txt")"
else
  echo "FAIL narrow slot"; grep -E "stop_reason|particles_over" "$work/narrow/summary.txt"; fail=1
fi
if grep -q "^stop_reason: flow stopped (a dead heap remains)" "$work/wide/summary.txt" \
   && grep -q "^particles_over_open_outlet: 0$" "$work/wide/summary.txt" \
   && awk -F': ' '/^discharged_mass_kg/ {d = $2} /^residual_mass_kg/ {r = $2} END {exit !(d > 10 * r)}' "$work/wide/summary.txt"; then
  echo "ok   wide slot: $(grep -E "stop_reason|discharged_mass|residual_mass" "$work/wide/summary.txt" | tr '\n' ' ')"
else
  echo "FAIL wide slot"; grep -E "stop_reason|particles_over|mass" "$work/wide/summary.txt"; fail=1
fi
exit $fail
