// Refinement by zones (doc/adaptive.md): the split of one particle keeps mass and momentum
// exactly and lays its daughters on the lattice of half its spacing; pair forces between
// particles of different smoothing lengths stay equal and opposite; a column at rest with a
// refined zone in its middle keeps sigma_v = rho0 g (H - z) across the zones' interfaces.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <map>
#include <set>

#include "gransph/geometry/dimension.hpp"
#include "gransph/particles/refinement.hpp"
#include "gransph/particles/time_bins.hpp"
#include "gransph/physics/kernels.hpp"
#include "gransph/scene/column.hpp"
#include "gransph/time/simulation.hpp"
#include "test_support.hpp"

using namespace gransph;

namespace {

template <int D>
ParticleSet<D> one_particle(Kind kind, const std::array<double, D>& x, double mass, double rho) {
  ParticleSet<D> ps;
  ps.push_back(7, kind, x, mass, rho, x[D - 1]);
  for (int d = 0; d < D; ++d) ps.v[d][0] = 0.3 + 0.1 * d;
  for (int c = 0; c < 6; ++c) ps.s[c][0] = -1000.0 * (c + 1);
  ps.plastic_strain[0] = 0.01;
  ps.n_owned = 1;
  return ps;
}

template <int D>
std::array<std::int64_t, (1 << D) - 1> new_ids() {
  std::array<std::int64_t, (1 << D) - 1> ids;
  for (std::size_t k = 0; k < ids.size(); ++k) ids[k] = 100 + static_cast<std::int64_t>(k);
  return ids;
}

template <int D>
void check_cartesian_split() {
  const double dx = 0.02, rho = 2000.0, m = rho * std::pow(dx, D);
  std::array<double, D> x{};
  for (int d = 0; d < D; ++d) x[d] = 0.31 + 0.07 * d;
  auto ps = one_particle<D>(Kind::Material, x, m, rho);
  split_particle<D, false>(ps, 0, dx, {}, new_ids<D>());
  ASSERT_EQ(ps.size(), std::size_t{1} << D);
  double mass = 0.0;
  std::array<double, D> momentum{}, centre{};
  std::set<std::int64_t> ids;
  for (std::size_t k = 0; k < ps.size(); ++k) {
    mass += ps.mass[k];
    for (int d = 0; d < D; ++d) momentum[d] += ps.mass[k] * ps.v[d][k], centre[d] += ps.mass[k] * ps.x[d][k];
    ids.insert(ps.gid[k]);
    EXPECT_EQ(ps.level[k], 1);
    EXPECT_EQ(ps.rho[k], rho);
    EXPECT_EQ(ps.s[2][k], -3000.0);
    EXPECT_EQ(ps.plastic_strain[k], 0.01);
    // On the lattice of half the spacing: a quarter spacing from the centre along every axis.
    for (int d = 0; d < D; ++d) EXPECT_NEAR(std::abs(ps.x[d][k] - x[d]), 0.25 * dx, 1e-15);
    // The marker is held in single precision.
    EXPECT_NEAR(ps.marker[k], ps.x[D - 1][k], 1e-7 * std::abs(ps.x[D - 1][k])) << "marker: the daughter's initial height";
  }
  EXPECT_EQ(ids.size(), ps.size());
  EXPECT_EQ(mass, m) << "mass kept to the last bit";
  for (int d = 0; d < D; ++d) {
    EXPECT_EQ(momentum[d], m * (0.3 + 0.1 * d)) << "momentum kept to the last bit, axis " << d;
    EXPECT_NEAR(centre[d] / mass, x[d], 1e-15) << "centre of mass";
  }
}

}  // namespace

TEST(Refinement, SplitKeepsMassMomentumAndCentrePlaneStrain) { check_cartesian_split<2>(); }
TEST(Refinement, SplitKeepsMassMomentumAndCentre3D) { check_cartesian_split<3>(); }

