// Not a test binary: tests/check_vectorised.sh compiles this file and reads the compiler's
// vectorisation report. It instantiates every variant of the two pair passes the solver runs
// and of the compaction of their lists to the pairs in range
// (each geometry; artificial stress, shear-free walls, hourglass control, the force correction
// and refinement on and off; summation or continuity density), so the report covers every lane loop.
#include "gransph/geometry/dimension.hpp"
#include "gransph/physics/forces.hpp"
#include "gransph/physics/kernels.hpp"
#include "gransph/physics/rates.hpp"

namespace gransph {

double lanes_sink = 0.0;

template <class Geo, class Kernel>
void instantiate_pair_passes(const ParticleSet<Geo::dim>& ps, const NeighbourList& nl, const Kernel& kernel,
                             const Geo& geo, Forces<Geo::dim>& forces, std::vector<double>& weights,
                             const double* scale, const ActiveSet* active, bool summation) {
  compute_forces(ps, nl, kernel, geo, ViscosityParams{}, ArtificialStressParams{}, WallPairParams{},
                 HourglassFields<Geo::dim>{}, forces, scale, active);
  visit_rates(ps, nl, kernel, geo, true, summation, false, weights,
              [](std::size_t, const ParticleRates<Geo::dim>& r) { lanes_sink += r.grad_v[0]; }, scale, active);
  // The corrected hoop factor (axisymmetric with the force correction; the same pass elsewhere).
  visit_rates(ps, nl, kernel, geo, true, summation, false, weights,
              [](std::size_t, const ParticleRates<Geo::dim>& r) { lanes_sink += r.hoop; }, scale, active, PassPart{},
              true);
  NeighbourList in_range;
  compact_in_range(ps, nl, 1.0, scale, in_range);
}

#define GRANSPH_PAIR_PASSES(Geo, Kernel)                                                                     \
  template void instantiate_pair_passes(const ParticleSet<Geo::dim>&, const NeighbourList&, const Kernel&, \
                                        const Geo&, Forces<Geo::dim>&, std::vector<double>&, const double*, \
                                        const ActiveSet*, bool);
GRANSPH_PAIR_PASSES(PlaneStrain, WendlandC2<2>)
GRANSPH_PAIR_PASSES(Axisymmetric, WendlandC2<2>)
GRANSPH_PAIR_PASSES(ThreeD, WendlandC2<3>)

}  // namespace gransph
