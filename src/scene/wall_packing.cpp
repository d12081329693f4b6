// Body-fitted material start: the material particles near a fitted wall are moved to an even
// distribution against it before the physics starts. Cut from the Cartesian lattice, the
// material next to a curved or inclined wall sits anywhere from 0 to dx inside it; each
// iteration here moves every particle of the band down the gradient of its kernel-weighted,
// volume-weighted neighbour count (a uniform background pressure, as body-fitted SPH packing
// does), with the fitted wall layers, the particles beyond the band and the images across
// mirror planes held fixed. Particles far from a wall or near the free surface stay on the
// lattice.
//
// Two choices matter for the stress the bed then carries (doc/silo.md, the frictionless
// cylinder): each neighbour counts by its volume m/rho0, as in the pair sums of the physics,
// so a wall particle with a larger share of its layer pushes harder; and the particles' mobility
// falls from 1 at two supports from the wall to 0 at three, so the packed band joins the
// lattice without a seam. Without either, the seam and the wall's uneven shares left stresses
// 7-15% off the weight at single particles. More iterations are not better: past about 100 the
// band drifts from the lattice into a disordered packing, and the stress noise grows again.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <unordered_map>
#include <vector>

#include "gransph/scene/silo.hpp"

namespace gransph {

namespace {

template <int D>
struct PackingGrid {
  double size;
  std::unordered_map<std::int64_t, std::vector<std::uint32_t>> cells;
  std::array<std::int64_t, D> cell_of(const std::array<double, D>& p) const {
    std::array<std::int64_t, D> c;
    for (int d = 0; d < D; ++d) c[d] = static_cast<std::int64_t>(std::floor(p[d] / size));
    return c;
  }
  static std::int64_t key(const std::array<std::int64_t, D>& c) {
    std::int64_t k = 0;
    for (int d = 0; d < D; ++d) k = k * 2097152 + (c[d] + 1048576);
    return k;
  }
};

}  // namespace

template <int D>
PackingReport pack_near_walls(Scene<D>& scene, const Settings& s, const SiloLayout<D>& layout) {
  PackingReport report;
  const long iterations = s.silo.packing_iterations;
  auto& ps = scene.particles;
  const auto& geo = layout.geometry;
  const double dx = s.spacing, h = s.smoothing_length(), support = 2.0 * h;
  const double mobile = 2.0 * support, band = 3.0 * support;  // fully mobile within `mobile`, held beyond `band`
  const double top = s.silo.fill_height - support;  // and below the free surface's support
  constexpr int up = D - 1;
  auto position = [&](std::size_t i) {
    std::array<double, D> p;
    for (int d = 0; d < D; ++d) p[d] = ps.x[d][i];
    return p;
  };
  std::vector<std::uint32_t> moved;
  for (std::size_t i = 0; i < ps.size(); ++i) {
    if (ps.kind[i] != Kind::Material) continue;
    const auto p = position(i);
    if (geo.distance(p) > -band && p[up] < top) moved.push_back(static_cast<std::uint32_t>(i));
  }
  report.moved = static_cast<long>(moved.size());
  if (iterations <= 0 || moved.empty()) return report;
  std::vector<double> mobility(moved.size());
  for (std::size_t k = 0; k < moved.size(); ++k)
    mobility[k] = std::clamp((band + geo.distance(position(moved[k]))) / (band - mobile), 0.0, 1.0);
  // The points the packing sees: every particle, then the images across the mirror planes of
  // those within a support of them (both planes' corner images too).
  std::vector<std::array<double, D>> pts(ps.size());
  for (std::size_t i = 0; i < ps.size(); ++i) pts[i] = position(i);
  std::vector<std::uint32_t> source;  // particle of each image
  std::vector<int> flips;             // bit a: mirrored across x_a = 0
  const auto& mirrors = layout.mirror_axes;
  for (std::size_t i = 0; i < ps.size(); ++i)
    for (int mask = 1; mask < (1 << mirrors.size()); ++mask) {
      bool near = true;
      for (std::size_t b = 0; b < mirrors.size(); ++b)
        if (mask & (1 << b)) near = near && pts[i][mirrors[b]] < support;
      if (near) source.push_back(static_cast<std::uint32_t>(i)), flips.push_back(mask);
    }
  const std::size_t n_real = ps.size();
  pts.resize(n_real + source.size());
  // Each point's volume in units of a lattice particle's: m / (rho0 dx^D), over 2 pi r for a ring.
  const double unit = s.material.density * std::pow(dx, D);
  std::vector<double> volume(pts.size());
  for (std::size_t i = 0; i < n_real; ++i)
    volume[i] = ps.mass[i] / (unit * (layout.axisymmetric ? 2.0 * std::numbers::pi * ps.x[0][i] : 1.0));
  for (std::size_t k = 0; k < source.size(); ++k) volume[n_real + k] = volume[source[k]];
  auto place_images = [&] {
    for (std::size_t k = 0; k < source.size(); ++k) {
      auto p = pts[source[k]];
      for (std::size_t b = 0; b < mirrors.size(); ++b)
        if (flips[k] & (1 << b)) p[mirrors[b]] = -p[mirrors[b]];
      pts[n_real + k] = p;
    }
  };
  PackingGrid<D> grid{support, {}};
  std::vector<std::array<double, D>> step(moved.size());
  const double max_step = 0.1 * dx, keep_inside = -0.25 * dx;
  for (long it = 0; it < iterations; ++it) {
    place_images();
    grid.cells.clear();
    for (std::size_t j = 0; j < pts.size(); ++j) grid.cells[PackingGrid<D>::key(grid.cell_of(pts[j]))].push_back(j);
    double largest = 0.0;
    for (std::size_t k = 0; k < moved.size(); ++k) {
      const std::uint32_t i = moved[k];
      const auto& xi = pts[i];
      const auto c = grid.cell_of(xi);
      // sum_j V_j (x_ij / h) (1 - q/2)^3, the Wendland C2 gradient's shape, over the weight sum:
      // zero for an even neighbourhood, pointing away from where the neighbours crowd.
      std::array<double, D> g{};
      double weight = 0.0;
      std::array<std::int64_t, D> o;
      for (int d = 0; d < D; ++d) o[d] = -1;
      while (true) {
        std::array<std::int64_t, D> cc;
        for (int d = 0; d < D; ++d) cc[d] = c[d] + o[d];
        const auto found = grid.cells.find(PackingGrid<D>::key(cc));
        if (found != grid.cells.end())
          for (const std::uint32_t j : found->second) {
            if (j == i) continue;
            double r2 = 0.0, xij[D];
            for (int d = 0; d < D; ++d) xij[d] = xi[d] - pts[j][d], r2 += xij[d] * xij[d];
            if (r2 >= support * support) continue;
            const double q = std::sqrt(r2) / h, w = (1.0 - 0.5 * q) * (1.0 - 0.5 * q) * (1.0 - 0.5 * q);
            for (int d = 0; d < D; ++d) g[d] += volume[j] * xij[d] / h * w;
            weight += volume[j] * w;
          }
        int d = 0;
        while (d < D && ++o[d] > 1) o[d] = -1, ++d;
        if (d == D) break;
      }
      double len = 0.0;
      for (int d = 0; d < D; ++d) step[k][d] = weight > 0.0 ? 0.5 * h * g[d] / weight : 0.0, len += step[k][d] * step[k][d];
      len = std::sqrt(len);
      const double scale = mobility[k] * (len > max_step ? max_step / len : 1.0);
      for (int d = 0; d < D; ++d) step[k][d] *= scale;
      largest = std::max(largest, scale * len);
    }
    // Jacobi update: every particle of the band moves on the same configuration.
    for (std::size_t k = 0; k < moved.size(); ++k) {
      auto& p = pts[moved[k]];
      for (int d = 0; d < D; ++d) p[d] += step[k][d];
      const double phi = geo.distance(p);
      if (phi > keep_inside) {  // never into the wall layers
        const auto n = geo.inward_normal(p, 1e-4 * dx);
        for (int d = 0; d < D; ++d) p[d] += (phi - keep_inside) * n[d];
      }
      for (int a : mirrors) p[a] = std::max(p[a], 0.25 * dx);
    }
    report.iterations = it + 1;
    report.last_step = largest / dx;
  }
  // The moved particles keep their mass (a ring's follows its radius), take their new height as
  // marker and, with a geostatic start, the stress of their new depth.
  const double rho0 = s.material.density;
  const double k0 = s.material.poisson_ratio / (1.0 - s.material.poisson_ratio);
  for (const std::uint32_t i : moved) {
    const auto& p = pts[i];
    for (int d = 0; d < D; ++d) ps.x[d][i] = p[d], ps.x_ref[d][i] = static_cast<float>(p[d]);
    ps.marker[i] = p[up];
    if (layout.axisymmetric) ps.mass[i] = rho0 * std::pow(dx, D) * 2.0 * std::numbers::pi * p[0];
    if (s.geostatic) set_geostatic_stress(ps, i, rho0, s.gravity, s.silo.fill_height, k0);
  }
  return report;
}

template PackingReport pack_near_walls<2>(Scene<2>&, const Settings&, const SiloLayout<2>&);
template PackingReport pack_near_walls<3>(Scene<3>&, const Settings&, const SiloLayout<3>&);

}  // namespace gransph
