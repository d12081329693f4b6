#pragma once
// PETSc log events for each phase of a step, so -log_view shows where the time goes.
#include <petsclog.h>

namespace gransph {

struct LogEvents {
  PetscLogEvent neighbours, compact, halo, migrate, rebalance, walls, rates, stress, forces, integrate, io;
};

/// Registered once; later calls return the same events.
const LogEvents& log_events();

/// RAII scope around one event.
class LogScope {
 public:
  explicit LogScope(PetscLogEvent e) : e_(e) { PetscLogEventBegin(e_, 0, 0, 0, 0); }
  /// An event that synchronises the ranks (a halo exchange): with -log_sync the time spent
  /// waiting for the slowest rank is timed apart, by a barrier before the event begins.
  LogScope(PetscLogEvent e, MPI_Comm comm) : e_(e) {
    PetscLogEventSync(e_, comm);
    PetscLogEventBegin(e_, 0, 0, 0, 0);
  }
  ~LogScope() { PetscLogEventEnd(e_, 0, 0, 0, 0); }
  LogScope(const LogScope&) = delete;
  LogScope& operator=(const LogScope&) = delete;

 private:
  PetscLogEvent e_;
};

}  // namespace gransph
