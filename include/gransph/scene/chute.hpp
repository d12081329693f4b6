#pragma once
// Chute scene: a layer of material of uniform thickness on an inclined floor, periodic along the
// slope (x) and, in 3D, across it (y). Built in the slope's frame (x down the slope, the vertical
// axis normal to the floor), so the floor is flat and gravity is tilted (Settings::
// gravity_normal, gravity_along_slope). The steady uniform flow of an infinite layer: the
// Bagnold profile of mu(I) (doc/chute.md).
#include <cmath>

#include "gransph/core/settings.hpp"
#include "gransph/neighbours/periodic_images.hpp"
#include "gransph/scene/scene.hpp"

namespace gransph {

/// The steady uniform flow of a mu(I) layer of depth h down a slope at angle theta (Jop,
/// Forterre & Pouliquen 2006; GDR MiDi 2004): mu(I) = tan(theta) fixes I through the whole depth,
///   I = I_0 (tan theta - mu_s) / (mu_2 - tan theta),
/// and with p = rho0 g cos(theta) (h - z) the shear rate I sqrt(p / rho_s) / d integrates to the
/// Bagnold profile u(z) = (2/3) (I/d) sqrt(rho0 g cos(theta) / rho_s) [h^1.5 - (h - z)^1.5].
/// `steady` is false where the law is not mu(I) or tan(theta) is outside (mu_s, mu_2) (no
/// steady flow: the layer stays or accelerates without bound).
struct BagnoldFlow {
  bool steady = false;
  double inertial_number = 0.0;
  double depth = 0.0;
  double coefficient = 0.0;  // (2/3) (I/d) sqrt(rho0 g cos(theta) / rho_s), 1/(m^0.5 s)
  double velocity(double z) const;  // m/s at height z above the floor
  double mean_velocity() const { return 0.6 * coefficient * depth * std::sqrt(depth); }  // depth average
  double surface_velocity() const { return velocity(depth); }
};
BagnoldFlow bagnold_flow(const Settings& s);

/// Build the chute on rank 0 (other ranks get an empty particle set and the same box).
template <int D>
Scene<D> build_chute(const Settings& s, int rank);

/// The periods of the scene: a chute's along x (and y in 3D), none for other scenes.
template <int D>
Periodicity<D> scene_periodicity(const Settings& s) {
  Periodicity<D> p;
  if (!s.is_chute()) return p;
  p.length[0] = chute_period(s.chute.length, s.spacing);
  if constexpr (D == 3) p.length[1] = chute_period(s.chute.width, s.spacing);
  return p;
}

}  // namespace gransph
