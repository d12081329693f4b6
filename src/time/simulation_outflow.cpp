#include "gransph/time/simulation.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "gransph/physics/kernels.hpp"

#include "simulation_instances.hpp"

// Particles that leave or split: outflow below the outlet, and axisymmetric ring splitting.

namespace gransph {

template <class Geo, class Kernel>
void Simulation<Geo, Kernel>::remove_outflow() {
  if (outflow_level_ <= -1e299) return;
  auto below = [&](const ParticleSet<D>& ps, std::size_t i) {
    return ps.kind[i] == Kind::Material && ps.x[D - 1][i] < outflow_level_;
  };
  ParticleSet<D> removed;
  extract_particles(below, removed);
  tally_removed(removed);
}

template <class Geo, class Kernel>
void Simulation<Geo, Kernel>::remove_escaped_outflow() {
  if (outlet_level_ <= -1e299) return;
  // Material out of the box, below the outlet or beyond the container's walls.
  auto escaped = [&](const ParticleSet<D>& ps, std::size_t i) {
    if (ps.kind[i] != Kind::Material) return false;
    std::array<double, D> p;
    for (int d = 0; d < D; ++d) p[d] = ps.x[d][i];
    if (grid_.contains(p)) return false;
    return departed(i) || (outside_container_ && outside_container_(p));
  };
  bool any = false;
  for (std::size_t i = 0; i < ps_.n_owned && !any; ++i) any = escaped(ps_, i);
  int flag = any;
  MPI_Allreduce(MPI_IN_PLACE, &flag, 1, MPI_INT, MPI_MAX, comm_);
  if (!flag) return;
  remove_particles(escaped);
}

template <class Geo, class Kernel>
void Simulation<Geo, Kernel>::split_rings() {
  if constexpr (Geo::axisymmetric) {
    const double dx = settings_.spacing, limit = settings_.ring_split_area * dx * dx;
    if (limit <= 0.0) return;
    // The cross-section is the ring's planar mass over its density. Within half a spacing of
    // the axis a ring's section spans the axis and m / r no longer measures it.
    auto section = [&](std::size_t i) {
      return ps_.mass[i] / (2.0 * std::numbers::pi * std::max(std::abs(ps_.x[0][i]), 0.5 * dx) * ps_.rho[i]);
    };
    std::vector<std::size_t> parents;
    std::vector<std::int64_t> parent_ids;
    for (std::size_t i = 0; i < ps_.n_owned; ++i) {
      if (ps_.kind[i] != Kind::Material) continue;
      if (section(i) > limit) {
        parents.push_back(i);
        parent_ids.push_back(ps_.gid[i]);
      }
    }
    // New ids follow the global order of the parents' ids: the same on any number of ranks.
    int ranks = 1;
    MPI_Comm_size(comm_, &ranks);
    std::vector<int> counts(ranks), offsets(ranks, 0);
    int mine = static_cast<int>(parents.size());
    MPI_Allgather(&mine, 1, MPI_INT, counts.data(), 1, MPI_INT, comm_);
    for (int k = 1; k < ranks; ++k) offsets[k] = offsets[k - 1] + counts[k - 1];
    const int total = offsets[ranks - 1] + counts[ranks - 1];
    if (total == 0) return;
    std::vector<std::int64_t> all(total);
    MPI_Allgatherv(parent_ids.data(), mine, MPI_INT64_T, all.data(), counts.data(), offsets.data(), MPI_INT64_T,
                   comm_);
    std::sort(all.begin(), all.end());
    // The scene's ids are 0 .. n_material + n_wall - 1; new ones follow, one per split so far.
    const std::int64_t first_id = scene_.n_material + scene_.n_wall + split_count_;
    for (std::size_t i : parents) {
      const double r = ps_.x[0][i], area = section(i);
      // Halves side by side along the motion (converging flow stretches a ring along its path),
      // vertically when at rest or when a half would cross the axis.
      double e[2] = {0.0, 1.0};
      const double speed = std::hypot(ps_.v[0][i], ps_.v[1][i]);
      const double offset = 0.25 * std::sqrt(area);
      if (speed > 0.0) e[0] = ps_.v[0][i] / speed, e[1] = ps_.v[1][i] / speed;
      if (r - offset * std::abs(e[0]) < 0.25 * dx) e[0] = 0.0, e[1] = 1.0;
      const std::size_t j = ps_.size();
      ps_.push_back_from(ps_, i);
      ps_.gid[j] = first_id + (std::lower_bound(all.begin(), all.end(), ps_.gid[i]) - all.begin());
      for (int d = 0; d < 2; ++d) {
        ps_.x[d][i] += offset * e[d];
        ps_.x[d][j] -= offset * e[d];
        ps_.x_ref[d][i] = ps_.x[d][i];
        ps_.x_ref[d][j] = ps_.x[d][j];
      }
      // Each half keeps the ring's density and section: its mass scales with its radius (halves
      // side by side vertically share it equally, also on the axis itself).
      const double m = ps_.mass[i];
      ps_.mass[i] = e[0] == 0.0 ? 0.5 * m : 0.5 * m * ps_.x[0][i] / r;
      ps_.mass[j] = m - ps_.mass[i];
    }
    ps_.n_owned = ps_.size();
    split_count_ += total;
  }
}

GRANSPH_INSTANTIATE_SIMULATION

}  // namespace gransph
