#pragma once
// Stage: the time integration of the owned material particles. The pair accelerations get the
// body forces (gravity along the vertical axis, and down a chute's slope; viscous damping), the axisymmetric hoop force
// and the walls' friction; then one symplectic Euler step, velocity first, position with the
// new velocity. Returns the largest acceleration on this rank (it limits the next step).
// Multi-rate sub-steps (time_bins.hpp): the active particles are kicked over their own steps,
// and every particle drifts over the sub-step with its velocity.
#include <algorithm>
#include <cmath>
#include <vector>

#include "gransph/neighbours/mirror_ghosts.hpp"
#include "gransph/particles/particle_set.hpp"
#include "gransph/particles/time_bins.hpp"
#include "gransph/physics/forces.hpp"
#include "gransph/physics/wall_model.hpp"

namespace gransph {

template <class Geo>
class Integrator {
 public:
  static constexpr int D = Geo::dim;

  /// gravity: its component along -(vertical axis); along_slope: along +x (a chute's slope, else 0).
  explicit Integrator(double gravity, double along_slope = 0.0) : gravity_(gravity), along_slope_(along_slope) {}

  /// hoop: the axisymmetric hoop factor of each owned particle (unused otherwise); mirrors: the
  /// symmetry planes a particle is reflected back across; wall_rise: the walls' upward speed.
  double advance(ParticleSet<D>& ps, Forces<D>& f, const std::vector<double>& hoop, const WallModel& walls,
                 const MirrorGhosts<D>& mirrors, const ActiveSet& steps, double damping, double wall_rise) const {
    for (std::size_t i = 0; i < ps.n_owned; ++i) {
      if (ps.kind[i] != Kind::Material || !steps.active(i)) continue;
      f.a[D - 1][i] -= gravity_;
      if (along_slope_ != 0.0) f.a[0][i] += along_slope_;
      for (int d = 0; d < D; ++d) f.a[d][i] -= damping * ps.v[d][i];
    }
    if constexpr (Geo::axisymmetric) {
      // The pair terms are the divergence of 2 pi r sigma over 2 pi r rho; what remains of the
      // cylindrical equilibrium is -sigma_tt / (rho r) radially, here with the discrete hoop
      // factor (see Rates::hoop) in place of 1/(rho r).
      for (std::size_t i = 0; i < ps.n_owned; ++i) {
        if (ps.kind[i] != Kind::Material || !steps.active(i)) continue;
        f.a[0][i] -= ps.s[2][i] * hoop[i];
      }
    }
    walls.apply_friction(ps, f, steps, wall_rise);
    double amax2 = 0.0;
    const double drift = steps.dt;
    for (std::size_t i = 0; i < ps.n_owned; ++i) {
      if (ps.kind[i] != Kind::Material) continue;
      if (!steps.active(i)) {
        for (int d = 0; d < D; ++d) ps.x[d][i] += ps.v[d][i] * drift;
        if (mirrors.active()) MirrorGhosts<D>::reflect_into_domain(ps, i, mirrors.axes());
        continue;
      }
      const double dt = steps.step(i);
      double a2 = 0.0;
      for (int d = 0; d < D; ++d) {
        a2 += f.a[d][i] * f.a[d][i];
        ps.v[d][i] += f.a[d][i] * dt;
        ps.x[d][i] += ps.v[d][i] * drift;
      }
      if (mirrors.active()) MirrorGhosts<D>::reflect_into_domain(ps, i, mirrors.axes());
      amax2 = std::max(amax2, a2);
    }
    return std::sqrt(amax2);
  }

 private:
  double gravity_, along_slope_;
};

}  // namespace gransph
