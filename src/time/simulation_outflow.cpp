#include "gransph/time/simulation.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "gransph/physics/kernels.hpp"

#include "simulation_instances.hpp"

// Particles that leave or split: outflow below the outlet, axisymmetric ring splitting, and
// refinement's splitting into daughters (particles/refinement.hpp).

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
    if (settings_.ring_split_area <= 0.0) return;
    // A ring's spacing is that of its refinement level (dx without refinement).
    auto spacing = [&](std::size_t i) { return settings_.spacing * level_scale(ps_.level[i]); };
    auto limit = [&](std::size_t i) { return settings_.ring_split_area * spacing(i) * spacing(i); };
    // The cross-section is the ring's planar mass over its density. Within half a spacing of
    // the axis a ring's section spans the axis and m / r no longer measures it.
    auto section = [&](std::size_t i) {
      return ps_.mass[i] / (2.0 * std::numbers::pi * std::max(std::abs(ps_.x[0][i]), 0.5 * spacing(i)) * ps_.rho[i]);
    };
    std::vector<std::size_t> parents;
    std::vector<std::int64_t> parent_ids;
    for (std::size_t i = 0; i < ps_.n_owned; ++i) {
      if (ps_.kind[i] != Kind::Material) continue;
      if (section(i) > limit(i)) {
        parents.push_back(i);
        parent_ids.push_back(ps_.gid[i]);
      }
    }
    const std::vector<std::int64_t> all = all_parent_ids(parent_ids);
    const auto total = static_cast<std::int64_t>(all.size());
    if (total == 0) return;
    // The scene's ids are 0 .. n_material + n_wall - 1; new ones follow, one per split so far.
    const std::int64_t first_id = scene_.n_material + scene_.n_wall + split_count_;
    for (std::size_t i : parents) {
      const double dx = spacing(i), r = ps_.x[0][i], area = section(i);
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

template <class Geo, class Kernel>
std::vector<std::int64_t> Simulation<Geo, Kernel>::all_parent_ids(const std::vector<std::int64_t>& mine) const {
  int ranks = 1;
  MPI_Comm_size(comm_, &ranks);
  std::vector<int> counts(ranks), offsets(ranks, 0);
  int n = static_cast<int>(mine.size());
  MPI_Allgather(&n, 1, MPI_INT, counts.data(), 1, MPI_INT, comm_);
  for (int k = 1; k < ranks; ++k) offsets[k] = offsets[k - 1] + counts[k - 1];
  std::vector<std::int64_t> all(offsets[ranks - 1] + counts[ranks - 1]);
  MPI_Allgatherv(mine.data(), n, MPI_INT64_T, all.data(), counts.data(), offsets.data(), MPI_INT64_T, comm_);
  std::sort(all.begin(), all.end());
  return all;
}

template <class Geo, class Kernel>
bool Simulation<Geo, Kernel>::refinement_due() const {
  int due = 0;
  if (zones_.active() && !refinement_frozen_)
    for (std::size_t i = 0; i < ps_.n_owned && !due; ++i) {
      std::array<double, D> p;
      for (int d = 0; d < D; ++d) p[d] = ps_.x_ref[d][i];
      due = ps_.level[i] < zones_.target_level(p);
    }
  MPI_Allreduce(MPI_IN_PLACE, &due, 1, MPI_INT, MPI_MAX, comm_);
  return due != 0;
}

template <class Geo, class Kernel>
void Simulation<Geo, Kernel>::refine_particles() {
  if (!zones_.active() || refinement_frozen_) return;
  constexpr int kids = 1 << D;
  // A particle may enter more than one zone between rebuilds (and the scene's walls and material
  // start inside all of theirs): split level by level until every particle has its zone's.
  for (int pass = 0; pass < zones_.levels(); ++pass) {
    std::vector<std::size_t> parents;
    std::vector<std::int64_t> parent_ids;
    for (std::size_t i = 0; i < ps_.n_owned; ++i) {
      // By reference position: at a rebuild it is the position; at construction from a
      // checkpoint it is where the particle was last refined, so nothing splits early.
      std::array<double, D> p;
      for (int d = 0; d < D; ++d) p[d] = ps_.x_ref[d][i];
      if (ps_.level[i] < zones_.target_level(p)) {
        parents.push_back(i);
        parent_ids.push_back(ps_.gid[i]);
      }
    }
    const std::vector<std::int64_t> all = all_parent_ids(parent_ids);
    if (all.empty()) return;
    // Daughter 0 keeps its parent's id; the others take new ones after every id so far, in the
    // global order of their parents.
    const std::int64_t first_id = scene_.n_material + scene_.n_wall + split_count_;
    std::array<std::int64_t, kids - 1> ids;
    for (std::size_t i : parents) {
      const std::int64_t rank_of_parent = std::lower_bound(all.begin(), all.end(), ps_.gid[i]) - all.begin();
      for (int k = 0; k < kids - 1; ++k) ids[k] = first_id + rank_of_parent * (kids - 1) + k;
      split_particle<D, Geo::axisymmetric>(ps_, i, settings_.spacing, mirrors_.axes(), ids);
    }
    ps_.n_owned = ps_.size();
    split_count_ += static_cast<std::int64_t>(all.size()) * (kids - 1);
  }
}

template <class Geo, class Kernel>
std::int64_t Simulation<Geo, Kernel>::drop_unreachable_walls() {
  if (!zones_.active() || !scene_.wall_depth || !settings_.refine.drop_deep_walls) return 0;
  const double support = Kernel::support * kernel_.h;
  auto skin_of = [&](double c) { return settings_.skin_at_scale(c); };
  auto unreachable = [&](const ParticleSet<D>& ps, std::size_t i) {
    if (ps.kind[i] != Kind::Wall || ps.level[i] == 0) return false;
    std::array<double, D> p;
    for (int d = 0; d < D; ++d) p[d] = ps.x_ref[d][i];
    const double s = list_scale(i), largest = zones_.largest_scale_reaching(p, s, support, skin_of);
    // A pair interacts within the mean of the two supports; a material particle may stand up
    // to one of its own spacings past the surface.
    return scene_.wall_depth(p) > support * 0.5 * (largest + s) + settings_.spacing * largest;
  };
  ParticleSet<D> dropped;
  extract_particles(unreachable, dropped);
  std::int64_t n = static_cast<std::int64_t>(dropped.size());
  MPI_Allreduce(MPI_IN_PLACE, &n, 1, MPI_INT64_T, MPI_SUM, comm_);
  dropped_walls_ += n;
  return n;
}

GRANSPH_INSTANTIATE_SIMULATION

}  // namespace gransph
