#pragma once
// The relaxation driver (template on the simulation type; see relaxation.hpp).
#include <petscts.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <numbers>
#include <string>
#include <vector>

#include "gransph/core/error.hpp"
#include "gransph/particles/particle_set.hpp"

namespace gransph {

template <class Sim>
RelaxationResult relax(Sim& sim, const Settings& s, MPI_Comm comm, const RelaxationObserver& on_end) {
  constexpr int D = Sim::D;
  const auto& rs = s.relax;
  const auto t0 = std::chrono::steady_clock::now();
  const char* sph = relax_detail::sph_ts_type();
  using relax_detail::ok;
  // The unknowns below are keyed by the ids that exist now: no refinement splits (the scene was
  // refined when it was built) until the bed is relaxed.
  struct Unfreeze {
    Sim& sim;
    ~Unfreeze() { sim.freeze_refinement(false); }
  } unfreeze{sim};
  sim.freeze_refinement(true);

  // Scales: |m g| over the material, and M g H for the kinetic energy.
  const auto& ps0 = sim.particles();
  std::vector<double> terms;
  std::int64_t max_gid = -1;
  for (std::size_t i = 0; i < ps0.n_owned; ++i) {
    max_gid = std::max(max_gid, ps0.gid[i]);
    if (ps0.kind[i] == Kind::Material) terms.push_back(ps0.mass[i] * ps0.mass[i] * s.gravity * s.gravity);
  }
  MPI_Allreduce(MPI_IN_PLACE, &max_gid, 1, MPI_INT64_T, MPI_MAX, comm);
  const double mg_norm = std::sqrt(exact_global_sum(terms.data(), terms.size(), comm));
  terms.clear();
  for (std::size_t i = 0; i < ps0.n_owned; ++i)
    if (ps0.kind[i] == Kind::Material) terms.push_back(ps0.mass[i]);
  const double H = sim.scene_info().fill_height;
  const double energy_scale = exact_global_sum(terms.data(), terms.size(), comm) * s.gravity * H;
  if (!(mg_norm > 0.0) || !(energy_scale > 0.0))
    throw RunError("relaxation: the scene has no weight (no material, or -gravity 0): nothing to relax");

  RelaxationResult res;
  res.energy_scale = energy_scale;
  const bool kinetic = rs.damping == RelaxDamping::Kinetic;
  res.damping = kinetic ? "kinetic" : "viscous";
  // Critical viscous damping of the bed's first (quarter-wave) mode: omega_1 = pi c / (2 H).
  res.damping_rate = kinetic ? 0.0 : rs.damping_rate > 0.0 ? rs.damping_rate : std::numbers::pi * s.material.wave_speed() / H;
  sim.set_damping(res.damping_rate);
  if (rs.viscosity_alpha >= 0.0) sim.set_viscosity_alpha(rs.viscosity_alpha);
  // Wall slip (-relax_wall_slip): the side walls slide up by a fraction of the bed's elastic
  // settlement g H^2 / (2 c^2) during the first three periods 12 H / c of its first mode, at a
  // speed that falls linearly to zero (a sudden stop would swing the bed back up the walls and
  // unload the friction). The bed then settles along the walls as it does while a silo fills.
  const double c_p = s.material.wave_speed();
  res.slip_time = rs.wall_slip > 0.0 ? 12.0 * H / c_p : 0.0;
  res.slip_distance = rs.wall_slip * s.gravity * H * H / (2.0 * c_p * c_p);
  const double slip_speed = res.slip_time > 0.0 ? 2.0 * res.slip_distance / res.slip_time : 0.0;
  const double t_start = sim.time();  // the schedule runs on the relaxation's own pseudo-time
  auto slide_walls = [&] {
    const double t = sim.time() - t_start;
    sim.set_wall_rise(t < res.slip_time ? slip_speed * (1.0 - t / res.slip_time) : 0.0);
  };

  // The unknowns in distributed Vecs, indexed by global id (so the layout survives migration
  // and is the same on any rank count): velocities (the TS solution) and unbalanced forces.
  ::Vec U = nullptr, R = nullptr;
  const PetscInt n_global = static_cast<PetscInt>((max_gid + 1) * D);
  ok(VecCreateMPI(comm, PETSC_DECIDE, n_global, &U), "VecCreateMPI");
  ok(VecDuplicate(U, &R), "VecDuplicate");
  ok(VecSet(U, 0.0), "VecSet");
  ok(VecSet(R, 0.0), "VecSet");
  std::vector<PetscInt> idx;
  std::vector<PetscScalar> vals, fvals;

  auto& history = res.history;
  double ke_prev = 0.0, ratio = 1.0, ke = 0.0;
  long resets = 0;
  std::vector<double> f2, e2;
  relax_detail::StepHook hook;
  hook.step = [&]() -> double {
    slide_walls();
    sim.step();
    const double dt = sim.last_dt();
    auto& ps = sim.particles();
    const auto& a = sim.last_acceleration();
    const double c = res.damping_rate;
    f2.clear();
    e2.clear();
    idx.clear();
    vals.clear();
    fvals.clear();
    for (std::size_t i = 0; i < ps.n_owned; ++i) {
      if (ps.kind[i] != Kind::Material) continue;
      double ff = 0.0, vv = 0.0;
      for (int d = 0; d < D; ++d) {
        const double v = ps.v[d][i];
        // The step applied a = a_unbalanced - c v_old, and v = v_old + a dt.
        const double fu = ps.mass[i] * (a[d][i] + c * (v - a[d][i] * dt));
        ff += fu * fu;
        vv += v * v;
        idx.push_back(static_cast<PetscInt>(ps.gid[i] * D + d));
        vals.push_back(v);
        fvals.push_back(fu);
      }
      f2.push_back(ff);
      e2.push_back(0.5 * ps.mass[i] * vv);
    }
    ratio = std::sqrt(exact_global_sum(f2.data(), f2.size(), comm)) / mg_norm;
    ke = exact_global_sum(e2.data(), e2.size(), comm);
    ok(VecSetValues(U, static_cast<PetscInt>(idx.size()), idx.data(), vals.data(), INSERT_VALUES), "VecSetValues");
    ok(VecSetValues(R, static_cast<PetscInt>(idx.size()), idx.data(), fvals.data(), INSERT_VALUES), "VecSetValues");
    ok(VecAssemblyBegin(U), "VecAssemblyBegin");
    ok(VecAssemblyEnd(U), "VecAssemblyEnd");
    ok(VecAssemblyBegin(R), "VecAssemblyBegin");
    ok(VecAssemblyEnd(R), "VecAssemblyEnd");
    history.push_back({static_cast<long>(history.size()) + 1, sim.time(), dt, ratio, ke, ke / energy_scale});
    if (kinetic) {
      // Kinetic damping: at a peak of the kinetic energy, stop every particle.
      if (ke < ke_prev) {
        for (std::size_t i = 0; i < ps.n_owned; ++i)
          if (ps.kind[i] == Kind::Material)
            for (int d = 0; d < D; ++d) ps.v[d][i] = 0.0;
        ke_prev = 0.0;
        ++resets;
      } else {
        ke_prev = ke;
      }
    }
    return dt;
  };
  // Relaxation as a filling (-relax_fill_layers N): the bed goes in as N lifts by initial height,
  // bottom up, each added (stress-free, where it was built) once the ones below have settled.
  // Every lift pushes the bed below it down along the walls and so mobilises the wall friction,
  // as filling does in a real silo; loaded all at once, an elastic bed mostly sticks to the
  // walls (doc/relaxation.md).
  double marker_lo = 1e300, marker_hi = -1e300;
  for (std::size_t i = 0; i < ps0.n_owned; ++i)
    if (ps0.kind[i] == Kind::Material)
      marker_lo = std::min<double>(marker_lo, ps0.marker[i]), marker_hi = std::max<double>(marker_hi, ps0.marker[i]);
  MPI_Allreduce(MPI_IN_PLACE, &marker_lo, 1, MPI_DOUBLE, MPI_MIN, comm);
  MPI_Allreduce(MPI_IN_PLACE, &marker_hi, 1, MPI_DOUBLE, MPI_MAX, comm);
  auto lift_top = [&](long k) {
    return k >= rs.fill_layers ? 1e300 : marker_lo + (marker_hi - marker_lo) * static_cast<double>(k) / rs.fill_layers;
  };
  long lift = 1;
  res.layers = rs.fill_layers;
  ParticleSet<D> held;
  if (rs.fill_layers > 1)
    sim.hold_back([&](const ParticleSet<D>& p, std::size_t i) { return p.kind[i] == Kind::Material && p.marker[i] > lift_top(1); },
                  held);
  hook.converged = [&] {
    if (!(ratio < rs.force_rtol && ke / energy_scale < rs.ke_rtol)) return false;
    if (sim.time() - t_start < res.slip_time) return false;  // the walls are still sliding
    if (lift >= rs.fill_layers) return true;
    ++lift;
    sim.put_back([&](const ParticleSet<D>& p, std::size_t i) { return p.marker[i] <= lift_top(lift); }, held);
    if (rs.monitor_every > 0)
      PetscPrintf(comm, "  relaxation: lift %ld of %ld added at iteration %zu\n", lift, rs.fill_layers, history.size());
    return false;
  };
  hook.monitor = [&](long step, bool final) {
    if (step == 0 || history.empty()) return;
    const bool due = rs.monitor_every > 0 && (step == 1 || step % rs.monitor_every == 0);
    if (!due && !(final && rs.monitor_every > 0)) return;
    const auto& h = history.back();
    PetscPrintf(comm, "%6ld RELAX pseudo-time %.6e dt %.3e |F_unbalanced|/|m g| %.6e KE %.6e J (KE/MgH %.3e)\n",
                h.iteration, h.pseudo_time, h.dt, h.force_ratio, h.kinetic_energy, h.ke_ratio);
  };

  TS ts = nullptr;
  ok(TSCreate(comm, &ts), "TSCreate");
  ok(TSSetOptionsPrefix(ts, "relax_"), "TSSetOptionsPrefix");
  ok(TSSetType(ts, sph), "TSSetType");
  ok(TSSetApplicationContext(ts, &hook), "TSSetApplicationContext");
  ok(TSSetSolution(ts, U), "TSSetSolution");
  ok(TSSetTime(ts, sim.time()), "TSSetTime");
  ok(TSSetTimeStep(ts, sim.last_dt() > 0.0 ? sim.last_dt() : 1e-6), "TSSetTimeStep");
  ok(TSSetMaxSteps(ts, static_cast<PetscInt>(rs.max_steps)), "TSSetMaxSteps");
  ok(TSSetMaxTime(ts, 1e300), "TSSetMaxTime");
  ok(TSSetExactFinalTime(ts, TS_EXACTFINALTIME_STEPOVER), "TSSetExactFinalTime");
  ok(TSSetPostStep(ts, relax_detail::post_step), "TSSetPostStep");
  ok(TSMonitorSet(ts, relax_detail::monitor, &hook, nullptr), "TSMonitorSet");
  ok(TSSetFromOptions(ts), "TSSetFromOptions");
  TSType type_name = nullptr;
  ok(TSGetType(ts, &type_name), "TSGetType");
  const std::string type = type_name;
  ok(TSSetUp(ts), "TSSetUp");
  // A misspelt -relax_ts_* option must not be ignored silently (the options reader leaves that
  // prefix to PETSc): anything under it that the TS has not read by now is an error.
  std::string unused;
  {
    PetscInt n = 0;
    char** names = nullptr;
    char** values = nullptr;
    PetscOptionsLeftGet(nullptr, &n, &names, &values);
    for (PetscInt i = 0; i < n && unused.empty(); ++i) {
      const std::string name = names[i];
      if (name.rfind("relax_ts_", 0) == 0 && name.rfind("relax_ts_view", 0) != 0) unused = name;
    }
    PetscOptionsLeftRestore(nullptr, &n, &names, &values);
  }
  if (type != sph || !unused.empty()) {
    TSDestroy(&ts);
    VecDestroy(&U);
    VecDestroy(&R);
    if (!unused.empty()) throw InputError("unknown option -" + unused + " (not an option of the relaxation TS); see -help");
    throw InputError("option -relax_ts_type: '" + type +
                     "' cannot step the SPH equations (their stress update is an incremental return map, "
                     "not a right-hand side); use 'sph'");
  }
  PetscInt max_steps = 0;
  ok(TSGetMaxSteps(ts, &max_steps), "TSGetMaxSteps");
  PetscPrintf(comm, "  relaxation: TS '%s', %s damping%s, converged when |F_unbalanced|/|m g| < %g and KE/MgH < %g, "
              "at most %ld iterations\n",
              type.c_str(), res.damping.c_str(),
              kinetic ? " (velocities zeroed at kinetic-energy peaks)"
                      : (" rate " + std::to_string(res.damping_rate) + " 1/s").c_str(),
              rs.force_rtol, rs.ke_rtol, static_cast<long>(max_steps));
  if (res.slip_time > 0.0)
    PetscPrintf(comm, "  relaxation: side walls slide up %.3e m over the first %.4g s (%g of the elastic settlement)\n",
                res.slip_distance, res.slip_time, rs.wall_slip);

  PetscPushErrorHandler(PetscReturnErrorHandler, nullptr);
  const PetscErrorCode e = TSSolve(ts, U);
  PetscPopErrorHandler();
  TSConvergedReason reason = TS_CONVERGED_ITERATING;
  PetscInt steps = 0;
  TSGetConvergedReason(ts, &reason);
  TSGetStepNumber(ts, &steps);
  TSDestroy(&ts);
  VecDestroy(&U);
  VecDestroy(&R);
  sim.set_damping(0.0);
  sim.set_wall_rise(0.0);
  sim.set_viscosity_alpha(s.viscosity_alpha);
  if (hook.error) std::rethrow_exception(hook.error);
  if (e) throw RunError("relaxation: PETSc TSSolve failed (error " + std::to_string(e) + ")");

  res.iterations = static_cast<long>(steps);
  res.pseudo_time = history.empty() ? 0.0 : history.back().pseudo_time;
  res.force_ratio = ratio;
  res.kinetic_energy = ke;
  res.ke_ratio = ke / energy_scale;
  res.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  res.walls = sim.wall_friction_stats();

  if (on_end) on_end(res);  // the outputs, also of a relaxation that did not converge
  char buf[512];
  if (reason != TS_CONVERGED_USER) {
    std::snprintf(buf, sizeof buf,
                  "relaxation did not converge in %ld iterations (TS reason %s): |F_unbalanced|/|m g| = %.3e "
                  "(tolerance %.3g), KE/MgH = %.3e (tolerance %.3g); raise -relax_ts_max_steps or check the scene",
                  res.iterations, TSConvergedReasons[reason], res.force_ratio, rs.force_rtol, res.ke_ratio,
                  rs.ke_rtol);
    throw RunError(buf);
  }
  PetscPrintf(comm, "  relaxation converged in %ld iterations%s, pseudo-time %.4g s, wall %.2f s: "
              "|F_unbalanced|/|m g| = %.3e, KE = %.3e J (KE/MgH %.3e)%s\n",
              res.iterations, rs.fill_layers > 1 ? (" (" + std::to_string(rs.fill_layers) + " lifts)").c_str() : "",
              res.pseudo_time, res.wall_seconds, res.force_ratio, res.kinetic_energy, res.ke_ratio,
              kinetic ? (", " + std::to_string(resets) + " kinetic-energy resets").c_str() : "");
  if (const WallFrictionStats& w = res.walls; w.contacts > 0)
    PetscPrintf(comm, "  relaxation: Coulomb walls push on %lld particles: wall shear / (mu_w x normal force) at most "
                "%.3f, above 1.02 at %.1f%%, at or above 0.9 (mobilised) at %.1f%%\n",
                w.contacts, w.max_ratio, 100.0 * static_cast<double>(w.over) / static_cast<double>(w.contacts),
                100.0 * static_cast<double>(w.mobilised) / static_cast<double>(w.contacts));
  return res;
}

}  // namespace gransph
