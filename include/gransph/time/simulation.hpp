#pragma once
// One simulation: the particles of this rank, the fixed cell grid, the decomposition, and the
// explicit time step that advances them. Templated on the geometry policy and the kernel so
// the pair loops are compiled for each combination. A step is a list of stages, each a small
// class of its own (physics/ and time/): neighbours, walls, stress update, pair forces,
// integrator. The member functions live in src/time/simulation*.cpp by concern.
#include <mpi.h>

#include <array>
#include <cstdint>
#include <functional>

#include "gransph/core/log_events.hpp"
#include "gransph/core/settings.hpp"
#include "gransph/neighbours/cell_grid.hpp"
#include "gransph/neighbours/cell_list.hpp"
#include "gransph/neighbours/cell_scales.hpp"
#include "gransph/neighbours/mirror_ghosts.hpp"
#include "gransph/neighbours/neighbour_list.hpp"
#include "gransph/neighbours/periodic_images.hpp"
#include "gransph/parallel/decomposition.hpp"
#include "gransph/parallel/halo.hpp"
#include "gransph/physics/pair_forces.hpp"
#include "gransph/physics/stress_filter.hpp"
#include "gransph/physics/stress_update.hpp"
#include "gransph/physics/wall_model.hpp"
#include "gransph/particles/refinement.hpp"
#include "gransph/particles/run_state.hpp"
#include "gransph/particles/time_bins.hpp"
#include "gransph/scene/run_view.hpp"
#include "gransph/scene/scene.hpp"
#include "gransph/time/integrator.hpp"

namespace gransph {

/// Memory of one rank's main structures, in bytes.
struct MemoryUse {
  double particles = 0.0;        // the particle state (owned and ghosts)
  double neighbour_lists = 0.0;  // Verlet lists
  double cells = 0.0;            // cell index
  double pair_passes = 0.0;      // per-particle arrays of the rates and force passes
  double lists = 0.0, wide_lists = 0.0;  // neighbour lists, and those stored wide (neighbour_list.hpp)
};

template <class Geo, class Kernel>
class Simulation {
 public:
  static constexpr int D = Geo::dim;
  using Geometry = Geo;

  /// Takes the scene's particles (they may all sit on one rank) and distributes them.
  Simulation(const Settings& settings, Scene<D> scene, MPI_Comm comm);
  // Holds pointers into its own particle arrays (the ghost-refresh field lists): not copyable.
  Simulation(const Simulation&) = delete;
  Simulation& operator=(const Simulation&) = delete;

  /// Advance one time step. Throws RunError on blow-up (non-finite state, particle leaving
  /// the domain), naming the step and the particle.
  void step();

  Diagnostics diagnostics() const;
  /// What the Coulomb walls' friction came to on the last step, all ranks (collective): at each
  /// material particle a wall pushes on, the walls' tangential force against mu_w times the
  /// normal one (physics/walls.hpp). Empty (no contacts) without Coulomb walls.
  WallFrictionStats wall_friction_stats() const;
  const ParticleSet<D>& particles() const { return ps_; }
  ParticleSet<D>& particles() { return ps_; }
  const Decomposition& decomposition() const { return decomp_; }
  const CellGrid<D>& grid() const { return grid_; }
  /// The cells the decomposition assigns (the background cells, or their sub-cells).
  const PartitionGrid<D>& partition_grid() const { return partition_grid_; }
  /// The neighbour lists' radius at scale 1 (a pair's: times the mean of its two scales).
  double list_radius() const { return Kernel::support * kernel_.h * (1.0 + settings_.neighbour_skin); }
  /// Refined runs: every particle's scale (owned, ghosts, mirrors) as of the last rebuild;
  /// empty in a uniform run.
  const std::vector<double>& particle_scales() const { return h_scale_; }
  /// The neighbour lists of the owned particles, as of the last rebuild (neighbour_list.hpp).
  const NeighbourList& neighbour_lists() const { return neighbours_; }
  double time() const { return time_; }
  long step_count() const { return step_; }
  double last_dt() const { return dt_; }
  /// What the outputs see of the run: particles, scene box and clock.
  RunView<D> view() const { return RunView<D>{ps_, scene_, clock()}; }
  Clock clock() const {
    return Clock{time_, dt_, max_accel_, step_, rebalances_, removed_mass_, removed_count_, split_count_};
  }
  void restore_clock(const Clock& c) {
    time_ = c.time;
    dt_ = c.dt;
    max_accel_ = c.max_accel;
    step_ = c.step;
    rebalances_ = c.rebalances;
    removed_mass_ = c.removed_mass;
    removed_count_ = c.removed_count;
    split_count_ = c.split_count;
    // The particles' x_ref are those of the interrupted run: rebuild the lists from them.
    lists_valid_ = false;
    keep_reference_ = true;
  }

