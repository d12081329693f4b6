#pragma once
// The outputs of a dynamic relaxation (doc/relaxation.md): its iteration history and the
// material's stress at the end, for profiles (scripts/plot_janssen.py).
#include <mpi.h>

#include <array>
#include <string>
#include <vector>

#include "gransph/particles/particle_set.hpp"

namespace gransph {

/// Rows of (iteration, pseudo-time, dt, |F|/|m g|, KE, KE/MgH) to `path` as CSV (rank 0 only;
/// atomically).
void write_relaxation_history(const std::string& path, const std::vector<std::array<double, 6>>& rows);

/// One row per material particle in global-id order, written by rank 0. Collective.
template <int D>
void write_relaxed_state(const ParticleSet<D>& ps, const std::string& path, MPI_Comm comm);

}  // namespace gransph
