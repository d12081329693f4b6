// Jaumann rate and Drucker-Prager return (thesis eqs. 3.2.18-3.2.27).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "gransph/physics/materials/drucker_prager.hpp"
#include "gransph/physics/materials/mu_i.hpp"
#include "gransph/physics/materials/viscoplastic_drucker_prager.hpp"
#include "gransph/physics/stress_invariants.hpp"

using namespace gransph;

namespace {

MaterialSettings pellets() { return MaterialSettings{}; }  // thesis pellets: G 2 MPa, nu 0.4, c1 1.05

double first_invariant(const double s[6]) { return s[0] + s[1] + s[2]; }
double second_invariant_dev(const double s[6]) {
  const double q = von_mises(s);
  return q * q / 3.0;
}
double det3(const double s[6]) {
  return s[0] * (s[1] * s[2] - s[4] * s[4]) - s[3] * (s[3] * s[2] - s[4] * s[5]) +
         s[5] * (s[3] * s[4] - s[1] * s[5]);
}

}  // namespace

TEST(Jaumann, RigidRotationKeepsStressInvariants) {
  // A rigid spin about z: L = [[0,-w,0],[w,0,0],[0,0,0]] has no strain rate, only rotation.
  DruckerPragerMaterial m(pellets());
  m.c1 = 1e6;  // keep the return out of the way: this tests the rate alone
  double s[6] = {-3e4, -1e4, -2e4, 5e3, 0.0, 0.0};
  const double I1 = first_invariant(s), J2 = second_invariant_dev(s), I3 = det3(s);
  const double w = 2.0, dt = 1e-4;
  const double L[3][3] = {{0, -w, 0}, {w, 0, 0}, {0, 0, 0}};
  for (int k = 0; k < 5000; ++k) m.update(s, L, dt);  // one radian
  EXPECT_NEAR(first_invariant(s), I1, 1e-12 * std::abs(I1));
  EXPECT_NEAR(second_invariant_dev(s), J2, 1e-3 * J2);
  EXPECT_NEAR(det3(s), I3, 1e-3 * std::abs(I3));
  // ... while the components did rotate (the shear changed sign region): not a no-op.
  EXPECT_GT(std::abs(s[3] - 5e3), 1e3);
}

TEST(Jaumann, RotationTurnsPrincipalAxesWithTheBody) {
  // Uniaxial stress along x rotated by a quarter turn about z ends up along y.
  DruckerPragerMaterial m(pellets());
  m.c1 = 1e6;
  double s[6] = {-1e4, 0, 0, 0, 0, 0};
  const double w = 1.0, n = 20000, dt = (M_PI / 2) / w / n;
  const double L[3][3] = {{0, -w, 0}, {w, 0, 0}, {0, 0, 0}};
  for (int k = 0; k < n; ++k) m.update(s, L, dt);
  EXPECT_NEAR(s[1], -1e4, 2.0);
  EXPECT_NEAR(s[0], 0.0, 2.0);
}

TEST(DruckerPrager, ElasticStressIsUntouched) {
  DruckerPragerMaterial m(pellets());
  double t[3][3] = {{1e3, 2e2, 0}, {2e2, -5e2, 0}, {0, 0, -5e2}};
  double p = 1e4;  // q ~ 1.6e3 << c1 p = 1.05e4
  double before[3][3];
  std::copy(&t[0][0], &t[0][0] + 9, &before[0][0]);
  EXPECT_EQ(m.return_to_yield(t, p), 0.0);
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b) EXPECT_EQ(t[a][b], before[a][b]);
  EXPECT_EQ(p, 1e4);
}

TEST(DruckerPrager, TrialStressReturnsOntoTheSurface) {
  DruckerPragerMaterial m(pellets());
  m.c2 = 500.0;
  double t[3][3] = {{4e4, 1e4, 0}, {1e4, -1e4, 3e3}, {0, 3e3, -3e4}};
  double p = 2e4;
  const double y = m.c1 * p + m.c2;
  double dir0 = t[0][1] / t[0][0];
  EXPECT_GT(m.return_to_yield(t, p), 0.0);
  double s[6] = {t[0][0] - p, t[1][1] - p, t[2][2] - p, t[0][1], t[1][2], t[0][2]};
  EXPECT_NEAR(von_mises(s), y, 1e-9 * y);
  EXPECT_NEAR(pressure(s), 2e4, 1e-9);
  EXPECT_NEAR(t[0][1] / t[0][0], dir0, 1e-12);  // radial: the deviator keeps its direction
}

