#include "gransph/app/run.hpp"

#include <petscsys.h>
#include <petscviewer.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstring>
#include <cstdio>
#include <memory>

#include <sys/resource.h>
#include <unistd.h>

#include "gransph/core/error.hpp"
#include "gransph/core/log_events.hpp"
#include "gransph/core/version.hpp"
#include "gransph/io/output_dir.hpp"
#include "gransph/io/checkpoint.hpp"
#include "gransph/io/particle_output.hpp"
#include "gransph/io/relaxation_output.hpp"
#include "gransph/io/snapshot.hpp"
#include "gransph/io/time_series.hpp"
#include "gransph/physics/kernels.hpp"
#include "gransph/physics/material.hpp"
#include "gransph/scene/chute.hpp"
#include "gransph/scene/column.hpp"
#include "gransph/scene/model.hpp"
#include "gransph/scene/rings.hpp"
#include "gransph/scene/scene_size.hpp"
#include "gransph/scene/silo.hpp"
#include "gransph/scene/silo_control.hpp"
#include "gransph/time/relaxation.hpp"

namespace gransph {

namespace {

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

/// Resident size of this process now (bytes; 0 where /proc is not available).
double resident_bytes() {
  long pages = 0, resident = 0;
  if (std::FILE* f = std::fopen("/proc/self/statm", "r")) {
    if (std::fscanf(f, "%ld %ld", &pages, &resident) != 2) resident = 0;
    std::fclose(f);
  }
  return static_cast<double>(resident) * static_cast<double>(sysconf(_SC_PAGESIZE));
}

/// The scene, each rank laying its share of the silos and columns (SceneShare), so that no rank
/// holds the whole of it; the small benchmark scenes (rings, chute) on rank 0.
template <int D>
Scene<D> build_scene(const Settings& s, MPI_Comm comm) {
  int rank = 0, ranks = 1;
  MPI_Comm_rank(comm, &rank);
  MPI_Comm_size(comm, &ranks);
  if (s.scene == "silo") return build_silo<D>(s, SceneShare{rank, ranks});
  if (s.scene == "rings") return build_rings<D>(s, rank);
  if (s.is_chute()) return build_chute<D>(s, rank);
  return build_column<D>(s, SceneShare{rank, ranks});
}

/// One run, in three parts: setup (scene or checkpoint, output directory, header, relaxation,
/// outputs opened), the step loop with its observers, and the final outputs. The simulation
/// knows nothing of files; every output here observes it through its RunView or diagnostics.
template <class Geo, class Kernel>
class RunDriver {
 public:
  static constexpr int D = Geo::dim;

  RunDriver(const Settings& s, MPI_Comm comm)
      : s_(s), comm_(comm), t0_(std::chrono::steady_clock::now()), baseline_rss_(resident_bytes()),
        // A restart reads and checks its checkpoint before anything in the output directory is touched.
        restart_file_(s.restart.empty() ? "" : resolve_restart(s.restart, s.output_dir)),
        restarting_(!restart_file_.empty()),
        sim_(s, restarting_ ? read_checkpoint<D>(restart_file_, s, comm, resumed_) : build_scene<D>(s, comm),
             comm) {
    MPI_Comm_rank(comm, &rank_);
    MPI_Comm_size(comm, &size_);
  }

  RunSummary run() {
    if (s_.write_output) lock_output_dir();
    if (s_.write_output && !restarting_) set_aside_earlier_run_files();
    print_header();
    relax_if_asked();
    open_outputs();
    loop();
    return finish();
  }

 private:
  static int rank_of(MPI_Comm comm) {
    int r = 0;
    MPI_Comm_rank(comm, &r);
    return r;
  }

  /// Run f on every rank; if it throws on any (rank 0 writes the text outputs, and a full disk
  /// fails there alone), every rank throws the first failing rank's error, so none is left
  /// waiting in a collective. f may contain collectives only before anything that can throw.
  template <class F>
  void collectively(F&& f) {
    char err[512] = "";
    try {
      f();
    } catch (const std::exception& e) {
      std::snprintf(err, sizeof err, "%s", e.what());
    }
    int first = err[0] ? rank_ : size_;
    MPI_Allreduce(MPI_IN_PLACE, &first, 1, MPI_INT, MPI_MIN, comm_);
    if (first == size_) return;
    MPI_Bcast(err, sizeof err, MPI_CHAR, first, comm_);
    throw RunError(err);
  }

