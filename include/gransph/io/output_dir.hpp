#pragma once
// Output files are written under a temporary name and renamed when complete, so a killed run
// never leaves a half-written file under the final name.
#include <string>

namespace gransph {

/// Create the directory (and parents) if missing; throws InputError naming it on failure.
void ensure_directory(const std::string& dir);

/// Rename tmp -> final atomically; throws RunError on failure.
void commit_file(const std::string& tmp, const std::string& final_name);

}  // namespace gransph
