#include "gransph/time/simulation.hpp"

#include <algorithm>

#include "gransph/core/log_events.hpp"
#include "gransph/physics/kernels.hpp"

#include "simulation_instances.hpp"
#include "trim_heap.hpp"

// Neighbour lists, ghosts and mirror images: when to rebuild, the rebuild, the refreshes.

namespace gransph {

template <class Geo, class Kernel>
void Simulation<Geo, Kernel>::update_neighbours(double look_ahead) {
  const Moved moved = moved_beyond_skins(look_ahead);
  if (!lists_valid_ || moved.lists) {
    // A forced rebuild (after a restart, a removal or a repartition) keeps the reference
    // positions unless they are stale anyway: the lists come out as an uninterrupted run's.
    const bool reset = moved.lists || !keep_reference_;
    rebuild_neighbours(reset);
    // Its pair lists, compacted from the last compaction's positions, are stale if a particle
    // has moved half the pair skin since: compacted afresh, as without the forced rebuild.
    if (!reset && moved.pairs) recompact_moved_pairs();
  } else {
    {
      LogScope ls(log_events().halo, comm_);
      // Ghosts move with their owners: positions and velocities (stress and density were
      // refreshed after last step's stress update and have not changed since).
      refresh_ghosts(moving_fields_);
    }
    if (moved.pairs) recompact_moved_pairs();
  }
}

template <class Geo, class Kernel>
typename Simulation<Geo, Kernel>::Moved Simulation<Geo, Kernel>::moved_beyond_skins(double look_ahead) const {
  const double support = Kernel::support * kernel_.h;
  const double half_pair_skin = 0.5 * settings_.pair_skin() * support;
  const bool pairs = half_pair_skin > 0.0;
  int moved[2] = {0, 0};  // beyond half the skin, beyond half the pair skin
  for (std::size_t i = 0; i < ps_.n_owned && !moved[0]; ++i) {
    if (ps_.kind[i] != Kind::Material) continue;
    double r2 = 0.0, p2 = 0.0, ahead2 = 0.0, v2 = 0.0;
    for (int d = 0; d < D; ++d) {
      const double dx = ps_.x[d][i] - ps_.x_ref[d][i], ahead = dx + look_ahead * ps_.v[d][i];
      const double dp = pairs ? ps_.x[d][i] - ps_.x_pair[d][i] : 0.0;
      r2 += dx * dx;
      ahead2 += ahead * ahead;
      v2 += ps_.v[d][i] * ps_.v[d][i];
      p2 += dp * dp;
    }
    // Refined: each particle's own half skin, so a pair's two together stay within the skin
    // of its list radius (scaled by the mean of the two scales; with the zones' own skins, the
    // list radius is the mean of the two reaches, so the margin is the sum of the half skins).
    // Both follow from x_ref alone: with the lists valid, as the last rebuild left them.
    const bool cached = lists_valid_ && zones_.active() && half_skin_.size() == ps_.n_owned;
    const double scale = cached ? h_scale_[i] : zones_.active() ? list_scale(i) : 1.0;
    const double own = cached ? half_skin_[i] : own_half_skin(scale);
    // Looking ahead only for a particle that crosses at most a quarter of its half skin in that
    // time: its lists last four such times or more, so renewing them one early costs fewer
    // rebuilds than it saves (with lists that last a cycle or two it would rebuild more often).
    const bool ahead = look_ahead > 0.0 && 16.0 * v2 * look_ahead * look_ahead <= own * own && ahead2 > own * own;
    moved[0] = r2 > own * own || ahead;
    moved[1] |= pairs && p2 > half_pair_skin * scale * half_pair_skin * scale;
  }
  MPI_Allreduce(MPI_IN_PLACE, moved, 2, MPI_INT, MPI_MAX, comm_);
  return Moved{moved[0] != 0, moved[1] != 0};
}

template <class Geo, class Kernel>
void Simulation<Geo, Kernel>::compact_pair_lists(bool fresh) {
  if (settings_.pair_skin() <= 0.0) return;
  LogScope ls(log_events().compact);
  if (fresh)
    for (int d = 0; d < D; ++d) ps_.x_pair[d] = ps_.x[d];
  compact_in_range(ps_, neighbours_, Kernel::support * kernel_.h * (1.0 + settings_.pair_skin()), scales(),
                   in_range_);
  ++compactions_;
}

template <class Geo, class Kernel>
void Simulation<Geo, Kernel>::recompact_moved_pairs() {
  LogScope ls(log_events().compact);
  // Which particles have moved a quarter of their pair skin since their x_pair (half of the half
  // that sets off a compaction: those close to it reset too, so the compactions stay as rare as
  // when every particle resets), decided from each one's own position (a ghost's are its
  // owner's bits), so every rank decides alike; an image as its source. Those take x_pair = x.
  const double half_pair_skin = 0.5 * settings_.pair_skin() * Kernel::support * kernel_.h;
  const std::size_t first_image = mirrors_.first(), size = ps_.size();
  auto& reset = pair_reset_;
  reset.assign(size, 0);
  for (std::size_t j = 0; j < first_image; ++j) {
    const double limit = half_pair_skin * (zones_.active() ? h_scale_[j] : 1.0);
    double p2 = 0.0;
    for (int d = 0; d < D; ++d) p2 += (ps_.x[d][j] - ps_.x_pair[d][j]) * (ps_.x[d][j] - ps_.x_pair[d][j]);
    reset[j] = p2 > 0.25 * limit * limit;  // beyond limit / 2
  }
  for (std::size_t q = 0; q < mirrors_.sources().size(); ++q) reset[first_image + q] = reset[mirrors_.sources()[q]];
  for (std::size_t q = 0; q < periodic_.sources().size(); ++q)
    reset[periodic_.first() + q] = reset[periodic_.sources()[q]];
  for (std::size_t j = 0; j < size; ++j)
    if (reset[j])
      for (int d = 0; d < D; ++d) ps_.x_pair[d][j] = ps_.x[d][j];
  // A pair list is compacted afresh where its particle or one of its neighbour list's moved:
  // every other one reads only positions x_pair that have not changed since it was made.
  auto& redo = pair_redo_;
  redo.assign(ps_.n_owned, 0);
  std::size_t redone = 0;
  for (std::size_t i = 0; i < ps_.n_owned; ++i) {
    const bool any = reset[i] != 0 || neighbours_.any_of(i, [&](std::size_t j) { return reset[j] != 0; });
    redo[i] = any;
    redone += any;
  }
  compact_in_range(ps_, neighbours_, Kernel::support * kernel_.h * (1.0 + settings_.pair_skin()), scales(),
                   in_range_next_, &in_range_, redo.data());
  std::swap(in_range_, in_range_next_);
  ++compactions_;
  pair_lists_redone_ += static_cast<double>(redone);
  pair_lists_kept_ += static_cast<double>(ps_.n_owned - redone);
}

template <class Geo, class Kernel>
void Simulation<Geo, Kernel>::rebuild_neighbours(bool reset_reference) {
  const auto& ev = log_events();
  const double list_radius = this->list_radius();
  ps_.resize(ps_.n_owned);
  // Outflow leaves only at rebuilds due to motion: their steps are the same on any rank count
  // and across restarts, unlike forced rebuilds (after a restart, removal or repartition).
  if (reset_reference) {
    if (periodic_.active())
      for (std::size_t i = 0; i < ps_.n_owned; ++i) periodic_.wrap(ps_, i);
    for (int d = 0; d < D; ++d) ps_.x_ref[d].assign(ps_.x[d].begin(), ps_.x[d].end());
    if (periodic_.active())
      for (std::size_t i = 0; i < ps_.n_owned; ++i) periodic_.keep_reference_inside(ps_, i);
    remove_outflow();
    // Within a multi-rate cycle the splits wait for the next cycle (its particles keep their bins).
    if (!in_cycle_) {
      split_rings();
      refine_particles();
    }
  }
  {
    LogScope ls(ev.migrate);
    halo_.migrate(ps_, partition_grid_, decomp_);
  }
  {
    LogScope ls(ev.neighbours);
    sort_by_cell(grid_, ps_, 0, ps_.n_owned);
  }
  const bool refined = zones_.active(), reach = refined && settings_.halo == Settings::Halo::reach;
  if (refined) {
    // The owned particles' scales first: how far each one's ghost and mirror image must reach
    // (halo.hpp, mirror_ghosts.hpp).
    fill_scales(0);  // the set holds only the owned particles here (migrate)
    owned_scales_.build(grid_, ps_, ps_.n_owned, reach_scales());
  }
  {
    LogScope ls(ev.halo);
    halo_.exchange_ghosts(ps_, grid_, partition_grid_, decomp_, &periodic_, list_radius,
                          settings_.halo == Settings::Halo::reach, reach ? reach_scales() : nullptr, reach ? &owned_scales_ : nullptr);
  }
  {
    LogScope ls(ev.neighbours);
    if (refined) fill_scales(ps_.n_owned);
    const std::size_t scaled = ps_.size();  // the images are appended (and sorted) after these
    mirrors_.build(ps_, grid_, list_radius, reach ? reach_scales() : nullptr, reach ? &owned_scales_ : nullptr);
    periodic_.build(ps_, grid_, list_radius);
    cells_.build(grid_, ps_, partition_grid_.k > 1);
    if (refined) {
      fill_scales(scaled);
      min_scale_ = 1.0;
      for (std::size_t i = 0; i < ps_.n_owned; ++i) min_scale_ = std::min(min_scale_, h_scale_[i]);
      MPI_Allreduce(MPI_IN_PLACE, &min_scale_, 1, MPI_DOUBLE, MPI_MIN, comm_);
      // Sub-cells about the finest level's range (grid_.sub_divisions): the lists are the same,
      // found from fewer candidates (neighbour_list.hpp).
      cells_.index_sub_cells(grid_, ps_, reach_scales());
    }
    build_neighbour_list(ps_, cells_, list_radius, neighbours_, refined ? reach_scales() : nullptr);
  }
  if (refined) {
    // The owned particles' half skins until the next rebuild (moved_beyond_skins, every step).
    half_skin_.resize(ps_.n_owned);
    for (std::size_t i = 0; i < ps_.n_owned; ++i) half_skin_[i] = own_half_skin(h_scale_[i]);
  }
  // A forced rebuild compacts from the positions of the last compaction (carried with the
  // particles, and checkpointed): the pair lists too come out as an uninterrupted run's.
  compact_pair_lists(reset_reference);
  lists_valid_ = true;
  keep_reference_ = false;
  ++rebuilds_;
  rebuilds_within_cycles_ += in_cycle_;
  ghosts_held_ += static_cast<double>(ps_.n_ghost());
  // The first rebuild after a start or a repartition frees the migration's and the sort's
  // buffers (in the default 3D case on 2 ranks 0.9 and 1.6 MB of the two ranks' peaks).
  if (trim_after_rebuild_) trim_heap(), trim_after_rebuild_ = false;
}

template <class Geo, class Kernel>
double Simulation<Geo, Kernel>::own_half_skin(double scale) const {
  const double support = Kernel::support * kernel_.h;
  return per_level_skin_ ? 0.5 * settings_.skin_at_scale(scale) * support * scale
                         : 0.5 * settings_.neighbour_skin * support * scale;
}

template <class Geo, class Kernel>
void Simulation<Geo, Kernel>::fill_scales(std::size_t from) {
  h_scale_.resize(ps_.size());
  for (std::size_t j = from; j < ps_.size(); ++j) h_scale_[j] = list_scale(j);
  if (!per_level_skin_) return;
  // A pair is listed within list_radius() times the mean of the two reaches: each particle's
  // share of the margin is then its own skin (moved_beyond_skins).
  reach_scale_.resize(ps_.size());
  const double bulk = 1.0 + settings_.neighbour_skin;
  for (std::size_t j = from; j < ps_.size(); ++j)
    reach_scale_[j] = h_scale_[j] * (1.0 + settings_.skin_at_scale(h_scale_[j])) / bulk;
}

template <class Geo, class Kernel>
void Simulation<Geo, Kernel>::refresh_ghosts(const std::vector<std::vector<double>*>& fields) {
  halo_.update_ghosts(ps_, fields, decomp_);
  mirrors_.refresh(ps_, fields);
  periodic_.refresh(ps_, fields);
}

template <class Geo, class Kernel>
void Simulation<Geo, Kernel>::refresh_stress_ghosts() {
  halo_.update_ghosts(ps_, halo_fields(Refresh::stress), decomp_);
  refresh_images(Refresh::stress);
}

template <class Geo, class Kernel>
const std::vector<std::vector<double>*>& Simulation<Geo, Kernel>::halo_fields(Refresh r) const {
  return r == Refresh::walls ? wall_fields_ : stress_halo_fields_;
}

template <class Geo, class Kernel>
void Simulation<Geo, Kernel>::refresh_images(Refresh r, std::size_t from) {
  const bool walls = r == Refresh::walls;
  const auto& fields = walls ? wall_fields_ : stress_image_fields_;
  mirrors_.refresh(ps_, fields, from);
  if (!walls)
    for (auto* t : stress_image_tensors_) mirrors_.refresh_symmetric_tensor(*t, from);
  periodic_.refresh(ps_, fields, from);
  if (!walls)
    for (auto* t : stress_image_tensors_) periodic_.refresh_tensor(*t, from);
}

template <class Geo, class Kernel>
void Simulation<Geo, Kernel>::split_interior() {
  if (interior_at_rebuild_ == rebuilds_) return;
  interior_at_rebuild_ = rebuilds_;
  // Which of the ghosts and images take their values from another rank: the MPI ghosts, and
  // the images whose source does (images of images: a quarter model's corners, a chute's ends).
  const std::size_t n = ps_.n_owned;
  std::vector<char> remote(ps_.size() - n, 0);
  std::fill(remote.begin(), remote.begin() + static_cast<std::ptrdiff_t>(mirrors_.first() - n), 1);
  auto inherit = [&](std::size_t first, const std::vector<std::size_t>& sources) {
    for (std::size_t q = 0; q < sources.size(); ++q) remote[first + q - n] = sources[q] >= n && remote[sources[q] - n];
  };
  inherit(mirrors_.first(), mirrors_.sources());
  inherit(periodic_.first(), periodic_.sources());
  interior_.clear();
  boundary_.clear();
  for (std::size_t i = 0; i < n; ++i) {
    if (ps_.kind[i] != Kind::Material) continue;
    const bool inner = !neighbours_.any_of(i, [&](std::size_t j) { return j >= n && remote[j - n]; });
    (inner ? interior_ : boundary_).push_back(static_cast<std::uint32_t>(i));
  }
}

template <class Geo, class Kernel>
double Simulation<Geo, Kernel>::mean_neighbours() const {
  const double r2max = Kernel::support * kernel_.h * Kernel::support * kernel_.h;
  double sums[2] = {0.0, 0.0};
  if (lists_valid_)
    for (std::size_t i = 0; i < ps_.n_owned; ++i) {
      if (ps_.kind[i] != Kind::Material) continue;
      sums[1] += 1.0;
      neighbours_.for_each(i, [&](std::size_t j) {
        double r2 = 0.0;
        for (int d = 0; d < D; ++d) r2 += (ps_.x[d][i] - ps_.x[d][j]) * (ps_.x[d][i] - ps_.x[d][j]);
        const double s = zones_.active() ? 0.5 * (h_scale_[i] + h_scale_[j]) : 1.0;
        sums[0] += r2 < r2max * s * s;
      });
    }
  MPI_Allreduce(MPI_IN_PLACE, sums, 2, MPI_DOUBLE, MPI_SUM, comm_);
  return sums[1] > 0.0 ? sums[0] / sums[1] : 0.0;
}

GRANSPH_INSTANTIATE_SIMULATION

}  // namespace gransph
