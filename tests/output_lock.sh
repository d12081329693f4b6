#!/usr/bin/env bash
# One run at a time in an output directory: a second run into a directory in use is refused
# with one line naming the directory and the holder, and leaves the first run's files alone; a
# lock left by a killed run is taken over; a run that ends (also by an error) releases it.
set -u
exe=$1
src=$2
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_rmaps_base_oversubscribe=1
work=$(mktemp -d)
trap 'kill -9 $first 2>/dev/null; rm -rf "$work"' EXIT
out="$work/out"
fail=0
run() { "$exe" -options_file "$src/inputs/column-bui2008.opts" -output_dir "$out" "$@"; }
# A long first run, held until the lock is there.
"$exe" -options_file "$src/inputs/column-bui2008.opts" -output_dir "$out" -time_max_steps 100000000 -time_end 1e9 \
  -stop_at_rest false -output_progress_every 100000000 > "$work/first.log" 2>&1 &
first=$!
for _ in $(seq 100); do [ -f "$out/.gransph.lock" ] && break; sleep 0.1; done
if [ ! -f "$out/.gransph.lock" ]; then echo "FAIL: the first run took no lock"; exit 1; fi
sleep 0.5
before=$(ls "$out")
run -time_max_steps 5 > "$work/second.log" 2> "$work/second.err"
rc=$?
if [ $rc -ne 2 ]; then echo "FAIL: second run exit $rc (expected 2)"; fail=1; fi
if [ "$(wc -l < "$work/second.err")" -ne 1 ] || ! grep -q "in use by another run (pid $first" "$work/second.err"; then
  echo "FAIL: second run's message:"; cat "$work/second.err"; fail=1
else
  echo "ok   second run refused: $(cat "$work/second.err")"
fi
if [ "$(ls "$out")" != "$before" ] || [ -e "$out/previous" ]; then echo "FAIL: the first run's files were moved"; fail=1; fi
# Killed: the lock stays, stale; the next run takes it over and ends normally, releasing it.
kill -9 $first
wait $first 2>/dev/null
[ -f "$out/.gransph.lock" ] || { echo "FAIL: no stale lock after kill -9 (the test needs one)"; fail=1; }
if run -time_max_steps 5 > "$work/third.log" 2>&1; then echo "ok   a stale lock is taken over"
else echo "FAIL: stale lock not taken over:"; tail -2 "$work/third.log"; fail=1; fi
[ -f "$out/.gransph.lock" ] && { echo "FAIL: lock left after a normal end"; fail=1; }
# A run that fails (bad restart file) releases the lock too.
run -time_max_steps 5 -restart "$work/none.h5" > /dev/null 2>&1
[ -f "$out/.gransph.lock" ] && { echo "FAIL: lock left after an error"; fail=1; }
# A lock held on another host is respected while fresh ...
printf 'another-host 1\n' > "$out/.gransph.lock"
run -time_max_steps 5 > /dev/null 2> "$work/fourth.err"
if [ $? -eq 2 ] && grep -q "on host another-host" "$work/fourth.err"; then echo "ok   a lock from another host is respected"
else echo "FAIL: lock from another host:"; cat "$work/fourth.err"; fail=1; fi
# ... and taken over once it has not been touched for 10 minutes (a job killed hard on another
# node: the owner touches its lock every minute).
touch -d "-11 minutes" "$out/.gransph.lock"
if run -time_max_steps 5 > "$work/fifth.log" 2>&1; then echo "ok   a silent lock from another host is taken over"
else echo "FAIL: silent lock from another host not taken over:"; tail -2 "$work/fifth.log"; fail=1; fi
exit $fail