TEST(Refinement, RingSplitKeepsMassAndEachDaughtersSection) {
  const double dx = 0.02, rho = 2000.0, r = 0.05;
  const double m = rho * dx * dx * 2.0 * std::numbers::pi * r;
  auto ps = one_particle<2>(Kind::Material, {r, 0.4}, m, rho);
  split_particle<2, true>(ps, 0, dx, {0}, new_ids<2>());
  ASSERT_EQ(ps.size(), 4u);
  double mass = 0.0, momentum = 0.0;
  for (std::size_t k = 0; k < ps.size(); ++k) {
    mass += ps.mass[k];
    momentum += ps.mass[k] * ps.v[1][k];
    const double section = ps.mass[k] / (2.0 * std::numbers::pi * ps.x[0][k] * ps.rho[k]);
    EXPECT_NEAR(section, 0.25 * dx * dx, 1e-12 * dx * dx) << "each ring a quarter of the section";
  }
  EXPECT_NEAR(mass, m, 1e-15 * m);
  EXPECT_NEAR(momentum, m * ps.v[1][0], 1e-15 * m);
}

TEST(Refinement, WallDaughtersStayOnTheLayersParallelToTheirWall) {
  // A wall particle of an inclined wall (normal at 30 degrees from vertical): its daughters lie at
  // a quarter spacing on either side of its layer, along the normal, wherever the normal points.
  const double dx = 0.02, a = 30.0 * std::numbers::pi / 180.0;
  const std::array<double, 3> given{std::sin(a) * std::cos(0.4), std::sin(a) * std::sin(0.4), std::cos(a)};
  auto ps = one_particle<3>(Kind::Wall, {0.1, 0.2, 0.3}, 1.0, 2000.0);
  for (int d = 0; d < 3; ++d) ps.n[d][0] = static_cast<float>(given[d]);
  // The normal as held (single precision), made unit again as the split does.
  std::array<double, 3> n;
  const double held = std::sqrt(double{ps.n[0][0]} * ps.n[0][0] + double{ps.n[1][0]} * ps.n[1][0] +
                                double{ps.n[2][0]} * ps.n[2][0]);
  for (int d = 0; d < 3; ++d) n[d] = ps.n[d][0] / held;
  const float n_z = ps.n[2][0];
  split_particle<3, false>(ps, 0, dx, {}, new_ids<3>());
  int above = 0;
  for (std::size_t k = 0; k < ps.size(); ++k) {
    double depth = 0.0, off2 = 0.0;
    const double x0[3] = {0.1, 0.2, 0.3};
    for (int d = 0; d < 3; ++d) depth += (ps.x[d][k] - x0[d]) * n[d], off2 += std::pow(ps.x[d][k] - x0[d], 2);
    EXPECT_NEAR(std::abs(depth), 0.25 * dx, 1e-15);
    EXPECT_NEAR(std::sqrt(off2), 0.25 * dx * std::sqrt(3.0), 1e-15);
    above += depth > 0.0;
    EXPECT_EQ(ps.n[2][k], n_z);
  }
  EXPECT_EQ(above, 4);
}

TEST(Refinement, ZonesNestAndASlotIsRefinedAlongItsLength) {
  Settings s;
  s.dim = 3;
  s.scene = "silo";
  s.silo.shape = SiloShape::Box;
  s.silo.outlet = OutletShape::Slot;
  s.silo.outlet_width = 0.2;
  s.refine.radii_outlet = {2.0, 1.0};
  RefinementZones<3> z(s);
  ASSERT_EQ(z.levels(), 2);
  EXPECT_EQ(z.target_level({0.1, 5.0, 0.1}), 2);  // along the slot, y is not measured
  EXPECT_EQ(z.target_level({0.3, 0.0, 0.0}), 1);
  EXPECT_EQ(z.target_level({0.0, 0.0, 0.41}), 0);
}

