#include "gransph/time/relaxation.hpp"

#include <petscts.h>
// A new TS type is written the way PETSc's own are: it fills in the step operation.
#include <petsc/private/tsimpl.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <exception>
#include <string>

#include "gransph/core/error.hpp"

namespace gransph {

double exact_global_sum(const double* terms, std::size_t n, MPI_Comm comm) {
  double mx = 0.0;
  for (std::size_t i = 0; i < n; ++i) mx = std::max(mx, terms[i]);
  MPI_Allreduce(MPI_IN_PLACE, &mx, 1, MPI_DOUBLE, MPI_MAX, comm);  // exact
  if (!(mx > 0.0)) return 0.0;
  if (!std::isfinite(mx)) return mx;
  int e = 0;
  std::frexp(mx, &e);                              // mx < 2^e
  const double scale = std::ldexp(1.0, 36 - e);    // every term * scale < 2^36
  std::int64_t sum = 0;                            // up to 2^27 terms fit in 63 bits
  for (std::size_t i = 0; i < n; ++i) sum += std::llround(terms[i] * scale);
  MPI_Allreduce(MPI_IN_PLACE, &sum, 1, MPI_INT64_T, MPI_SUM, comm);  // integers: order-free
  return static_cast<double>(sum) / scale;
}

namespace relax_detail {

constexpr const char* kTSType = "sph";

namespace {

PetscErrorCode TSStep_SPH(TS ts) {
  void* p = nullptr;
  PetscCall(TSGetApplicationContext(ts, &p));
  auto* hook = static_cast<StepHook*>(p);
  try {
    const double dt = hook->step();
    ts->time_step = dt;
    ts->ptime += dt;
  } catch (...) {
    hook->error = std::current_exception();
    return PETSC_ERR_USER;
  }
  return 0;
}

PetscErrorCode TSCreate_SPH(TS ts) {
  ts->ops->step = TSStep_SPH;
  ts->usessnes = PETSC_FALSE;
  ts->default_adapt_type = TSADAPTNONE;
  return 0;
}

}  // namespace

const char* sph_ts_type() {
  static bool done = false;
  if (!done) {
    if (TSRegister(kTSType, TSCreate_SPH)) throw RunError("relaxation: cannot register the PETSc TS type");
    done = true;
  }
  return kTSType;
}

PetscErrorCode post_step(TS ts) {
  void* p = nullptr;
  PetscCall(TSGetApplicationContext(ts, &p));
  if (static_cast<StepHook*>(p)->converged()) PetscCall(TSSetConvergedReason(ts, TS_CONVERGED_USER));
  return 0;
}

PetscErrorCode monitor(TS ts, PetscInt step, PetscReal, ::Vec, void* ctx) {
  TSConvergedReason reason;
  PetscCall(TSGetConvergedReason(ts, &reason));
  static_cast<StepHook*>(ctx)->monitor(step, reason != TS_CONVERGED_ITERATING);
  return 0;
}

void ok(PetscErrorCode e, const char* what) {
  if (e) throw RunError(std::string("relaxation: PETSc ") + what + " failed (error " + std::to_string(e) + ")");
}

}  // namespace relax_detail

}  // namespace gransph
