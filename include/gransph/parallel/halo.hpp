#pragma once
// Moving particles between ranks: migration of owned particles to the owner of their cell, and
// ghost copies of every particle that can pair with one of another rank's (exchange_ghosts).
// Ghosts are rebuilt at each neighbour-list rebuild; update_ghosts refreshes chosen fields of
// the current ghosts between the phases of a step without rebuilding them.
#include <mpi.h>

#include <cstdint>
#include <vector>

#include "gransph/neighbours/cell_grid.hpp"
#include "gransph/neighbours/cell_scales.hpp"
#include "gransph/neighbours/periodic_images.hpp"
#include "gransph/parallel/decomposition.hpp"
#include "gransph/parallel/partition_grid.hpp"
#include "gransph/particles/particle_set.hpp"

namespace gransph {

template <int D>
class Halo {
 public:
  /// Drop ghosts, send owned particles whose cell belongs to another rank there, and append
  /// the particles received. Returns the number of particles this rank sent.
  std::size_t migrate(ParticleSet<D>& ps, const PartitionGrid<D>& parts, const Decomposition& decomp);

  /// Build ghosts: owned particles must be sorted (the send lists index them). Received
  /// ghosts are appended and sorted by cell and global id. A particle goes to the owner of a
  /// partition cell (`parts`) in the background cells next to its own (with `reach` false:
  /// always, whole cells) when it lies within reach of that partition cell's box: `radius` (the list radius) in a uniform run; with `scale` (each owned
  /// particle's scale, refined runs) and `owned` (their largest per cell) radius × (s_i + S) / 2,
  /// S the largest scale among the owner's particles in that cell (sent first, one record per
  /// occupied cell next to another rank). Every particle that can be in a neighbour list of one
  /// of the owner's particles (range radius × the pair's mean scale) is then a ghost there, and
  /// the lists are those that whole cells of ghosts would give. With periodic ends (`periodic`,
  /// images within `radius` of an end) a particle near one end also goes to the ranks that own
  /// the cells around its image at the other: they make the image themselves.
  void exchange_ghosts(ParticleSet<D>& ps, const CellGrid<D>& grid, const PartitionGrid<D>& parts,
                       const Decomposition& decomp, const PeriodicImages<D>* periodic, double radius,
                       bool reach = true, const double* scale = nullptr, const CellScales<D>* owned = nullptr);

  /// Refresh the given per-particle fields of the ghosts from their owners.
  void update_ghosts(ParticleSet<D>& ps, const std::vector<std::vector<double>*>& fields,
                     const Decomposition& decomp) {
    begin_update(ps, fields, decomp);
    finish_update(ps, fields);
  }

  /// The same in two halves, so that work which reads no ghost can run between them: the owned
  /// particles' values are packed and sent here (they may change afterwards), the ghosts'
  /// written by finish_update. The counts per rank are those of the last exchange_ghosts.
  void begin_update(ParticleSet<D>& ps, const std::vector<std::vector<double>*>& fields,
                    const Decomposition& decomp);
  void finish_update(ParticleSet<D>& ps, const std::vector<std::vector<double>*>& fields);

  std::size_t ghosts_sent() const { return send_index_.size(); }

 private:
  /// Send the owned particles of send_index_ (send_count_ per rank) as ghosts and append those
  /// received, a few fields at a time: whole records would make the buffers, kept for the
  /// refreshes, about twice the size the refreshes need, for the whole run (kBatchBytes).
  void send_fields_in_batches(ParticleSet<D>& ps, const Decomposition& decomp);
  void exchange_cell_scales(const CellGrid<D>& grid, const PartitionGrid<D>& parts, const Decomposition& decomp,
                            const CellScales<D>& owned);

  CellScales<D> neighbour_scales_;          // largest scale of other ranks' particles in cells next to mine
  std::vector<int> send_count_;             // particles to each rank
  std::vector<std::size_t> send_index_;     // owned indices, grouped by destination rank
  std::vector<int> recv_count_;             // ghosts from each rank
  std::vector<std::size_t> ghost_slot_;     // k-th received ghost -> its index after sorting
  std::vector<char> sendbuf_, recvbuf_;   // the refreshes' and the ghost exchange's records
  /// The most bytes per record a ghost exchange sends at once: the wall refresh's record
  /// (velocity, stress and density, 10 doubles in 3D), so the exchange grows the buffers no
  /// further than that refresh does (the stress refresh with hourglass control, 14, grows them itself).
  static constexpr std::size_t kBatchBytes = 10 * sizeof(double);
  std::vector<MPI_Request> requests_;       // of an update in flight (begin_update)
};

/// Global number of owned particles (all ranks).
template <int D>
std::int64_t global_count(const ParticleSet<D>& ps, MPI_Comm comm) {
  std::int64_t n = static_cast<std::int64_t>(ps.n_owned);
  MPI_Allreduce(MPI_IN_PLACE, &n, 1, MPI_INT64_T, MPI_SUM, comm);
  return n;
}

}  // namespace gransph
