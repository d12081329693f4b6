#include "gransph/scene/scene_size.hpp"

#include <cmath>
#include <numbers>

#include "gransph/scene/model.hpp"

namespace gransph {

SceneSize estimate_scene_size(const Settings& s) {
  const double dx = s.spacing, pi = std::numbers::pi;
  const double layers = s.effective_wall_layers(), depth = layers * dx;
  SceneSize n;
  if (s.scene == "rings") {
    const auto& r = s.rings;
    n.material = 2.0 * pi * (r.outer_radius * r.outer_radius - r.inner_radius * r.inner_radius) / (dx * dx);
    return n;
  }
  if (s.is_chute()) {
    const auto& c = s.chute;
    const double area = chute_period(c.length, dx) * (s.dim == 3 ? chute_period(c.width, dx) : 1.0);
    n.material = area * c.depth / std::pow(dx, s.dim);
    n.wall = layers * area / std::pow(dx, s.dim - 1);
    return n;
  }
  if (s.scene == "column" && s.column.cylinder()) {
    const auto& c = s.column;
    const ModelChoice m = choose_model(s);
    if (m.model == Model::Axisymmetric) {
      n.material = c.radius * c.height / (dx * dx);
      n.wall = layers * c.domain_radius / dx;
    } else {
      n.material = pi * c.radius * c.radius * c.height / (dx * dx * dx) / m.symmetry_factor;
      n.wall = layers * pi * c.domain_radius * c.domain_radius / (dx * dx) / m.symmetry_factor;
    }
    return n;
  }
  if (s.scene == "column") {
    const auto& c = s.column;
    const double floor = c.right_wall ? c.length : c.domain_length, wall_h = c.height + 2.0 * depth;
    if (s.dim == 2) {
      n.material = c.length * c.height / (dx * dx);
      n.wall = layers * (floor + 2.0 * depth + wall_h * (c.right_wall ? 2.0 : 1.0)) / dx;
    } else {
      n.material = c.length * c.height * c.width / (dx * dx * dx);
      const double w = c.width + 2.0 * depth;
      n.wall = layers * ((floor + 2.0 * depth) * w + wall_h * w * (c.right_wall ? 2.0 : 1.0) +
                         2.0 * wall_h * (floor + 2.0 * depth)) / (dx * dx);
    }
    return n;
  }
  // A silo: the fill and the walls of the part that is simulated. A hopper (height h, up to the
  // fill) holds less than the full section over its height.
  const auto& g = s.silo;
  const double R = 0.5 * g.diameter, H = g.height + depth, fill = g.fill_height;
  const double r0 = 0.5 * g.outlet_width, tan_a = std::tan(g.hopper_half_angle * pi / 180.0);
  const double h = g.bottom == SiloBottom::Flat ? 0.0 : std::min(fill, (R - r0) / tan_a);
  const double top = r0 + h * tan_a;  // the hopper's half-width at its top (or at the fill)
  if (s.dim == 2) {
    n.material = (g.diameter * (fill - h) + h * (r0 + top)) / (dx * dx);
    n.wall = layers * (2.0 * H + g.diameter + 2.0 * depth) / dx;
    return n;
  }
  const ModelChoice m = choose_model(s);
  if (m.model == Model::Axisymmetric) {
    n.material = (R * (fill - h) + 0.5 * h * (r0 + top)) / (dx * dx);
    n.wall = layers * (H + R + depth) / dx;
    return n;
  }
  const bool box = g.shape == SiloShape::Box;
  const double section = box ? g.diameter * g.depth : pi * R * R;
  const double perimeter = box ? 2.0 * (g.diameter + g.depth) : 2.0 * pi * R;
  // The hopper's volume: a cone's frustum, a wedge (trapezium times the depth), a pyramid's frustum.
  double hopper = 0.0;
  if (h > 0.0 && !box) hopper = pi * h / 3.0 * (top * top + top * r0 + r0 * r0);
  if (h > 0.0 && box && g.bottom == SiloBottom::Hopper) hopper = h * (top + r0) * g.depth;
  if (h > 0.0 && box && g.bottom == SiloBottom::Pyramid) {
    const double b0 = 0.5 * g.outlet_length, btop = b0 + (0.5 * g.depth - b0) * (top - r0) / (R - r0);
    const double a_top = 4.0 * top * btop, a_out = 4.0 * r0 * b0;
    hopper = h / 3.0 * (a_top + a_out + std::sqrt(a_top * a_out));
  }
  n.material = (section * (fill - h) + hopper) / (dx * dx * dx) / m.symmetry_factor;
  n.wall = layers * (perimeter * H + section) / (dx * dx) / m.symmetry_factor;
  return n;
}

double build_bytes_per_particle(int dim) {
  // gid, kind, x, x_ref, v, n, mass, rho, six stresses, plastic strain, marker, level; doubled
  // for the arrays' growth while the builder appends.
  return 2.0 * (8 + 1 + 4 * dim * 8 + 2 * 8 + 6 * 8 + 2 * 8 + 1);
}

double run_bytes_per_particle(int dim) { return dim == 3 ? 600.0 : 400.0; }

}  // namespace gransph
