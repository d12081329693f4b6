#include "gransph/time/run.hpp"

#include <petscsys.h>
#include <petscviewer.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <memory>

#include <sys/resource.h>
#include <unistd.h>

#include "gransph/core/error.hpp"
#include "gransph/core/log_events.hpp"
#include "gransph/io/output_dir.hpp"
#include "gransph/io/checkpoint.hpp"
#include "gransph/io/particle_output.hpp"
#include "gransph/io/snapshot.hpp"
#include "gransph/io/time_series.hpp"
#include "gransph/physics/kernels.hpp"
#include "gransph/physics/material.hpp"
#include "gransph/scene/column.hpp"
#include "gransph/scene/model.hpp"
#include "gransph/scene/rings.hpp"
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

template <int D>
Scene<D> build_scene(const Settings& s, int rank) {
  if (s.scene == "silo") return build_silo<D>(s, rank);
  if (s.scene == "rings") return build_rings<D>(s, rank);
  return build_column<D>(s, rank);
}

template <class Geo, class Kernel>
RunSummary run_with(const Settings& s, MPI_Comm comm) {
  constexpr int D = Geo::dim;
  int rank = 0, size = 1;
  MPI_Comm_rank(comm, &rank);
  MPI_Comm_size(comm, &size);
  const auto t0 = std::chrono::steady_clock::now();
  const double baseline_rss = resident_bytes();  // libraries and MPI/PETSc, before any particle
  // A restart reads and checks its checkpoint before anything in the output directory is touched.
  const std::string restart_file = s.restart.empty() ? "" : resolve_restart(s.restart, s.output_dir);
  const bool restarting = !restart_file.empty();
  CheckpointHeader resumed;
  Simulation<Geo, Kernel> sim(s, restarting ? read_checkpoint<D>(restart_file, s, comm, resumed) : build_scene<D>(s, rank), comm);
  if (s.write_output && !restarting) {  // the scene is valid: this run replaces any earlier one
    ensure_directory(s.output_dir);
    int moved = 0;
    std::string why;
    if (rank == 0) try {
        moved = set_aside_earlier_run(s.output_dir);
      } catch (const RunError& e) {
        moved = -1, why = e.what();
      }
    MPI_Bcast(&moved, 1, MPI_INT, 0, comm);
    if (moved < 0) throw RunError(rank == 0 ? why : "rank 0 could not set aside an earlier run's files");
    if (moved > 0)
      PetscPrintf(comm, "%s held an earlier run: its %d output files were moved to %s/previous\n",
                  s.output_dir.c_str(), moved, s.output_dir.c_str());
  }
  const auto& scene = sim.scene_info();
  PetscPrintf(comm,
              "gransph %s (%s): %s %s scene, %lld material + %lld wall particles, dx = %g m, "
              "kernel %s with h = %g dx, %d rank(s)\n",
              GRANSPH_VERSION, GRANSPH_GIT, Geo::name, s.scene.c_str(),
              static_cast<long long>(scene.n_material), static_cast<long long>(scene.n_wall),
              s.spacing, to_string(s.kernel), s.h_ratio, size);
  PetscPrintf(comm, "  material: rho0 = %g kg/m^3, G = %g Pa, nu = %g, K = %g Pa, wave speed %g m/s; %s\n",
              s.material.density, s.material.shear_modulus, s.material.poisson_ratio,
              s.material.bulk_modulus(), s.material.wave_speed(), make_material(s.material)->describe().c_str());
  if (effective_artificial_stress(s) > 0.0)
    PetscPrintf(comm, "  artificial stress: epsilon = %g, n = %ld\n", effective_artificial_stress(s),
                s.artificial_stress_exponent);

  if (s.relax.enabled && !restarting) {
    // Dynamic relaxation to the state at rest (outlet closed) replaces the damped settling; the
    // run's clock then starts at the relaxed state.
    relax(sim, s, comm);
    auto c = sim.clock();
    c.time = 0.0;
    c.step = 0;
    sim.restore_clock(c);
  } else if (s.relax.enabled) {
    PetscPrintf(comm, "  relaxation skipped: the run continues from a checkpoint\n");
  }
  if (s.cfl > 1.0)
    PetscPrintf(comm, "  warning: -time_cfl %g is above 1: the explicit step is expected to be unstable\n", s.cfl);
  if (restarting) {
    sim.restore_clock(resumed.clock);
    PetscPrintf(comm, "  restarted from %s: step %ld, t = %.9g s (written by gransph %s (%s) on %lld rank(s))\n",
                restart_file.c_str(), sim.step_count(), sim.time(), resumed.version.c_str(), resumed.git.c_str(),
                static_cast<long long>(resumed.ranks));
  }

  std::unique_ptr<TimeSeries> series;
  if (s.write_output) {
    ensure_directory(s.output_dir);
    PetscViewer viewer;
    PetscViewerASCIIOpen(comm, (s.output_dir + "/options_used.txt").c_str(), &viewer);
    PetscOptionsView(nullptr, viewer);
    PetscViewerDestroy(&viewer);
    series = std::make_unique<TimeSeries>(s.output_dir + "/series.csv", rank, restarting ? sim.step_count() : -1);
  }
  std::unique_ptr<SiloControl<D>> silo;
  if (s.scene == "silo") {
    silo = std::make_unique<SiloControl<D>>(s, comm, restarting ? sim.time() : -1.0);
    if (restarting) silo->restore(resumed.extras.scene_state);
    sim.set_outflow_level(silo->geometry().removal_level());
    sim.set_outlet_level(0.0);
    PetscPrintf(comm, "  silo: outlet opens at t = %g s; open area %g m^%d; Beverloo W = %g kg/s%s\n",
                s.silo.open_time, silo->geometry().open_area(), s.dim - 1,
                silo->geometry().beverloo(s.material.density, s.gravity), s.dim == 2 ? " per m" : "");
  }

  RunSummary out;
  double peak_ke = resumed.extras.peak_kinetic_energy;
  Diagnostics diag = sim.diagnostics();
  if (series) series->write(diag, 0.0);
  CheckpointSchedule checkpoints(s, comm, sim.time(), restarting ? sim.step_count() : -1);
  SnapshotSeries snapshots(s, comm, sim.time(), sim.step_count(), restarting);
  auto write_snapshot_now = [&] {
    LogScope ls(log_events().io);
    snapshots.write(sim.particles(), sim.time(), sim.step_count());
  };
  auto write_checkpoint_now = [&] {
    LogScope ls(log_events().io);
    checkpoints.write(sim, CheckpointExtras{peak_ke, silo ? silo->state() : std::vector<double>{}});
  };
  if (snapshots.due(sim.time())) write_snapshot_now();
  const auto tstep = std::chrono::steady_clock::now();
  while (true) {
    if (sim.time() >= s.time_end) { out.stop_reason = "reached -time_end"; break; }
    if (sim.step_count() >= s.max_steps) { out.stop_reason = "reached -time_max_steps"; break; }
    sim.step();
    if (silo) {
      const std::string why = silo->after_step(sim);
      if (!why.empty()) {
        out.stop_reason = why;
        break;
      }
    }
    const long n = sim.step_count();
    if (n % s.rebalance_check_every == 0) {
      const double imb = sim.imbalance();
      const auto before = sim.rebalance_count();
      const std::int64_t moved = sim.rebalance_if_needed();
      if (sim.rebalance_count() != before)
        PetscPrintf(comm, "  rebalance at step %ld: imbalance %.3f > %.3f, %lld particles moved\n", n,
                    imb, s.rebalance_threshold, static_cast<long long>(moved));
    }
    if (n % s.series_every == 0 || n % s.progress_every == 0) {
      diag = sim.diagnostics();
      peak_ke = std::max(peak_ke, diag.kinetic_energy);
      if (series && n % s.series_every == 0) {
        LogScope ls(log_events().io);
        series->write(diag, seconds_since(t0));
      }
      if (n % s.progress_every == 0) {
        const double wall = seconds_since(tstep);
        const double eta = sim.time() > 0.0 ? wall * (s.time_end - sim.time()) / sim.time() : 0.0;
        PetscPrintf(comm, "step %7ld  t = %.5e s  dt = %.3e s  KE = %.4e J  vmax = %.3e m/s  "
                    "wall %.1f s  eta %.0f s\n",
                    n, sim.time(), sim.last_dt(), diag.kinetic_energy, diag.max_speed, wall, eta);
      }
      if (s.stop_at_rest && sim.time() >= s.rest_min_time && peak_ke > 0.0 &&
          diag.kinetic_energy < s.rest_ratio * peak_ke) {
        out.stop_reason = "at rest (kinetic energy below -stop_rest_ratio of its peak)";
        break;
      }
    }
    if (snapshots.due(sim.time())) write_snapshot_now();
    if (checkpoints.due(sim.time(), n)) write_checkpoint_now();
    if (checkpoints.stop_requested()) {
      out.stop_reason = std::string("received ") + checkpoints.signal_name() +
                        (checkpoints.enabled() ? " (checkpoint written; continue with -restart latest)" : "");
      break;
    }
  }
  if (snapshots.enabled() && snapshots.last_written() != sim.step_count()) write_snapshot_now();
  if (checkpoints.enabled() && (s.checkpoint_at_end || checkpoints.stop_requested()) &&
      checkpoints.last_written() != sim.step_count())
    write_checkpoint_now();
  out.wall_seconds = seconds_since(tstep);
  out.final_state = sim.diagnostics();
  out.rebalances = sim.rebalance_count();
  const double work = sim.material_particle_steps();
  out.particle_steps_per_core_second = out.wall_seconds > 0.0 ? work / (out.wall_seconds * size) : 0.0;

  out.mean_neighbours = sim.mean_neighbours();
  {
    // Peak resident memory of this process over the particles it holds (owned and ghosts),
    // worst rank. Includes the MPI/PETSc baseline, which dominates small runs.
    rusage ru{};
    getrusage(RUSAGE_SELF, &ru);
    const double held = static_cast<double>(std::max<std::size_t>(1, sim.particles().size()));
    const double peak = static_cast<double>(ru.ru_maxrss) * 1024.0;
    double per[2] = {peak / held, (peak - baseline_rss) / held};
    MPI_Allreduce(MPI_IN_PLACE, per, 2, MPI_DOUBLE, MPI_MAX, comm);
    out.peak_memory_per_particle = per[0];
    out.marginal_memory_per_particle = per[1];
    // What the main structures hold, over all ranks' particles.
    const MemoryUse m = sim.memory_use();
    double parts[5] = {m.particles, m.neighbour_lists, m.cells, m.pair_passes, held};
    MPI_Allreduce(MPI_IN_PLACE, parts, 5, MPI_DOUBLE, MPI_SUM, comm);
    out.memory_per_particle = {parts[0] / parts[4], parts[1] / parts[4], parts[2] / parts[4], parts[3] / parts[4]};
  }
  if (silo) out.silo = silo->report(sim);
  const auto rows = gather_particles(sim.particles(), comm);
  if (rank == 0) {
    for (const auto& r : rows) {
      if (r[1] != 0.0) continue;
      out.runout = std::max(out.runout, r[2] + 0.5 * s.spacing);
      out.final_height = std::max(out.final_height, r[2 + D - 1] + 0.5 * s.spacing);
    }
  }
  MPI_Bcast(&out.runout, 1, MPI_DOUBLE, 0, comm);
  MPI_Bcast(&out.final_height, 1, MPI_DOUBLE, 0, comm);
  if (s.write_output && rank == 0) {
    LogScope ls(log_events().io);
    write_particles_csv<D>(s.output_dir + "/particles_final.csv", rows);
    const std::string tmp = s.output_dir + "/summary.txt.part";
    if (std::FILE* f = std::fopen(tmp.c_str(), "w")) {
      std::fprintf(f, "geometry: %s\nscene: %s\nranks: %d\nsteps: %ld\nsimulated_time_s: %.6g\n"
                   "stop_reason: %s\nwall_seconds: %.3f\nparticle_steps_per_core_second: %.4g\n"
                   "n_material: %lld\nrunout_m: %.5g\nfinal_height_m: %.5g\ninitial_length_m: %.5g\n"
                   "initial_height_m: %.5g\nkinetic_energy_J: %.6g\nrebalances: %lld\n"
                   "mean_neighbours: %.4g\npeak_memory_bytes_per_particle: %.4g\n"
                   "marginal_memory_bytes_per_particle: %.4g\nmemory_bytes_per_particle_state: %.4g\n"
                   "memory_bytes_per_particle_neighbour_lists: %.4g\nmemory_bytes_per_particle_cells: %.4g\n"
                   "memory_bytes_per_particle_pair_passes: %.4g\nneighbour_rebuilds: %ld\nrings_split: %lld\n",
                   Geo::name, s.scene.c_str(), size, sim.step_count(), sim.time(), out.stop_reason.c_str(),
                   out.wall_seconds, out.particle_steps_per_core_second,
                   static_cast<long long>(out.final_state.n_material), out.runout, out.final_height,
                   s.column.length, s.column.height, out.final_state.kinetic_energy,
                   static_cast<long long>(out.rebalances), out.mean_neighbours,
                   out.peak_memory_per_particle, out.marginal_memory_per_particle, out.memory_per_particle.particles,
                   out.memory_per_particle.neighbour_lists, out.memory_per_particle.cells,
                   out.memory_per_particle.pair_passes, sim.rebuild_count(),
                   static_cast<long long>(sim.split_count()));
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
      }
      std::fclose(f);
      commit_file(tmp, s.output_dir + "/summary.txt");
    }
  }
  PetscPrintf(comm, "done: %s after %ld steps, t = %.5g s, wall %.2f s, %.3g particle-steps/s/core; "
              "run-out %.4g m, height %.4g m\n",
              out.stop_reason.c_str(), sim.step_count(), sim.time(), out.wall_seconds,
              out.particle_steps_per_core_second, out.runout, out.final_height);
  if (out.silo) {
    const auto& r = *out.silo;
    PetscPrintf(comm, "silo: discharged %.6g kg of %.6g kg in %.4g s (mean %.4g kg/s, peak %.4g kg/s, "
                "Beverloo %.4g kg/s); residual %.6g kg, heap angle %.3g deg\n",
                r.discharged_mass, r.initial_mass, r.discharge_time, r.mean_flow_rate, r.peak_flow_rate,
                r.beverloo, r.residual_mass, r.heap_angle_deg);
  }
  return out;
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

RunSummary run_simulation(const Settings& settings, MPI_Comm comm) {
  Settings s = settings;
  // A silo settles (damped) with its outlet closed, then discharges undamped.
  if (s.scene == "silo") s.damping_end = std::min(s.damping_end, s.silo.open_time);
  if (s.dim == 2) return dispatch_kernel<PlaneStrain>(s, comm);
  const ModelChoice model = choose_model(s);
  PetscPrintf(comm, "model: %s (%s)\n", to_string(model.model), model.reason.c_str());
  return model.model == Model::Axisymmetric ? dispatch_kernel<Axisymmetric>(s, comm) : dispatch_kernel<ThreeD>(s, comm);
}

}  // namespace gransph
