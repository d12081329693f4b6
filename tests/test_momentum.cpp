// An isolated elastic body (no walls, no gravity) conserves total momentum to round-off, with
// and without hourglass control and the force correction; hourglass control leaves a linear velocity field alone and
// damps a particle-scale one.
#include <gtest/gtest.h>

#include <algorithm>
#include <random>

#include "gransph/geometry/dimension.hpp"
#include "gransph/physics/kernels.hpp"
#include "gransph/time/simulation.hpp"
#include "test_support.hpp"

using namespace gransph;

template <class Geo, class Kernel>
void check_momentum(double hourglass = 0.0, bool force_correction = false) {
  constexpr int D = Geo::dim;
  Settings s = test::small_column(D);
  s.gravity = 0.0;
  s.viscosity_alpha = 1.0;
  s.viscosity_beta = 1.0;
  s.viscosity_hourglass = hourglass;
  s.force_correction = force_correction;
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
TEST(Momentum, ConservedWithHourglassControl3D) { check_momentum<ThreeD, WendlandC2<3>>(1.0); }
TEST(Momentum, ConservedWithHourglassControlPlaneStrain) { check_momentum<PlaneStrain, WendlandC2<2>>(1.0); }
// Each particle's stress term with its own correction: still equal and opposite pair by pair.
TEST(Momentum, ConservedWithForceCorrection3D) { check_momentum<ThreeD, WendlandC2<3>>(0.0, true); }
TEST(Momentum, ConservedWithForceCorrectionPlaneStrain) { check_momentum<PlaneStrain, WendlandC2<2>>(0.0, true); }

namespace {

constexpr int kBlock = 14;  // particles along each edge of the block

/// A free block of kBlock^3 particles, no gravity, no artificial viscosity, velocities from
/// `velocity(lattice index, position)`; the velocities after one step, by global id (the
/// lattice index i + n (j + n k)), with hourglass control at `hourglass`.
template <class Velocity>
std::vector<std::array<double, 3>> velocities_after_one_step(double hourglass, Velocity velocity,
                                                             bool elastic_only = false) {
  Settings s = test::small_column(3);
  s.gravity = 0.0;
  s.viscosity_alpha = 0.0;
  s.viscosity_hourglass = hourglass;
  s.viscosity_hourglass_elastic = elastic_only;
  Scene<3> scene;
  const int n = kBlock;
  std::int64_t id = 0;
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        const std::array<double, 3> p = {(i + 0.5) * s.spacing, (j + 0.5) * s.spacing, (k + 0.5) * s.spacing};
        scene.particles.push_back(id++, Kind::Material, p, s.material.density * std::pow(s.spacing, 3),
                                  s.material.density, p[2]);
        const std::array<double, 3> v = velocity(std::array<int, 3>{i, j, k}, p);
        for (int d = 0; d < 3; ++d) scene.particles.v[d].back() = v[d];
      }
  scene.n_material = id;
  scene.lo.fill(-1.0);
  scene.hi.fill(1.0);
  Simulation<ThreeD, WendlandC2<3>> sim(s, scene, MPI_COMM_SELF);
  sim.step();
  const auto& ps = sim.particles();
  std::vector<std::array<double, 3>> out(id);
  for (std::size_t q = 0; q < ps.n_owned; ++q)
    for (int d = 0; d < 3; ++d) out[ps.gid[q]][d] = ps.v[d][q];
  return out;
}

/// The largest velocity difference over the particles at least `layers` lattice layers inside
/// the block's faces.
double largest_difference(const std::vector<std::array<double, 3>>& a, const std::vector<std::array<double, 3>>& b,
                          int layers = 0) {
  double m = 0.0;
  for (std::size_t q = 0; q < a.size(); ++q) {
    const int idx[3] = {int(q % kBlock), int(q / kBlock % kBlock), int(q / (kBlock * kBlock))};
    bool inside = true;
    for (int d = 0; d < 3; ++d) inside = inside && idx[d] >= layers && idx[d] < kBlock - layers;
    if (inside)
      for (int d = 0; d < 3; ++d) m = std::max(m, std::abs(a[q][d] - b[q][d]));
  }
  return m;
}

double kinetic(const std::vector<std::array<double, 3>>& v) {
  double k = 0.0;
  for (const auto& u : v) k += u[0] * u[0] + u[1] * u[1] + u[2] * u[2];
  return k;
}

}  // namespace