  /// Material below this height (vertical axis) is removed, at neighbour-list rebuilds due to
  /// motion (so the removal times do not depend on the decomposition or on restarts), and
  /// tallied. Set it before the first step.
  void set_outflow_level(double level) { outflow_level_ = level; }
  /// Material below this height (the outlet) has left the silo: if it leaves the domain box on
  /// its way down (a grain thrown sideways from the falling stream) it is removed as outflow at
  /// once instead of ending the run.
  void set_outlet_level(double level) { outlet_level_ = level; }
  /// Where `outside(p)` holds, p lies beyond the container's walls, where material can only
  /// have come through the outlet: a grain flung out of the falling stream and up past the
  /// outlet level under a hopper's sloping underside. One that leaves the domain box there is
  /// removed as outflow too, like one below the outlet.
  void set_outside_container(std::function<bool(const std::array<double, D>&)> outside) {
    outside_container_ = std::move(outside);
  }
  /// Owned particle i is material below the outlet: it has left the silo (never true before
  /// set_outlet_level).
  bool departed(std::size_t i) const { return ps_.kind[i] == Kind::Material && ps_.x[D - 1][i] < outlet_level_; }
  /// Pseudo-time controls for dynamic relaxation (time/relaxation.hpp): viscous damping rate
  /// (1/s, applied from the next step on, with no end time) and artificial-viscosity alpha.
  void set_damping(double rate) {
    settings_.damping = rate;
    settings_.damping_end = 1e300;
  }
  void set_viscosity_alpha(double alpha) {
    settings_.viscosity_alpha = alpha;
    pair_forces_.set_viscosity_alpha(alpha);
  }
  void set_wall_rise(double speed) { wall_rise_ = speed; }
  const Settings& settings() const { return settings_; }
  /// Accelerations of the owned particles in the last step (damping and wall friction
  /// included), in the current storage order; zero-length before the first step.
  const std::array<std::vector<double>, D>& last_acceleration() const { return pair_forces_.forces().a; }
  /// The geometry policy the pair loops use (axisymmetric: its axis regularisation).
  const Geo& geometry() const { return geo_; }
  /// Replace it (tests compare regularisations); takes effect from the next step.
  void set_geometry(const Geo& geo) { geo_ = geo; }
  /// Bytes this rank holds in its main structures (array capacities).
  MemoryUse memory_use() const;
  /// Number of neighbour-list rebuilds so far.
  long rebuild_count() const { return rebuilds_; }
  /// Of them, those within a multi-rate cycle (after its first sub-step's; they leave the splits
  /// to the next cycle's start, which then rebuilds again).
  long rebuilds_within_cycles() const { return rebuilds_within_cycles_; }
  /// Number of pair-list compactions so far (each rebuild's included; 0 without a pair skin).
  long compaction_count() const { return compactions_; }
  /// Of the pair lists at the compactions between rebuilds (recompact_moved_pairs), the share
  /// compacted afresh, all ranks (collective); 0 if there were none.
  double pair_lists_redone_share() const {
    double c[2] = {pair_lists_redone_, pair_lists_kept_};
    MPI_Allreduce(MPI_IN_PLACE, c, 2, MPI_DOUBLE, MPI_SUM, comm_);
    return c[0] + c[1] > 0.0 ? c[0] / (c[0] + c[1]) : 0.0;
  }
  /// Ghosts (MPI ghosts, mirror and periodic images) this rank held after each rebuild, summed.
  double ghosts_held_at_rebuilds() const { return ghosts_held_; }
  /// Mean number of particles within the kernel support of a material particle (collective).
  double mean_neighbours() const;
  /// Material particles finer than the zone they are in now: refined particles that have left
  /// their zone stay fine (no merging); this counts them (collective; 0 in a uniform run).
  std::int64_t material_finer_than_zone() const;

