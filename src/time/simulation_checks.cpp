#include "gransph/time/simulation.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>

#include "gransph/core/error.hpp"
#include "gransph/physics/kernels.hpp"
#include "gransph/physics/stress_invariants.hpp"

#include "simulation_instances.hpp"

// Blow-up detection: non-finite state, particles outside the box or faster than sound, energy growth.

namespace gransph {

template <class Geo, class Kernel>
void Simulation<Geo, Kernel>::energy_terms(double& ke_minus_released, double& elastic) const {
  const double K = settings_.material.bulk_modulus(), G = settings_.material.shear_modulus;
  double sums[2] = {0.0, 0.0};
  for (std::size_t i = 0; i < ps_.n_owned; ++i) {
    // Material below the outlet has left the silo and is not held to the budget (see check_state).
    if (ps_.kind[i] != Kind::Material || departed(i)) continue;
    double v2 = 0.0;
    for (int d = 0; d < D; ++d) v2 += ps_.v[d][i] * ps_.v[d][i];
    sums[0] += ps_.mass[i] * (0.5 * v2 - settings_.gravity_normal() * (ps_.marker[i] - ps_.x[D - 1][i]));
    double s[6];
    for (int c = 0; c < 6; ++c) s[c] = ps_.s[c][i];
    const double p = pressure(s), q = von_mises(s);
    sums[1] += ps_.mass[i] / ps_.rho[i] * (p * p / (2.0 * K) + q * q / (6.0 * G));
  }
  sums[0] -= slope_work_;  // a chute: what gravity released down the slope (0 elsewhere)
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

GRANSPH_INSTANTIATE_SIMULATION

}  // namespace gransph
