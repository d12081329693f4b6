#pragma once
// Dynamic relaxation: the filled scene (outlet closed) is integrated in pseudo-time with
// damping until the unbalanced force and the kinetic energy vanish, giving the initial stress
// state at rest (doc/relaxation.md). PETSc drives it: a TS under the options prefix relax_
// whose step is the SPH engine's explicit step (registered TS type "sph"), the owned
// particles' velocities and unbalanced forces in distributed Vecs, a TSMonitor for the
// history and a TS convergence reason for the stop.
#include <mpi.h>
#include <petscts.h>

#include <exception>
#include <functional>
#include <string>
#include <vector>

#include "gransph/core/settings.hpp"
#include "gransph/physics/walls.hpp"

namespace gransph {

/// One iteration of the relaxation, as its monitor reports it.
struct RelaxationStep {
  long iteration;
  double pseudo_time, dt, force_ratio, kinetic_energy, ke_ratio;
};

struct RelaxationResult {
  long iterations = 0;
  double pseudo_time = 0.0;      // s
  double wall_seconds = 0.0;
  double force_ratio = 0.0;      // final |F_unbalanced| / |m g|
  double kinetic_energy = 0.0;   // final, J (J/m in plane strain)
  double ke_ratio = 0.0;         // final KE / (M g H)
  double damping_rate = 0.0;     // viscous rate used (1/s); 0 for kinetic damping
  std::string damping;           // "viscous" | "kinetic"
  long layers = 1;               // lifts of the filling (-relax_fill_layers)
  double slip_distance = 0.0;    // how far the side walls slid up (-relax_wall_slip), m
  double slip_time = 0.0;        // over this much pseudo-time, s
  double energy_scale = 0.0;     // M g H, J
  WallFrictionStats walls;       // the Coulomb walls' friction at the last iteration
  std::vector<RelaxationStep> history;
};

/// Called (collectively) when the pseudo-time solve has ended, converged or not, with the
/// result so far: the run driver writes the relaxation's outputs from it.
using RelaxationObserver = std::function<void(const RelaxationResult&)>;

/// Relax sim to rest with the settings in s.relax. Throws RunError (one line) if the TS stops
/// for any reason other than convergence (e.g. -relax_ts_max_steps reached). Collective. The
/// simulation's clock keeps running through the relaxation; the caller decides whether to
/// reset it. Damping and viscosity are restored to the run's values at the end. on_end, if
/// given, observes the end before a non-convergence is thrown.
template <class Sim>
RelaxationResult relax(Sim& sim, const Settings& s, MPI_Comm comm, const RelaxationObserver& on_end = {});

/// Order-independent (hence rank-count-independent) global sum of non-negative terms: each is
/// rounded to a fixed-point multiple of 2^-36 of the global largest and summed as integers.
double exact_global_sum(const double* terms, std::size_t n, MPI_Comm comm);

namespace relax_detail {
/// What the TS type's step, post-step and monitor call back into.
struct StepHook {
  std::function<double()> step;              // advance the engine one step; returns its dt
  std::function<bool()> converged;           // after a step: tolerances met?
  std::function<void(long, bool)> monitor;   // (iteration, final)
  std::exception_ptr error;                  // an exception thrown inside the step
};
/// Registers (once) the TS type whose step is the SPH engine's, and returns its name "sph".
const char* sph_ts_type();
PetscErrorCode post_step(TS ts);
PetscErrorCode monitor(TS ts, PetscInt step, PetscReal time, ::Vec u, void* hook);
/// Throw RunError naming the PETSc call if e is an error.
void ok(PetscErrorCode e, const char* what);
}  // namespace relax_detail

}  // namespace gransph

#include "gransph/time/relaxation_impl.hpp"
