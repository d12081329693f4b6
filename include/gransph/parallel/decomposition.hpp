#pragma once
// Assignment of background cells to ranks. Cells (not particles) are partitioned so that a
// particle's owner follows from its position alone, and the halo is whole cells: a rank needs
// the particles of every cell adjacent to a cell it owns.
//
// The graph given to METIS has one vertex per occupied cell, weighted by the work in it
// (a material particle counts 12, a wall particle 1: the measured cost per particle and step of
// the two material pair passes plus the stress update, against the one wall extrapolation
// pass, from -log_view of inputs/column-pellets-3d.opts), and an edge to each of the 3^D - 1 face/edge/corner neighbours,
// because those are exactly the cells whose particles interact. Unoccupied cells then take the
// owner of an occupied neighbour by a breadth-first flood, so particles that move into empty
// space always land in an owned cell. With multi-rate steps each sub-step's active set is
// balanced on its own (balance_constraints below).
#include <mpi.h>

#include <algorithm>
#include <cstdint>
#include <vector>

#include "gransph/neighbours/cell_grid.hpp"
#include "gransph/particles/particle_set.hpp"

namespace gransph {

class Decomposition {
 public:
  explicit Decomposition(MPI_Comm comm);

  /// (Re)partition from the current particles. With `keep_close`, new parts are renumbered to
  /// overlap the previous assignment as much as possible, so few particles move.
  /// Returns the number of particles (global) whose owner changes.
  template <int D>
  std::int64_t partition(const CellGrid<D>& grid, const ParticleSet<D>& ps, bool keep_close);

  int owner(std::int64_t cell) const { return owner_[static_cast<std::size_t>(cell)]; }
  const std::vector<int>& owners() const { return owner_; }
  int rank() const { return rank_; }
  int size() const { return size_; }
  MPI_Comm comm() const { return comm_; }

 private:
  MPI_Comm comm_;
  int rank_ = 0, size_ = 1;
  std::vector<int> owner_;
};

/// Work of a particle in the load model above.
inline int particle_work(Kind k) { return k == Kind::Material ? 12 : 1; }

/// Multi-rate steps (time_bins.hpp): the sub-steps of a cycle synchronise the ranks, and the one
/// whose lowest active bin is l updates the particles of bins >= l only. Each such set is a
/// balance constraint of its own (METIS's multi-constraint partitioning): constraint l weighs
/// the particles of bins >= l, so every sub-step is balanced, not just the cycle. One
/// constraint, the work above, where all particles are in bin 0 (single rate).
inline int balance_constraints(int max_time_bin) { return max_time_bin + 1; }

/// The number of balance constraints of these particles (collective).
template <int D>
int balance_constraints(const ParticleSet<D>& ps, MPI_Comm comm) {
  int top = 0;
  for (std::size_t i = 0; i < ps.n_owned; ++i) top = std::max<int>(top, ps.time_bin[i]);
  MPI_Allreduce(MPI_IN_PLACE, &top, 1, MPI_INT, MPI_MAX, comm);
  return balance_constraints(top);
}

}  // namespace gransph