  /// Remove the owned particles for which pred(particles, i) is true (e.g. material that has
  /// left through an outlet, or the gate wall of an outlet being opened). Material removed is
  /// added to the tally. Collective; returns the global number removed.
  template <class Pred>
  std::int64_t remove_particles(Pred&& pred) {
    ParticleSet<D> removed;
    extract_particles(pred, removed);
    const std::int64_t n = tally_removed(removed);
    if (n > 0) {
      // Indices changed: rebuild the lists, from the same reference positions, so the result
      // is as if the removed particles had never been listed.
      lists_valid_ = false;
      keep_reference_ = true;
    }
    return n;
  }
  /// Move the owned particles for which pred(particles, i) is true into `held`, without
  /// counting them as discharged, and back again with put_back: relaxation as a filling keeps
  /// the lifts above the settling one out of the simulation. Collective.
  template <class Pred>
  void hold_back(Pred&& pred, ParticleSet<D>& held) {
    extract_particles(pred, held);
    lists_valid_ = false;
    keep_reference_ = true;
  }
  /// Put back the held particles for which pred(held, i) is true (at their held positions).
  template <class Pred>
  void put_back(Pred&& pred, ParticleSet<D>& held) {
    ps_.resize(ps_.n_owned);
    ParticleSet<D> still;
    for (std::size_t i = 0; i < held.size(); ++i) {
      if (pred(static_cast<const ParticleSet<D>&>(held), i)) {
        for (int d = 0; d < D; ++d) held.x_ref[d][i] = held.x[d][i];
        ps_.push_back_from(held, i);
      } else {
        still.push_back_from(held, i);
      }
    }
    still.n_owned = still.size();
    held = std::move(still);
    ps_.n_owned = ps_.size();
    lists_valid_ = false;
    keep_reference_ = true;
  }
  /// Measured load imbalance: max over ranks of work / mean work (the load model of
  /// decomposition.hpp, from the pair lists' lengths once they exist).
  double imbalance() const;
  /// Repartition if the imbalance exceeds the threshold; returns particles moved (0: none).
  /// `measured`, if given, receives the imbalance the check found (left as it is when the check
  /// did not measure: one rank, or lists made stale by a removal).
  std::int64_t rebalance_if_needed(double* measured = nullptr);
  /// Each owned particle's work in the load model (decomposition.hpp): from its pair list's
  /// length while the lists are valid, else from its kind alone.
  std::vector<int> particle_works() const;
  bool lists_match_particles() const { return lists_valid_ && pair_lists().size() == ps_.n_owned; }
  std::int64_t rebalance_count() const { return rebalances_; }
  /// Particles created by splits so far (rings split in two, refinement's daughters; all ranks).
  std::int64_t split_count() const { return split_count_; }
  /// Refined walls this run dropped at construction as beyond every material particle's reach.
  std::int64_t dropped_wall_count() const { return dropped_walls_; }
  /// The refinement zones (inactive in a uniform run).
  const RefinementZones<D>& refinement() const { return zones_; }
  /// Hold the particle count fixed (no refinement splits) while frozen: dynamic relaxation keys
  /// its unknowns by the ids that exist when it starts. The scene is refined at construction.
  void freeze_refinement(bool frozen) { refinement_frozen_ = frozen; }
  const Scene<D>& scene_info() const { return scene_; }
  /// Material particle-steps done by all ranks since construction (collective): the work
  /// measure of throughput figures.
  /// -decomp_overlap: this rank's interior and boundary material particles of the last split
  /// (both 0 where it has not overlapped a pass).
  std::array<std::size_t, 2> overlap_parts() const { return {interior_.size(), boundary_.size()}; }
  double material_particle_steps() const {
    double n = material_steps_;
    MPI_Allreduce(MPI_IN_PLACE, &n, 1, MPI_DOUBLE, MPI_SUM, comm_);
    return n;
  }