  // ---- setup ----

  /// One run at a time in the output directory (before anything in it is touched).
  void lock_output_dir() {
    ensure_directory(s_.output_dir);
    char err[512] = "";
    if (rank_ == 0) try {
        lock_ = std::make_unique<OutputLock>(s_.output_dir);
      } catch (const std::exception& e) {
        std::snprintf(err, sizeof err, "%s", e.what());
      }
    MPI_Bcast(err, sizeof err, MPI_CHAR, 0, comm_);
    if (err[0]) throw InputError(err);
  }

  /// The scene is valid: this run replaces any earlier one in the output directory.
  void set_aside_earlier_run_files() {
    ensure_directory(s_.output_dir);
    int moved = 0;
    std::string why;
    if (rank_ == 0) try {
        moved = set_aside_earlier_run(s_.output_dir);
      } catch (const RunError& e) {
        moved = -1, why = e.what();
      }
    MPI_Bcast(&moved, 1, MPI_INT, 0, comm_);
    if (moved < 0) throw RunError(rank_ == 0 ? why : "rank 0 could not set aside an earlier run's files");
    if (moved > 0)
      PetscPrintf(comm_, "%s held an earlier run: its %d output files were moved to %s/previous\n",
                  s_.output_dir.c_str(), moved, s_.output_dir.c_str());
  }

  void print_header() {
    const auto& s = s_;
    const auto& scene = sim_.scene_info();
    PetscPrintf(comm_,
                "gransph %s (%s): %s %s scene, %lld material + %lld wall particles, dx = %g m, "
                "kernel %s with h = %g dx, %d rank(s)\n",
                GRANSPH_VERSION, git_describe(), Geo::name, s.scene.c_str(),
                static_cast<long long>(scene.n_material), static_cast<long long>(scene.n_wall),
                s.spacing, to_string(s.kernel), s.h_ratio, size_);
    PetscPrintf(comm_, "  material: rho0 = %g kg/m^3, G = %g Pa, nu = %g, K = %g Pa, wave speed %g m/s; %s\n",
                s.material.density, s.material.shear_modulus, s.material.poisson_ratio,
                s.material.bulk_modulus(), s.material.wave_speed(), make_material(s.material)->describe().c_str());
    if (effective_artificial_stress(s) > 0.0)
      PetscPrintf(comm_, "  artificial stress: epsilon = %g, n = %ld\n", effective_artificial_stress(s),
                  s.artificial_stress_exponent);
    if (sim_.refinement().active()) print_refinement();
  }

  /// The particles of each refinement level (the scene was refined as it was built).
  void print_refinement() {
    const int levels = sim_.refinement().levels();
    std::vector<long long> counts(2 * (levels + 1), 0);  // material, then walls, per level
    const auto& ps = sim_.particles();
    for (std::size_t i = 0; i < ps.n_owned; ++i)
      ++counts[(ps.kind[i] == Kind::Material ? 0 : levels + 1) + std::min<int>(ps.level[i], levels)];
    MPI_Allreduce(MPI_IN_PLACE, counts.data(), static_cast<int>(counts.size()), MPI_LONG_LONG, MPI_SUM, comm_);
    std::string material, walls;
    for (int l = 0; l <= levels; ++l) {
      material += (l ? " / " : "") + std::to_string(counts[l]);
      walls += (l ? " / " : "") + std::to_string(counts[levels + 1 + l]);
    }
    PetscPrintf(comm_, "  refinement: %d level(s), dx = %g m down to %g m; material particles per level %s, walls %s",
                levels, s_.spacing, std::ldexp(s_.spacing, -levels), material.c_str(), walls.c_str());
    if (sim_.dropped_wall_count() > 0)
      PetscPrintf(comm_, " (%lld refined walls beyond every reach dropped)", static_cast<long long>(sim_.dropped_wall_count()));
    PetscPrintf(comm_, "\n");
  }