TEST(DruckerPrager, TensionIsCutOffAtTheApex) {
  DruckerPragerMaterial m(pellets());
  double t[3][3] = {{1e3, 0, 0}, {0, -1e3, 0}, {0, 0, 0}};
  double p = -200.0;  // cohesionless: no tension
  m.return_to_yield(t, p);
  EXPECT_EQ(p, 0.0);
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b) EXPECT_EQ(t[a][b], 0.0);
}

TEST(DruckerPrager, MohrCoulombMatchesTriaxialCompressionSlope) {
  double c1 = 0, c2 = 0;
  drucker_prager_from_mohr_coulomb(30.0, 1000.0, DruckerPragerFit::Compression, c1, c2);
  EXPECT_NEAR(c1, 1.2, 1e-12);  // M = 6 sin(phi)/(3 - sin(phi)) = 1.2 at 30 degrees
  EXPECT_NEAR(c2, 6.0 * 1000.0 * std::cos(M_PI / 6) / 2.5, 1e-9);
  // The plane-strain fit gives a smaller cone.
  double p1 = 0, p2 = 0;
  drucker_prager_from_mohr_coulomb(30.0, 1000.0, DruckerPragerFit::PlaneStrain, p1, p2);
  EXPECT_LT(p1, c1);
  EXPECT_NEAR(p1, 3.0 * std::sqrt(3.0) * std::tan(M_PI / 6) / std::sqrt(9.0 + 12.0 / 3.0), 1e-12);
}

// Independent of the fit's formula: on the Mohr-Coulomb surface sigma_1 = N sigma_3 with
// N = (1 + sin phi)/(1 - sin phi) (c = 0); triaxial compression (sigma_2 = sigma_3) has
// q/p = 3 (N - 1)/(N + 2), extension (sigma_2 = sigma_1) 3 (N - 1)/(2 N + 1).
TEST(DruckerPrager, MeanFitLiesHalfwayBetweenTheCompressionAndExtensionMeridians) {
  for (const double phi : {20.0, 30.0, 36.0}) {
    const double s = std::sin(phi * M_PI / 180.0), N = (1.0 + s) / (1.0 - s);
    const double compression = 3.0 * (N - 1.0) / (N + 2.0), extension = 3.0 * (N - 1.0) / (2.0 * N + 1.0);
    double c1 = 0, c2 = 0, k1 = 0, k2 = 0;
    drucker_prager_from_mohr_coulomb(phi, 0.0, DruckerPragerFit::Mean, c1, c2);
    EXPECT_NEAR(c1, 0.5 * (compression + extension), 1e-12) << phi;
    EXPECT_EQ(c2, 0.0);
    drucker_prager_from_mohr_coulomb(phi, 0.0, DruckerPragerFit::Compression, k1, k2);
    EXPECT_NEAR(k1, compression, 1e-12) << phi;
    // Cohesion: the mean of the two cones' intercepts.
    drucker_prager_from_mohr_coulomb(phi, 1000.0, DruckerPragerFit::Mean, c1, c2);
    const double cs = 6.0 * 1000.0 * std::cos(phi * M_PI / 180.0);
    EXPECT_NEAR(c2, 0.5 * (cs / (3.0 - s) + cs / (3.0 + s)), 1e-9) << phi;
  }
}

TEST(Material, ElasticConstantsUseCorrectYoungModulus) {
  MaterialSettings m;  // G = 2 MPa, nu = 0.4
  EXPECT_NEAR(m.young_modulus(), 5.6e6, 1e-6);         // E = 2G(1+nu), not 2G(1-nu)
  EXPECT_NEAR(m.bulk_modulus(), 5.6e6 / 0.6, 1e-6);    // K = E / (3(1-2nu))
  EXPECT_NEAR(m.wave_speed(), std::sqrt((5.6e6 / 0.6 + 4.0 / 3.0 * 2e6) / 2260.0), 1e-9);
}

