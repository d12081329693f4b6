#!/usr/bin/env bash
# Time-step limit: above the CFL limit the run must not produce garbage. It stops with exit
# code 3 and one line naming the step and the particle, and its last checkpoint restarts.
set -u
exe=$1
src=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
opts=(-options_file "$src/inputs/column-bui2008.opts" -particle_spacing 0.005 -output_progress_every 100000)
"$exe" "${opts[@]}" -time_cfl 4 -output_dir "$work/run" -checkpoint_every_steps 5 -checkpoint_keep 0 \
  > "$work/out" 2> "$work/err"
rc=$?
fail=0
[ $rc -eq 3 ] || { echo "FAIL: exit code $rc, expected 3"; fail=1; }
[ "$(wc -l < "$work/err")" -eq 1 ] || { echo "FAIL: stderr is not one line:"; cat "$work/err"; fail=1; }
grep -Eq "step [0-9]+ .*particle [0-9]+ (became non-finite|left the domain|outran the elastic wave speed|at )" "$work/err" ||
  { echo "FAIL: message does not name the step and particle"; cat "$work/err"; fail=1; }
grep -q "warning: -time_cfl 4.* is above 1" "$work/out" || { echo "FAIL: no CFL warning"; fail=1; }
# Energy growth is caught within ten steps, before the state is garbage: the last checkpoint
# written before the blow-up continues at a stable step.
"$exe" "${opts[@]}" -time_cfl 0.3 -output_dir "$work/run" -restart latest \
  -time_max_steps 400 > "$work/out2" 2>&1 ||
  { echo "FAIL: restart from the last checkpoint failed"; tail -3 "$work/out2"; fail=1; }
[ $fail -eq 0 ] && echo "ok: $(cat "$work/err")"
exit $fail
