// Body-fitted wall layers for a silo. The container is a profile in the meridian plane (r, z)
// of a cylindrical silo, or in the (x, z) plane of a plane-strain one: floor, hopper, vertical
// wall. Wall layer k lies on the profile's offset at (k + 1/2) dx outside it, with particles
// spread evenly by arc length, so curved and inclined walls are smooth and the first layer is
// half a spacing from the surface everywhere. In 3D each profile point is revolved into a ring
// of round(arc / dx) particles about the axis. Every wall particle's mass is rho0 times the
// volume it stands for, so the wall's kernel sums see the density rho0.
//
// The material stays on the Cartesian lattice (silo.cpp). Laid instead on the meridian lattice
// revolved into rings, which fits the cylinder and the floor too, the closed 3D silo at rest
// grew faster than on the Cartesian lattice (doc/stability.md case 7), so it is not offered.
#include <cmath>
#include <numbers>
#include <vector>

#include "gransph/scene/silo.hpp"
#include "gransph/scene/wall_profile.hpp"

namespace gransph {

namespace {

/// The container's profile with the material on its left. Revolved scenes (3D cylinder,
/// axisymmetric) start on the axis; plane strain runs from the top of the left wall across the
/// floor to the top of the right one.
WallProfile container_profile(const SiloSettings& o, double hopper_height, bool revolved) {
  const double R = 0.5 * o.diameter, r0 = 0.5 * o.outlet_width, H = o.height;
  std::vector<Point2> right;  // from the axis outward and up
  right.push_back({0.0, 0.0});
  if (o.bottom == SiloBottom::Hopper) {
    right.push_back({r0, 0.0});
    right.push_back({R, hopper_height});
  } else {
    right.push_back({R, 0.0});
  }
  right.push_back({R, H});
  if (revolved) return WallProfile(right);
  std::vector<Point2> full;
  for (std::size_t j = right.size(); j-- > 1;) full.push_back({-right[j][0], right[j][1]});
  full.insert(full.end(), right.begin() + 1, right.end());
  return WallProfile(full);
}

/// The angles of a ring of radius r in the kept sector [0, span): n points at the middle of
/// their shares, n = round(span r / dx), at least one. The half-share offset keeps every point
/// off the mirror planes at the sector's edges.
std::vector<double> ring_angles(double r, double span, double dx) {
  const long n = std::max(1L, std::lround(span * r / dx));
  std::vector<double> a(static_cast<std::size_t>(n));
  for (long j = 0; j < n; ++j)
    a[static_cast<std::size_t>(j)] = (static_cast<double>(j) + 0.5) * span / static_cast<double>(n);
  return a;
}

}  // namespace

template <int D>
void lay_fitted_walls(Scene<D>& scene, const Settings& s, const SiloLayout<D>& layout) {
  const auto& geo = layout.geometry;
  const double dx = s.spacing, rho0 = s.material.density;
  // Step for the wall normal (the distance's gradient): small, so the curvature of the wall adds
  // no error (the lattice build's quarter spacing tilts a cylinder's normals by 1e-4).
  const double probe = 1e-4 * dx;
  const bool revolved = D == 3 || layout.axisymmetric;
  // The kept sector of a 3D ring: the mirror planes x = 0 and/or y = 0 cut it to a half or quarter.
  double span = 2.0 * std::numbers::pi;
  if (layout.mirror_axes.size() == 2) span = 0.5 * std::numbers::pi;
  if (layout.mirror_axes.size() == 1) span = std::numbers::pi;
  auto& ps = scene.particles;
  std::int64_t id = static_cast<std::int64_t>(ps.size());
  auto add = [&](const std::array<double, D>& p, double m) {
    ps.push_back(id++, Kind::Wall, p, m, rho0, 0.0);
    const auto n = geo.inward_normal(p, probe);
    for (int d = 0; d < D; ++d) ps.n[d].back() = n[d];
    ++scene.n_wall;
  };
  const WallProfile profile = container_profile(s.silo, geo.hopper_height(), revolved);
  const int layers = static_cast<int>(std::lround(layout.wall_depth / dx));
  for (int k = 0; k < layers; ++k) {
    for (const auto& q : profile.offset((k + 0.5) * dx).sample(dx)) {
      const double a = q.x[0], z = q.x[1], area = q.ds * dx;  // the point's share of the layer
      if constexpr (D == 3) {
        const auto angles = ring_angles(a, span, dx);
        const double m = rho0 * span * a * area / static_cast<double>(angles.size());
        for (double t : angles) add({a * std::cos(t), a * std::sin(t), z}, m);
      } else {
        add({a, z}, layout.axisymmetric ? rho0 * 2.0 * std::numbers::pi * a * area : rho0 * area);
      }
    }
  }
}

template void lay_fitted_walls<2>(Scene<2>&, const Settings&, const SiloLayout<2>&);
template void lay_fitted_walls<3>(Scene<3>&, const Settings&, const SiloLayout<3>&);

}  // namespace gransph
