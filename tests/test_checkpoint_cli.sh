#!/usr/bin/env bash
# Checkpoint/restart through the command line: a run killed (SIGKILL) in the middle of writing a
# checkpoint restarts from the previous one and ends bit-identical to a straight run (also on
# other rank counts); SIGUSR1/SIGTERM write a checkpoint and stop cleanly; a bad -restart file
# fails with one line naming it and leaves the output directory untouched.
set -u
exe=$1
src=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
fail=0
base=(-options_file "$src/inputs/column-bui2008.opts" -particle_spacing 0.005 -output_series_every 5
      -output_progress_every 10 -checkpoint_every_steps 20 -checkpoint_keep 0)
mpi() { local n=$1; shift; mpiexec -n "$n" --oversubscribe "$@"; }
ok() { echo "ok   $*"; }
bad() { echo "FAIL $*"; fail=1; }
# Particle files without the last column (the owning rank).
same_particles() { cmp -s <(cut -d, -f1-11 "$1") <(cut -d, -f1-11 "$2"); }
# Time series without the wall-clock column.
same_series() { cmp -s <(cut -d, -f1-10 "$1") <(cut -d, -f1-10 "$2"); }

# Straight run: 60 steps, checkpoints at 20, 40, 60.
mpi 2 "$exe" "${base[@]}" -time_max_steps 60 -output_dir "$work/straight" > "$work/straight.log" 2>&1 \
  || { bad "straight run"; tail -5 "$work/straight.log"; }

# Killed half-way through writing the checkpoint of step 40.
GRANSPH_TEST_KILL_IN_CHECKPOINT=2 mpi 2 "$exe" "${base[@]}" -time_max_steps 60 -output_dir "$work/killed" \
  > "$work/killed.log" 2>&1
rc=$?
if [ $rc -ne 0 ] && [ -s "$work/killed/checkpoint_000000020.h5" ] && [ ! -e "$work/killed/checkpoint_000000040.h5" ]; then
  ok "kill -9 during a checkpoint write leaves the previous checkpoint (rc $rc; $(ls "$work/killed" | tr '\n' ' '))"
else
  bad "killed run: rc $rc, files: $(ls "$work/killed" | tr '\n' ' ')"
fi
if mpi 2 "$exe" "${base[@]}" -time_max_steps 60 -output_dir "$work/killed" -restart latest > "$work/resumed.log" 2>&1 \
   && grep -q "restarted from $work/killed/checkpoint_000000020.h5" "$work/resumed.log" \
   && same_particles "$work/killed/particles_final.csv" "$work/straight/particles_final.csv" \
   && same_series "$work/killed/series.csv" "$work/straight/series.csv"; then
  ok "-restart latest after the kill: final state and series.csv identical to the straight run"
else
  bad "restart after kill"; tail -5 "$work/resumed.log"
fi

# Written on 2 ranks, restarted on 1 and on 3.
for n in 1 3; do
  cp -r "$work/straight" "$work/r$n"
  if mpi $n "$exe" "${base[@]}" -time_max_steps 60 -output_dir "$work/r$n" \
       -restart "$work/r$n/checkpoint_000000040.h5" > "$work/r$n.log" 2>&1 \
     && same_particles "$work/r$n/particles_final.csv" "$work/straight/particles_final.csv"; then
    ok "2-rank checkpoint restarted on $n rank(s): identical final state"
  else
    bad "restart on $n rank(s)"; tail -5 "$work/r$n.log"
  fi
done

# SIGUSR1 to mpiexec (forwarded to the ranks), then SIGTERM to a single process.
signal_run() {
  local sig=$1 dir=$2
  shift 2
  "$@" "${base[@]}" -checkpoint_every_steps 0 -time_end 100 -output_dir "$dir" > "$dir.log" 2>&1 &
  local pid=$! i
  for i in $(seq 200); do grep -q "^step" "$dir.log" 2>/dev/null && break; sleep 0.1; done
  kill -"$sig" $pid
  wait $pid
  local rc=$?
  if [ $rc -eq 0 ] && grep -q "received SIG$sig" "$dir.log" && ls "$dir"/checkpoint_*.h5 > /dev/null 2>&1 \
     && grep -q "stop_reason: received SIG$sig" "$dir/summary.txt"; then
    ok "SIG$sig: checkpoint written, clean exit ($(grep -o 'checkpoint at step [0-9]*' "$dir.log"))"
  else
    bad "SIG$sig: rc $rc"; tail -5 "$dir.log"
  fi
}
signal_run USR1 "$work/usr1" mpiexec -n 2 --oversubscribe "$exe"
signal_run TERM "$work/term" "$exe"
step=$(grep -o 'checkpoint at step [0-9]*' "$work/term.log" | grep -o '[0-9]*$')
if "$exe" "${base[@]}" -time_end 100 -time_max_steps $((step + 15)) -output_dir "$work/term" -restart latest \
     > "$work/term2.log" 2>&1 && grep -q "after $((step + 15)) steps" "$work/term2.log"; then
  ok "restart after SIGTERM continues to step $((step + 15))"
else
  bad "restart after SIGTERM"; tail -5 "$work/term2.log"
fi

# A failed start touches nothing.
mkdir -p "$work/keep"
echo sentinel > "$work/keep/series.csv"
echo "not a checkpoint" > "$work/junk.h5"
for arg in "$work/junk.h5" "$work/missing.h5" latest; do
  "$exe" "${base[@]}" -output_dir "$work/keep" -restart "$arg" > "$work/stdout" 2> "$work/stderr"
  rc=$?
  if [ $rc -eq 2 ] && [ "$(wc -l < "$work/stderr")" -eq 1 ] && [ "$(ls "$work/keep")" = series.csv ] \
     && [ "$(cat "$work/keep/series.csv")" = sentinel ] \
     && { [ "$arg" = latest ] && grep -q -- "-restart" "$work/stderr" || grep -q -- "$arg" "$work/stderr"; }; then
    ok "-restart $(basename "$arg"): $(cat "$work/stderr")"
  else
    bad "-restart $arg: rc $rc"; cat "$work/stderr"; ls "$work/keep"
  fi
done

# A fresh run into a directory holding an earlier (longer) run moves that run's files into
# previous/: -restart latest then continues the new run, not the stale checkpoint of the old one.
"$exe" "${base[@]}" -output_dir "$work/again" -time_max_steps 60 > /dev/null 2>&1
"$exe" "${base[@]}" -output_dir "$work/again" -time_max_steps 40 > "$work/stdout" 2>&1
"$exe" "${base[@]}" -output_dir "$work/again" -time_max_steps 50 -restart latest > "$work/restart" 2>&1
if grep -q "moved to .*previous" "$work/stdout" && [ -f "$work/again/previous/checkpoint_000000060.h5" ] \
   && [ ! -f "$work/again/checkpoint_000000060.h5" ] && grep -q "restarted from .*checkpoint_000000040.h5" "$work/restart"; then
  ok "fresh rerun: earlier run set aside in previous/, -restart latest continues the new run"
else
  bad "fresh rerun into an earlier run's directory"; ls "$work/again" "$work/again/previous"; tail -3 "$work/restart"
fi
exit $fail