  /// Dynamic relaxation to the state at rest (outlet closed) replaces the damped settling; the
  /// run's clock then starts at the relaxed state.
  void relax_if_asked() {
    const auto& s = s_;
    if (s.relax.enabled && !restarting_) {
      relax(sim_, s, comm_, [&](const RelaxationResult& r) { collectively([&] { write_relaxation_outputs(r); }); });
      auto c = sim_.clock();
      c.time = 0.0;
      c.step = 0;
      sim_.restore_clock(c);
    } else if (s.relax.enabled) {
      PetscPrintf(comm_, "  relaxation skipped: the run continues from a checkpoint\n");
    }
    if (s.cfl > 1.0)
      PetscPrintf(comm_, "  warning: -time_cfl %g is above 1: the explicit step is expected to be unstable\n", s.cfl);
    if (restarting_) {
      sim_.restore_clock(resumed_.clock);
      PetscPrintf(comm_, "  restarted from %s: step %ld, t = %.9g s (written by gransph %s (%s) on %lld rank(s))\n",
                  restart_file_.c_str(), sim_.step_count(), sim_.time(), resumed_.version.c_str(),
                  resumed_.git.c_str(), static_cast<long long>(resumed_.ranks));
    }
  }

  void write_relaxation_outputs(const RelaxationResult& r) {
    if (!s_.write_output) return;
    if (rank_ == 0) {
      ensure_directory(s_.output_dir);
      std::vector<std::array<double, 6>> rows;
      rows.reserve(r.history.size());
      for (const auto& h : r.history)
        rows.push_back({static_cast<double>(h.iteration), h.pseudo_time, h.dt, h.force_ratio, h.kinetic_energy,
                        h.ke_ratio});
      write_relaxation_history(s_.output_dir + "/relaxation.csv", rows);
    }
    write_relaxed_state(sim_.particles(), s_.output_dir + "/relaxed_state.csv", comm_);
  }

  void open_outputs() {
    const auto& s = s_;
    if (s.write_output) {
      ensure_directory(s.output_dir);
      collectively([&] { write_options_used(); });
      collectively([&] {
        series_ = std::make_unique<TimeSeries>(s.output_dir + "/series.csv", rank_, restarting_ ? sim_.step_count() : -1);
      });
    }
    if (s.is_chute()) {
      const SteadyChuteFlow b = steady_chute_flow(s);
      PetscPrintf(comm_, "  chute: %g deg, layer %g m, period %g m along the slope%s",
                  s.chute.angle, chute_period(s.chute.depth, s.spacing), chute_period(s.chute.length, s.spacing),
                  D == 3 ? "" : "\n");
      if (D == 3) PetscPrintf(comm_, " and %g m across\n", chute_period(s.chute.width, s.spacing));
      if (b.steady)
        PetscPrintf(comm_, "  chute: steady flow (%s): mean velocity %.4g m/s, surface %.4g m/s\n", b.law,
                    b.mean_velocity(), b.surface_velocity());
    }
    if (s.scene == "silo") {
      silo_ = std::make_unique<SiloControl<D>>(s, comm_, restarting_ ? sim_.time() : -1.0);
      if (restarting_) silo_->restore(resumed_.extras.scene_state);
      sim_.set_outflow_level(silo_->geometry().removal_level());
      sim_.set_outlet_level(0.0);
      sim_.set_outside_container([&geo = silo_->geometry()](const auto& p) { return geo.beyond_walls(p); });
      PetscPrintf(comm_, "  silo: outlet opens at t = %g s; open area %g m^%d; Beverloo W = %g kg/s%s\n",
                  s.silo.open_time, silo_->geometry().open_area(), s.dim - 1,
                  silo_->geometry().beverloo(s.material.density, s.gravity), s.dim == 2 ? " per m" : "");
      const auto& geo = silo_->geometry();
      if (s.silo.bottom == SiloBottom::Pyramid)
        PetscPrintf(comm_, "  silo: pyramidal hopper %g m high, walls across x at %g deg and across y at %.4g deg "
                    "from the vertical\n", geo.hopper_height(), s.silo.hopper_half_angle, geo.hopper_half_angle_y());
      if (s.silo.outlet == OutletShape::Rectangle)
        PetscPrintf(comm_, "  silo: rectangular outlet %g x %g m open: Beverloo above on its hydraulic diameter 4A/P = "
                    "%.4g m; the slot form on its sides, (L - k d)(B - k d)^1.5, gives W = %.4g kg/s\n",
                    s.silo.valve_opening > 0.0 ? s.silo.valve_opening : s.silo.outlet_width, s.silo.outlet_length,
                    geo.hydraulic_diameter(), geo.beverloo_slot_form(s.material.density, s.gravity));
    }
    peak_ke_ = resumed_.extras.peak_kinetic_energy;
    checkpoints_ = std::make_unique<CheckpointSchedule>(s, comm_, sim_.time(), restarting_ ? sim_.step_count() : -1);
    snapshots_ = std::make_unique<SnapshotSeries>(s, comm_, sim_.time(), sim_.step_count(), restarting_);
  }

