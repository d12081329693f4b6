#include "gransph/time/simulation.hpp"

#include <algorithm>
#include <cmath>
#include <vector>
#if defined(__GLIBC__)
#endif

#include "gransph/core/error.hpp"
#include "gransph/core/log_events.hpp"
#include "gransph/physics/kernels.hpp"
#include "gransph/scene/chute.hpp"
#include "gransph/scene/model.hpp"

#include "simulation_instances.hpp"
#include "trim_heap.hpp"

// Construction, the time step and step(): the list of stages.

namespace gransph {

namespace {

std::vector<int> mirror_axes(const Settings& s) {
  return s.dim == 3 ? choose_model(s).mirror_axes : std::vector<int>{};
}

/// The global grid, shifted so that every symmetry plane x_a = 0 is a cell boundary: mirror
/// images then never share a cell with real particles. Along a periodic axis the period is whole
/// cells with one margin cell beyond each end, for the images (periodic_images.hpp).
template <int D>
CellGrid<D> make_grid(std::array<double, D> lo, std::array<double, D> hi, double cell,
                      const std::vector<int>& axes, const Periodicity<D>& period) {
  if (period.active()) {
    const auto edges = PeriodicImages<D>::cell_edges(period, cell);
    for (int a = 0; a < D; ++a)
      if (period.periodic(a)) lo[a] = -edges[a], hi[a] = period.length[a] + edges[a];
    return CellGrid<D>(lo, hi, edges);
  }
  for (int a : axes) lo[a] = -std::ceil(std::max(-lo[a], cell) / cell) * cell;
  CellGrid<D> grid(lo, hi, cell);
  for (int a : axes) grid.set_mirror_plane(a);
  return grid;
}

}  // namespace

template <class Geo, class Kernel>
Simulation<Geo, Kernel>::Simulation(const Settings& settings, Scene<D> scene, MPI_Comm comm)
    : settings_(settings),
      comm_(comm),
      scene_(),
      grid_(make_grid<D>(scene.lo, scene.hi,
                         Kernel::support * settings.smoothing_length() * (1.0 + settings.neighbour_skin),
                         mirror_axes(settings), scene_periodicity<D>(settings))),
      decomp_(comm),
      ps_(std::move(scene.particles)),
      kernel_(settings.smoothing_length()),
      // The axis regularisation follows the finest smoothing length (the outlet's zone reaches the axis).
      geo_(Geo::for_smoothing_length(std::ldexp(settings.smoothing_length(), -settings.refine.levels()))),
      zones_(settings),
      walls_(settings),
      stress_update_(settings),
      pair_forces_(settings),
      integrator_(settings.gravity_normal(), settings.gravity_along_slope()) {
  // Refined runs: each cell split into sub-cells about the finest level's list range (at most 4
  // per axis), and the particles ordered by sub-cell within a cell (cell_list.hpp).
  if (zones_.active()) grid_.sub_divisions = std::clamp(1 << zones_.levels(), 1, 4);
  // The partition's cells: the background cells, or (-decomp_subcells) the sub-cells above.
  partition_grid_ = PartitionGrid<D>(grid_, settings.decomp_subcells && zones_.active() ? grid_.sub_divisions : 1);
  // Zones' skins all the bulk's: the plain lists, exactly.
  for (double k : settings.refine.neighbour_skin) per_level_skin_ = per_level_skin_ || k != settings.neighbour_skin;
  per_level_skin_ = per_level_skin_ && zones_.active();
  mirrors_ = MirrorGhosts<D>(mirror_axes(settings));
  periodic_ = PeriodicImages<D>(scene_periodicity<D>(settings));
  // Images of images are not made: a period must hold two list radii (validate() says so first).
  for (int a = 0; a < D; ++a)
    if (periodic_.periodicity().periodic(a) && periodic_.periodicity().length[a] < 2.0 * grid_.edge[a] * (1.0 - 1e-12))
      throw InputError(std::string("option -chute_") + (a == 0 ? "length" : "width") +
                       ": the period is shorter than two neighbour-list radii");
  for (int a : mirrors_.axes())
    if (!zones_.symmetric_about(a))
      throw InputError("option -refine_centre: the model's mirror plane " + std::string(1, "xyz"[a]) +
                       " = 0 must pass through the zones' centre (or use -model 3d)");
  // The fields each ghost refresh carries (the arrays are members of ps_: their addresses hold).
  for (auto& c : ps_.x) moving_fields_.push_back(&c);
  for (auto& c : ps_.v) moving_fields_.push_back(&c), wall_fields_.push_back(&c);
  for (auto& c : ps_.s) wall_fields_.push_back(&c), stress_fields_.push_back(&c);
  wall_fields_.push_back(&ps_.rho);
  stress_fields_.push_back(&ps_.rho);
  stress_halo_fields_ = stress_image_fields_ = stress_fields_;
  if (stress_update_.keeps_strain_rate()) {
    for (auto& c : stress_update_.strain_rate()) stress_halo_fields_.push_back(&c);
    stress_halo_fields_.push_back(&stress_update_.hourglass_weight());
    stress_image_fields_.push_back(&stress_update_.hourglass_weight());
    stress_image_tensors_.push_back(&stress_update_.strain_rate());
  }
  if (stress_update_.keeps_correction()) {
    for (auto& c : stress_update_.correction()) stress_halo_fields_.push_back(&c);
    stress_image_tensors_.push_back(&stress_update_.correction());
  }
  scene_.lo = scene.lo;
  scene_.hi = scene.hi;
  // The scene's counts: on every rank when it was laid in shares, on rank 0 alone for a scene
  // laid there (a restart's come to every rank): all ranks take the largest.
  std::int64_t counts[2] = {scene.n_material, scene.n_wall};
  MPI_Allreduce(MPI_IN_PLACE, counts, 2, MPI_INT64_T, MPI_MAX, comm_);
  scene_.n_material = counts[0];
  scene_.n_wall = counts[1];
  scene_.fill_height = scene.fill_height;
  scene_.wall_depth = scene.wall_depth;
  ps_.n_owned = ps_.size();
  // The scene's walls and material inside the refinement zones split here, before the
  // partition, so the ranks share the refined particles.
  refine_particles();
  drop_unreachable_walls();
  // Multi-rate cycles: the arrays the force pass reads of every particle travel with the
  // particles between sub-steps (swap_kept_fields), so a rebuild within a cycle keeps them.
  if (settings_.time_multirate && zones_.active()) {
    kept_fields_ = stress_update_.kept_fields();
    ps_.carried.assign(kept_fields_.size(), std::vector<double>(ps_.size(), 0.0));
  }
  if (settings_.pair_skin() <= 0.0) ps_.drop_pair_positions();
  ps_.shrink_to_fit();
  trim_heap();
  if (periodic_.active())
    for (std::size_t i = 0; i < ps_.n_owned; ++i) periodic_.keep_reference_inside(ps_, i);
  check_state();
  LogScope ls(log_events().rebalance);
  decomp_.partition(partition_grid_, ps_, false);
  halo_.migrate(ps_, partition_grid_, decomp_);
  trim_heap();
}

template <class Geo, class Kernel>
double Simulation<Geo, Kernel>::stable_dt(int levels) const {
  double vmax2 = 0.0;
  for (std::size_t i = 0; i < ps_.n_owned; ++i) {
    if (ps_.kind[i] != Kind::Material) continue;
    double v2 = 0.0;
    for (int d = 0; d < D; ++d) v2 += ps_.v[d][i] * ps_.v[d][i];
    vmax2 = std::max(vmax2, v2);
  }
  const double h = zones_.active() ? kernel_.h * min_scale_ : kernel_.h;  // the finest h
  double dt = settings_.cfl * h / (settings_.material.wave_speed() + std::sqrt(vmax2));
  if (max_accel_ > 0.0) {
    // Multi-rate: a particle stepping 2^L times the finest step has 2^L times its h at most; the
    // acceleration limit grows only with the root of h, so it is taken for the coarsest step.
    const double limit = 0.25 * std::sqrt(h / max_accel_);
    dt = std::min(dt, levels == 0 ? limit : limit / std::sqrt(std::ldexp(1.0, levels)));
  }
  // Exact minimum over ranks: every rank takes the same step.
  MPI_Allreduce(MPI_IN_PLACE, &dt, 1, MPI_DOUBLE, MPI_MIN, comm_);
  return dt;
}

template <class Geo, class Kernel>
int Simulation<Geo, Kernel>::multirate_levels() const {
  // Relaxation freezes the refinement and runs at one rate (its pseudo-time needs no hierarchy).
  return settings_.time_multirate && zones_.active() && !refinement_frozen_ ? zones_.levels() : 0;
}

template <class Geo, class Kernel>
void Simulation<Geo, Kernel>::step() {
  const int levels = multirate_levels();
  walls_.reset_friction_stats();
  if (levels == 0) {
    update_neighbours();
    dt_ = stable_dt(0);
    reduce_max_acceleration(sub_step(ActiveSet::single_rate(dt_), true));
    time_ += dt_;
  } else {
    // A cycle: 2^L sub-steps of the finest step. Particles split only at its start, so every
    // particle keeps one time bin through it; a rebuild within it leaves the splits to the next,
    // which then rebuilds again. So the lists are renewed here already where a particle, moving
    // on at its velocity for a cycle as long as the last, would leave its skin within the cycle:
    // in a flowing silo that halves the rebuilds (the fall through the outlet sets them off).
    if (refinement_due())
      rebuild_neighbours(true);
    else
      update_neighbours(settings_.multirate_look_ahead ? dt_ : 0.0);
    assign_time_bins(levels);
    const double dt = stable_dt(levels);
    double amax = 0.0;
    in_cycle_ = true;
    for (long k = 0; k < (1L << levels); ++k) {
      if (k > 0) update_neighbours();
      const ActiveSet steps{ps_.time_bin.data(), lowest_active_bin(k, levels), levels, dt};
      amax = std::max(amax, sub_step(steps, k == 0));
      time_ += dt;
      if (k + 1 < (1L << levels)) remove_escaped_outflow();
    }
    in_cycle_ = false;
    reduce_max_acceleration(amax);
    dt_ = std::ldexp(dt, levels);
  }
  ++step_;
  remove_escaped_outflow();
  check_state();
}

template <class Geo, class Kernel>
void Simulation<Geo, Kernel>::swap_kept_fields() {
  // The carried arrays follow every reordering, migration and ghost exchange, so both sides
  // of the swap are sized to the particles held.
  for (std::size_t k = 0; k < kept_fields_.size(); ++k) kept_fields_[k]->swap(ps_.carried[k]);
}

template <class Geo, class Kernel>
double Simulation<Geo, Kernel>::sub_step(const ActiveSet& steps, bool first) {
  // A multi-rate sub-step takes the kept arrays from the particles and gives them back after.
  struct KeptFields {
    Simulation& sim;
    bool on;
    KeptFields(Simulation& s, bool multirate) : sim(s), on(multirate && !s.ps_.carried.empty()) {
      if (on) sim.swap_kept_fields();
    }
    ~KeptFields() {
      if (on) sim.swap_kept_fields();
    }
  } kept(*this, steps.bin != nullptr);
  const auto& ev = log_events();
  const NeighbourList& pairs = pair_lists();
  {
    LogScope ls(ev.walls);
    walls_.extrapolate(ps_, pairs, kernel_, scales());
  }
  pass_after_refresh(Refresh::walls, ev.rates, [&](const PassPart& part) {
    material_steps_ += static_cast<double>(stress_update_.run(ps_, pairs, kernel_, geo_, steps, scales(), part));
  });
  auto forces = [&](const PassPart& part) {
    pair_forces_.run(ps_, pairs, kernel_, geo_, walls_.pair_params(),
                     stress_update_.keeps_strain_rate() ? &stress_update_.strain_rate() : nullptr,
                     stress_update_.hourglass_weight().data(), scales(), steps.bin != nullptr ? &steps : nullptr,
                     part, stress_update_.keeps_correction() ? &stress_update_.correction() : nullptr);
  };
  // The filter averages every particle's stress: only where all are in step (a cycle's start),
  // and with every ghost's stress in.
  if (first && stress_filter_due()) {
    {
      LogScope ls(ev.halo, comm_);
      refresh_stress_ghosts();
    }
    filter_and_measure_stress();
    LogScope ls(ev.forces);
    forces(PassPart::whole());
  } else {
    pass_after_refresh(Refresh::stress, ev.forces, forces);
  }
  LogScope ls(ev.integrate);
  const double damping = time_ < settings_.damping_end ? settings_.damping : 0.0;
  const double amax = integrator_.advance(ps_, pair_forces_.forces(), stress_update_.hoop(), walls_, mirrors_, steps,
                                          damping, wall_rise_);
  // A chute: the work of gravity's slope component, m g_x dx over the drift just taken (this
  // rank's share; the energy check sums the ranks).
  if (const double gx = settings_.gravity_along_slope(); gx != 0.0)
    for (std::size_t i = 0; i < ps_.n_owned; ++i)
      if (ps_.kind[i] == Kind::Material) slope_work_ += ps_.mass[i] * gx * ps_.v[0][i] * steps.dt;
  return amax;
}

template <class Geo, class Kernel>
template <class Pass>
void Simulation<Geo, Kernel>::pass_after_refresh(Refresh r, PetscLogEvent event, Pass&& pass) {
  const auto& ev = log_events();
  if (!settings_.halo_overlap || decomp_.size() == 1) {
    {
      LogScope ls(ev.halo, comm_);
      halo_.update_ghosts(ps_, halo_fields(r), decomp_);
      refresh_images(r);
    }
    LogScope ls(event);
    pass(PassPart::whole());
    return;
  }
  split_interior();
  const std::size_t n = ps_.n_owned;
  {
    LogScope ls(ev.halo, comm_);
    halo_.begin_update(ps_, halo_fields(r), decomp_);
    refresh_images(r);  // the images of owned particles are current now, the others after the wait
  }
  {
    LogScope ls(event);
    // Every particle's data prepared: the interior reads the images of owned particles, whose
    // values are current; the ghosts' (and their images') are prepared again after the wait.
    pass(PassPart{true, interior_.data(), interior_.size(), 0, ps_.size(), true, false});
  }
  {
    LogScope ls(ev.halo);
    halo_.finish_update(ps_, halo_fields(r));
    refresh_images(r, n);
  }
  LogScope ls(event);
  pass(PassPart{true, boundary_.data(), boundary_.size(), n, ps_.size(), false, true});
}

template <class Geo, class Kernel>
void Simulation<Geo, Kernel>::assign_time_bins(int levels) {
  // Each material particle's step may be as many times the finest as its finest pair's smoothing
  // length (the list's pairs, the skin included) is the finest anywhere: so next to a finer
  // level a coarse particle steps at the finer rate, and no pair steps beyond its own limit.
  // The bins follow from the lists and the scales alone, which change only at a rebuild (the
  // particles' order and number too): between rebuilds they stand.
  if (bins_at_rebuild_ == rebuilds_ && bins_levels_ == levels) return;
  bins_at_rebuild_ = rebuilds_;
  bins_levels_ = levels;
  for (std::size_t i = 0; i < ps_.n_owned; ++i) {
    if (ps_.kind[i] != Kind::Material) {
      ps_.time_bin[i] = static_cast<std::uint8_t>(levels);  // walls take the material's state every sub-step
      continue;
    }
    double pair = h_scale_[i];
    if (!per_level_skin_) {
      neighbours_.for_each(i, [&](std::size_t j) { pair = std::min(pair, 0.5 * (h_scale_[i] + h_scale_[j])); });
    } else {
      // Zones' own skins widen some lists: the bins take the pairs within the bulk's skin only,
      // those a list of uniform skin would hold.
      const double r2max = list_radius() * list_radius();
      neighbours_.for_each(i, [&](std::size_t j) {
        const double s = 0.5 * (h_scale_[i] + h_scale_[j]);
        double r2 = 0.0;
        for (int d = 0; d < D; ++d) r2 += (ps_.x_ref[d][i] - ps_.x_ref[d][j]) * (ps_.x_ref[d][i] - ps_.x_ref[d][j]);
        if (r2 < r2max * s * s) pair = std::min(pair, s);
      });
    }
    ps_.time_bin[i] = static_cast<std::uint8_t>(time_bin_for_ratio(pair / min_scale_, levels));
  }
}

template <class Geo, class Kernel>
void Simulation<Geo, Kernel>::reduce_max_acceleration(double local) {
  max_accel_ = local;
  MPI_Allreduce(MPI_IN_PLACE, &max_accel_, 1, MPI_DOUBLE, MPI_MAX, comm_);
}

GRANSPH_INSTANTIATE_SIMULATION

}  // namespace gransph
