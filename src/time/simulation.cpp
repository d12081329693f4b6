#include "gransph/time/simulation.hpp"

#include <cmath>
#include <cstdio>
#include <algorithm>
#include <limits>
#include <numbers>
#include <string>

#include "gransph/core/error.hpp"
#include "gransph/core/log_events.hpp"
#include "gransph/geometry/dimension.hpp"
#include "gransph/physics/kernels.hpp"
#include "gransph/physics/walls.hpp"
#include "gransph/scene/model.hpp"

namespace gransph {

namespace {

std::vector<int> mirror_axes(const Settings& s) {
  return s.dim == 3 ? choose_model(s).mirror_axes : std::vector<int>{};
}

/// The global grid, shifted so that every symmetry plane x_a = 0 is a cell boundary: mirror
/// images then never share a cell with real particles.
template <int D>
CellGrid<D> make_grid(std::array<double, D> lo, const std::array<double, D>& hi, double cell,
                      const std::vector<int>& axes) {
  for (int a : axes) lo[a] = -std::ceil(std::max(-lo[a], cell) / cell) * cell;
  return CellGrid<D>(lo, hi, cell);
}

}  // namespace

template <class Geo, class Kernel>
Simulation<Geo, Kernel>::Simulation(const Settings& settings, Scene<D> scene, MPI_Comm comm)
    : settings_(settings),
      comm_(comm),
      scene_(),
      grid_(make_grid<D>(scene.lo, scene.hi,
                         Kernel::support * settings.smoothing_length() * (1.0 + settings.neighbour_skin),
                         mirror_axes(settings))),
      decomp_(comm),
      ps_(std::move(scene.particles)),
      kernel_(settings.smoothing_length()),
      material_(settings.material) {
  mirrors_ = MirrorGhosts<D>(mirror_axes(settings));
  if constexpr (Geo::axisymmetric) Geo::axis_radius = 0.25 * kernel_.h;
  // The fields each ghost refresh carries (the arrays are members of ps_: their addresses hold).
  for (auto& c : ps_.x) moving_fields_.push_back(&c);
  for (auto& c : ps_.v) moving_fields_.push_back(&c), wall_fields_.push_back(&c);
  for (auto& c : ps_.s) wall_fields_.push_back(&c), stress_fields_.push_back(&c);
  wall_fields_.push_back(&ps_.rho);
  stress_fields_.push_back(&ps_.rho);
  scene_.lo = scene.lo;
  scene_.hi = scene.hi;
  // A scene is built on rank 0 (a restart's counts come to every rank): all ranks take them.
  std::int64_t counts[2] = {scene.n_material, scene.n_wall};
  MPI_Allreduce(MPI_IN_PLACE, counts, 2, MPI_INT64_T, MPI_MAX, comm_);
  scene_.n_material = counts[0];
  scene_.n_wall = counts[1];
  scene_.fill_height = scene.fill_height;
  ps_.n_owned = ps_.size();
  ps_.shrink_to_fit();
  check_state();
  LogScope ls(log_events().rebalance);
  decomp_.partition(grid_, ps_, false);
  halo_.migrate(ps_, grid_, decomp_);
}

template <class Geo, class Kernel>
double Simulation<Geo, Kernel>::stable_dt() const {
  double vmax2 = 0.0;
  for (std::size_t i = 0; i < ps_.n_owned; ++i) {
    if (ps_.kind[i] != Kind::Material) continue;
    double v2 = 0.0;
    for (int d = 0; d < D; ++d) v2 += ps_.v[d][i] * ps_.v[d][i];
    vmax2 = std::max(vmax2, v2);
  }
  const double h = kernel_.h;
  double dt = settings_.cfl * h / (settings_.material.wave_speed() + std::sqrt(vmax2));
  if (max_accel_ > 0.0) dt = std::min(dt, 0.25 * std::sqrt(h / max_accel_));
  // Exact minimum over ranks: every rank takes the same step.
  MPI_Allreduce(MPI_IN_PLACE, &dt, 1, MPI_DOUBLE, MPI_MIN, comm_);
  return dt;
}

template <class Geo, class Kernel>
bool Simulation<Geo, Kernel>::moved_beyond_skin() const {
  const double half_skin = 0.5 * settings_.neighbour_skin * Kernel::support * kernel_.h;
  int moved = 0;
  for (std::size_t i = 0; i < ps_.n_owned && !moved; ++i) {
    if (ps_.kind[i] != Kind::Material) continue;
    double r2 = 0.0;
    for (int d = 0; d < D; ++d) {
      const double dx = ps_.x[d][i] - ps_.x_ref[d][i];
      r2 += dx * dx;
    }
    moved = r2 > half_skin * half_skin;
  }
  MPI_Allreduce(MPI_IN_PLACE, &moved, 1, MPI_INT, MPI_MAX, comm_);
  return moved != 0;
}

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
  bool any = false;
  for (std::size_t i = 0; i < ps_.n_owned && !any; ++i) {
    if (!departed(i)) continue;
    std::array<double, D> p;
    for (int d = 0; d < D; ++d) p[d] = ps_.x[d][i];
    any = !grid_.contains(p);
  }
  int flag = any;
  MPI_Allreduce(MPI_IN_PLACE, &flag, 1, MPI_INT, MPI_MAX, comm_);
  if (!flag) return;
  remove_particles([&](const ParticleSet<D>& ps, std::size_t i) {
    if (!departed(i)) return false;
    std::array<double, D> p;
    for (int d = 0; d < D; ++d) p[d] = ps.x[d][i];
    return !grid_.contains(p);
  });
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

template <class Geo, class Kernel>
void Simulation<Geo, Kernel>::rebuild_neighbours(bool reset_reference) {
  const auto& ev = log_events();
  ps_.resize(ps_.n_owned);
  // Outflow leaves only at rebuilds due to motion: their steps are the same on any rank count
  // and across restarts, unlike forced rebuilds (after a restart, removal or repartition).
  if (reset_reference) {
    for (int d = 0; d < D; ++d) ps_.x_ref[d] = ps_.x[d];
    remove_outflow();
    split_rings();
  }
  {
    LogScope ls(ev.migrate);
    halo_.migrate(ps_, grid_, decomp_);
  }
  {
    LogScope ls(ev.neighbours);
    sort_by_cell(grid_, ps_, 0, ps_.n_owned);
  }
  {
    LogScope ls(ev.halo);
    halo_.exchange_ghosts(ps_, grid_, decomp_);
  }
  {
    LogScope ls(ev.neighbours);
    mirrors_.build(ps_, grid_, Kernel::support * kernel_.h * (1.0 + settings_.neighbour_skin));
    cells_.build(grid_, ps_);
    build_neighbour_list(ps_, cells_, Kernel::support * kernel_.h * (1.0 + settings_.neighbour_skin),
                         neighbours_);
  }
  lists_valid_ = true;
  keep_reference_ = false;
  ++rebuilds_;
}

template <class Geo, class Kernel>
void Simulation<Geo, Kernel>::refresh_ghosts(const std::vector<std::vector<double>*>& fields) {
  halo_.update_ghosts(ps_, fields, decomp_);
  mirrors_.refresh(ps_, fields);
}

template <class Geo, class Kernel>
void Simulation<Geo, Kernel>::add_hoop_forces() {
  if constexpr (Geo::axisymmetric) {
    // The pair terms are the divergence of 2 pi r sigma over 2 pi r rho; what remains of the
    // cylindrical equilibrium is -sigma_tt / (rho r) radially, here with the discrete hoop
    // factor (see Rates::hoop) in place of 1/(rho r).
    for (std::size_t i = 0; i < ps_.n_owned; ++i) {
      if (ps_.kind[i] != Kind::Material) continue;
      forces_.a[0][i] -= ps_.s[2][i] * rates_.hoop[i];
    }
  }
}

template <class Geo, class Kernel>
void Simulation<Geo, Kernel>::filter_and_measure_stress() {
  const long every = settings_.stress_filter_every;
  const bool filter = every > 0 && step_ % every == 0;
  const bool measure = settings_.pressure_noise && (step_ + 1) % settings_.series_every == 0;
  if (!filter && !measure) return;
  LogScope ls(log_events().stress);
  shepard_average_stress<Geo>(ps_, neighbours_, kernel_, shepard_);
  if (measure) {
    // Interior particles only (a full material neighbourhood): near a free surface or a wall the
    // one-sided average differs from a smooth linear field too, and that is not noise.
    double sums[2] = {0.0, 0.0};
    for (std::size_t i = 0; i < ps_.n_owned; ++i) {
      if (ps_.kind[i] != Kind::Material || shepard_.completeness[i] < 0.95) continue;
      const double d = (shepard_.s[0][i] + shepard_.s[1][i] + shepard_.s[2][i] - ps_.s[0][i] - ps_.s[1][i] -
                        ps_.s[2][i]) / 3.0;
      sums[0] += d * d;
      sums[1] += 1.0;
    }
    MPI_Allreduce(MPI_IN_PLACE, sums, 2, MPI_DOUBLE, MPI_SUM, comm_);
    pressure_noise_ = sums[1] > 0.0 ? std::sqrt(sums[0] / sums[1]) : 0.0;
  }
  if (filter) {
    for (std::size_t i = 0; i < ps_.n_owned; ++i)
      if (ps_.kind[i] == Kind::Material)
        for (int c = 0; c < 6; ++c) ps_.s[c][i] = shepard_.s[c][i];
    LogScope lh(log_events().halo);
    refresh_ghosts(stress_fields_);
  }
}

template <class Geo, class Kernel>
void Simulation<Geo, Kernel>::step() {
  const auto& ev = log_events();
  const bool moved = moved_beyond_skin();
  if (!lists_valid_ || moved) {
    // A forced rebuild (after a restart, a removal or a repartition) keeps the reference
    // positions unless they are stale anyway: the lists come out as an uninterrupted run's.
    rebuild_neighbours(moved || !keep_reference_);
  } else {
    LogScope ls(ev.halo);
    // Ghosts move with their owners: positions and velocities (stress and density were
    // refreshed after last step's stress update and have not changed since).
    refresh_ghosts(moving_fields_);
  }
  const double K = settings_.material.bulk_modulus();
  const double rho_floor = settings_.density_floor * settings_.material.density;
  // Only a cohesionless granular material falls apart when dilated; a solid or a cohesive
  // material carries the tension instead.
  const double rho_loose = settings_.material.carries_tension()
                               ? 0.0
                               : settings_.material.loose_density * settings_.material.density;
  {
    LogScope ls(ev.walls);
    extrapolate_to_walls(ps_, neighbours_, kernel_, settings_.wall, settings_.gravity,
                         settings_.material.density, K);
  }
  {
    LogScope ls(ev.halo);
    refresh_ghosts(wall_fields_);
  }
  dt_ = stable_dt();
  const bool summation = settings_.density != DensityMethod::Continuity;
  const bool normalised = settings_.density == DensityMethod::NormalisedSummation;
  {
    // The velocity gradient and the stress update it drives, in one pass: no particle's rates
    // are stored, and each is used while its data are in cache.
    LogScope ls(ev.rates);
    // Summation density and the hoop factor read the neighbours' densities: the new ones wait.
    const bool defer_density = summation || Geo::axisymmetric;
    if (defer_density) next_rho_.resize(ps_.n_owned);
    if constexpr (Geo::axisymmetric) rates_.hoop.resize(ps_.n_owned);
    visit_rates<Geo>(ps_, neighbours_, kernel_, settings_.gradient_correction, summation, normalised, rates_.weight,
                     [&](std::size_t i, const ParticleRates<D>& r) {
      material_steps_ += 1.0;
      const auto& g = r.grad_v;
      double L[3][3] = {};
      double div = 0.0;
      for (int a = 0; a < D; ++a) {
        div += g[a * D + a];
        for (int b = 0; b < D; ++b) L[a][b] = g[a * D + b];
      }
      if constexpr (Geo::axisymmetric) {
        rates_.hoop[i] = r.hoop;
        L[2][2] = ps_.v[0][i] * ps_.rho[i] * r.hoop;  // hoop strain rate, v_r / r off the axis
        div += L[2][2];
      }
      // A grain in a dilute stream (below an outlet) keeps dilating in the continuum sense and
      // its continuity density falls towards zero; its kernel volume m/rho and sigma/rho^2 then
      // grow without bound and one contact flings it out at hundreds of m/s. The floor keeps
      // the volume that of a loosely packed grain.
      const double rho = std::max(summation ? r.rho_sum : ps_.rho[i] * (1.0 - div * dt_), rho_floor);
      (defer_density ? next_rho_[i] : ps_.rho[i]) = rho;
      if (rho < rho_loose) {
        // Dilated past its loosest packing: the grains have parted and carry nothing until the
        // material is compacted again (the rate law alone would give a loose network the
        // stiffness of the dense bed, and with it arches of loose material).
        for (int c = 0; c < 6; ++c) ps_.s[c][i] = 0.0;
        return;
      }
      double s[6];
      for (int c = 0; c < 6; ++c) s[c] = ps_.s[c][i];
      ps_.plastic_strain[i] += material_.update(s, L, dt_);
      for (int c = 0; c < 6; ++c) ps_.s[c][i] = s[c];
    });
    if (defer_density)
      for (std::size_t i = 0; i < ps_.n_owned; ++i)
        if (ps_.kind[i] == Kind::Material) ps_.rho[i] = next_rho_[i];
  }
  {
    LogScope ls(ev.halo);
    refresh_ghosts(stress_fields_);
  }
  filter_and_measure_stress();
  {
    LogScope ls(ev.forces);
    compute_forces<Geo>(ps_, neighbours_, kernel_,
                   ViscosityParams{settings_.viscosity_alpha, settings_.viscosity_beta,
                                   settings_.material.wave_speed()},
                   ArtificialStressParams{settings_.effective_artificial_stress(),
                                          settings_.artificial_stress_exponent, settings_.spacing},
                   WallPairParams{settings_.wall_pair_shear_free && settings_.wall != WallCondition::NoSlip,
                                  settings_.wall == WallCondition::Coulomb},
                   forces_);
  }
  {
    LogScope ls(ev.integrate);
    const double damping = time_ < settings_.damping_end ? settings_.damping : 0.0;
    for (std::size_t i = 0; i < ps_.n_owned; ++i) {
      if (ps_.kind[i] != Kind::Material) continue;
      forces_.a[D - 1][i] -= settings_.gravity;
      for (int d = 0; d < D; ++d) forces_.a[d][i] -= damping * ps_.v[d][i];
    }
    add_hoop_forces();
    if (settings_.wall == WallCondition::Coulomb) apply_wall_friction(ps_, forces_, settings_.wall_friction, dt_, wall_rise_);
    double amax2 = 0.0;
    for (std::size_t i = 0; i < ps_.n_owned; ++i) {
      if (ps_.kind[i] != Kind::Material) continue;
      double a2 = 0.0;
      for (int d = 0; d < D; ++d) {
        a2 += forces_.a[d][i] * forces_.a[d][i];
        ps_.v[d][i] += forces_.a[d][i] * dt_;
        ps_.x[d][i] += ps_.v[d][i] * dt_;
      }
      if (mirrors_.active()) MirrorGhosts<D>::reflect_into_domain(ps_, i, mirrors_.axes());
      amax2 = std::max(amax2, a2);
    }
    max_accel_ = std::sqrt(amax2);
    MPI_Allreduce(MPI_IN_PLACE, &max_accel_, 1, MPI_DOUBLE, MPI_MAX, comm_);
  }
  time_ += dt_;
  ++step_;
  remove_escaped_outflow();
  check_state();
}

template <class Geo, class Kernel>
void Simulation<Geo, Kernel>::energy_terms(double& ke_minus_released, double& elastic) const {
  const double K = settings_.material.bulk_modulus(), G = settings_.material.shear_modulus;
  double sums[2] = {0.0, 0.0};
  for (std::size_t i = 0; i < ps_.n_owned; ++i) {
    // Material below the outlet has left the silo and is not held to the budget (see check_state).
    if (ps_.kind[i] != Kind::Material || departed(i)) continue;
    double v2 = 0.0;
    for (int d = 0; d < D; ++d) v2 += ps_.v[d][i] * ps_.v[d][i];
    sums[0] += ps_.mass[i] * (0.5 * v2 - settings_.gravity * (ps_.marker[i] - ps_.x[D - 1][i]));
    double s[6];
    for (int c = 0; c < 6; ++c) s[c] = ps_.s[c][i];
    const double p = DruckerPragerMaterial::pressure(s), q = DruckerPragerMaterial::von_mises(s);
    sums[1] += ps_.mass[i] / ps_.rho[i] * (p * p / (2.0 * K) + q * q / (6.0 * G));
  }
  MPI_Allreduce(MPI_IN_PLACE, sums, 2, MPI_DOUBLE, MPI_SUM, comm_);
  ke_minus_released = sums[0];
  elastic = sums[1];
}

template <class Geo, class Kernel>
void Simulation<Geo, Kernel>::check_state() {
  // Smallest global id of a particle that is non-finite, outside the box or faster than the
  // elastic wave speed (no granular flow outruns its own sound speed), on any rank.
  const double c2 = settings_.material.wave_speed() * settings_.material.wave_speed();
  constexpr std::int64_t none = std::numeric_limits<std::int64_t>::max();
  std::int64_t bad = none;
  double vmax2 = 0.0;
  for (std::size_t i = 0; i < ps_.n_owned; ++i) {
    std::array<double, D> p;
    bool finite = std::isfinite(ps_.rho[i]);
    double v2 = 0.0;
    for (int d = 0; d < D; ++d) {
      p[d] = ps_.x[d][i];
      finite = finite && std::isfinite(p[d]) && std::isfinite(ps_.v[d][i]);
      v2 += ps_.v[d][i] * ps_.v[d][i];
    }
    // Material below the outlet has left the silo: the thin falling stream, where a grain with
    // few neighbours can be flung out fast, is removed at the removal level or when it leaves
    // the box (remove_escaped_outflow). Only the material inside is held to the wave-speed and
    // energy bounds.
    const bool gone = departed(i);
    if (!finite || !grid_.contains(p) || (v2 > c2 && !gone)) bad = std::min(bad, ps_.gid[i]);
    if (ps_.kind[i] == Kind::Material && !gone) vmax2 = std::max(vmax2, v2);
  }
  MPI_Allreduce(MPI_IN_PLACE, &bad, 1, MPI_INT64_T, MPI_MIN, comm_);
  // Energy growth: without external work other than gravity's, kinetic energy can never exceed
  // the initial kinetic and elastic energy plus the gravitational energy released. An unstable
  // step breaks that bound (by a factor 2 here, clear of round-off and of the approximate
  // elastic energy of a plastic state) well before particles turn non-finite or leave the box.
  std::string energy;
  if (bad == none && step_ % 10 == 0) {
    double excess = 0.0, elastic = 0.0;
    energy_terms(excess, elastic);
    if (energy_budget_ < 0.0) {
      energy_budget_ = std::max(excess, 0.0) + elastic;
    } else if (excess > 2.0 * energy_budget_ && excess > 0.0) {
      char b[160];
      std::snprintf(b, sizeof b, "kinetic energy %.4g J beyond what gravity and the initial state can supply "
                    "(%.4g J); fastest", excess, energy_budget_);
      energy = b;
      MPI_Allreduce(MPI_IN_PLACE, &vmax2, 1, MPI_DOUBLE, MPI_MAX, comm_);
      for (std::size_t i = 0; i < ps_.n_owned; ++i) {
        if (ps_.kind[i] != Kind::Material || departed(i)) continue;
        double v2 = 0.0;
        for (int d = 0; d < D; ++d) v2 += ps_.v[d][i] * ps_.v[d][i];
        if (v2 == vmax2) bad = std::min(bad, ps_.gid[i]);
      }
      MPI_Allreduce(MPI_IN_PLACE, &bad, 1, MPI_INT64_T, MPI_MIN, comm_);
    }
  }
  if (bad == none) return;
  // Tell every rank where the particle was, how fast it went and what was wrong.
  double where[2 * 3 + 1] = {0, 0, 0, 0, 0, 0, 0};
  for (std::size_t i = 0; i < ps_.n_owned; ++i)
    if (ps_.gid[i] == bad) {
      std::array<double, D> p;
      bool finite = std::isfinite(ps_.rho[i]);
      for (int d = 0; d < D; ++d) {
        where[d] = p[d] = ps_.x[d][i], where[3 + d] = ps_.v[d][i];
        finite = finite && std::isfinite(p[d]) && std::isfinite(ps_.v[d][i]);
      }
      where[6] = !finite ? 1.0 : !grid_.contains(p) ? 2.0 : 3.0;
    }
  MPI_Allreduce(MPI_IN_PLACE, where, 7, MPI_DOUBLE, MPI_SUM, comm_);
  const std::string what = !energy.empty() ? "" : where[6] == 1.0 ? " became non-finite"
                                                : where[6] == 2.0 ? " left the domain"
                                                                  : " outran the elastic wave speed";
  char buf[256];
  std::snprintf(buf, sizeof buf, " at (%.4g, %.4g, %.4g) m with velocity (%.3g, %.3g, %.3g) m/s", where[0],
                where[1], where[2], where[3], where[4], where[5]);
  throw RunError("step " + std::to_string(step_) + " (t = " + std::to_string(time_) + " s): " + energy +
                 (energy.empty() ? "" : " ") + "particle " + std::to_string(bad) + what + buf +
                 "; reduce -time_cfl or check the scene");
}

template <class Geo, class Kernel>
Diagnostics Simulation<Geo, Kernel>::diagnostics() const {
  Diagnostics g;
  g.time = time_;
  g.dt = dt_;
  g.step = step_;
  double sums[5] = {0, 0, 0, 0, 0};  // KE, momentum x3, mass
  double vmax = 0.0;
  std::int64_t counts[2] = {0, static_cast<std::int64_t>(ps_.n_owned)};
  for (std::size_t i = 0; i < ps_.n_owned; ++i) {
    if (ps_.kind[i] != Kind::Material) continue;
    ++counts[0];
    double v2 = 0.0;
    for (int d = 0; d < D; ++d) {
      v2 += ps_.v[d][i] * ps_.v[d][i];
      sums[1 + d] += ps_.mass[i] * ps_.v[d][i];
    }
    sums[0] += 0.5 * ps_.mass[i] * v2;
    sums[4] += ps_.mass[i];
    vmax = std::max(vmax, std::sqrt(v2));
  }
  MPI_Allreduce(MPI_IN_PLACE, sums, 5, MPI_DOUBLE, MPI_SUM, comm_);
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
double Simulation<Geo, Kernel>::mean_neighbours() const {
  const double r2max = Kernel::support * kernel_.h * Kernel::support * kernel_.h;
  double sums[2] = {0.0, 0.0};
  if (lists_valid_)
    for (std::size_t i = 0; i < ps_.n_owned; ++i) {
      if (ps_.kind[i] != Kind::Material) continue;
      sums[1] += 1.0;
      for (std::uint32_t q = neighbours_.start[i]; q < neighbours_.start[i + 1]; ++q) {
        const std::size_t j = neighbours_.index[q];
        double r2 = 0.0;
        for (int d = 0; d < D; ++d) r2 += (ps_.x[d][i] - ps_.x[d][j]) * (ps_.x[d][i] - ps_.x[d][j]);
        sums[0] += r2 < r2max;
      }
    }
  MPI_Allreduce(MPI_IN_PLACE, sums, 2, MPI_DOUBLE, MPI_SUM, comm_);
  return sums[1] > 0.0 ? sums[0] / sums[1] : 0.0;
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
  m.neighbour_lists = static_cast<double>(neighbours_.bytes());
  m.cells = static_cast<double>(cells_.bytes());
  m.pair_passes = bytes_of(rates_.grad_v) + bytes_of(rates_.rho_sum) + bytes_of(rates_.hoop) + bytes_of(rates_.weight) +
                  bytes_of(next_rho_) + bytes_of(forces_.a) + bytes_of(forces_.a_wall) + bytes_of(forces_.n_wall) +
                  bytes_of(forces_.s_over_rho2) + bytes_of(forces_.r_art) + bytes_of(shepard_.s) +
                  bytes_of(shepard_.completeness);
  return m;
}

template <class Geo, class Kernel>
double Simulation<Geo, Kernel>::imbalance() const {
  double work = 0.0;
  for (std::size_t i = 0; i < ps_.n_owned; ++i) work += particle_work(ps_.kind[i]);
  double mx = work, sum = work;
  MPI_Allreduce(MPI_IN_PLACE, &mx, 1, MPI_DOUBLE, MPI_MAX, comm_);
  MPI_Allreduce(MPI_IN_PLACE, &sum, 1, MPI_DOUBLE, MPI_SUM, comm_);
  const double mean = sum / decomp_.size();
  return mean > 0.0 ? mx / mean : 1.0;
}

template <class Geo, class Kernel>
std::int64_t Simulation<Geo, Kernel>::rebalance_if_needed() {
  if (decomp_.size() == 1 || imbalance() <= settings_.rebalance_threshold) return 0;
  LogScope ls(log_events().rebalance);
  ps_.resize(ps_.n_owned);
  const std::int64_t moved = decomp_.partition(grid_, ps_, true);
  // Particles move to their new owners at a rebuild from the same reference positions.
  lists_valid_ = false;
  keep_reference_ = true;
  ++rebalances_;
  return moved;
}

template class Simulation<PlaneStrain, WendlandC2<2>>;
template class Simulation<PlaneStrain, CubicSpline<2>>;
template class Simulation<PlaneStrain, QuinticSpline<2>>;
template class Simulation<ThreeD, WendlandC2<3>>;
template class Simulation<ThreeD, CubicSpline<3>>;
template class Simulation<ThreeD, QuinticSpline<3>>;
template class Simulation<Axisymmetric, WendlandC2<2>>;
template class Simulation<Axisymmetric, CubicSpline<2>>;
template class Simulation<Axisymmetric, QuinticSpline<2>>;

}  // namespace gransph