// The corrected velocity gradient is exact for a linear field, so the residual
// v_ij - (L_i + L_j) x_ij / 2 vanishes: rotation, shear and dilation (here all three at once)
// feel no hourglass viscosity. Not at the block's edges and corners, where the correction falls
// back on the raw gradient (too few neighbours, rates.hpp), nor within a support of them: the
// check is on the particles at least 5 layers (two supports) inside.
TEST(HourglassControl, LeavesALinearVelocityFieldUndamped) {
  const double A[3][3] = {{0.3, -1.0, 0.2}, {1.0, -0.1, 0.4}, {-0.2, 0.5, 0.05}};  // 1/s
  auto linear = [&](std::array<int, 3>, std::array<double, 3> p) {
    std::array<double, 3> v{};
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b) v[a] += A[a][b] * (p[b] - 0.04);
    return v;
  };
  const auto off = velocities_after_one_step(0.0, linear), on = velocities_after_one_step(1.0, linear);
  double vmax = 0.0;
  for (const auto& u : off) vmax = std::max({vmax, std::abs(u[0]), std::abs(u[1]), std::abs(u[2])});
  const double change = largest_difference(on, off, 5), near_surface = largest_difference(on, off);
  std::printf("linear field: hourglass control changed a velocity by at most %.3g of the largest inside, %.3g "
              "anywhere\n", change / vmax, near_surface / vmax);
  EXPECT_LT(change, 1e-9 * vmax) << "a linear velocity field is damped";
}

// A checkerboard of velocities (each particle against its neighbours) is the particle-scale
// mode the velocity gradient averages away; hourglass control takes energy out of it.
TEST(HourglassControl, DampsACheckerboardMode) {
  auto checkerboard = [](std::array<int, 3> k, std::array<double, 3>) {
    const double u = (k[0] + k[1] + k[2]) % 2 ? 0.01 : -0.01;
    return std::array<double, 3>{u, -u, 0.5 * u};
  };
  // Inside the block, away from the surface: the change is the hourglass viscosity's alone.
  const auto off = velocities_after_one_step(0.0, checkerboard), on = velocities_after_one_step(1.0, checkerboard);
  std::printf("checkerboard: kinetic energy after one step %.6g with hourglass control, %.6g without\n",
              kinetic(on), kinetic(off));
  EXPECT_GT(largest_difference(on, off, 5), 1e-4 * 0.01) << "hourglass control does not act on the mode";
  EXPECT_LT(kinetic(on), kinetic(off)) << "hourglass control feeds the mode";
}

// With -viscosity_hourglass_elastic the control leaves a yielding particle alone. A
// cohesionless block without stress yields at once wherever it is sheared (its cone has no
// elastic range at zero pressure), so the checkerboard's first step is the uncontrolled one.
TEST(HourglassControl, ElasticOnlyLeavesYieldingMaterialAlone) {
  auto checkerboard = [](std::array<int, 3> k, std::array<double, 3>) {
    const double u = (k[0] + k[1] + k[2]) % 2 ? 0.01 : -0.01;
    return std::array<double, 3>{u, -u, 0.5 * u};
  };
  const auto off = velocities_after_one_step(0.0, checkerboard),
             elastic = velocities_after_one_step(1.0, checkerboard, true);
  EXPECT_EQ(largest_difference(elastic, off, 5), 0.0) << "hourglass control acted on yielding material";
}
