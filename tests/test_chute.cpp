// The chute scene: a layer on an inclined floor, periodic along the slope. Its periodic images
// (a layer at rest stays uniform along the slope, as an infinite one must), the closed-form
// steady flow of mu(I) (the Bagnold profile), and the flowing layer against it.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <map>
#include <numbers>

#include "gransph/geometry/dimension.hpp"
#include "gransph/physics/kernels.hpp"
#include "gransph/physics/stress_invariants.hpp"
#include "gransph/scene/chute.hpp"
#include "gransph/time/simulation.hpp"
#include "test_support.hpp"

using namespace gransph;

namespace {

/// Mass-weighted mean velocity down the slope of the material (one rank).
template <int D>
double mean_velocity(const ParticleSet<D>& ps) {
  double m = 0.0, mv = 0.0;
  for (std::size_t i = 0; i < ps.n_owned; ++i)
    if (ps.kind[i] == Kind::Material) m += ps.mass[i], mv += ps.mass[i] * ps.v[0][i];
  return mv / m;
}

/// The chute of inputs/chute-perzyna.opts: the Bagnold chute with the viscoplastic law.
Settings perzyna_chute() {
  Settings s = test::bagnold_chute(2, 0.0025);
  s.material.model = "viscoplastic_drucker_prager";
  s.material.law = {};
  s.material.law.set("vp_c1", 0.6582);
  s.material.law.set("vp_fluidity", 2e4);
  return s;
}

/// The plane-strain chute of s released from rest: its mean velocity at 4 s and at 5 s, and the
/// height of its lowest material particle at 5 s.
std::array<double, 3> mean_velocity_at_4_and_5_s(const Settings& s) {
  Simulation<PlaneStrain, WendlandC2<2>> sim(s, build_chute<2>(s, 0), MPI_COMM_SELF);
  while (sim.time() < 4.0) sim.step();
  const double at4 = mean_velocity(sim.particles());
  while (sim.time() < 5.0) sim.step();
  double lowest = 1.0;
  for (std::size_t i = 0; i < sim.particles().n_owned; ++i)
    if (sim.particles().kind[i] == Kind::Material) lowest = std::min(lowest, sim.particles().x[1][i]);
  return {at4, mean_velocity(sim.particles()), lowest};
}

/// A level chute (angle 0) at rest under its weight for `steps` steps: the largest spread of the
/// pressure within one layer of particles (all at the same height in an infinite layer), over
/// the layer's largest pressure, and the largest speed.
template <class Geo>
std::array<double, 2> level_layer_spread(int steps) {
  constexpr int D = Geo::dim;
  Settings s = test::bagnold_chute(D, D == 2 ? 0.0025 : 0.005);
  s.chute.angle = 0.0;
  s.chute.depth = D == 2 ? 0.02 : 0.03;
  s.chute.width = 0.04;
  s.material.model = "elastic";  // the geostatic start is its state at rest
  Simulation<Geo, WendlandC2<D>> sim(s, build_chute<D>(s, 0), MPI_COMM_SELF);
  for (int k = 0; k < steps; ++k) sim.step();
  const auto& ps = sim.particles();
  std::map<long, std::pair<double, double>> layer;  // by initial height: min and max pressure
  double pmax = 0.0, vmax = 0.0;
  for (std::size_t i = 0; i < ps.n_owned; ++i) {
    if (ps.kind[i] != Kind::Material) continue;
    double sig[6];
    for (int c = 0; c < 6; ++c) sig[c] = ps.s[c][i];
    const double p = pressure(sig);
    // Rows lie at (k + 1/2) spacings: floor, not the nearest integer, which a single-precision
    // marker could round either way.
    auto [it, fresh] = layer.try_emplace(static_cast<long>(std::floor(ps.marker[i] / s.spacing)), p, p);
    if (!fresh) it->second = {std::min(it->second.first, p), std::max(it->second.second, p)};
    pmax = std::max(pmax, p);
    double v2 = 0.0;
    for (int d = 0; d < D; ++d) v2 += ps.v[d][i] * ps.v[d][i];
    vmax = std::max(vmax, std::sqrt(v2));
  }
  double spread = 0.0;
  for (const auto& [k, mm] : layer) spread = std::max(spread, mm.second - mm.first);
  return {spread / pmax, vmax};
}

}  // namespace