  /// options_used.txt: every option the run saw, one per line (rank 0).
  void write_options_used() {
    char* all = nullptr;
    PetscOptionsGetAll(nullptr, &all);
    const std::string text = all ? all : "";
    PetscFree(all);
    if (rank_ != 0) return;
    OutputFile f(s_.output_dir + "/options_used.txt");
    std::fprintf(f.get(), "#PETSc Option Table entries:\n");
    // One option with its value per line, as an options file reads them back.
    std::string line;
    for (std::size_t i = 0; i <= text.size(); ++i) {
      const bool option_starts = i == text.size() || (text[i] == '-' && (i == 0 || text[i - 1] == ' ') &&
                                                      i + 1 < text.size() && std::isalpha(static_cast<unsigned char>(text[i + 1])));
      if (option_starts && !line.empty()) {
        while (!line.empty() && line.back() == ' ') line.pop_back();
        std::fprintf(f.get(), "%s\n", line.c_str());
        line.clear();
      }
      if (i < text.size()) line += text[i];
    }
    std::fprintf(f.get(), "#End of PETSc Option Table entries\n");
    f.commit();
  }

  // ---- observers of the loop ----

  void write_snapshot() {
    LogScope ls(log_events().io);
    snapshots_->write(sim_.particles(), sim_.time(), sim_.step_count());
  }
  void write_checkpoint() {
    LogScope ls(log_events().io);
    checkpoints_->write(sim_.view(), CheckpointExtras{peak_ke_, silo_ ? silo_->state() : std::vector<double>{}});
  }
  /// A particle file for cross-sections (-silo_particles_interval), when the silo says it is due.
  void write_silo_particles() {
    collectively([&] {
      const auto rows = gather_particles(sim_.particles(), comm_);
      if (rank_ != 0) return;
      char name[64];
      std::snprintf(name, sizeof name, "/particles_t%08.3f.csv", sim_.time());
      write_particles_csv<D>(s_.output_dir + name, rows);
    });
  }
  void rebalance(long n) {
    double imb = 0.0;  // measured by the check itself: the lists are walked once
    const auto before = sim_.rebalance_count();
    const std::int64_t moved = sim_.rebalance_if_needed(&imb);
    if (sim_.rebalance_count() != before)
      PetscPrintf(comm_, "  rebalance at step %ld: imbalance %.3f > %.3f, %lld particles moved\n", n, imb,
                  s_.rebalance_threshold, static_cast<long long>(moved));
  }
  /// Series row, progress line and the at-rest end condition; returns a stop reason or "".
  std::string monitor(long n) {
    const auto& s = s_;
    const Diagnostics diag = sim_.diagnostics();
    peak_ke_ = std::max(peak_ke_, diag.kinetic_energy);
    if (series_ && n % s.series_every == 0) {
      LogScope ls(log_events().io);
      const bool ok = series_->write(diag, seconds_since(t0_));
      collectively([&] {
        if (!ok) throw RunError("writing " + s.output_dir + "/series.csv failed: " + series_->error());
      });
    }
    if (n % s.progress_every == 0) {
      const double wall = seconds_since(tstep_);
      const double eta = sim_.time() > 0.0 ? wall * (s.time_end - sim_.time()) / sim_.time() : 0.0;
      PetscPrintf(comm_, "step %7ld  t = %.5e s  dt = %.3e s  KE = %.4e J  vmax = %.3e m/s  "
                  "wall %.1f s  eta %.0f s\n",
                  n, sim_.time(), sim_.last_dt(), diag.kinetic_energy, diag.max_speed, wall, eta);
    }
    if (s.stop_at_rest && sim_.time() >= s.rest_min_time && peak_ke_ > 0.0 &&
        diag.kinetic_energy < s.rest_ratio * peak_ke_)
      return "at rest (kinetic energy below -stop_rest_ratio of its peak)";
    return {};
  }

  // ---- the loop ----

