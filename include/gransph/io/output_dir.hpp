#pragma once
// Output files are written under a temporary name and renamed when complete, so a killed run
// never leaves a half-written file under the final name.
#include <cstdio>
#include <memory>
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

/// One run at a time in an output directory: the lock file DIR/.gransph.lock holds the host and
/// pid of the run that owns it, and goes when that run ends (normally or by an error). A thread
/// of the owner touches it every lock_heartbeat_seconds for as long as the process lives (also
/// through a long relaxation or checkpoint write). A lock is stale, and taken over, when
/// its process is gone from this host, or when it was not touched for lock_stale_seconds (a job
/// killed hard on another node of a cluster); any other lock is refused with InputError naming
/// the directory and the holder. Rank 0 only (the caller broadcasts).
inline constexpr double lock_heartbeat_seconds = 60.0;
inline constexpr double lock_stale_seconds = 600.0;

class OutputLock {
 public:
  OutputLock() = default;
  explicit OutputLock(const std::string& dir);
  ~OutputLock();
  OutputLock(const OutputLock&) = delete;
  OutputLock& operator=(const OutputLock&) = delete;
  OutputLock(OutputLock&&) = delete;
  OutputLock& operator=(OutputLock&&) = delete;

 private:
  void release();
  std::string path_;
  struct Heartbeat;
  std::unique_ptr<Heartbeat> heartbeat_;
};

/// A text output written under `path.part` and renamed to `path` once complete. A full disk
/// shows up only when buffered data reach it, so commit() flushes, syncs and closes, checks every
/// step, and only then renames; any failure throws RunError "writing PATH failed: why" and
/// removes the partial file, leaving an earlier `path` untouched. A file never committed is
/// removed when the object goes away.
class OutputFile {
 public:
  /// Throws RunError naming the file if it cannot be created.
  explicit OutputFile(std::string path);
  ~OutputFile();
  OutputFile(const OutputFile&) = delete;
  OutputFile& operator=(const OutputFile&) = delete;

  std::FILE* get() { return file_; }
  /// Push buffered rows to the file (a series written as the run goes); false once a write has
  /// failed.
  bool flush();
  bool failed() const { return failed_; }
  /// Why the first failed write failed.
  const std::string& error() const { return error_; }
  const std::string& path() const { return path_; }
  void commit();

 private:
  std::string path_, tmp_;
  std::FILE* file_ = nullptr;
  bool failed_ = false;
  std::string error_;
};

}  // namespace gransph
