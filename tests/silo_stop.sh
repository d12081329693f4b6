#!/usr/bin/env bash
# The end of a discharge tells a jam from a dead heap: a plane-strain silo whose slot is 3
# particles wide arches over it and stops with the arch named in the stop reason; with a slot
# 10 particles wide it empties down to a dead heap beside a clear outlet. With smooth walls the
# same silo empties through a long tail: a trickle rule of 20% of the steady W stops it there,
# and its steady W and discharge times agree with silo.csv's own mass series.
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
"$exe" "${opts[@]}" -silo_outlet_width 0.4 -wall_condition free_slip -silo_stop_trickle_fraction 0.2 \
  -output_dir "$work/smooth" > "$work/smooth.log" 2>&1 || { cat "$work/smooth.log"; exit 1; }
if grep -q "^stop_reason: discharge fell to a trickle" "$work/smooth/summary.txt"; then
  echo "ok   smooth walls, trickle rule: $(grep stop_reason "$work/smooth/summary.txt")"
else
  echo "FAIL smooth walls: no trickle stop"; grep -E "stop_reason" "$work/smooth/summary.txt"; fail=1
fi
# The steady W (10% to 50% of the bed out) and the 50% time, from silo.csv by linear
# interpolation, against summary.txt.
for run in wide smooth; do
  if awk -F'[,:] *' -v S="$work/$run/summary.txt" '
      BEGIN { while ((getline l < S) > 0) { split(l, kv, ": "); v[kv[1]] = kv[2] } M = v["initial_mass_kg"] }
      NR > 1 { for (k = 1; k <= 2; ++k) { f = (k == 1 ? 0.1 : 0.5) * M
                 if (!(k in t) && $2 >= f && $2 > pm) t[k] = pt + (f - pm) / ($2 - pm) * ($1 - pt) }
               pt = $1; pm = $2 }
      END { w = 0.4 * M / (t[2] - t[1]); t50 = t[2] - v["open_time_s"]
            printf "  %s: steady W %.6g (summary %s), 50%% out at %.6g s (summary %s)\n", FILENAME, w,
                   v["steady_flow_rate_kg_s"], t50, v["time_50_percent_out_s"]
            ok = w > v["mean_flow_rate_kg_s"] && (w / v["steady_flow_rate_kg_s"] - 1)^2 < 1e-8 \
                 && (t50 - v["time_50_percent_out_s"])^2 < 1e-8
            exit !ok }' "$work/$run/silo.csv"; then
    echo "ok   $run: steady W and 50% time agree with silo.csv, steady W above the mean"
  else
    echo "FAIL $run: steady W or 50% time"; fail=1
  fi
done
exit $fail