  void loop() {
    const auto& s = s_;
    if (series_) series_->write(sim_.diagnostics(), 0.0);
    if (snapshots_->due(sim_.time())) write_snapshot();
    tstep_ = std::chrono::steady_clock::now();
    while (true) {
      if (sim_.time() >= s.time_end) { stop_reason_ = "reached -time_end"; break; }
      if (sim_.step_count() >= s.max_steps) { stop_reason_ = "reached -time_max_steps"; break; }
      sim_.step();
      if (silo_) {
        const std::string why = silo_->after_step(sim_);
        if (silo_->take_particles_due()) write_silo_particles();
        if (!why.empty()) {
          stop_reason_ = why;
          break;
        }
      }
      const long n = sim_.step_count();
      // Also after the first step: the first partition could not yet see the lists' lengths.
      if (n % s.rebalance_check_every == 0 || n == 1) rebalance(n);
      if (n % s.series_every == 0 || n % s.progress_every == 0) {
        const std::string why = monitor(n);
        if (!why.empty()) {
          stop_reason_ = why;
          break;
        }
      }
      if (snapshots_->due(sim_.time())) write_snapshot();
      if (checkpoints_->due(sim_.time(), n)) write_checkpoint();
      if (checkpoints_->stop_requested()) {
        stop_reason_ = std::string("received ") + checkpoints_->signal_name() +
                       (checkpoints_->enabled() ? " (checkpoint written; continue with -restart latest)" : "");
        break;
      }
    }
  }

  // ---- output ----

  RunSummary finish() {
    const auto& s = s_;
    if (snapshots_->enabled() && snapshots_->last_written() != sim_.step_count()) write_snapshot();
    if (checkpoints_->enabled() && (s.checkpoint_at_end || checkpoints_->stop_requested()) &&
        checkpoints_->last_written() != sim_.step_count())
      write_checkpoint();
    RunSummary out;
    out.stop_reason = stop_reason_;
    out.wall_seconds = seconds_since(tstep_);
    out.final_state = sim_.diagnostics();
    out.rebalances = sim_.rebalance_count();
    const double work = sim_.material_particle_steps();
    out.particle_steps_per_core_second = out.wall_seconds > 0.0 ? work / (out.wall_seconds * size_) : 0.0;
    out.mean_neighbours = sim_.mean_neighbours();
    // Every rank rebuilds at the same steps: the count is the same everywhere.
    double ghosts = sim_.ghosts_held_at_rebuilds();
    MPI_Allreduce(MPI_IN_PLACE, &ghosts, 1, MPI_DOUBLE, MPI_SUM, comm_);
    out.ghosts_per_rebuild = sim_.rebuild_count() > 0 ? ghosts / static_cast<double>(sim_.rebuild_count()) : 0.0;
    out.pair_lists_redone_share = sim_.pair_lists_redone_share();
    out.finer_than_zone = sim_.material_finer_than_zone();
    measure_memory(out);
    if (silo_) out.silo = silo_->report(sim_);
    const auto rows = gather_particles(sim_.particles(), comm_);
    if (rank_ == 0 && s.is_chute()) {
      // The layer's mean velocity down the slope (mass-weighted: its depth average).
      double m = 0.0, mv = 0.0;
      for (const auto& r : rows)
        if (r[1] == 0.0) m += r[8 + 2 * D], mv += r[8 + 2 * D] * r[2 + D];
      out.chute_mean_velocity = m > 0.0 ? mv / m : 0.0;
    }
    MPI_Bcast(&out.chute_mean_velocity, 1, MPI_DOUBLE, 0, comm_);
    if (rank_ == 0 && !s.is_chute()) {
      for (const auto& r : rows) {
        if (r[1] != 0.0) continue;
        // A cylinder's run-out is the deposit's radius about its axis.
        const double reach = s.column.cylinder() && D == 3 ? std::hypot(r[2], r[3]) : std::abs(r[2]);
        out.runout = std::max(out.runout, reach + 0.5 * s.spacing);
        out.final_height = std::max(out.final_height, r[2 + D - 1] + 0.5 * s.spacing);
      }
    }
    MPI_Bcast(&out.runout, 1, MPI_DOUBLE, 0, comm_);
    MPI_Bcast(&out.final_height, 1, MPI_DOUBLE, 0, comm_);
    collectively([&] {
      if (!s.write_output || rank_ != 0) return;
      LogScope ls(log_events().io);
      if (series_) series_->close();
      write_particles_csv<D>(s.output_dir + "/particles_final.csv", rows);
      write_summary(out);
    });
    print_done(out);
    return out;
  }