// The bound that trims refined walls (drop_unreachable_walls): no particle that can pair with
// one of scale s at p, |q - p| < support (s_q + s)/2, has a scale above
// largest_scale_reaching(p, s). Random pairs about the Edinburgh valve input's four nested
// zones, with the easing band, each particle's scale the zones' at its own position.
TEST(Refinement, NoParticleThatCanPairIsCoarserThanTheReachBound) {
  Settings s;
  s.dim = 3;
  s.spacing = 0.144;
  s.refine.radii = {1.4, 0.8, 0.45, 0.25};
  s.refine.centre = {0.185, 0.0, 0.0};
  const RefinementZones<3> z(s);
  const double support = kernel_support_factor(s.kernel) * s.smoothing_length();
  auto no_skin = [](double) { return 0.0; };
  int pairs = 0, tight = 0;
  std::uint64_t seed = 12345;
  auto uniform = [&seed] {
    seed = seed * 6364136223846793005ull + 1442695040888963407ull;
    return static_cast<double>(seed >> 11) * 0x1.0p-53;
  };
  for (int k = 0; k < 200000; ++k) {
    std::array<double, 3> p, q;
    for (int d = 0; d < 3; ++d) p[d] = (d == 0 ? 0.185 : 0.0) + 3.0 * (uniform() - 0.5);
    const double sp = z.scale_at(p);
    for (int d = 0; d < 3; ++d) q[d] = p[d] + support * (uniform() - 0.5) * 2.0;
    const double sq = z.scale_at(q);
    double r2 = 0.0;
    for (int d = 0; d < 3; ++d) r2 += (q[d] - p[d]) * (q[d] - p[d]);
    if (r2 >= support * 0.5 * (sp + sq) * support * 0.5 * (sp + sq)) continue;
    ++pairs;
    const double bound = z.largest_scale_reaching(p, sp, support, no_skin);
    ASSERT_LE(sq, bound * (1.0 + 1e-12)) << "a particle of scale " << sq << " pairs with one of scale " << sp;
    tight += sq > 0.8 * bound;
  }
  std::printf("%d pairs within reach; %d of them within 20%% of the bound\n", pairs, tight);
  EXPECT_GT(pairs, 10000);
  EXPECT_GT(tight, pairs / 10) << "the bound is not loose everywhere";
}

namespace {

/// A free plane-strain block at rest, no gravity, walls far away, with a refined zone in its
/// middle and a random velocity field: the pair forces are then the only forces.
template <class Geo, class Kernel>
void check_momentum_with_refinement(double hourglass) {
  constexpr int D = Geo::dim;
  Settings s = test::confined_column(D, D == 2 ? 0.01 : 0.02);
  s.column.domain_length = 1.0;
  s.column.height = D == 2 ? 0.3 : 0.2;
  s.gravity = 0.0;
  s.viscosity_hourglass = hourglass;
  s.refine.radii = {0.07};
  s.refine.centre = D == 2 ? std::vector<double>{0.1, 0.15} : std::vector<double>{0.1, 0.1, 0.1};
  Scene<D> scene = build_column<D>(s, 0);
  // Remove the walls so nothing external acts; keep the material.
  ParticleSet<D> only;
  for (std::size_t i = 0; i < scene.particles.size(); ++i)
    if (scene.particles.kind[i] == Kind::Material) only.push_back_from(scene.particles, i);
  only.n_owned = only.size();
  for (std::size_t i = 0; i < only.size(); ++i)
    for (int d = 0; d < D; ++d) only.v[d][i] = 0.05 * std::sin(37.0 * i + 11.0 * d);
  scene.particles = std::move(only);
  scene.n_wall = 0;
  Simulation<Geo, Kernel> sim(s, std::move(scene), MPI_COMM_SELF);
  for (int k = 0; k < 20; ++k) sim.step();
  const auto& ps = sim.particles();
  int fine = 0;
  for (std::size_t i = 0; i < ps.n_owned; ++i) fine += ps.level[i] == 1;
  ASSERT_GT(fine, 10) << "the zone holds refined particles";
  std::array<double, D> f{}, scale{};
  const auto& a = sim.last_acceleration();
  for (std::size_t i = 0; i < ps.n_owned; ++i)
    for (int d = 0; d < D; ++d) {
      f[d] += ps.mass[i] * a[d][i];
      scale[d] += std::abs(ps.mass[i] * a[d][i]);
    }
  for (int d = 0; d < D; ++d) {
    std::printf("refined block: axis %d, |sum m a| / sum |m a| = %.3g\n", d, std::abs(f[d]) / scale[d]);
    EXPECT_LT(std::abs(f[d]), 1e-12 * scale[d]) << "pair forces equal and opposite, axis " << d;
  }
}

}  // namespace

