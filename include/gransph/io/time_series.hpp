#pragma once
// Per-step time series (CSV), written by rank 0.
#include <cstdio>
#include <string>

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

  void write(const Diagnostics& d, double wall_seconds);

 private:
  std::FILE* file_ = nullptr;
  std::string tmp_, path_;
};

}  // namespace gransph
