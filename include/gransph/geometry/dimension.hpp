#pragma once
// The dimension/geometry policy the engine is templated on. Each policy names its spatial
// dimension; the physics asks it for geometric terms, so plane strain, 3D and (later) the
// axisymmetric form share one code path.
#include <array>

namespace gransph {

/// Plane strain: particles in the (x, y) plane, y vertical; the out-of-plane strain is zero
/// but the out-of-plane stress sigma_zz is carried.
struct PlaneStrain {
  static constexpr int dim = 2;
  static constexpr const char* name = "plane strain";
};

/// Three-dimensional Cartesian: (x, y, z), z vertical.
struct ThreeD {
  static constexpr int dim = 3;
  static constexpr const char* name = "3D";
};

template <int D>
using Vec = std::array<double, D>;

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