TEST(Refinement, PairForcesStayEqualAndOppositePlaneStrain) {
  check_momentum_with_refinement<PlaneStrain, WendlandC2<2>>(0.0);
}
TEST(Refinement, PairForcesStayEqualAndOppositeWithHourglassControl3D) {
  check_momentum_with_refinement<ThreeD, WendlandC2<3>>(0.5);
}

namespace {

struct RestStats {
  int coarse = 0, fine = 0;
  double median = 0.0, p90 = 0.0, worst = 0.0;  // |sigma_v / (rho0 g depth) - 1| over interior particles
  double worst_layer = 0.0;                      // the same of each horizontal layer's mean
  double max_speed = 0.0, limit_speed = 0.0, mass = 0.0, bed = 0.0;
};

/// The frictionless column at rest of test_column_rest.cpp with a refined zone (half the
/// spacing) in its middle, damped to equilibrium.
template <class Geo, class Kernel>
RestStats refined_column_at_rest(double spacing, double t_end, double zone_radius, bool multirate = false,
                                 bool force_correction = false, double band = -1.0) {
  constexpr int D = Geo::dim;
  Settings s = test::confined_column(D, spacing);
  if (band >= 0.0) s.refine.band = band;
  s.time_multirate = multirate;
  s.force_correction = force_correction;
  s.damping = 250.0;
  s.refine.radii = {zone_radius};
  s.refine.centre = D == 2 ? std::vector<double>{0.1, 0.25} : std::vector<double>{0.1, 0.1, 0.25};
  Simulation<Geo, Kernel> sim(s, build_column<D>(s, 0), MPI_COMM_SELF);
  while (sim.time() < t_end) sim.step();
  const auto& ps = sim.particles();
  const double g = s.gravity, rho0 = s.material.density, H = s.column.height;
  const double support = Kernel::support * s.smoothing_length();
  const double margin = 2.0 * support;
  RestStats out;
  std::vector<double> errors;
  std::map<long, std::pair<double, int>> layers;  // by height in fine spacings: (sum of ratios, count)
  for (std::size_t i = 0; i < ps.n_owned; ++i) {
    if (ps.kind[i] != Kind::Material) continue;
    out.mass += ps.mass[i];
    const double z0 = ps.marker[i];
    bool interior = z0 > margin && z0 < H - margin;
    for (int d = 0; d < D - 1; ++d)
      interior = interior && ps.x[d][i] > support && ps.x[d][i] < s.column.length - support;
    if (!interior) continue;
    const double ratio = -ps.s[D - 1][i] / (rho0 * g * (H - z0));
    errors.push_back(std::abs(ratio - 1.0));
    auto& layer = layers[std::lround(ps.x[D - 1][i] / (0.5 * spacing))];
    layer.first += ratio;
    ++layer.second;
    ++(ps.level[i] == 0 ? out.coarse : out.fine);
  }
  std::sort(errors.begin(), errors.end());
  if (!errors.empty()) {
    out.median = errors[errors.size() / 2];
    out.p90 = errors[errors.size() * 9 / 10];
    out.worst = errors.back();
  }
  for (const auto& [k, l] : layers) out.worst_layer = std::max(out.worst_layer, std::abs(l.first / l.second - 1.0));
  out.max_speed = sim.diagnostics().max_speed;
  out.limit_speed = 1e-3 * std::sqrt(g * H);
  out.bed = rho0 * s.column.length * H * (D == 3 ? s.column.width : 1.0);
  std::printf("refined column at rest (%s%s%s, band %g): %d coarse and %d fine interior particles; |sigma_v/(rho g depth) - 1|: "
              "median %.4f, 90%% %.4f, worst %.4f, worst layer mean %.4f; max speed %.3g m/s (limit %.3g)\n",
              Geo::name, multirate ? ", multi-rate" : "", force_correction ? ", force correction" : "", s.refine.band, out.coarse, out.fine, out.median, out.p90, out.worst, out.worst_layer, out.max_speed,
              out.limit_speed);
  return out;
}

void check_no_flow_and_mass(const RestStats& r) {
  EXPECT_GT(r.coarse, 10);
  EXPECT_GT(r.fine, 10);
  EXPECT_LT(r.max_speed, r.limit_speed) << "spurious flow";
  EXPECT_NEAR(r.mass, r.bed, 1e-9 * r.bed) << "mass balance";
}

}  // namespace

