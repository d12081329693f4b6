#include "gransph/time/simulation.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include "gransph/core/log_events.hpp"
#include "gransph/parallel/exact_sum.hpp"
#include "gransph/physics/kernels.hpp"

#include "simulation_instances.hpp"

// Global diagnostics, the stress filter stage, memory use and load balance.

namespace gransph {

template <class Geo, class Kernel>
bool Simulation<Geo, Kernel>::stress_filter_due() const {
  const long every = settings_.stress_filter_every;
  return (every > 0 && step_ % every == 0) || (settings_.pressure_noise && (step_ + 1) % settings_.series_every == 0);
}

template <class Geo, class Kernel>
void Simulation<Geo, Kernel>::filter_and_measure_stress() {
  const long every = settings_.stress_filter_every;
  const bool filter = every > 0 && step_ % every == 0;
  const bool measure = settings_.pressure_noise && (step_ + 1) % settings_.series_every == 0;
  if (!filter && !measure) return;
  LogScope ls(log_events().stress);
  shepard_average_stress(ps_, neighbours_, kernel_, geo_, shepard_, scales());
  if (measure) {
    // Interior particles only (a full material neighbourhood): near a free surface or a wall the
    // one-sided average differs from a smooth linear field too, and that is not noise.
    // (d^2, 1) per interior particle: sums independent of the ranks
    const auto sums = exact_global_sums<2>(
        [&](auto&& term) {
          for (std::size_t i = 0; i < ps_.n_owned; ++i) {
            if (ps_.kind[i] != Kind::Material || shepard_.completeness[i] < 0.95) continue;
            const double d = (shepard_.s[0][i] + shepard_.s[1][i] + shepard_.s[2][i] - ps_.s[0][i] - ps_.s[1][i] -
                              ps_.s[2][i]) / 3.0;
            term(std::array<double, 2>{d * d, 1.0});
          }
        },
        comm_);
    pressure_noise_ = sums[1] > 0.0 ? std::sqrt(sums[0] / sums[1]) : 0.0;
  }
  if (filter) {
    for (std::size_t i = 0; i < ps_.n_owned; ++i)
      if (ps_.kind[i] == Kind::Material)
        for (int c = 0; c < 6; ++c) ps_.s[c][i] = shepard_.s[c][i];
    LogScope lh(log_events().halo, comm_);
    refresh_ghosts(stress_fields_);
  }
}

template <class Geo, class Kernel>
Diagnostics Simulation<Geo, Kernel>::diagnostics() const {
  Diagnostics g;
  g.time = time_;
  g.dt = dt_;
  g.step = step_;
  // Per material particle: KE, momentum x3, mass; summed exactly, so the totals (series.csv, the
  // at-rest rule's peak) are the same bits on any number of ranks. The sums visit the particles
  // twice: the count starts afresh on each visit, and the largest speed is the same on both.
  double vmax = 0.0;
  std::int64_t counts[2] = {0, static_cast<std::int64_t>(ps_.n_owned)};
  const auto sums = exact_global_sums<5>(
      [&](auto&& term) {
        counts[0] = 0;
        for (std::size_t i = 0; i < ps_.n_owned; ++i) {
          if (ps_.kind[i] != Kind::Material) continue;
          ++counts[0];
          double v2 = 0.0, p[3] = {0.0, 0.0, 0.0};
          for (int d = 0; d < D; ++d) {
            v2 += ps_.v[d][i] * ps_.v[d][i];
            p[d] = ps_.mass[i] * ps_.v[d][i];
          }
          vmax = std::max(vmax, std::sqrt(v2));
          term(std::array<double, 5>{0.5 * ps_.mass[i] * v2, p[0], p[1], p[2], ps_.mass[i]});
        }
      },
      comm_);
  MPI_Allreduce(MPI_IN_PLACE, counts, 2, MPI_INT64_T, MPI_SUM, comm_);
  MPI_Allreduce(MPI_IN_PLACE, &vmax, 1, MPI_DOUBLE, MPI_MAX, comm_);
  g.kinetic_energy = sums[0];
  g.momentum = {sums[1], sums[2], sums[3]};
  g.mass = sums[4];
  g.n_material = counts[0];
  g.n_total = counts[1];
  g.max_speed = vmax;
  g.pressure_noise = pressure_noise_;
  return g;
}

template <class Geo, class Kernel>
WallFrictionStats Simulation<Geo, Kernel>::wall_friction_stats() const {
  WallFrictionStats g = walls_.friction_stats();
  long long counts[3] = {g.contacts, g.over, g.mobilised};
  MPI_Allreduce(MPI_IN_PLACE, counts, 3, MPI_LONG_LONG, MPI_SUM, comm_);
  MPI_Allreduce(MPI_IN_PLACE, &g.max_ratio, 1, MPI_DOUBLE, MPI_MAX, comm_);
  g.contacts = counts[0], g.over = counts[1], g.mobilised = counts[2];
  return g;
}

namespace {
template <class T>
double bytes_of(const std::vector<T>& v) {
  return static_cast<double>(v.capacity() * sizeof(T));
}
template <class T, std::size_t N>
double bytes_of(const std::array<std::vector<T>, N>& a) {
  double b = 0.0;
  for (const auto& v : a) b += bytes_of(v);
  return b;
}
}  // namespace

template <class Geo, class Kernel>
MemoryUse Simulation<Geo, Kernel>::memory_use() const {
  MemoryUse m;
  m.particles = static_cast<double>(ps_.bytes());
  m.neighbour_lists = static_cast<double>(neighbours_.bytes() + in_range_.bytes() + in_range_next_.bytes());
  m.cells = static_cast<double>(cells_.bytes());
  m.lists = static_cast<double>(neighbours_.size());
  m.wide_lists = static_cast<double>(neighbours_.wide_lists());
  const auto& f = pair_forces_.forces();
  m.pair_passes = stress_update_.bytes() + bytes_of(f.a) + bytes_of(f.a_wall) + bytes_of(f.n_wall) +
                  bytes_of(f.r_art) + bytes_of(shepard_.s) + bytes_of(shepard_.completeness);
  return m;
}

template <class Geo, class Kernel>
std::int64_t Simulation<Geo, Kernel>::material_finer_than_zone() const {
  std::int64_t n = 0;
  if (zones_.active())
    for (std::size_t i = 0; i < ps_.n_owned; ++i) {
      if (ps_.kind[i] != Kind::Material) continue;
      std::array<double, D> p;
      for (int d = 0; d < D; ++d) p[d] = ps_.x[d][i];
      n += ps_.level[i] > zones_.target_level(p);
    }
  MPI_Allreduce(MPI_IN_PLACE, &n, 1, MPI_INT64_T, MPI_SUM, comm_);
  return n;
}

template <class Geo, class Kernel>
double Simulation<Geo, Kernel>::imbalance() const {
  // The worst of the balance constraints (one in a single-rate run; decomposition.hpp).
  const int ncon = balance_constraints(ps_, comm_);
  const std::vector<int> works = particle_works();
  std::vector<double> work(static_cast<std::size_t>(ncon), 0.0), mx, sum;
  for (std::size_t i = 0; i < ps_.n_owned; ++i)
    for (int l = 0; l <= ps_.time_bin[i]; ++l) work[l] += works[i];
  mx = sum = work;
  MPI_Allreduce(MPI_IN_PLACE, mx.data(), ncon, MPI_DOUBLE, MPI_MAX, comm_);
  MPI_Allreduce(MPI_IN_PLACE, sum.data(), ncon, MPI_DOUBLE, MPI_SUM, comm_);
  double worst = 1.0;
  for (int l = 0; l < ncon; ++l) {
    const double mean = sum[l] / decomp_.size();
    if (mean > 0.0) worst = l == 0 ? mx[l] / mean : std::max(worst, mx[l] / mean);
  }
  return worst;
}

template <class Geo, class Kernel>
std::vector<int> Simulation<Geo, Kernel>::particle_works() const {
  std::vector<int> works(ps_.n_owned);
  const NeighbourList& lists = pair_lists();
  const bool listed = settings_.load_model == Settings::LoadModel::lists && lists_match_particles();
  for (std::size_t i = 0; i < ps_.n_owned; ++i)
    works[i] = listed ? particle_work(ps_.kind[i], lists.count(i)) : particle_work(ps_.kind[i]);
  return works;
}

template <class Geo, class Kernel>
std::int64_t Simulation<Geo, Kernel>::rebalance_if_needed(double* measured) {
  // Lists made stale by a removal since the last rebuild: the check waits for valid ones, so
  // that one load model decides throughout the run.
  const bool stale = settings_.load_model == Settings::LoadModel::lists && rebuilds_ > 0 && !lists_match_particles();
  if (decomp_.size() == 1 || stale) return 0;
  const double found = imbalance();
  if (measured != nullptr) *measured = found;
  if (found <= settings_.rebalance_threshold) return 0;
  LogScope ls(log_events().rebalance);
  const std::vector<int> works = particle_works();
  ps_.resize(ps_.n_owned);
  const std::int64_t moved = decomp_.partition(partition_grid_, ps_, true, &works);
  // Particles move to their new owners at a rebuild from the same reference positions.
  lists_valid_ = false;
  keep_reference_ = true;
  trim_after_rebuild_ = true;
  ++rebalances_;
  return moved;
}

GRANSPH_INSTANTIATE_SIMULATION

}  // namespace gransph