// mu(tan theta) = I fixes I; the profile's depth average is 3/5 of its surface value. Numbers
// from the closed form by hand: theta = 25 deg, glass beads, d = 5 mm, h = 5 cm.
TEST(Chute, BagnoldProfileClosedForm) {
  const Settings s = test::bagnold_chute(2, 0.0025);
  const SteadyChuteFlow b = steady_chute_flow(s);
  ASSERT_TRUE(b.steady);
  const double t = std::tan(25.0 * std::numbers::pi / 180.0);
  EXPECT_NEAR(b.inertial_number, 0.279 * (t - 0.38) / (0.64 - t), 1e-15);
  EXPECT_NEAR(b.inertial_number, 0.13863, 1e-5);
  const double c = 2.0 / 3.0 * b.inertial_number / 0.005 * std::sqrt(1470.0 * 9.81 * std::cos(25.0 * std::numbers::pi / 180.0) / 2450.0);
  EXPECT_NEAR(b.velocity(0.0), 0.0, 1e-15);
  EXPECT_NEAR(b.surface_velocity(), c * std::pow(0.05, 1.5), 1e-12);
  EXPECT_NEAR(b.mean_velocity(), 0.6 * b.surface_velocity(), 1e-12);
  EXPECT_NEAR(b.mean_velocity(), 0.2864, 1e-4);
  // Shear rate (2/3 c) 1.5 sqrt(h - z): I sqrt(p / rho_s) / d at every depth.
  for (double z : {0.01, 0.03, 0.045}) {
    const double rate = (b.velocity(z + 1e-7) - b.velocity(z - 1e-7)) / 2e-7;
    const double p = 1470.0 * 9.81 * std::cos(25.0 * std::numbers::pi / 180.0) * (0.05 - z);
    EXPECT_NEAR(rate, b.inertial_number * std::sqrt(p / 2450.0) / 0.005, 1e-5 * rate);
  }
  // Below mu_s the layer stays; above mu_2 it accelerates without bound: no steady flow.
  Settings slow = s, fast = s;
  slow.chute.angle = 20.0;  // tan = 0.364 < 0.38
  fast.chute.angle = 33.0;  // tan = 0.649 > 0.64
  EXPECT_FALSE(steady_chute_flow(slow).steady);
  EXPECT_FALSE(steady_chute_flow(fast).steady);
}

// The viscoplastic law's steady flow: overstress u = (A (h - z) - c2) / G, shear rate
// sqrt(3) gamma u^N, integrated (scene/chute.hpp). N = 1, c2 = 0: a parabola, mean = C h^2 (2/3)
// with C = sqrt(3) gamma A / (2 G); numbers for inputs/chute-perzyna.opts worked by hand. N = 2
// and a cohesion: the shear rate at three depths, and the plug above the sheared layer.
TEST(Chute, PerzynaProfileClosedForm) {
  Settings s = perzyna_chute();
  const SteadyChuteFlow b = steady_chute_flow(s);
  ASSERT_TRUE(b.steady);
  const double th = 25.0 * std::numbers::pi / 180.0;
  const double A = 1470.0 * 9.81 * (std::sqrt(3.0) * std::sin(th) - 0.6582 * std::cos(th));
  const double C = std::sqrt(3.0) * 2e4 * A / 2e5 / 2.0;
  EXPECT_NEAR(b.velocity(0.02), C * (0.05 * 0.05 - 0.03 * 0.03), 1e-12);
  EXPECT_NEAR(b.mean_velocity(), C * 0.05 * 0.05 * 2.0 / 3.0, 1e-12);
  EXPECT_NEAR(b.mean_velocity(), 0.2820, 1e-4);
  EXPECT_NEAR(b.surface_velocity(), 1.5 * b.mean_velocity(), 1e-12);
  s.material.law.set("vp_exponent", 2.0);
  s.material.law.set("vp_c2", 20.0);
  const SteadyChuteFlow c = steady_chute_flow(s);
  ASSERT_TRUE(c.steady);
  const double plug = 20.0 / A;  // the top of the layer, where the overstress stays below the cohesion
  EXPECT_NEAR(c.shear_depth, 0.05 - plug, 1e-15);
  for (double z : {0.005, 0.02, 0.035}) {
    const double rate = (c.velocity(z + 1e-7) - c.velocity(z - 1e-7)) / 2e-7;
    const double u = (A * (0.05 - z) - 20.0) / 2e5;
    EXPECT_NEAR(rate, std::sqrt(3.0) * 2e4 * u * u, 1e-5 * rate);
  }
  EXPECT_EQ(c.velocity(0.05 - 0.5 * plug), c.surface_velocity());  // the plug moves as one
  // A slope below the cone, sqrt(3) tan(theta) <= c1, does not flow.
  s.chute.angle = 20.0;  // sqrt(3) tan 20 = 0.630 < 0.6582
  EXPECT_FALSE(steady_chute_flow(s).steady);
}