  void measure_memory(RunSummary& out) const {
    // Peak resident memory of this process over the particles it holds (owned and ghosts),
    // worst rank. Includes the MPI/PETSc baseline, which dominates small runs.
    rusage ru{};
    getrusage(RUSAGE_SELF, &ru);
    const double held = static_cast<double>(std::max<std::size_t>(1, sim_.particles().size()));
    const double peak = static_cast<double>(ru.ru_maxrss) * 1024.0;
    double per[2] = {peak / held, (peak - baseline_rss_) / held};
    MPI_Allreduce(MPI_IN_PLACE, per, 2, MPI_DOUBLE, MPI_MAX, comm_);
    out.peak_memory_per_particle = per[0];
    out.marginal_memory_per_particle = per[1];
    // What the main structures hold, over all ranks' particles.
    const MemoryUse m = sim_.memory_use();
    double parts[7] = {m.particles, m.neighbour_lists, m.cells, m.pair_passes, held, m.lists, m.wide_lists};
    MPI_Allreduce(MPI_IN_PLACE, parts, 7, MPI_DOUBLE, MPI_SUM, comm_);
    out.memory_per_particle = {parts[0] / parts[4], parts[1] / parts[4], parts[2] / parts[4], parts[3] / parts[4]};
    out.wide_list_share = parts[5] > 0.0 ? parts[6] / parts[5] : 0.0;
  }

  void write_summary(const RunSummary& out) const {
    OutputFile file(s_.output_dir + "/summary.txt");
    std::FILE* f = file.get();
    {
      std::fprintf(f, "geometry: %s\nscene: %s\nranks: %d\nsteps: %ld\nsimulated_time_s: %.6g\n"
                   "stop_reason: %s\nwall_seconds: %.3f\nparticle_steps_per_core_second: %.4g\n"
                   "n_material: %lld\nkinetic_energy_J: %.6g\nrebalances: %lld\n"
                   "mean_neighbours: %.4g\npeak_memory_bytes_per_particle: %.4g\n"
                   "marginal_memory_bytes_per_particle: %.4g\nmemory_bytes_per_particle_state: %.4g\n"
                   "memory_bytes_per_particle_neighbour_lists: %.4g\nmemory_bytes_per_particle_cells: %.4g\n"
                   "memory_bytes_per_particle_pair_passes: %.4g\nneighbour_rebuilds: %ld\nneighbour_rebuilds_within_cycles: %ld\n"
                   "pair_list_compactions: %ld\n"
                   "particles_split: %lld\nghosts_per_rebuild: %.4g\npair_lists_redone_share: %.4g\n"
                   "neighbour_lists_wide_share: %.4g\n",
                   Geo::name, s_.scene.c_str(), size_, sim_.step_count(), sim_.time(), out.stop_reason.c_str(),
                   out.wall_seconds, out.particle_steps_per_core_second,
                   static_cast<long long>(out.final_state.n_material), out.final_state.kinetic_energy,
                   static_cast<long long>(out.rebalances), out.mean_neighbours,
                   out.peak_memory_per_particle, out.marginal_memory_per_particle, out.memory_per_particle.particles,
                   out.memory_per_particle.neighbour_lists, out.memory_per_particle.cells,
                   out.memory_per_particle.pair_passes, sim_.rebuild_count(), sim_.rebuilds_within_cycles(),
                   sim_.compaction_count(),
                   static_cast<long long>(sim_.split_count()), out.ghosts_per_rebuild, out.pair_lists_redone_share,
                   out.wide_list_share);
      if (sim_.refinement().active())
        std::fprintf(f, "refined_material_outside_zones: %lld\n", static_cast<long long>(out.finer_than_zone));
      // Only the figures that belong to the scene: the column's deposit, or the silo's discharge.
      if (s_.scene == "column" && s_.column.cylinder())
        std::fprintf(f, "column_shape: cylinder\nrunout_m: %.5g\nfinal_height_m: %.5g\ninitial_radius_m: %.5g\n"
                     "initial_height_m: %.5g\n", out.runout, out.final_height, s_.column.radius, s_.column.height);
      else if (s_.scene == "column")
        std::fprintf(f, "runout_m: %.5g\nfinal_height_m: %.5g\ninitial_length_m: %.5g\ninitial_height_m: %.5g\n",
                     out.runout, out.final_height, s_.column.length, s_.column.height);
      if (s_.is_chute()) {
        const SteadyChuteFlow b = steady_chute_flow(s_);
        std::fprintf(f, "chute_angle_deg: %.6g\nchute_depth_m: %.6g\nmean_velocity_m_s: %.6g\n", s_.chute.angle,
                     chute_period(s_.chute.depth, s_.spacing), out.chute_mean_velocity);
        // The closed-form steady profile u(z) = C [a^n - max(a - z, 0)^n] (scene/chute.hpp).
        if (b.steady)
          std::fprintf(f, "steady_flow_law: %s\nsteady_mean_velocity_m_s: %.6g\nsteady_surface_velocity_m_s: %.6g\n"
                       "steady_profile_coefficient: %.9g\nsteady_profile_exponent: %.6g\nsteady_shear_depth_m: %.9g\n",
                       b.law, b.mean_velocity(), b.surface_velocity(), b.coefficient, b.exponent, b.shear_depth);
      }
      if (out.silo) {
        const auto& r = *out.silo;
        std::fprintf(f, "initial_mass_kg: %.6g\ndischarged_mass_kg: %.6g\nresidual_mass_kg: %.6g\n"
                     "mass_balance_error_kg: %.3g\nopen_time_s: %.6g\ndischarge_time_s: %.6g\n"
                     "peak_flow_rate_kg_s: %.6g\nmean_flow_rate_kg_s: %.6g\nbeverloo_kg_s: %.6g\n"
                     "residual_heap_angle_deg: %.4g\nparticles_over_open_outlet: %lld\n",
                     r.initial_mass, r.discharged_mass, r.residual_mass,
                     r.initial_mass - r.discharged_mass - r.residual_mass, r.open_time, r.discharge_time,
                     r.peak_flow_rate, r.mean_flow_rate, r.beverloo, r.heap_angle_deg,
                     static_cast<long long>(r.over_opening));
        // The steady W (10% to 50% of the bed out, doc/silo.md) and the times after opening at
        // which 10/50/90/95% were out: nan where not reached.
        if (s_.silo.outlet == OutletShape::Rectangle)
          std::fprintf(f, "hydraulic_diameter_m: %.6g\nbeverloo_slot_form_kg_s: %.6g\n", r.hydraulic_diameter,
                       r.beverloo_slot_form);
        std::fprintf(f, "steady_flow_rate_kg_s: %.6g\n", r.steady_flow_rate);
        for (int k = 0; k < 4; ++k)
          std::fprintf(f, "time_%.0f_percent_out_s: %.6g\n", 100.0 * kDischargeFractions[k], r.time_out[k]);
      }
      file.commit();
    }
  }

