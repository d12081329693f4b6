#pragma once
// Assignment of cells to ranks: the background cells, or each split into sub-cells
// (-decomp_subcells, partition_grid.hpp). Cells (not particles) are partitioned so that a
// particle's owner follows from its position alone, and a rank's ghosts come from the cells
// adjacent to the cells it owns (only those particles that can pair with its own: halo.hpp).
//
// The graph given to METIS has one vertex per occupied cell, weighted by the work in it, and an
// edge to each of the 3^D - 1 face/edge/corner neighbours, because those are exactly the cells
// whose particles interact. A particle's work is its neighbour-list length (the pair passes' cost
// is about the same per list entry for material and wall particles: 21 and 24 ns in the 3D
// pellet column, from -log_view), plus a little for the per-particle updates, in units of 8
// entries (particle_work below); before any lists exist a material particle counts 12 and a wall
// particle 1 (those units in that column). Refined runs need the lists' lengths: a coarse
// particle next to a finer zone lists many times the pairs of one in the bulk. Unoccupied cells
// then take the owner of an occupied neighbour by a breadth-first flood, so particles that move
// into empty space always land in an owned cell. With multi-rate steps each sub-step's active set
// is balanced on its own (balance_constraints below).
#include <mpi.h>

#include <algorithm>
#include <cstdint>
#include <vector>

#include "gransph/parallel/partition_grid.hpp"
#include "gransph/particles/particle_set.hpp"

namespace gransph {

class Decomposition {
 public:
  explicit Decomposition(MPI_Comm comm);

  /// (Re)partition from the current particles. With `keep_close`, new parts are renumbered to
  /// overlap the previous assignment as much as possible, so few particles move.
  /// Returns the number of particles (global) whose owner changes.
  /// `work`: each owned particle's work (particle_work), or null before any lists exist.
  template <int D>
  std::int64_t partition(const PartitionGrid<D>& grid, const ParticleSet<D>& ps, bool keep_close,
                         const std::vector<int>* work = nullptr);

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

/// Work of a particle in the load model above, before any neighbour lists exist.
inline int particle_work(Kind k) { return k == Kind::Material ? 12 : 1; }
/// Work of a particle whose list (the one the pair passes read) has `entries` entries.
inline int particle_work(Kind k, std::uint32_t entries) {
  const std::uint32_t own = k == Kind::Material ? 4 : 1;  // its own updates, in list entries
  return static_cast<int>(std::max<std::uint32_t>(1, (entries + own + 4) / 8));
}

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
