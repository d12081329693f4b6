#pragma once
// Output files are written under a temporary name and renamed when complete, so a killed run
// never leaves a half-written file under the final name.
#include <string>

namespace gransph {

/// Create the directory (and parents) if missing; throws InputError naming it on failure.
void ensure_directory(const std::string& dir);

/// A fresh run (not a restart) into a directory that holds an earlier run's files moves them
/// into dir/previous (replacing what an older run left there), so the new run's snapshots and
/// checkpoints are never mixed with stale ones (-restart latest picks the highest step) and
/// one mistaken rerun loses nothing. Returns how many entries were moved.
int set_aside_earlier_run(const std::string& dir);

/// Rename tmp -> final atomically; throws RunError on failure.
void commit_file(const std::string& tmp, const std::string& final_name);

}  // namespace gransph