  void print_done(const RunSummary& out) const {
    PetscPrintf(comm_, "done: %s after %ld steps, t = %.5g s, wall %.2f s, %.3g particle-steps/s/core",
                out.stop_reason.c_str(), sim_.step_count(), sim_.time(), out.wall_seconds,
                out.particle_steps_per_core_second);
    if (s_.scene == "column")
      PetscPrintf(comm_, "; run-out %s%.4g m, height %.4g m", s_.column.cylinder() ? "radius " : "", out.runout,
                  out.final_height);
    if (s_.is_chute()) {
      PetscPrintf(comm_, "; mean velocity %.4g m/s", out.chute_mean_velocity);
      const SteadyChuteFlow b = steady_chute_flow(s_);
      if (b.steady) PetscPrintf(comm_, " (steady flow, %s: %.4g m/s)", b.law, b.mean_velocity());
    }
    PetscPrintf(comm_, "\n");
    if (out.silo) {
      const auto& r = *out.silo;
      PetscPrintf(comm_, "silo: discharged %.6g kg of %.6g kg in %.4g s (mean %.4g kg/s, peak %.4g kg/s, "
                  "Beverloo %.4g kg/s); residual %.6g kg, heap angle %.3g deg\n",
                  r.discharged_mass, r.initial_mass, r.discharge_time, r.mean_flow_rate, r.peak_flow_rate,
                  r.beverloo, r.residual_mass, r.heap_angle_deg);
      PetscPrintf(comm_, "silo: steady W %.4g kg/s (10%% to 50%% out); 50/90/95%% out at %.4g/%.4g/%.4g s after opening\n",
                  r.steady_flow_rate, r.time_out[1], r.time_out[2], r.time_out[3]);
    }
  }