 private:
  /// Move the owned particles for which pred(particles, i) is true to the end of `out`, keeping
  /// the others in order. If any moved, the ghosts are dropped too (the rebuild that must follow
  /// makes them again).
  template <class Pred>
  void extract_particles(Pred& pred, ParticleSet<D>& out) {
    std::vector<std::size_t> keep;
    keep.reserve(ps_.n_owned);
    for (std::size_t i = 0; i < ps_.n_owned; ++i) {
      if (pred(static_cast<const ParticleSet<D>&>(ps_), i))
        out.push_back_from(ps_, i);
      else
        keep.push_back(i);
    }
    if (keep.size() != ps_.n_owned) {
      ps_.resize(ps_.n_owned);
      ps_.permute(0, keep);
      ps_.resize(keep.size());
      ps_.n_owned = keep.size();
    }
    out.n_owned = out.size();
  }

  /// Add the material of `removed` (this rank's part) to the discharged tally. Collective;
  /// returns the global number of particles removed.
  std::int64_t tally_removed(const ParticleSet<D>& removed) {
    double mass = 0.0;
    std::int64_t counts[2] = {0, static_cast<std::int64_t>(removed.size())};
    for (std::size_t i = 0; i < removed.size(); ++i)
      if (removed.kind[i] == Kind::Material) mass += removed.mass[i], ++counts[0];
    MPI_Allreduce(MPI_IN_PLACE, &mass, 1, MPI_DOUBLE, MPI_SUM, comm_);
    MPI_Allreduce(MPI_IN_PLACE, counts, 2, MPI_INT64_T, MPI_SUM, comm_);
    removed_mass_ += mass;
    removed_count_ += counts[0];
    return counts[1];
  }

