#!/usr/bin/env bash
# The plotting scripts, run by a Python that cannot import their packages (python3 -S: no
# site-packages), stop with one line naming the package to install, not a traceback.
set -u
root=$1
fail=0
for script in "$root"/scripts/plot_*.py "$root"/scripts/pareto.py "$root"/scripts/compare_walls.py; do
  out=$(python3 -S "$script" --help 2>&1)
  rc=$?
  if [ $rc -eq 0 ] || ! grep -q "needs the Python package .*apt-get install python3-" <<<"$out" ||
     grep -q Traceback <<<"$out"; then
    echo "FAIL $(basename "$script") (exit $rc): $out"
    fail=1
  else
    echo "ok   $(basename "$script"): $(tail -1 <<<"$out")"
  fi
done
exit $fail