TEST(Refinement, ColumnAtRestAcrossZoneInterfacesPlaneStrain) {
  const RestStats r = refined_column_at_rest<PlaneStrain, WendlandC2<2>>(0.01, 0.3, 0.07);
  check_no_flow_and_mass(r);
  EXPECT_LT(r.median, 0.05) << "the bulk of the column carries its weight";
}

// Known issue (doc/adaptive.md): next to a zone's edge, where the spacing halves, the stress of a
// bed at rest departs from rho0 g (H - z) by far more than the 5% the uniform column meets: the
// coarse lattice, seen from the fine particles between its sites, does not sum to zero. This
// pins the size of the error so that a change for better or worse shows.
TEST(RefinementKnownIssue, StressAtRestDepartsFromTheWeightNextToAZoneEdge) {
  const RestStats r = refined_column_at_rest<PlaneStrain, WendlandC2<2>>(0.01, 0.3, 0.07);
  EXPECT_GT(r.worst, 0.05) << "the defect is gone: make the 5% bound the test's";
  EXPECT_LT(r.worst, 0.35);
  EXPECT_LT(r.p90, 0.15);
  EXPECT_LT(r.worst_layer, 0.3);
}

// The easing band (-refine_band, in supports of the coarser level) against the error at rest
// next to a zone's edge: the wider the band, the smaller the largest error, from the step in h
// (band 0) up to the default 2. A narrower band makes fewer neighbours (doc/adaptive.md, "How
// wide a band"); this pins what it costs at rest.
template <class Geo, class Kernel>
void check_band_eases_the_edge_stress(double spacing, double t_end, double zone_radius, std::vector<double> bands) {
  double wider_is_below = 1e9;
  for (double band : bands) {
    const RestStats r = refined_column_at_rest<Geo, Kernel>(spacing, t_end, zone_radius, false, false, band);
    check_no_flow_and_mass(r);
    EXPECT_LT(r.worst, wider_is_below) << "band " << band << ": not better than the narrower band before it";
    wider_is_below = r.worst;
  }
}

TEST(Refinement, AWiderBandEasesTheEdgeStressAtRestPlaneStrain) {
  check_band_eases_the_edge_stress<PlaneStrain, WendlandC2<2>>(0.01, 0.3, 0.07, {0.0, 0.5, 1.0, 2.0});
}
// The same in 3D (46 s): run by scripts/refine_band_study.py, not by ctest.
TEST(Refinement, DISABLED_AWiderBandEasesTheEdgeStressAtRest3D) {
  check_band_eases_the_edge_stress<ThreeD, WendlandC2<3>>(0.025, 0.25, 0.08, {0.0, 0.5, 1.0, 2.0});
}

// The same defect in 3D, where the small column (2.5 cm, a zone of 8 cm radius) is nearly all
// interface: even the median particle is off by more than 5%. No spurious flow all the same.
TEST(RefinementKnownIssue, StressAtRestDepartsFromTheWeightNextToAZoneEdge3D) {
  const RestStats r = refined_column_at_rest<ThreeD, WendlandC2<3>>(0.025, 0.25, 0.08);
  check_no_flow_and_mass(r);
  EXPECT_GT(r.median, 0.05) << "the defect is gone: make the 5% bound the test's";
  EXPECT_LT(r.median, 0.15);
  EXPECT_LT(r.worst, 0.4);
}

