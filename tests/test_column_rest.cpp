// A column at rest between frictionless walls, loaded by gravity from a stress-free start and
// damped to equilibrium: sigma_v = rho0 g (H - z0) within 5% and sigma_h / sigma_v = nu/(1-nu)
// within 10%, away from the walls and the free surface.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "gransph/geometry/dimension.hpp"
#include "gransph/physics/kernels.hpp"
#include "gransph/scene/column.hpp"
#include "gransph/time/simulation.hpp"
#include "test_support.hpp"

using namespace gransph;

template <class Geo, class Kernel>
void check_column_at_rest(double spacing, double t_end) {
  constexpr int D = Geo::dim;
  Settings s = test::confined_column(D, spacing);  // thesis pellets
  s.damping = 250.0;
  Simulation<Geo, Kernel> sim(s, build_column<D>(s, 0), MPI_COMM_SELF);
  while (sim.time() < t_end) sim.step();
  const auto& ps = sim.particles();
  const double g = s.gravity, rho0 = s.material.density, H = s.column.height;
  const double k0 = s.material.poisson_ratio / (1.0 - s.material.poisson_ratio);
  const double support = Kernel::support * s.smoothing_length();
  const double margin = 2.0 * support;  // from the floor and the free surface
  int checked = 0;
  double worst_v = 0.0, worst_k = 0.0;
  for (std::size_t i = 0; i < ps.n_owned; ++i) {
    if (ps.kind[i] != Kind::Material) continue;
    const double z0 = ps.marker[i];  // initial height: the weight above is rho0 g (H - z0)
    bool interior = z0 > margin && z0 < H - margin;
    for (int d = 0; d < D - 1; ++d)
      interior = interior && ps.x[d][i] > support && ps.x[d][i] < s.column.length - support;
    if (!interior) continue;
    const double sv = -ps.s[D - 1][i];
    const double expected = rho0 * g * (H - z0);
    worst_v = std::max(worst_v, std::abs(sv - expected) / expected);
    worst_k = std::max(worst_k, std::abs(-ps.s[0][i] / sv - k0) / k0);
    ++checked;
  }
  std::printf("column at rest (%s): %d interior particles, worst |sigma_v/(rho g depth) - 1| = %.4f, "
              "worst |(sigma_h/sigma_v)/K0 - 1| = %.4f\n",
              Geo::name, checked, worst_v, worst_k);
  EXPECT_GT(checked, 10);
  EXPECT_LT(worst_v, 0.05) << "vertical stress vs rho g depth";
  EXPECT_LT(worst_k, 0.10) << "horizontal/vertical ratio vs nu/(1-nu)";
  const Diagnostics d = sim.diagnostics();
  EXPECT_LT(d.max_speed, 1e-3) << "not at rest";
}

TEST(ColumnAtRest, PlaneStrainWendland) { check_column_at_rest<PlaneStrain, WendlandC2<2>>(0.01, 0.3); }
TEST(ColumnAtRest, PlaneStrainQuintic) { check_column_at_rest<PlaneStrain, QuinticSpline<2>>(0.01, 0.3); }
TEST(ColumnAtRest, ThreeDWendland) { check_column_at_rest<ThreeD, WendlandC2<3>>(0.025, 0.25); }
