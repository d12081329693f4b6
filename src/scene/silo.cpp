#include "gransph/scene/silo.hpp"

#include <algorithm>
#include <numbers>
#include <vector>

#include "gransph/scene/model.hpp"

namespace gransph {

template <int D>
SiloGeometry<D>::SiloGeometry(const SiloSettings& s, double spacing, double wall_depth, bool axisymmetric)
    : s_(s),
      axisymmetric_(axisymmetric),
      half_width_(0.5 * s.diameter),
      half_depth_(0.5 * s.depth),
      outlet_half_(0.5 * s.outlet_width),
      wall_depth_(wall_depth) {
  if (s.bottom != SiloBottom::Flat) {
    const double a = s.hopper_half_angle * std::numbers::pi / 180.0;
    tan_angle_ = std::tan(a);
    cos_angle_ = std::cos(a);
    hopper_height_ = s.hopper_height();
  }
  if (s.bottom == SiloBottom::Pyramid) {
    // The walls across y rise from the outlet's long edges to the box's y walls over the same height.
    tan_angle_y_ = (half_depth_ - 0.5 * s.outlet_length) / hopper_height_;
    cos_angle_y_ = 1.0 / std::sqrt(1.0 + tan_angle_y_ * tan_angle_y_);
  }
  // Far enough below the outlet that removal does not disturb the flow through it.
  removal_depth_ = s.removal_depth > 0.0 ? s.removal_depth : std::max(3.0 * wall_depth, 4.0 * spacing);
}

template <int D>
double SiloGeometry<D>::radial(const std::array<double, D>& p) const {
  if constexpr (D == 2) {
    return std::abs(p[0]);
  } else {
    if (s_.shape == SiloShape::Cylinder) return std::hypot(p[0], p[1]);
    // Box: distance measured along x, scaled so the y walls sit at the same "radius".
    return std::max(std::abs(p[0]), std::abs(p[1]) * half_width_ / half_depth_);
  }
}

template <int D>
double SiloGeometry<D>::distance(const std::array<double, D>& p) const {
  const double z = p[D - 1];
  double d = -z;  // the bottom plane z = 0
  if constexpr (D == 3) {
    if (s_.shape == SiloShape::Box) {
      d = std::max(d, std::abs(p[1]) - half_depth_);
      const double rx = std::abs(p[0]);
      d = std::max(d, rx - half_width_);
      if (s_.bottom != SiloBottom::Flat)  // wedge converging along x to the slot, or a pyramid's x walls
        d = std::max(d, (rx - outlet_half_ - z * tan_angle_) * cos_angle_);
      if (s_.bottom == SiloBottom::Pyramid)  // and its y walls
        d = std::max(d, (std::abs(p[1]) - 0.5 * s_.outlet_length - z * tan_angle_y_) * cos_angle_y_);
      return d;
    }
  }
  const double r = radial(p);
  d = std::max(d, r - half_width_);
  if (s_.bottom == SiloBottom::Hopper) d = std::max(d, (r - outlet_half_ - z * tan_angle_) * cos_angle_);
  return d;
}

template <int D>
double SiloGeometry<D>::outlet_footprint_distance(const std::array<double, D>& p) const {
  const double x = p[0] - s_.outlet_offset;
  const double ex = std::abs(x) - outlet_half_;
  if constexpr (D == 3) {
    if (s_.outlet == OutletShape::Circle) return std::hypot(x, p[1]) - outlet_half_;
    const double half_y = s_.outlet == OutletShape::Rectangle ? 0.5 * s_.outlet_length : half_depth_;
    return std::max(ex, std::abs(p[1]) - half_y);
  }
  return ex;
}

template <int D>
bool SiloGeometry<D>::in_outlet(const std::array<double, D>& p) const {
  return p[D - 1] < 0.0 && outlet_footprint_distance(p) < 0.0;
}

template <int D>
double SiloGeometry<D>::reach_depth(const std::array<double, D>& p) const {
  const double d = distance(p);
  if (is_gate(p)) return d;
  // The open column below the outlet, an intersection of convex sets: the largest of the
  // distances to each is a lower bound of the distance to it.
  const double x = p[0] - s_.outlet_offset;
  double e = std::max(p[D - 1], outlet_footprint_distance(p));
  if (s_.valve_opening > 0.0) e = std::max(e, outlet_half_ - s_.valve_opening - x);
  return std::min(d, e);
}

template <int D>
bool SiloGeometry<D>::in_opening(const std::array<double, D>& p) const {
  if (!in_outlet(p)) return false;
  if (s_.valve_opening <= 0.0) return true;
  // The plate slides in along -x: it covers the outlet up to the straight edge at
  // x = outlet_half - opening (relative to the outlet centre).
  return p[0] - s_.outlet_offset > outlet_half_ - s_.valve_opening;
}

template <int D>
double SiloGeometry<D>::open_area() const {
  const double r = outlet_half_;
  const double w = s_.valve_opening > 0.0 ? s_.valve_opening : 2.0 * r;
  if (D == 2 && !axisymmetric_) {
    return w;
  } else {
    if (D == 3 && s_.outlet == OutletShape::Slot) return w * s_.depth;
    if (D == 3 && s_.outlet == OutletShape::Rectangle) return w * s_.outlet_length;
    // Circular segment of the part of the circle with x > r - w.
    const double c = r - w;  // chord position
    const double theta = 2.0 * std::acos(std::clamp(c / r, -1.0, 1.0));
    return 0.5 * r * r * (theta - std::sin(theta));
  }
}

template <int D>
double SiloGeometry<D>::beverloo(double rho, double g) const {
  // Beverloo et al. (1961): W = C rho sqrt(g) (D - k d)^{5/2}, C = 0.58, k = 1.5. For a slot of
  // width w and length l (and per unit length in plane strain): W = C' rho sqrt(g) l (w - k d)^{3/2}
  // with C' = 1.03 (the slot form of the same law). A part-open circle uses the hydraulic
  // diameter 4A/P of the open segment.
  const double C = 0.58, k = 1.5, d = s_.grain_diameter;
  if (D == 3 && s_.outlet == OutletShape::Rectangle)  // Beverloo's own rule for other shapes: D = 4A/P
    return C * rho * std::sqrt(g) * std::pow(std::max(0.0, hydraulic_diameter() - k * d), 2.5);
  if ((D == 2 && !axisymmetric_) || s_.outlet == OutletShape::Slot) {
    const double w = s_.valve_opening > 0.0 ? s_.valve_opening : s_.outlet_width;
    const double l = D == 2 ? 1.0 : s_.depth;
    const double e = std::max(0.0, w - k * d);
    return 1.03 * rho * std::sqrt(g) * l * std::pow(e, 1.5);
  }
  double Dh = s_.outlet_width;
  if (s_.valve_opening > 0.0) {
    const double r = outlet_half_, c = r - s_.valve_opening;
    const double theta = 2.0 * std::acos(std::clamp(c / r, -1.0, 1.0));
    const double perimeter = r * theta + 2.0 * std::sqrt(std::max(0.0, r * r - c * c));
    Dh = 4.0 * open_area() / perimeter;
  }
  const double e = std::max(0.0, Dh - k * d);
  return C * rho * std::sqrt(g) * std::pow(e, 2.5);
}

template <int D>
double SiloGeometry<D>::hydraulic_diameter() const {
  if (D == 3 && s_.outlet == OutletShape::Rectangle) {
    const double w = s_.valve_opening > 0.0 ? s_.valve_opening : s_.outlet_width;
    return 2.0 * w * s_.outlet_length / (w + s_.outlet_length);  // 4A/P of the open rectangle
  }
  return s_.outlet_width;
}

template <int D>
double SiloGeometry<D>::beverloo_slot_form(double rho, double g) const {
  // W = C' rho sqrt(g) (L - k d) (B - k d)^{3/2}, B the open outlet's short side, L its long one.
  const double w = s_.valve_opening > 0.0 ? s_.valve_opening : s_.outlet_width;
  const double l = D == 3 && s_.outlet == OutletShape::Rectangle ? s_.outlet_length : D == 3 ? s_.depth : 1.0;
  const double lo = std::min(w, l), hi = std::max(w, l), k = 1.5, d = s_.grain_diameter;
  return 1.03 * rho * std::sqrt(g) * std::max(0.0, hi - k * d) * std::pow(std::max(0.0, lo - k * d), 1.5);
}

template <int D>
std::array<double, D> SiloGeometry<D>::inward_normal(const std::array<double, D>& p, double probe) const {
  std::array<double, D> n{};
  double nn = 0.0;
  for (int d = 0; d < D; ++d) {
    auto a = p, b = p;
    a[d] += probe;
    b[d] -= probe;
    n[d] = -(distance(a) - distance(b));
    nn += n[d] * n[d];
  }
  if (nn == 0.0) n[D - 1] = 1.0, nn = 1.0;
  for (int d = 0; d < D; ++d) n[d] /= std::sqrt(nn);
  return n;
}

namespace {

/// The material cut from a Cartesian lattice by the container's signed distance, and with
/// `walls` the wall shell cut from the same lattice; this rank's share of it.
template <int D>
void lay_lattice_silo(Scene<D>& scene, const Settings& s, const SiloLayout<D>& layout,
                      const std::array<double, D>& lo, const std::array<double, D>& hi, bool walls,
                      const SceneShare& share) {
  const double dx = s.spacing, depth = layout.wall_depth;
  const auto& geo = layout.geometry;
  const auto& o = s.silo;
  constexpr int up = D - 1;
  std::array<int, D> nlo{}, nhi{};
  for (int d = 0; d < D; ++d) {
    nlo[d] = static_cast<int>(std::floor(lo[d] / dx));
    nhi[d] = static_cast<int>(std::ceil(hi[d] / dx));
  }
  const double rho0 = s.material.density, mass = rho0 * std::pow(dx, D);
  const double k0 = s.material.poisson_ratio / (1.0 - s.material.poisson_ratio);
  const double probe = 0.25 * dx;  // step for the wall normal (gradient of the distance)
  auto& ps = scene.particles;
  std::int64_t id = 0;
  for_each_lattice_point<D>(nlo, nhi, dx, [&](const std::array<double, D>& p) {
    const double phi = geo.distance(p);
    bool kept = true;
    for (int a : layout.mirror_axes) kept = kept && p[a] > 0.0;
    // A ring's mass in the axisymmetric model: rho0 2 pi r dr dz.
    const double m = layout.axisymmetric ? mass * 2.0 * std::numbers::pi * p[0] : mass;
    if (!kept) {
    } else if (phi < 0.0 && p[up] < o.fill_height) {
      share.lay(id, scene.n_material, [&](std::int64_t k) {
        ps.push_back(k, Kind::Material, p, m, rho0, p[up]);
        if (s.geostatic) set_geostatic_stress(ps, ps.size() - 1, rho0, s.gravity, o.fill_height, k0);
      });
    } else if (walls && phi >= 0.0 && phi < depth) {
      // Wall shell, including the gate across the outlet (removed when it opens) and the
      // slide-valve plate over the part of the outlet that stays closed.
      share.lay(id, scene.n_wall, [&](std::int64_t k) {
        ps.push_back(k, Kind::Wall, p, m, rho0, 0.0);
        const auto n = geo.inward_normal(p, probe);
        for (int d = 0; d < D; ++d) ps.n[d].back() = n[d];
      });
    }
  });
}

}  // namespace

template <int D>
Scene<D> build_silo(const Settings& s, const SceneShare& share) {
  Scene<D> scene;
  const double dx = s.spacing;
  const int layers = s.effective_wall_layers();
  const double depth = layers * dx;
  // A 2D build of a 3D scene is its axisymmetric model; mirror planes keep only x_a > 0.
  const bool axisymmetric = D == 2 && s.dim == 3;
  const std::vector<int> mirrors = s.dim == 3 ? choose_model(s).mirror_axes : std::vector<int>{};
  const SiloGeometry<D> geo(s.silo, dx, depth, axisymmetric);
  const SiloLayout<D> layout{geo, axisymmetric, mirrors, depth};
  const auto& o = s.silo;
  constexpr int up = D - 1;
  // The container plus its wall shell.
  std::array<double, D> lo{}, hi{};
  lo[0] = -0.5 * o.diameter - depth;
  hi[0] = 0.5 * o.diameter + depth;
  if constexpr (D == 3) {
    const double half_y = o.shape == SiloShape::Box ? 0.5 * o.depth : 0.5 * o.diameter;
    lo[1] = -half_y - depth;
    hi[1] = half_y + depth;
  }
  lo[up] = -depth;
  hi[up] = o.height;
  if (o.build == SiloBuild::Fitted) {
    // The fitted walls and the packing next to them see the whole scene: all on rank 0.
    if (share.rank == 0) {
      lay_lattice_silo<D>(scene, s, layout, lo, hi, false, SceneShare{});
      lay_fitted_walls(scene, s, layout);
      pack_near_walls(scene, s, layout);
    }
  } else {
    lay_lattice_silo<D>(scene, s, layout, lo, hi, true, share);
  }
  for (int d = 0; d < D; ++d) {
    scene.lo[d] = lo[d] - depth;
    scene.hi[d] = hi[d] + depth;
  }
  scene.lo[up] = geo.removal_level() - 2.0 * depth;
  scene.hi[up] = o.height + 2.0 * depth;
  scene.fill_height = o.fill_height;
  scene.wall_depth = [geo](const std::array<double, D>& p) { return geo.reach_depth(p); };
  return scene;
}

template class SiloGeometry<2>;
template class SiloGeometry<3>;
template Scene<2> build_silo<2>(const Settings&, const SceneShare&);
template Scene<3> build_silo<3>(const Settings&, const SceneShare&);

}  // namespace gransph