// Multi-rate steps (-time_multirate): the power-of-two hierarchy of time bins.
TEST(Multirate, SubStepsActivateThePowerOfTwoHierarchy) {
  // L = 2: all bins at sub-step 0, then bin 2 alone, bins 1 and 2, bin 2 alone.
  EXPECT_EQ(lowest_active_bin(0, 2), 0);
  EXPECT_EQ(lowest_active_bin(1, 2), 2);
  EXPECT_EQ(lowest_active_bin(2, 2), 1);
  EXPECT_EQ(lowest_active_bin(3, 2), 2);
  // Over a cycle a particle of bin b is active 2^b times, and its steps add up to the cycle.
  for (int L = 0; L <= 4; ++L)
    for (int b = 0; b <= L; ++b) {
      const std::uint8_t bin = static_cast<std::uint8_t>(b);
      const ActiveSet first{&bin, 0, L, 1.0};
      double covered = 0.0;
      int active = 0;
      for (long k = 0; k < (1L << L); ++k) {
        const ActiveSet at{&bin, lowest_active_bin(k, L), L, 1.0};
        if (at.active(0)) ++active, covered += at.step(0);
      }
      EXPECT_EQ(active, 1 << b) << "L " << L << " bin " << b;
      EXPECT_EQ(covered, std::ldexp(1.0, L)) << "L " << L << " bin " << b;
      EXPECT_EQ(first.step(0), std::ldexp(1.0, L - b));
    }
  // A particle whose finest pair has 3 times the finest smoothing length steps at twice the
  // finest step (the largest power of two not above 3), one with 4 at four times, never beyond L.
  EXPECT_EQ(time_bin_for_ratio(1.0, 2), 2);
  EXPECT_EQ(time_bin_for_ratio(1.99, 2), 2);
  EXPECT_EQ(time_bin_for_ratio(3.0, 2), 1);
  EXPECT_EQ(time_bin_for_ratio(4.0, 2), 0);
  EXPECT_EQ(time_bin_for_ratio(100.0, 2), 0);
}

// In a column at rest with a refined zone in its middle, the coarse particles away from the zone
// step 2^L times less often than the finest, the particles next to the zone's edge at the finer
// rate, and the bed still carries its weight with no spurious flow.
TEST(Multirate, ColumnAtRestAcrossZoneInterfacesPlaneStrain) {
  const RestStats single = refined_column_at_rest<PlaneStrain, WendlandC2<2>>(0.01, 0.3, 0.07);
  const RestStats multi = refined_column_at_rest<PlaneStrain, WendlandC2<2>>(0.01, 0.3, 0.07, true);
  check_no_flow_and_mass(multi);
  EXPECT_LT(multi.median, 0.05) << "the bulk of the column carries its weight";
  // The interface's error is the refinement's (known issue above), not made worse by the rates.
  EXPECT_LT(multi.p90, single.p90 + 0.02);
  EXPECT_LT(multi.worst, single.worst + 0.05);
}

// The force correction with multi-rate steps: a particle not active at a sub-step lends its
// neighbours the correction of its last update (carried with it through the cycle), and the
// column carries its weight as at one rate.
TEST(Multirate, ColumnAtRestWithForceCorrectionAsAtOneRate) {
  const RestStats single = refined_column_at_rest<PlaneStrain, WendlandC2<2>>(0.01, 0.3, 0.07, false, true);
  const RestStats multi = refined_column_at_rest<PlaneStrain, WendlandC2<2>>(0.01, 0.3, 0.07, true, true);
  check_no_flow_and_mass(multi);
  EXPECT_LT(multi.median, single.median + 0.005);
  EXPECT_LT(multi.p90, single.p90 + 0.02);
  EXPECT_LT(multi.worst, single.worst + 0.05);
}

