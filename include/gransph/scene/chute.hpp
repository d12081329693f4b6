#pragma once
// Chute scene: a layer of material of uniform thickness on an inclined floor, periodic along the
// slope (x) and, in 3D, across it (y). Built in the slope's frame (x down the slope, the vertical
// axis normal to the floor), so the floor is flat and gravity is tilted (Settings::
// gravity_normal, gravity_along_slope). The steady uniform flow of an infinite layer in closed
// form: the Bagnold profile of mu(I), and the viscoplastic law's (doc/chute.md).
#include <cmath>

#include "gransph/core/settings.hpp"
#include "gransph/neighbours/periodic_images.hpp"
#include "gransph/scene/scene.hpp"

namespace gransph {

/// The steady uniform flow of a layer of depth h down a slope at angle theta, in closed form,
/// for the two rate-dependent laws (a rate-independent cone has none: it stays or accelerates).
/// In steady flow the shear stress is rho0 g sin(theta) (h - z) and the pressure rho0 g cos(theta)
/// (h - z) at every depth; each law turns that into a shear rate, whose integral is the profile
///   u(z) = C [a^n - max(a - z, 0)^n]   (a plug of thickness h - a above z = a, if any).
/// - mu(I) (Jop, Forterre & Pouliquen 2006; GDR MiDi 2004): mu(I) = tan(theta) fixes
///   I = I_0 (tan theta - mu_s) / (mu_2 - tan theta) at every depth, the shear rate is
///   I sqrt(p / rho_s) / d, and the profile is Bagnold's: n = 3/2, a = h,
///   C = (2/3) (I/d) sqrt(rho0 g cos(theta) / rho_s).
/// - Elastic-viscoplastic Drucker-Prager (Perzyna, q = sqrt(3) tau, yield c1 p + c2): the steady
///   overstress u = (q - y)/G = (A (h - z) - c2)/G with A = rho0 g (sqrt(3) sin(theta) - c1
///   cos(theta)) gives the shear rate sqrt(3) gamma u^N: n = N + 1, a = h - c2/A,
///   C = sqrt(3) gamma (A/G)^N / (N + 1).
/// `steady` is false for other laws, or where the slope is too gentle to flow (tan(theta) <= mu_s,
/// sqrt(3) tan(theta) <= c1, or a plug as deep as the layer) or, for mu(I), too steep
/// (tan(theta) >= mu_2: the layer accelerates without bound).
struct SteadyChuteFlow {
  bool steady = false;
  const char* law = "";        // "Bagnold, mu(I)" or "Perzyna"
  double depth = 0.0;          // h (m)
  double shear_depth = 0.0;    // a: the sheared part, from the floor up (m)
  double exponent = 0.0;       // n
  double coefficient = 0.0;    // C (m^(1-n)/s)
  double inertial_number = 0.0;  // mu(I): I throughout the layer
  double velocity(double z) const;  // m/s at height z above the floor
  double mean_velocity() const;     // depth average
  double surface_velocity() const { return velocity(depth); }
};
SteadyChuteFlow steady_chute_flow(const Settings& s);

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