namespace {

ViscoplasticDruckerPragerMaterial viscoplastic(double fluidity, double exponent) {
  MaterialSettings m;  // thesis pellets
  m.model = "viscoplastic_drucker_prager";
  m.law.set("vp_fluidity", fluidity);
  m.law.set("vp_exponent", exponent);
  return ViscoplasticDruckerPragerMaterial(m);
}

/// Pure shear at rate e in the x-y plane (no volume change, no spin) from a stress state at
/// pressure p: returns q - c1 p after n steps of dt.
double pure_shear_overstress(const Material& m, double e, double dt, int n, double p) {
  double s[6] = {-p, -p, -p, 0, 0, 0};
  const double L[3][3] = {{e, 0, 0}, {0, -e, 0}, {0, 0, 0}};
  for (int k = 0; k < n; ++k) m.update(s, L, dt);
  return von_mises(s) - 1.05 * pressure(s);
}

}  // namespace

// Steady pure shear: the plastic rate gamma u^N must carry the whole elastic loading rate
// dq/dt = 2 sqrt(3) G e, so the overstress settles at u = (q - y)/G = (2 e / (sqrt(3) gamma))^(1/N).
// Backward Euler reaches that exactly, at any step.
TEST(ViscoplasticDruckerPrager, SteadyShearOverstressIsThePerzynaValue) {
  const double e = 0.5, dt = 2e-5, p = 1e4, G = 2e6;
  for (double N : {1.0, 2.0, 3.0}) {
    const double gamma = 2e4;
    const auto m = viscoplastic(gamma, N);
    const double expected = G * std::pow(2.0 * e / (std::sqrt(3.0) * gamma), 1.0 / N);
    const double got = pure_shear_overstress(m, e, dt, 40000, p);  // 0.8 s, many relaxation times
    std::printf("N = %g: overstress %.6e Pa, Perzyna %.6e Pa\n", N, got, expected);
    EXPECT_NEAR(got, expected, 1e-6 * expected) << "N = " << N;
  }
}

// At rest above the cone (no strain rate), an overstress relaxes as 1/(1 + 3 gamma dt)^n per step,
// exp(-3 gamma t) as dt -> 0 (N = 1).
TEST(ViscoplasticDruckerPrager, OverstressRelaxesExponentially) {
  const double gamma = 50.0, dt = 1e-5, p = 1e4;
  const auto m = viscoplastic(gamma, 1.0);
  // Deviator along pure shear with q = y + 3 kPa.
  const double y = 1.05 * p, q0 = y + 3e3, a = q0 / std::sqrt(3.0);
  double s[6] = {a - p, -a - p, -p, 0, 0, 0};
  ASSERT_NEAR(von_mises(s), q0, 1e-6 * q0);
  const double zero[3][3] = {};
  const int n = 1000;  // t = 0.01 s, 3 gamma t = 1.5
  for (int k = 0; k < n; ++k) m.update(s, zero, dt);
  const double got = von_mises(s) - y;
  EXPECT_NEAR(got, 3e3 / std::pow(1.0 + 3.0 * gamma * dt, n), 1e-9 * 3e3);
  // Backward Euler's error against the exponential: n (3 gamma dt)^2 / 2 = 1.1e-3 relative.
  EXPECT_NEAR(got, 3e3 * std::exp(-1.5), 2e-3 * 3e3 * std::exp(-1.5));
}

// gamma -> infinity: the rate-independent Drucker-Prager, step for step, on a loading path with
// compression, shear and spin.
TEST(ViscoplasticDruckerPrager, LargeFluidityRecoversTheRateIndependentLaw) {
  const auto vp = viscoplastic(1e15, 1.0);
  const DruckerPragerMaterial dp(pellets());
  double a[6] = {-2e4, -1e4, -1.5e4, 0, 0, 0}, b[6];
  std::copy(a, a + 6, b);
  const double L[3][3] = {{-0.2, 1.0, 0.0}, {-0.3, 0.1, 0.0}, {0.0, 0.0, 0.05}};
  double plastic_a = 0.0, plastic_b = 0.0;
  for (int k = 0; k < 2000; ++k) {
    plastic_a += vp.update(a, L, 1e-4);
    plastic_b += dp.update(b, L, 1e-4);
  }
  ASSERT_GT(plastic_b, 0.01);  // the path yields
  for (int c = 0; c < 6; ++c) EXPECT_NEAR(a[c], b[c], 1e-7 * std::abs(b[0])) << "component " << c;
  EXPECT_NEAR(plastic_a, plastic_b, 1e-6 * plastic_b);
  // ... while a finite fluidity lets the stress stand above the cone.
  const auto slow = viscoplastic(10.0, 1.0);
  double c[6];
  std::copy(b, b + 6, c);
  slow.update(c, L, 1e-4);
  EXPECT_GT(von_mises(c), 1.05 * pressure(c) * (1.0 + 1e-6));
}