TEST(Multirate, CoarseParticlesStepLessOftenThanTheFine) {
  Settings s = test::confined_column(2, 0.01);
  s.refine.radii = {0.12, 0.06};
  s.refine.centre = {0.1, 0.25};
  s.time_multirate = true;
  Simulation<PlaneStrain, WendlandC2<2>> sim(s, build_column<2>(s, 0), MPI_COMM_SELF);
  sim.step();  // one cycle: 4 sub-steps
  const auto& ps = sim.particles();
  const double steps = sim.material_particle_steps();
  double expected = 0.0;
  int material = 0, by_bin[3] = {0, 0, 0};
  const double support = WendlandC2<2>::support * s.smoothing_length() * (1.0 + s.neighbour_skin);
  for (std::size_t i = 0; i < ps.n_owned; ++i) {
    if (ps.kind[i] != Kind::Material) continue;
    ++material;
    ASSERT_LE(ps.time_bin[i], 2);
    ++by_bin[ps.time_bin[i]];
    expected += std::ldexp(1.0, ps.time_bin[i]);
    // The finest particles (inside the finest zone's easing band, -refine_band 2 supports) step
    // at the finest rate; a coarse one farther than a support from any zone at the coarsest.
    const double r = std::hypot(ps.x[0][i] - 0.1, ps.x[1][i] - 0.25);
    if (r < 0.06 - 1.5 * support) {
      EXPECT_EQ(ps.time_bin[i], 2) << "fine particle " << ps.gid[i];
    }
    if (r > 0.12 + support) {
      EXPECT_EQ(ps.time_bin[i], 0) << "coarse particle " << ps.gid[i];
    }
  }
  std::printf("multi-rate bins 0/1/2: %d/%d/%d of %d material particles; %.0f particle-steps in a cycle against "
              "%d at one rate\n", by_bin[0], by_bin[1], by_bin[2], material, steps, 4 * material);
  EXPECT_EQ(steps, expected) << "each particle updated 2^bin times in the cycle";
  EXPECT_GT(by_bin[0], 0);
  EXPECT_GT(by_bin[1], 0);
  EXPECT_GT(by_bin[2], 0);
  EXPECT_LT(steps, 0.8 * 4 * material);
}

namespace {

struct CycleRebuilds {
  long total, within;
};

/// A column collapsing into two refined zones, in multi-rate cycles (4 sub-steps each).
CycleRebuilds multirate_collapse_rebuilds(bool look_ahead, int cycles, double skin) {
  Settings s = test::small_column(2);
  s.refine.radii = {0.08, 0.05};
  s.refine.centre = {0.1, 0.0};
  s.refine.band = 0.5;
  s.neighbour_skin = skin;
  s.time_multirate = true;
  s.multirate_look_ahead = look_ahead;
  Simulation<PlaneStrain, WendlandC2<2>> sim(s, build_column<2>(s, 0), MPI_COMM_SELF);
  for (int k = 0; k < cycles; ++k) sim.step();
  return {sim.rebuild_count(), sim.rebuilds_within_cycles()};
}

}  // namespace

// A rebuild within a multi-rate cycle leaves the splits of the particles that entered a finer
// zone to the next cycle's start, which rebuilds again: the look-ahead (-time_multirate_look_ahead)
// renews the lists at the cycle's start where a particle would leave its skin within the cycle,
// so most rebuilds fall at cycle starts and the run rebuilds less often.
TEST(Multirate, LookAheadRebuildsAtCycleStartsAndLessOften) {
  const CycleRebuilds off = multirate_collapse_rebuilds(false, 600, 0.15), on = multirate_collapse_rebuilds(true, 600, 0.15);
  std::printf("skin 0.15, 600 cycles: %ld rebuilds (%ld within cycles) without the look-ahead, %ld (%ld) with it\n",
              off.total, off.within, on.total, on.within);
  ASSERT_GT(off.within, 10) << "the collapse sets off rebuilds within cycles";
  EXPECT_LT(on.within, off.within / 4);
  EXPECT_LT(on.total, 0.95 * off.total);
  // Lists that last only a cycle or two (a skin of 0.05): the look-ahead stands aside for the
  // particles that set them off, and the run rebuilds as often as without it.
  const CycleRebuilds off_short = multirate_collapse_rebuilds(false, 600, 0.05);
  const CycleRebuilds on_short = multirate_collapse_rebuilds(true, 600, 0.05);
  std::printf("skin 0.05, 600 cycles: %ld (%ld) without, %ld (%ld) with it\n", off_short.total, off_short.within,
              on_short.total, on_short.within);
  EXPECT_LE(on_short.total, 1.02 * off_short.total);
}

