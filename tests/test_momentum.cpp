// An isolated elastic body (no walls, no gravity) conserves total momentum to round-off.
#include <gtest/gtest.h>

#include <random>

#include "gransph/geometry/dimension.hpp"
#include "gransph/physics/kernels.hpp"
#include "gransph/time/simulation.hpp"
#include "test_support.hpp"

using namespace gransph;

template <class Geo, class Kernel>
void check_momentum() {
  constexpr int D = Geo::dim;
  Settings s = test::small_column(D);
  s.gravity = 0.0;
  s.viscosity_alpha = 1.0;
  s.viscosity_beta = 1.0;
  Scene<D> scene;
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-0.3, 0.3);
  const int n = D == 2 ? 20 : 8;
  std::int64_t id = 0;
  std::array<int, D> k{};
  while (true) {
    std::array<double, D> p;
    for (int d = 0; d < D; ++d) p[d] = (k[d] + 0.5) * s.spacing;
    scene.particles.push_back(id++, Kind::Material, p, s.material.density * std::pow(s.spacing, D),
                              s.material.density, p[D - 1]);
    for (int d = 0; d < D; ++d) scene.particles.v[d].back() = u(rng);
    int d = 0;
    while (d < D && ++k[d] >= n) k[d] = 0, ++d;
    if (d == D) break;
  }
  scene.n_material = id;
  scene.lo.fill(-1.0);
  scene.hi.fill(1.0);
  Simulation<Geo, Kernel> sim(s, scene, MPI_COMM_SELF);
  const Diagnostics d0 = sim.diagnostics();
  double scale = 0.0;  // sum of |m v|: the size round-off is measured against
  for (std::size_t i = 0; i < sim.particles().n_owned; ++i)
    for (int d = 0; d < D; ++d) scale += sim.particles().mass[i] * std::abs(sim.particles().v[d][i]);
  for (int step = 0; step < 100; ++step) sim.step();
  const Diagnostics d1 = sim.diagnostics();
  double change_ke = std::abs(d1.kinetic_energy - d0.kinetic_energy);
  EXPECT_GT(change_ke, 1e-6 * d0.kinetic_energy);  // the body did deform: forces acted
  for (int d = 0; d < D; ++d) EXPECT_NEAR(d1.momentum[d], d0.momentum[d], 1e-12 * scale) << "axis " << d;
}

TEST(Momentum, ConservedPlaneStrain) { check_momentum<PlaneStrain, WendlandC2<2>>(); }
TEST(Momentum, Conserved3D) { check_momentum<ThreeD, WendlandC2<3>>(); }
TEST(Momentum, ConservedQuintic3D) { check_momentum<ThreeD, QuinticSpline<3>>(); }