// A level layer, periodic along its floor, is an infinite layer: every particle of one row sees
// the same neighbourhood through the periodic ends, so after 400 steps the pressure within a row
// is the same to round-off and nothing moves. Without the images the rows' end particles would
// see a free surface there and the layer would slump at both ends (pressure spread of order 1).
TEST(Chute, LevelLayerStaysUniformAlongThePeriodicFloor) {
  const auto plane = level_layer_spread<PlaneStrain>(400);
  const auto space = level_layer_spread<ThreeD>(150);
  std::printf("level layer: pressure spread within a row %.3g (2D), %.3g (3D) of the largest; "
              "fastest %.3g, %.3g m/s\n", plane[0], space[0], plane[1], space[1]);
  EXPECT_LT(plane[0], 1e-9);
  EXPECT_LT(space[0], 1e-9);
  EXPECT_LT(plane[1], 1e-3);
  EXPECT_LT(space[1], 1e-3);
}

// The mu(I) layer at 25 degrees, h / dx = 20, from rest: the mean velocity settles (within 0.5%
// over the last second of 5 s) within 5% of the Bagnold flow's 0.2864 m/s, and no particle has
// sunk into the floor. Measured: 0.2733 m/s (-4.6%); at h / dx = 10 and 40 -3.1% and -2.8%
// (doc/chute.md, scripts/chute_flow.py).
TEST(Chute, MuILayerReachesTheBagnoldVelocity) {
  const Settings s = test::bagnold_chute(2, 0.0025);
  const auto [at4, at5, lowest] = mean_velocity_at_4_and_5_s(s);
  const double bagnold = steady_chute_flow(s).mean_velocity();
  std::printf("chute at 25 deg, h/dx = 20: mean velocity %.4f m/s at 4 s, %.4f m/s at 5 s; Bagnold %.4f m/s "
              "(%+.1f%%); lowest particle %.3g m above the floor\n", at4, at5, bagnold,
              100.0 * (at5 / bagnold - 1.0), lowest);
  EXPECT_NEAR(at5, at4, 0.005 * at5) << "not steady yet";
  EXPECT_NEAR(at5, bagnold, 0.05 * bagnold);
  EXPECT_GT(lowest, 0.0) << "material has sunk into the floor";
}

// The same layer with the viscoplastic law of inputs/chute-perzyna.opts: within 5% of its closed
// form's 0.2820 m/s and steady. Measured: 0.2754 m/s (-2.3%).
TEST(Chute, PerzynaLayerReachesItsSteadyFlow) {
  const Settings s = perzyna_chute();
  const auto v = mean_velocity_at_4_and_5_s(s);
  const double at4 = v[0], at5 = v[1];
  const double exact = steady_chute_flow(s).mean_velocity();
  std::printf("viscoplastic chute at 25 deg, h/dx = 20: mean velocity %.4f m/s at 4 s, %.4f m/s at 5 s; closed "
              "form %.4f m/s (%+.1f%%)\n", at4, at5, exact, 100.0 * (at5 / exact - 1.0));
  EXPECT_NEAR(at5, at4, 0.005 * at5) << "not steady yet";
  EXPECT_NEAR(at5, exact, 0.05 * exact);
}
