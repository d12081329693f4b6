#pragma once
// A particle file (CSV, one row per particle, global-id order) gathered on rank 0: the final
// state that scripts/plot_column.py turns into a picture.
#include <mpi.h>

#include <string>
#include <vector>

#include "gransph/particles/particle_set.hpp"

namespace gransph {

/// Gather per-rank rows of `cols` doubles (flattened in `mine`) to rank 0, sorted by their first
/// column (a global id); other ranks get an empty result.
std::vector<std::vector<double>> gather_rows(const std::vector<double>& mine, int cols, MPI_Comm comm);

/// Gather the owned particles of all ranks to rank 0 as rows of doubles:
/// gid, kind, x[D], v[D], rho, p, q (von Mises), plastic_strain, marker, rank.
template <int D>
std::vector<std::vector<double>> gather_particles(const ParticleSet<D>& ps, MPI_Comm comm);

/// Write the gathered rows to `path` (rank 0 only; atomically).
template <int D>
void write_particles_csv(const std::string& path, const std::vector<std::vector<double>>& rows);

}  // namespace gransph