  Settings s_;
  MPI_Comm comm_;
  std::unique_ptr<OutputLock> lock_;  // rank 0: held for the whole run
  int rank_ = 0, size_ = 1;
  std::chrono::steady_clock::time_point t0_, tstep_;
  double baseline_rss_;  // libraries and MPI/PETSc, before any particle
  std::string restart_file_;
  bool restarting_;
  CheckpointHeader resumed_;
  Simulation<Geo, Kernel> sim_;
  std::unique_ptr<TimeSeries> series_;
  std::unique_ptr<SiloControl<D>> silo_;
  std::unique_ptr<CheckpointSchedule> checkpoints_;
  std::unique_ptr<SnapshotSeries> snapshots_;
  double peak_ke_ = 0.0;
  std::string stop_reason_;
};

template <class Geo, class Kernel>
RunSummary run_with(const Settings& s, MPI_Comm comm) {
  return RunDriver<Geo, Kernel>(s, comm).run();
}

template <class Geo>
RunSummary dispatch_kernel(const Settings& s, MPI_Comm comm) {
  constexpr int D = Geo::dim;
  switch (s.kernel) {
    case KernelType::WendlandC2: return run_with<Geo, WendlandC2<D>>(s, comm);
    case KernelType::CubicSpline: return run_with<Geo, CubicSpline<D>>(s, comm);
    case KernelType::Quintic: return run_with<Geo, QuinticSpline<D>>(s, comm);
  }
  throw InputError("option -kernel_type: unknown kernel");
}

}  // namespace

/// Physical memory of this node (bytes; 0 if unknown).
double node_memory() {
  const long pages = sysconf(_SC_PHYS_PAGES), size = sysconf(_SC_PAGESIZE);
  return pages > 0 && size > 0 ? static_cast<double>(pages) * static_cast<double>(size) : 0.0;
}

/// The scene's size from its description, printed, and refused before anything is allocated if
/// rank 0 could not build it or the ranks could not hold it (or beyond -max_particles).
void check_scene_size(const Settings& s, MPI_Comm comm) {
  int ranks = 1;
  MPI_Comm_size(comm, &ranks);
  const SceneSize n = estimate_scene_size(s);
  const double build = n.total() * build_bytes_per_particle(s.dim);
  const double run = n.total() * run_bytes_per_particle(s.dim);
  const double mem = node_memory();
  PetscPrintf(comm, "scene: about %.3g particles (%.3g material, %.3g wall): about %.3g MB to build on rank 0, %.3g MB "
              "to run\n", n.total(), n.material, n.wall, build / 1e6, run / 1e6);
  char why[512] = "";
  if (s.max_particles > 0.0 && n.total() > s.max_particles)
    std::snprintf(why, sizeof why, "more than -max_particles %.15g", s.max_particles);
  else if (mem > 0.0 && build > mem)
    std::snprintf(why, sizeof why, "%.3g GB to build on rank 0, beyond this node's %.3g GB of memory", build / 1e9, mem / 1e9);
  else if (mem > 0.0 && run > ranks * mem)
    std::snprintf(why, sizeof why, "%.3g GB to run, beyond %d rank(s) x %.3g GB of memory", run / 1e9, ranks, mem / 1e9);
  if (why[0]) {
    char b[768];
    std::snprintf(b, sizeof b, "option -particle_spacing: %g m gives about %.3g particles, %s", s.spacing, n.total(), why);
    throw InputError(b);
  }
}

RunSummary run_simulation(const Settings& settings, MPI_Comm comm) {
  Settings s = settings;
  // A silo settles (damped) with its outlet closed, then discharges undamped.
  if (s.scene == "silo") s.damping_end = std::min(s.damping_end, s.silo.open_time);
  if (s.dim == 3) {
    const ModelChoice model = choose_model(s);
    PetscPrintf(comm, "model: %s (%s)\n", to_string(model.model), model.reason.c_str());
  }
  if (s.restart.empty()) check_scene_size(s, comm);
  if (s.dim == 2) return dispatch_kernel<PlaneStrain>(s, comm);
  const ModelChoice model = choose_model(s);
  return model.model == Model::Axisymmetric ? dispatch_kernel<Axisymmetric>(s, comm) : dispatch_kernel<ThreeD>(s, comm);
}

}  // namespace gransph
