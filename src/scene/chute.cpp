#include "gransph/scene/chute.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "gransph/physics/materials/mu_i.hpp"
#include "gransph/physics/materials/viscoplastic_drucker_prager.hpp"

namespace gransph {

double SteadyChuteFlow::velocity(double z) const {
  const double below = std::max(shear_depth - std::clamp(z, 0.0, depth), 0.0);
  return coefficient * (std::pow(shear_depth, exponent) - std::pow(below, exponent));
}

double SteadyChuteFlow::mean_velocity() const {
  // (1/h) [ int_0^a C (a^n - (a - z)^n) dz + (h - a) C a^n ]
  const double an = std::pow(shear_depth, exponent);
  return coefficient * (an * shear_depth * exponent / (exponent + 1.0) + (depth - shear_depth) * an) / depth;
}

SteadyChuteFlow steady_chute_flow(const Settings& s) {
  SteadyChuteFlow f;
  if (!s.is_chute()) return f;
  const double theta = s.chute.angle * std::numbers::pi / 180.0, t = std::tan(theta);
  const double rho_g = s.material.density * s.gravity;
  f.depth = chute_period(s.chute.depth, s.spacing);  // the built layer: whole rows
  if (s.material.model == "mu_i") {
    const MuIMaterial law(s.material);
    if (!(t > law.mu_s && t < law.mu_2)) return f;
    f.law = "Bagnold, mu(I)";
    f.inertial_number = law.i0 * (t - law.mu_s) / (law.mu_2 - t);
    f.shear_depth = f.depth;
    f.exponent = 1.5;
    f.coefficient = 2.0 / 3.0 * f.inertial_number / law.d * std::sqrt(rho_g * std::cos(theta) / law.rho_s);
  } else if (s.material.model == "viscoplastic_drucker_prager") {
    const ViscoplasticDruckerPragerMaterial law(s.material);
    const double A = rho_g * (std::sqrt(3.0) * std::sin(theta) - law.c1 * std::cos(theta));
    if (!(A > 0.0) || !(law.c2 < A * f.depth)) return f;
    f.law = "Perzyna";
    f.shear_depth = f.depth - law.c2 / A;
    f.exponent = law.exponent + 1.0;
    f.coefficient = std::sqrt(3.0) * law.fluidity * std::pow(A / law.G, law.exponent) / f.exponent;
  } else {
    return f;
  }
  f.steady = true;
  return f;
}

template <int D>
Scene<D> build_chute(const Settings& s, int rank) {
  Scene<D> scene;
  const double dx = s.spacing;
  const int layers = s.effective_wall_layers();
  constexpr int up = D - 1;
  const auto period = scene_periodicity<D>(s);
  const double rho0 = s.material.density;
  const double mass = rho0 * std::pow(dx, D);
  const double k0 = s.material.poisson_ratio / (1.0 - s.material.poisson_ratio);
  // Lattice: whole spacings along each period, the floor's layers below z = 0, the layer above.
  std::array<int, D> nlo{}, nhi{};
  for (int d = 0; d < up; ++d) nhi[d] = static_cast<int>(std::lround(period.length[d] / dx));
  nlo[up] = -layers;
  const double depth = chute_period(s.chute.depth, dx);  // whole rows
  nhi[up] = static_cast<int>(std::lround(depth / dx));
  auto& ps = scene.particles;
  std::int64_t id = 0;
  if (rank == 0)
    for_each_lattice_point<D>(nlo, nhi, dx, [&](const std::array<double, D>& p) {
      if (p[up] > 0.0) {
        ps.push_back(id++, Kind::Material, p, mass, rho0, p[up]);
        if (s.geostatic) set_geostatic_stress(ps, ps.size() - 1, rho0, s.gravity_normal(), depth, k0);
        ++scene.n_material;
      } else {
        ps.push_back(id++, Kind::Wall, p, mass, rho0, 0.0);
        ps.n[up].back() = 1.0;
        ++scene.n_wall;
      }
    });
  // The box: one period along the slope (the images beyond its ends live in the grid's margin
  // cells), the floor below, and room above the layer for its surface to rise.
  for (int d = 0; d < up; ++d) scene.lo[d] = 0.0, scene.hi[d] = period.length[d];
  scene.lo[up] = -(layers + 2) * dx;
  scene.hi[up] = 2.0 * depth + 4.0 * layers * dx;
  scene.fill_height = depth;
  return scene;
}

template Scene<2> build_chute<2>(const Settings&, int);
template Scene<3> build_chute<3>(const Settings&, int);

}  // namespace gransph