TEST(MaterialRegistry, EveryLawIsRegisteredAndBuildsFromItsName) {
  for (const char* name : {"drucker_prager", "elastic", "viscoplastic_drucker_prager", "mu_i"}) {
    MaterialSettings m;
    m.model = name;
    EXPECT_NE(make_material(m), nullptr) << name;
  }
  MaterialSettings bad;
  bad.model = "hookean";
  EXPECT_THROW(make_material(bad), std::exception);
  MaterialSettings elastic;
  elastic.model = "elastic";
  EXPECT_TRUE(carries_tension(elastic));
  EXPECT_FALSE(carries_tension(MaterialSettings{}));  // cohesionless Drucker-Prager
}

namespace {

MuIMaterial glass_beads() {
  MaterialSettings m;  // elastic constants of the pellets; mu(I) defaults: Jop et al.'s glass beads
  m.model = "mu_i";
  return MuIMaterial(m);
}

}  // namespace

TEST(MuI, FrictionRisesFromStaticToLimitingValue) {
  const auto m = glass_beads();
  EXPECT_DOUBLE_EQ(m.mu(0.0), 0.38);
  EXPECT_NEAR(m.mu(0.279), 0.5 * (0.38 + 0.64), 1e-15);  // half-way at I = I_0
  EXPECT_NEAR(m.mu(1e9), 0.64, 1e-9);
  // The published form mu_s + (mu_2 - mu_s) / (I_0/I + 1), at a few I.
  for (double I : {1e-3, 0.05, 0.3, 2.0}) EXPECT_NEAR(m.mu(I), 0.38 + 0.26 / (0.279 / I + 1.0), 1e-14);
}

// Simple shear at a prescribed inertial number: once flowing, sqrt(J2)/p is mu(I) (closed form).
TEST(MuI, SimpleShearAtPrescribedInertialNumberReturnsMuOfI) {
  const auto m = glass_beads();
  const double p = 2e3;  // Pa
  for (double I : {0.01, 0.1, 0.5}) {
    const double rate = I * std::sqrt(p / m.rho_s) / m.d;  // simple shear rate giving this I
    double s[6] = {-p, -p, -p, 0, 0, 0};
    const double L[3][3] = {{0, rate, 0}, {0, 0, 0}, {0, 0, 0}};
    const double dt = 0.05 * p / (m.G * rate);  // the shear stress grows by 5% of p a step
    double plastic = 0.0;
    for (int k = 0; k < 200; ++k) plastic += m.update(s, L, dt);
    const double tau = von_mises(s) / std::sqrt(3.0);
    std::printf("I = %g: sqrt(J2)/p = %.6f, mu(I) = %.6f\n", I, tau / pressure(s), m.mu(I));
    EXPECT_NEAR(pressure(s), p, 1e-9 * p);  // no volume change: the pressure stays
    EXPECT_NEAR(tau / pressure(s), m.mu(I), 1e-9);
    EXPECT_GT(plastic, 0.0);
  }
}

TEST(MuI, StressBelowStaticFrictionIsUntouchedAndTensionIsCutOff) {
  const auto m = glass_beads();
  double s[6] = {-1.1e3, -0.9e3, -1e3, 50.0, 0, 0};  // sqrt(J2)/p ~ 0.1 < mu_s
  double before[6];
  std::copy(s, s + 6, before);
  const double zero[3][3] = {};
  EXPECT_EQ(m.update(s, zero, 1e-4), 0.0);
  for (int c = 0; c < 6; ++c) EXPECT_NEAR(s[c], before[c], 1e-12 * 1e3);
  double t[6] = {500.0, -200.0, 0.0, 10.0, 0, 0};  // mean stress tensile
  m.update(t, zero, 1e-4);
  for (int c = 0; c < 6; ++c) EXPECT_EQ(t[c], 0.0);
}