  /// The step of the finest particles; `levels`: multi-rate's L (0: single rate).
  double stable_dt(int levels) const;
  /// Multi-rate steps: the levels L of the time-bin hierarchy (a cycle is 2^L sub-steps), 0 for
  /// single rate (-time_multirate off, no refinement zones, or relaxation's frozen refinement).
  int multirate_levels() const;
  /// One (sub-)step after the neighbour update: walls, stress update, forces, integrator for the
  /// particles `steps` holds active; `first`: all particles are in step (the stress filter runs).
  /// Returns this rank's largest acceleration.
  double sub_step(const ActiveSet& steps, bool first);
  /// Multi-rate: each owned particle's time bin, from its list's pairs (time_bins.hpp).
  void assign_time_bins(int levels);
  /// Has any particle a reference position in a zone finer than its level (collective)? A
  /// rebuild within a multi-rate cycle leaves such particles unsplit until the next cycle.
  bool refinement_due() const;
  void check_state();
  /// Kinetic energy minus the gravitational energy released since the particles' initial
  /// heights (markers), and the elastic energy stored in the stress (collective).
  void energy_terms(double& ke_minus_released, double& elastic) const;
  /// Has any material particle moved more than half the skin since the last rebuild (or will it,
  /// moving on at its velocity for `look_ahead` seconds), and more than half the pair skin since
  /// the last compaction? (collective, one reduction)
  struct Moved {
    bool lists = false, pairs = false;
  };
  Moved moved_beyond_skins(double look_ahead = 0.0) const;
  /// Half the neighbour-list skin of a particle of smoothing-length scale `scale` (m): how far it
  /// may move before the lists are rebuilt.
  double own_half_skin(double scale) const;
  /// Migrate, sort, rebuild ghosts and the neighbour lists from x_ref.
  void rebuild_neighbours(bool reset_reference);
  void remove_outflow();
  void remove_escaped_outflow();
  /// Axisymmetric: split each ring whose cross-section has grown beyond -ring_split_area dx^2
  /// (a ring moving towards the axis keeps its mass while its circumference shrinks) in two.
  void split_rings();
  /// Refinement: split every owned particle coarser than its zone asks into 2^D daughters
  /// (particles/refinement.hpp), until none is. Mass and momentum are kept exactly.
  void refine_particles();
  /// Drop the refined walls (the scene's, split at construction) that no material particle can
  /// reach, by Scene::wall_depth: a wall split into a zone's spacing fills the coarse wall's
  /// whole depth, several times what the zone's kernel reaches. Returns the number dropped.
  std::int64_t drop_unreachable_walls();
  /// Exchange the stress update's kept arrays (StressUpdate::kept_fields) with the particles'
  /// carried ones: into the stage for a multi-rate sub-step, back to the particles after it.
  void swap_kept_fields();
  /// The global order of the split parents' ids: new ids follow it, on any number of ranks.
  std::vector<std::int64_t> all_parent_ids(const std::vector<std::int64_t>& mine) const;
  /// Refined runs: particle j's smoothing-length scale, from its reference position as every list
  /// is built (the same on any rank), and never below its own level's (it splits only at rebuilds).
  double list_scale(std::size_t j) const {
    std::array<double, D> p;
    for (int d = 0; d < D; ++d) p[d] = ps_.x_ref[d][j];
    return std::max(zones_.scale_at(p), level_scale(ps_.level[j]));
  }
  /// Per-particle smoothing-length scales for the pair passes: null in a uniform run.
  const double* scales() const { return zones_.active() ? h_scale_.data() : nullptr; }
  /// Refined runs: each particle's reach in the neighbour search, in units of list_radius():
  /// its scale, widened by its own skin over the bulk's where zones have their own skins.
  const double* reach_scales() const { return per_level_skin_ ? reach_scale_.data() : h_scale_.data(); }
  /// Refined runs: h_scale_ (and reach_scale_) of particles [from, size) from their reference positions.
  void fill_scales(std::size_t from);
  /// Stage: neighbour lists rebuilt if stale (or, with `look_ahead` > 0, if a particle moving on
  /// at its velocity would leave its skin within that time), else ghosts moved with their owners.
  void update_neighbours(double look_ahead = 0.0);
  /// The lists the pair passes read: with a pair skin (-neighbour_pair_skin) the neighbour
  /// lists' pairs within the support and that skin (neighbour_list.hpp), else the lists themselves.
  const NeighbourList& pair_lists() const { return settings_.pair_skin() > 0.0 ? in_range_ : neighbours_; }
  /// The pair lists compacted from the neighbour lists at x_pair; `fresh`: x_pair = x first
  /// (for every particle, ghosts and images included: their positions are current).
  void compact_pair_lists(bool fresh);
  /// Between rebuilds, once a particle has moved half the pair skin: x_pair = x for every
  /// particle that has moved a quarter of it (owned, ghosts, images), and the pair lists of those
  /// particles and of the lists that hold one compacted afresh; every other list is kept
  /// (neighbour_list.hpp). The lists
  /// stay a function of the x_pair alone, so the same on any number of ranks and across restarts.
  void recompact_moved_pairs();
  /// Refresh ghost fields from their owners (MPI), mirror and periodic images from their sources.
  void refresh_ghosts(const std::vector<std::vector<double>*>& fields);
  /// After the stress update: stress and density, and the strain rate and weight where hourglass
  /// control wants them, in one exchange.
  void refresh_stress_ghosts();
  /// The two refreshes a pair pass waits for: the walls' state before the rates pass, the stress
  /// (and what hourglass control reads) before the force pass.
  enum class Refresh { walls, stress };
  const std::vector<std::vector<double>*>& halo_fields(Refresh r) const;
  /// Mirror and periodic images of `r`'s fields from their sources; with `from`, only the images
  /// of sources from that index on (the ghosts': those of owned particles keep the values the
  /// pass began with, though the pass has changed their sources since).
  void refresh_images(Refresh r, std::size_t from = 0);
  /// Refresh `r`'s fields and run `pass(part)` (the rates or force pass, timed as `event`) over
  /// every owned particle. With other ranks and -decomp_overlap: the interior particles' part
  /// while the ghosts' values travel, the boundary's once they are in (pass_part.hpp).
  template <class Pass>
  void pass_after_refresh(Refresh r, PetscLogEvent event, Pass&& pass);
  /// The interior and boundary particles of the lists of the last rebuild (split_interior_).
  void split_interior();
  /// Stage: stress filter and pressure-noise measurement, after the stress update (ghosts current).
  void filter_and_measure_stress();
  /// Does filter_and_measure_stress() filter or measure at this step?
  bool stress_filter_due() const;
  /// Stage: the largest acceleration over all ranks, after the integrator.
  void reduce_max_acceleration(double local);

