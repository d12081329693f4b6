#include "gransph/scene/rings.hpp"

#include <cmath>
#include <numbers>

#include "gransph/core/error.hpp"
#include "gransph/physics/kernels.hpp"

namespace gransph {

template <int D>
Scene<D> build_rings(const Settings& s, int rank) {
  Scene<D> scene;
  if constexpr (D != 2) {
    throw InputError("-scene_dim: the rings scene is plane strain (-scene_dim 2)");
  } else {
    const auto& g = s.rings;
    const double dx = s.spacing, rho0 = s.material.density;
    const double gap = g.gap > 0.0 ? g.gap : kernel_support_factor(s.kernel) * s.smoothing_length();
    const double speed = g.speed > 0.0 ? g.speed : 0.059 * std::sqrt(s.material.bulk_modulus() / rho0);
    const double centre = g.outer_radius + 0.5 * gap;
    const int circles = static_cast<int>(std::floor((g.outer_radius - g.inner_radius) / dx + 1e-9));
    std::int64_t id = 0;
    if (rank == 0)
      for (int side = -1; side <= 1; side += 2)
        for (int c = 0; c < circles; ++c) {
          // Circles at the centres of equal radial slices; each particle carries its arc's area.
          const double r = g.inner_radius + (c + 0.5) * dx;
          const int count = std::max(3, static_cast<int>(std::lround(2.0 * std::numbers::pi * r / dx)));
          const double area = 2.0 * std::numbers::pi * r * dx / count;
          for (int k = 0; k < count; ++k) {
            const double phi = 2.0 * std::numbers::pi * (k + 0.5 * (c % 2)) / count;
            std::array<double, 2> p = {side * centre + r * std::cos(phi), r * std::sin(phi)};
            scene.particles.push_back(id++, Kind::Material, p, rho0 * area, rho0, p[1]);
            scene.particles.v[0].back() = -side * speed;
            ++scene.n_material;
          }
        }
    // Room for the rings to bounce apart (or for fragments to fly) for several ring diameters.
    scene.lo = {-12.0 * g.outer_radius, -6.0 * g.outer_radius};
    scene.hi = {12.0 * g.outer_radius, 6.0 * g.outer_radius};
    scene.fill_height = g.outer_radius;
  }
  return scene;
}

template Scene<2> build_rings<2>(const Settings&, int);
template Scene<3> build_rings<3>(const Settings&, int);

}  // namespace gransph
