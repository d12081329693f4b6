#!/usr/bin/env bash
# Every input in inputs/ (and its subfolders) parses and runs a few steps (on 2 ranks), writing its outputs;
# each summary.txt carries the figures of its own scene only (a silo's no run-out).
set -u
exe=$1
src=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
fail=0
for f in "$src"/inputs/*.opts "$src"/inputs/*.yaml "$src"/inputs/*/*.opts; do
  [ -e "$f" ] || continue
  name=$(basename "$f")
  case "$f" in *.yaml) flag=-options_file_yaml ;; *) flag=-options_file ;; esac
  # Cluster-size inputs name smaller settings for this check in a "# smoke test:" line.
  extra=$(sed -n 's/^# smoke test: //p' "$f")
  if mpiexec -n 2 --oversubscribe "$exe" $flag "$f" -time_max_steps 20 -output_dir "$work/$name" $extra \
       > "$work/$name.log" 2>&1 \
     && [ -s "$work/$name/series.csv" ] && [ -s "$work/$name/particles_final.csv" ] \
     && [ -s "$work/$name/summary.txt" ]; then
    # The summary carries the figures of its own scene only.
    if grep -q "^scene: silo" "$work/$name/summary.txt" && grep -q "^runout_m:" "$work/$name/summary.txt"; then
      echo "FAIL $name: a silo's summary carries the column's run-out"; fail=1
    elif grep -q "^scene: column" "$work/$name/summary.txt" && ! grep -q "^runout_m:" "$work/$name/summary.txt"; then
      echo "FAIL $name: a column's summary lacks its run-out"; fail=1
    elif grep -q "^scene: chute" "$work/$name/summary.txt" && { grep -q "^runout_m:" "$work/$name/summary.txt" ||
         ! grep -q "^mean_velocity_m_s:" "$work/$name/summary.txt"; }; then
      echo "FAIL $name: a chute's summary carries a run-out or lacks its mean velocity"; fail=1
    else
      echo "ok   $name"
    fi
  else
    echo "FAIL $name"; tail -5 "$work/$name.log"; fail=1
  fi
done
exit $fail
