#!/usr/bin/env bash
# A full disk never loses data silently: runs into a tiny tmpfs output directory must end with
# one line naming the file that could not be written and a non-zero exit (not a crash, not a
# hang, not exit 0 with truncated files). Needs root and mount (as CI has); skipped otherwise.
set -u
exe=$1
src=$2
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_rmaps_base_oversubscribe=1
mnt=$(mktemp -d)
if ! mount -t tmpfs -o size=8k tmpfs "$mnt" 2>/dev/null; then
  echo "cannot mount a tmpfs here (needs root): skipped"
  rmdir "$mnt"
  exit 77
fi
trap 'umount "$mnt" 2>/dev/null; rmdir "$mnt"' EXIT
fail=0
# expect NAME RANKS SIZE PATTERN ARGS...: a fresh tmpfs of SIZE, the run must exit non-zero
# within 60 s with PATTERN on stderr, the last stderr line from gransph, no signal.
expect() {
  local name=$1 ranks=$2 size=$3 pattern=$4
  shift 4
  umount "$mnt" 2>/dev/null
  mount -t tmpfs -o size="$size" tmpfs "$mnt"
  timeout 60 mpiexec -n "$ranks" "$exe" -options_file "$src/inputs/column-bui2008.opts" -output_dir "$mnt/run" "$@" \
    > "$mnt.out" 2> "$mnt.err"
  local rc=$?
  local line
  line=$(grep "^gransph:" "$mnt.err" | head -1)
  if [ "$rc" -eq 0 ]; then echo "FAIL $name: exit 0"; fail=1
  elif [ "$rc" -eq 124 ]; then echo "FAIL $name: hung"; fail=1
  elif [ "$rc" -gt 128 ]; then echo "FAIL $name: killed by signal $((rc - 128))"; fail=1
  elif ! grep -q -- "$pattern" <<< "$line"; then echo "FAIL $name: rc $rc, message: $line"; cat "$mnt.err" | head -5; fail=1
  else
    # Nothing under a final name is cut mid-record: every text file left ends with a newline.
    local cut=""
    for f in "$mnt"/run/*; do
      case "$f" in *.h5|*.part) continue ;; esac
      [ -f "$f" ] && [ -s "$f" ] && [ "$(tail -c 1 "$f" | od -An -c | tr -d ' ')" != '\n' ] && cut="$cut $(basename "$f")"
      [ -f "$f" ] && [ ! -s "$f" ] && cut="$cut $(basename "$f")(empty)"
    done
    if [ -n "$cut" ]; then echo "FAIL $name: truncated files left:$cut"; fail=1
    else echo "ok   $name: rc $rc: $line"
    fi
  fi
  rm -f "$mnt.out" "$mnt.err"
}
# The first checkpoint cannot be written (it used to crash inside MPI_Finalize, or hang on 2 ranks).
expect "checkpoint, 1 rank" 1 8k "checkpoint" -time_max_steps 50 -checkpoint_every_steps 10
expect "checkpoint, 2 ranks" 2 8k "checkpoint" -time_max_steps 50 -checkpoint_every_steps 10
# A ParaView snapshot that does not fit (the same HDF5 path as checkpoints).
expect "snapshot, 2 ranks" 2 64k "snapshot" -time_max_steps 50 -snapshot_every_time 0.001 -checkpoint_at_end false
# The final outputs do not fit: CSV and summary were cut mid-record and the run exited 0.
expect "final outputs, 2 MB" 1 2m "failed" -particle_spacing 0.0015 -time_max_steps 50
expect "final outputs, no checkpoint, 1 MB" 1 1m "particles_final.csv" -particle_spacing 0.0015 -time_max_steps 50 \
  -checkpoint_at_end false
expect "final outputs, 2 ranks" 2 1m "particles_final.csv" -particle_spacing 0.0015 -time_max_steps 50 \
  -checkpoint_at_end false
exit $fail
