#pragma once
// Silo scenes. SiloGeometry answers "where is the container wall, where is the outlet" for a
// point; the builder fills the interior on a lattice and lays wall particles in the shell
// outside it; the driver asks the geometry which wall particles form the gate to remove when
// the outlet opens, and at which level discharged material leaves the simulation.
#include <array>
#include <cmath>
#include <numbers>
#include <vector>

#include "gransph/core/settings.hpp"
#include "gransph/scene/scene.hpp"

namespace gransph {

template <int D>
class SiloGeometry {
 public:
  /// `axisymmetric`: a 2D geometry that stands for the rotationally symmetric 3D silo (areas
  /// and the Beverloo law are those of the 3D silo, x is the radius).
  SiloGeometry(const SiloSettings& s, double spacing, double wall_depth, bool axisymmetric = false);

  /// Approximate signed distance to the container surface: < 0 inside, > 0 outside. The
  /// outlet is not a hole here (see in_outlet).
  double distance(const std::array<double, D>& p) const;
  /// Farther outside the container than its wall shell is thick: where material can only
  /// have come through the outlet.
  bool beyond_walls(const std::array<double, D>& p) const { return distance(p) > wall_depth_; }
  /// Horizontal signed distance to the outlet's footprint (< 0 over it; a lower bound of the
  /// distance where the footprint is a rectangle, exact for a circle).
  double outlet_footprint_distance(const std::array<double, D>& p) const;
  /// Below the outlet level and over the outlet footprint.
  bool in_outlet(const std::array<double, D>& p) const;
  /// Over the part of the outlet the slide valve leaves open.
  bool in_opening(const std::array<double, D>& p) const;
  /// A lower bound of the distance from p to wherever material can be: the container or,
  /// once the outlet is open, the column below its open part (for a gate wall the container
  /// alone: the gate goes when the outlet opens). It changes by no more than p moves, so a wall
  /// particle this deep lies at least this far, less a material particle's own overshoot past
  /// the surface, from every material particle (refined walls are trimmed by it).
  double reach_depth(const std::array<double, D>& p) const;
  /// A wall particle here is part of the gate that closes the outlet until it opens.
  bool is_gate(const std::array<double, D>& p) const { return p[D - 1] < 0.0 && in_opening(p); }
  /// Material below this height has left the silo and is removed.
  double removal_level() const { return -removal_depth_; }
  /// Outlet area (m^2; m per unit depth in plane strain) actually open.
  double open_area() const;
  /// Beverloo mass flow rate (kg/s; kg/s per m in plane strain) for bulk density rho; for a
  /// rectangular outlet the circular form on its hydraulic diameter.
  double beverloo(double rho, double gravity) const;
  /// A rectangular outlet's hydraulic diameter 4A/P (of its open part); else the outlet width.
  double hydraulic_diameter() const;
  /// The slot form on the open outlet's sides, (L - k d)(B - k d)^{3/2}: a rectangle's second
  /// estimate (kg/s).
  double beverloo_slot_form(double rho, double gravity) const;
  /// Height of the hopper (0 for a flat bottom).
  double hopper_height() const { return hopper_height_; }
  /// Unit normal of the wall at p, into the material (the distance's gradient by central
  /// differences of step `probe`).
  std::array<double, D> inward_normal(const std::array<double, D>& p, double probe) const;

  /// Slopes tan(alpha) of the hopper walls across x (cone, wedge, pyramid) and across y (pyramid).
  double hopper_tan_x() const { return tan_angle_; }
  double hopper_tan_y() const { return tan_angle_y_; }
  /// Half-angle from the vertical of a pyramid's walls across y (degrees; 0 otherwise).
  double hopper_half_angle_y() const { return std::atan(tan_angle_y_) * 180.0 / std::numbers::pi; }

 private:
  /// Horizontal distance from the silo axis (cylinder), or the box-norm distance.
  double radial(const std::array<double, D>& p) const;
  SiloSettings s_;
  bool axisymmetric_ = false;
  double half_width_, half_depth_, outlet_half_, tan_angle_ = 0.0, cos_angle_ = 1.0, hopper_height_ = 0.0;
  double tan_angle_y_ = 0.0, cos_angle_y_ = 1.0;  // a pyramid's walls across y
  double removal_depth_;
  double wall_depth_;
};

/// Build the filled silo, laid as -silo_build asks: each rank its share of the particles
/// (SceneShare; the fitted build all on rank 0), the same box on every rank.
template <int D>
Scene<D> build_silo(const Settings& s, const SceneShare& share);

/// The whole silo on rank 0 (the other ranks: no particles, the same box).
template <int D>
Scene<D> build_silo(const Settings& s, int rank) {
  return build_silo<D>(s, SceneShare{rank, 1});
}

/// What a silo layout needs to know besides the settings.
template <int D>
struct SiloLayout {
  const SiloGeometry<D>& geometry;
  bool axisymmetric;             // a 2D build standing for the 3D silo: x is the radius
  std::vector<int> mirror_axes;  // 3D symmetric models keep only x_a > 0
  double wall_depth;             // thickness of the wall shell (m)
};

/// Body-fitted wall layers (silo_fitted.cpp) on offsets of the container's profile, appended to
/// scene.particles.
template <int D>
void lay_fitted_walls(Scene<D>& scene, const Settings& s, const SiloLayout<D>& layout);

/// What the packing of the material near a fitted wall did.
struct PackingReport {
  long moved = 0;          // material particles in the band next to the walls
  long iterations = 0;
  double last_step = 0.0;  // largest move of the last iteration, in spacings
};

/// Body-fitted material start (wall_packing.cpp): -silo_packing_iterations iterations moving the
/// material within three supports of a fitted wall to an even distribution against it (the
/// whole step within two supports, a share falling to none at three).
template <int D>
PackingReport pack_near_walls(Scene<D>& scene, const Settings& s, const SiloLayout<D>& layout);

}  // namespace gransph
