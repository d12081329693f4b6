#pragma once
// The dimension/geometry policy the engine is templated on. Each policy names its spatial
// dimension and supplies the geometric terms of the pair loops and the stress update, so plane
// strain, 3D and the axisymmetric form share one code path. The pair loops take a policy
// instance: the axisymmetric one carries its own regularisation radius (no process-wide state,
// so two simulations with different smoothing lengths can live side by side).
#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>

namespace gransph {

/// Plane strain: particles in the (x, y) plane, y vertical; the out-of-plane strain is zero
/// but the out-of-plane stress sigma_zz is carried.
struct PlaneStrain {
  static constexpr int dim = 2;
  static constexpr bool axisymmetric = false;
  static constexpr const char* name = "plane strain";
  /// The policy a simulation with smoothing length h uses (nothing to set in Cartesian geometry).
  static PlaneStrain for_smoothing_length(double) { return {}; }
  /// Mass a neighbour contributes to kernel interpolations: its own in Cartesian geometry.
  static double pair_mass(double m, double) { return m; }
  /// Volume of neighbour j in the velocity gradient of particle i, as a per-neighbour part
  /// (here m_j / rho_j) times a per-particle part (here 1), so the pair loop only multiplies.
  static double gradient_weight(double mj, double rho_j) { return mj / rho_j; }
  static double gradient_scale(double, double) { return 1.0; }
  /// Circumference factor of a particle and of a pair in the momentum equation: 1 here.
  static double ring(double) { return 1.0; }
  static double pair_ring(double, double) { return 1.0; }
};

/// Three-dimensional Cartesian: (x, y, z), z vertical.
struct ThreeD {
  static constexpr int dim = 3;
  static constexpr bool axisymmetric = false;
  static constexpr const char* name = "3D";
  static ThreeD for_smoothing_length(double) { return {}; }
  static double pair_mass(double m, double) { return m; }
  static double gradient_weight(double mj, double rho_j) { return mj / rho_j; }
  static double gradient_scale(double, double) { return 1.0; }
  static double ring(double) { return 1.0; }
  static double pair_ring(double, double) { return 1.0; }
};

/// 2D axisymmetric: particles are rings in the (r, z) half-plane, r = x >= 0, z = y vertical;
/// a particle's mass is that of its ring, m = rho0 2 pi r dr dz. Summation density is a planar
/// SPH sum with each ring's mass per unit circumference, m / (2 pi r), so it gives the true
/// density with no 1/r of the particle itself (the thesis's spike on the axis). The velocity
/// gradient uses the volumes m_j / (2 pi r_i rho_i), the hoop strain rate v_r / r is added. The
/// momentum equation is the divergence of 2 pi r sigma over the ring density eta = 2 pi r rho
/// in the symmetric SPH form with the ring masses, minus sigma_tt / (rho r) radially:
///   dv_i/dt = sum_j m_j (sigma_i/(2 pi r_i rho_i^2) + sigma_j/(2 pi r_j rho_j^2)) grad W - sigma_tt/(rho r) e_r,
/// whose pair terms are equal and opposite. (Planar masses in the momentum equation as well
/// made the pair forces unequal by r_i/r_j and a column at rest unstable near the axis.)
/// The out-of-plane stress component (index 2) is the hoop stress sigma_tt.
struct Axisymmetric {
  static constexpr int dim = 2;
  static constexpr bool axisymmetric = true;
  static constexpr const char* name = "axisymmetric";
  /// The radius in every 1/r of the model is at least this (m; h/4 in a simulation, below the
  /// lattice's first ring at dx/2, so a bed at rest never meets it). A ring that flows onto the
  /// axis keeps its mass while r -> 0: unregularised, its planar mass m/(2 pi r) and
  /// sigma/(2 pi r rho^2) grow without bound, and one such ring on the axis flung a neighbour
  /// out at 2.6 km/s.
  double axis_radius = 0.0;
  Axisymmetric() = default;
  explicit Axisymmetric(double axis_radius_m) : axis_radius(axis_radius_m) {}
  static Axisymmetric for_smoothing_length(double h) { return Axisymmetric(0.25 * h); }
  double radius(double r) const { return std::max(std::abs(r), axis_radius); }
  double pair_mass(double m, double r) const { return m / (2.0 * std::numbers::pi * radius(r)); }
  double ring(double r) const { return 2.0 * std::numbers::pi * radius(r); }
  /// Volumes m_j / (2 pi r_i rho_i): the velocity gradient that is the adjoint of the momentum
  /// equation's divergence, so stress power and kinetic energy balance (with the neighbour's
  /// own ring volume the two differ by r_j / r_i, which near the axis is far from 1).
  static double gradient_weight(double mj, double) { return mj; }
  double gradient_scale(double rho_i, double r_i) const { return 1.0 / (2.0 * std::numbers::pi * radius(r_i) * rho_i); }
  double pair_ring(double ri, double rj) const { return std::numbers::pi * (radius(ri) + radius(rj)); }
};

/// Index of the symmetric tensor component (a, b) in the 6-component storage
/// [xx, yy, zz, xy, yz, zx]; stress is always stored in full 3D form.
constexpr int sym_index(int a, int b) {
  if (a == b) return a;
  const int lo = a < b ? a : b, hi = a < b ? b : a;
  if (lo == 0 && hi == 1) return 3;
  if (lo == 1 && hi == 2) return 4;
  return 5;
}

}  // namespace gransph
