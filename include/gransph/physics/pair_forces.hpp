#pragma once
// Stage: the accelerations of the material from its neighbours (forces.hpp): the divergence of
// the stress, artificial viscosity and, where on, hourglass control and artificial stress, with
// the walls' pair treatment. The run's coefficients are fixed at construction; relaxation may change alpha.
#include "gransph/core/settings.hpp"
#include "gransph/neighbours/neighbour_list.hpp"
#include "gransph/particles/particle_set.hpp"
#include "gransph/physics/forces.hpp"
#include "gransph/physics/material.hpp"

namespace gransph {

template <int D>
class PairForces {
 public:
  explicit PairForces(const Settings& s)
      : viscosity_{s.viscosity_alpha, s.viscosity_beta, s.material.wave_speed(), s.viscosity_hourglass},
        artificial_stress_{effective_artificial_stress(s), s.artificial_stress_exponent, s.spacing} {}

  /// `strain_rate` and `hourglass_weight`: the strain rate and the weight in hourglass control
  /// of every particle (owned and ghosts) where it is on, else null. `scale`: the particles'
  /// smoothing-length scales in a refined run, else null. `active`: multi-rate steps' active
  /// particles (the others get no acceleration), else null. `part`: one part of the pass
  /// (pass_part.hpp), by default the whole. `correction`: every particle's gradient correction
  /// with -kernel_force_correction, else null (forces.hpp).
  template <class Geo, class Kernel>
  void run(const ParticleSet<D>& ps, const NeighbourList& nl, const Kernel& kernel, const Geo& geo,
           const WallPairParams& walls, const StrainRateField<D>* strain_rate = nullptr,
           const double* hourglass_weight = nullptr, const double* scale = nullptr,
           const ActiveSet* active = nullptr, const PassPart& part = {},
           const SymmetricField<D>* correction = nullptr) {
    compute_forces(ps, nl, kernel, geo, viscosity_, artificial_stress_, walls, {strain_rate, hourglass_weight},
                   forces_, scale, active, part, correction);
  }

  void set_viscosity_alpha(double alpha) { viscosity_.alpha = alpha; }

  /// The accelerations of the last run (the integrator adds the body forces to them in place).
  Forces<D>& forces() { return forces_; }
  const Forces<D>& forces() const { return forces_; }

 private:
  ViscosityParams viscosity_;
  ArtificialStressParams artificial_stress_;
  Forces<D> forces_;
};

}  // namespace gransph