  Settings settings_;
  MPI_Comm comm_;
  Scene<D> scene_;  // box and counts (its particle set is moved into ps_)
  CellGrid<D> grid_;
  PartitionGrid<D> partition_grid_;
  Decomposition decomp_;
  Halo<D> halo_;
  ParticleSet<D> ps_;
  CellList<D> cells_;
  MirrorGhosts<D> mirrors_;
  PeriodicImages<D> periodic_;  // a chute's periodic ends (inactive otherwise)
  NeighbourList neighbours_;
  NeighbourList in_range_;  // -neighbour_pair_skin: the pairs of neighbours_ within the pair skin
  NeighbourList in_range_next_;  // recompact_moved_pairs()'s new lists, swapped with in_range_
  std::vector<char> pair_reset_, pair_redo_;  // its scratch: x_pair reset (every particle), list redone (owned)
  double pair_lists_redone_ = 0.0, pair_lists_kept_ = 0.0;  // over its calls (this rank)
  // Ghost refreshes: positions and velocities between rebuilds; wall state after the walls'
  // extrapolation; stress and density after the stress update.
  std::vector<std::vector<double>*> moving_fields_, wall_fields_, stress_fields_;
  // After the stress update: what the halo carries (the stress fields, and with hourglass
  // control or -kernel_force_correction the fields the force pass reads besides), the scalar
  // part of it the images refresh, and its symmetric tensors, whose images follow a tensor's
  // sign rules (MirrorGhosts::refresh_symmetric_tensor).
  std::vector<std::vector<double>*> stress_halo_fields_, stress_image_fields_;
  std::vector<SymmetricField<D>*> stress_image_tensors_;
  // Multi-rate runs with hourglass control or the force correction: the stress update's arrays
  // the particles carry between sub-steps (StressUpdate::kept_fields, set once).
  std::vector<std::vector<double>*> kept_fields_;
  bool lists_valid_ = false, keep_reference_ = false;
  bool trim_after_rebuild_ = true;  // the next rebuild gives the heap's free pages back (trim_heap.hpp)
  long rebuilds_ = 0, rebuilds_within_cycles_ = 0;
  long bins_at_rebuild_ = -1;  // the rebuild (and levels) the time bins were assigned for (assign_time_bins)
  int bins_levels_ = -1;
  long compactions_ = 0;
  // -decomp_overlap: the owned material particles whose neighbour lists hold no particle that
  // takes its values from another rank (a ghost, or an image of one), and the others, in index
  // order; split for the lists of rebuild interior_at_rebuild_.
  std::vector<std::uint32_t> interior_, boundary_;
  long interior_at_rebuild_ = -1;
  double ghosts_held_ = 0.0;
  double outflow_level_ = -1e300;
  double outlet_level_ = -1e300;
  std::function<bool(const std::array<double, D>&)> outside_container_;
  Kernel kernel_;
  Geo geo_;
  RefinementZones<D> zones_;
  std::vector<double> h_scale_;  // refined runs: 2^-level of every particle (owned, ghosts, mirrors)
  std::vector<double> reach_scale_;  // -refine_neighbour_skin: reach_scales() of every particle
  std::vector<double> half_skin_;    // refined runs: own_half_skin() of each owned particle, at the last rebuild
  bool per_level_skin_ = false;      // zones with skins of their own (-refine_neighbour_skin)
  CellScales<D> owned_scales_;   // refined runs: the owned particles' largest scale in each cell
  double min_scale_ = 1.0;       // refined runs: the finest scale of any particle (all ranks)
  bool refinement_frozen_ = false;
  bool in_cycle_ = false;        // within a multi-rate cycle: rebuilds leave the splits for later
  // The stages of a step.
  WallModel walls_;
  StressUpdate<Geo, Kernel> stress_update_;
  PairForces<D> pair_forces_;
  Integrator<Geo> integrator_;
  double wall_rise_ = 0.0;
  ShepardAverage<D> shepard_;
  double pressure_noise_ = 0.0;
  // Energy the run can ever turn into motion: kinetic plus elastic at the start (gravity's
  // share is counted as it is released); negative until measured.
  double energy_budget_ = -1.0;
  double slope_work_ = 0.0;  // a chute: work of gravity's slope component on this rank's particles
  double time_ = 0.0, dt_ = 0.0, max_accel_ = 0.0;
  long step_ = 0;
  std::int64_t rebalances_ = 0;
  double removed_mass_ = 0.0;
  std::int64_t removed_count_ = 0;
  std::int64_t split_count_ = 0;
  std::int64_t dropped_walls_ = 0;  // refined walls beyond every reach (drop_unreachable_walls)
  double material_steps_ = 0.0;
};

}  // namespace gransph
