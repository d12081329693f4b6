#pragma once
// Per-step time series (CSV), written by rank 0.
#include <cstdio>
#include <memory>
#include <string>

#include "gransph/io/output_dir.hpp"
#include "gransph/particles/run_state.hpp"

namespace gransph {

class TimeSeries {
 public:
  /// Opens `path` on rank 0 (other ranks hold no file). With resume_step >= 0 (a restart), the
  /// rows of an existing `path` before that step are kept.
  TimeSeries(const std::string& path, int rank, long resume_step = -1);
  ~TimeSeries();
  TimeSeries(const TimeSeries&) = delete;
  TimeSeries& operator=(const TimeSeries&) = delete;

  /// Append a row and push it to the file; false if a write has failed (a full disk).
  bool write(const Diagnostics& d, double wall_seconds);
  /// Finish the file under its final name; throws RunError naming it if any write failed. The
  /// destructor does the same without throwing (a run that failed keeps its series).
  void close();
  /// Why a write failed (empty if none has).
  std::string error() const { return file_ ? file_->error() : std::string(); }

 private:
  std::unique_ptr<OutputFile> file_;
  std::string tmp_, path_;
};

}  // namespace gransph
