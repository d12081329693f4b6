#!/usr/bin/env bash
# Relaxation from the command line: a relaxed silo opens and discharges; the history and the
# relaxed stresses are written; a relaxation that does not converge, a TS type that cannot step
# the SPH equations and a misspelt -relax_ts_ option each stop with one line; a restart from a
# checkpoint written after relaxation skips it and continues bit-identically.
set -u
exe=$1
src=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
fail=0
opts=(-options_file "$src/inputs/silo-plane-strain-relaxed.opts" -particle_spacing 0.04 -relax_monitor_every 0
      -output_progress_every 100000)
run() { mpiexec -n "$1" "$exe" "${opts[@]}" "${@:2}"; }
run1() { "$exe" "${opts[@]}" "$@"; }   # one rank, no mpiexec: stderr is gransph's own

run 2 -time_max_steps 400 -output_dir "$work/straight" > "$work/a.log" 2>&1 || { echo "FAIL: relaxed run"; cat "$work/a.log"; exit 1; }
grep -q "relaxation converged in" "$work/a.log" || { echo "FAIL: no convergence line"; fail=1; }
grep -q "outlet opened at t" "$work/a.log" || { echo "FAIL: the outlet did not open after relaxation"; fail=1; }
for f in relaxation.csv relaxed_state.csv summary.txt; do
  [ -s "$work/straight/$f" ] || { echo "FAIL: $f missing"; fail=1; }
done

# Not converged: exit status 3, one line naming the iterations.
run1 -relax_ts_max_steps 30 -output_dir "$work/nc" > "$work/nc.out" 2> "$work/nc.err"
rc=$?
if [ $rc -ne 3 ] || [ "$(wc -l < "$work/nc.err")" -ne 1 ] || ! grep -q "did not converge in 30 iterations" "$work/nc.err"; then
  echo "FAIL: non-convergence (rc $rc)"; cat "$work/nc.err"; fail=1
fi
# Bad TS options: exit status 2, one line naming the option.
for bad in "-relax_ts_type euler" "-relax_ts_max_step 30"; do
  run1 $bad -output_dir "$work/bad" > "$work/bad.out" 2> "$work/bad.err"
  rc=$?
  opt=${bad%% *}
  if [ $rc -ne 2 ] || [ "$(wc -l < "$work/bad.err")" -ne 1 ] || ! grep -q -- "${opt}" "$work/bad.err"; then
    echo "FAIL: $bad (rc $rc)"; cat "$work/bad.err"; fail=1
  fi
done

# Relax, 200 steps, checkpoint; restart (on another rank count) to 400: same particles.
run 2 -time_max_steps 200 -output_dir "$work/split" > "$work/b.log" 2>&1 || { echo "FAIL: split run"; cat "$work/b.log"; exit 1; }
run 1 -time_max_steps 400 -output_dir "$work/split" -restart latest > "$work/c.log" 2>&1 || { echo "FAIL: restart"; cat "$work/c.log"; exit 1; }
grep -q "relaxation skipped" "$work/c.log" || { echo "FAIL: the restart relaxed again"; fail=1; }
strip() { rev "$1" | cut -d, -f2- | rev; }   # all columns but the last (rank)
if ! diff -q <(strip "$work/straight/particles_final.csv") <(strip "$work/split/particles_final.csv") > /dev/null; then
  echo "FAIL: final particles differ after a restart from the relaxed run"; fail=1
fi
[ $fail -eq 0 ] && echo "ok: $(grep 'relaxation converged' "$work/a.log" | sed 's/^ *//')"
exit $fail