namespace {

/// A collapsing column whose toe runs into two refined zones, stepped at one rate: after every
/// step, either every pair within its support (at the positions of now) is in the neighbour
/// lists, or some particle has moved beyond its own half skin, and then the next step rebuilds.
/// Returns the rebuilds of the run.
long check_lists_hold_every_pair(const std::vector<double>& zone_skins, int steps) {
  Settings s = test::small_column(2);
  s.refine.radii = {0.08, 0.05};
  s.refine.centre = {0.1, 0.0};
  s.refine.band = 0.5;
  s.neighbour_skin = 0.05;
  s.refine.neighbour_skin = zone_skins;
  Simulation<PlaneStrain, WendlandC2<2>> sim(s, build_column<2>(s, 0), MPI_COMM_SELF);
  const double support = WendlandC2<2>::support * s.smoothing_length();
  long fine_pairs = 0;
  for (int k = 0; k < steps; ++k) {
    sim.step();
    const auto& ps = sim.particles();
    const auto& h = sim.particle_scales();
    const auto& lists = sim.neighbour_lists();
    bool beyond = false;
    for (std::size_t i = 0; i < ps.n_owned; ++i) {
      if (ps.kind[i] != Kind::Material) continue;
      const double half = 0.5 * s.skin_at_scale(h[i]) * support * h[i];
      beyond = beyond || std::hypot(ps.x[0][i] - ps.x_ref[0][i], ps.x[1][i] - ps.x_ref[1][i]) > half;
    }
    long missing = 0;
    for (std::size_t i = 0; i < ps.n_owned; ++i) {
      if (ps.kind[i] != Kind::Material) continue;
      std::vector<std::uint32_t> listed = lists.entries(i);
      std::sort(listed.begin(), listed.end());
      for (std::size_t j = 0; j < ps.size(); ++j) {
        const double range = support * 0.5 * (h[i] + h[j]);
        const double dx = ps.x[0][i] - ps.x[0][j], dy = ps.x[1][i] - ps.x[1][j];
        if (j == i || dx * dx + dy * dy >= range * range) continue;
        missing += !std::binary_search(listed.begin(), listed.end(), static_cast<std::uint32_t>(j));
        fine_pairs += h[i] < 0.26 && h[j] < 0.26;
      }
    }
    if (!beyond) {
      EXPECT_EQ(missing, 0) << "step " << k << ": pairs in range missing, no particle beyond its skin";
    }
    if (beyond && k + 1 < steps) {
      const long now = sim.rebuild_count();
      sim.step();
      ++k;
      EXPECT_GT(sim.rebuild_count(), now) << "step " << k << ": a particle beyond its skin, and no rebuild";
    }
  }
  EXPECT_GT(fine_pairs, 0) << "the finest zone's particles met";
  return sim.rebuild_count();
}

}  // namespace

// Zones with list skins of their own (-refine_neighbour_skin) in a run: the lists hold every
// pair in range whenever no particle has moved beyond its own half skin, a particle beyond it
// makes the next step rebuild, and with the finest zone's skin widened the run rebuilds less
// often. (In this collapse the coarse particles set off most rebuilds, so the fine particles
// never use much of their skin: Neighbours.ZoneSkinsListEveryPairWithinTheirParticlesSkins
// is the sharp test of the widened lists.)
TEST(Refinement, ZoneSkinsKeepEveryPairInRangeListed) {
  const long uniform = check_lists_hold_every_pair({}, 300);
  const long wide = check_lists_hold_every_pair({0.05, 0.8}, 300);
  std::printf("rebuilds over 300 steps: %ld with the bulk's skin (0.05) everywhere, %ld with the finest zone's at "
              "0.8\n",
              uniform, wide);
  EXPECT_LT(wide, uniform);
}
