#pragma once
// Refinement by zones (doc/adaptive.md): where a particle should be finer than it is, and the
// pattern in which it splits. Nested zones about a centre; inside zone k (k = 1 .. levels) the
// spacing is dx 2^-k. A particle splits into 2^D daughters at a quarter of its spacing from its
// centre, one in each quadrant (octant in 3D) of its cell, so a lattice splits into the lattice
// of half its spacing. Material daughters are laid out along the coordinate axes, wall daughters
// along the wall's normal and tangents (they stay on the layers parallel to the wall).
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <vector>

#include "gransph/core/settings.hpp"
#include "gransph/particles/particle_set.hpp"

namespace gransph {

template <int D>
class RefinementZones {
 public:
  RefinementZones() = default;
  /// The zones of `s` (none when s.refine gives no radii). A silo's zones default to its
  /// outlet's centre; a slot outlet in 3D is refined along its whole length (y is not measured).
  explicit RefinementZones(const Settings& s) {
    const auto& z = s.refine;
    const bool by_outlet = !z.radii_outlet.empty();
    for (double r : by_outlet ? z.radii_outlet : z.radii)
      radius2_.push_back(by_outlet ? r * s.silo.outlet_width * r * s.silo.outlet_width : r * r);
    // The smoothing length eases from one level's to the next over a band inside each zone's
    // edge, `band` supports of the coarser level wide (doc/adaptive.md: a step in h between
    // neighbours unbalances the pair sums of a stressed bed).
    const double support = kernel_support_factor(s.kernel) * s.smoothing_length();
    for (int k = 0; k < static_cast<int>(radius2_.size()); ++k) band_.push_back(z.band * support * std::ldexp(1.0, -k));
    counted_.fill(true);
    centre_.fill(0.0);
    if (!z.centre.empty()) {
      for (int d = 0; d < D && d < static_cast<int>(z.centre.size()); ++d) centre_[d] = z.centre[d];
    } else if (s.scene == "silo") {
      centre_[0] = s.silo.outlet_offset;
      if (D == 3 && s.silo.outlet == OutletShape::Slot) counted_[1] = false;
    }
  }
  int levels() const { return static_cast<int>(radius2_.size()); }
  /// Whether the zones are symmetric about the plane x_axis = 0 (a mirror plane of the model
  /// must be one of theirs, or a particle and its mirror image would differ in smoothing length).
  bool symmetric_about(int axis) const { return !counted_[axis] || centre_[axis] == 0.0; }
  bool active() const { return !radius2_.empty(); }

  /// The level a particle at p should have: the number of zones it lies in.
  int target_level(const std::array<double, D>& p) const {
    double r2 = 0.0;
    for (int d = 0; d < D; ++d)
      if (counted_[d]) r2 += (p[d] - centre_[d]) * (p[d] - centre_[d]);
    int level = 0;
    while (level < levels() && r2 < radius2_[level]) ++level;
    return level;
  }

  /// The smoothing-length scale h / h0 at p: 2^-k well inside zone k, easing linearly from
  /// 2^-(k-1) at the zone's edge to 2^-k a band's width inside it.
  double scale_at(const std::array<double, D>& p) const { return scale_at_radius2(radius2(p)); }

  /// The largest smoothing-length scale of any particle that can pair with one of scale `s` at
  /// p. A particle of scale at most c = 2^-k reaches `support` (c + s)/2 (the pair's mean),
  /// having moved at most its skin, skin_of(c) support c, since its scale was set at its
  /// reference position; scales only grow outward, so that position's scale is at most the
  /// one a reach farther out from the centre. `support`: the bulk's kernel support.
  template <class SkinOf>
  double largest_scale_reaching(const std::array<double, D>& p, double s, double support, SkinOf&& skin_of) const {
    const double r = std::sqrt(radius2(p));
    double largest = 0.0;
    for (int k = 0; k <= levels(); ++k) {
      const double c = std::ldexp(1.0, -k), reach = support * (0.5 * (c + s) + skin_of(c) * c);
      largest = std::max(largest, std::min(c, scale_at_radius2((r + reach) * (r + reach))));
    }
    return largest;
  }

 private:
  double radius2(const std::array<double, D>& p) const {
    double r2 = 0.0;
    for (int d = 0; d < D; ++d)
      if (counted_[d]) r2 += (p[d] - centre_[d]) * (p[d] - centre_[d]);
    return r2;
  }
  double scale_at_radius2(double r2) const {
    double s = 1.0;
    for (int k = 0; k < levels() && r2 < radius2_[k]; ++k) {
      const double depth = std::sqrt(radius2_[k]) - std::sqrt(r2);
      const double t = band_[k] > 0.0 ? std::min(1.0, depth / band_[k]) : 1.0;
      s = std::ldexp(1.0 - 0.5 * t, -k);
    }
    return s;
  }

  std::vector<double> radius2_;  // squared radius of each zone, outermost first
  std::vector<double> band_;     // width of each zone's band of easing smoothing length (m)
  std::array<double, D> centre_{};
  std::array<bool, D> counted_{};
};

/// Smoothing-length scale of a particle at `level`: h = h0 2^-level.
inline double level_scale(std::uint8_t level) { return std::ldexp(1.0, -static_cast<int>(level)); }

/// The 2^D offsets at which a particle of spacing a splits: a/4 (+-e_0 +- e_1 [+- e_2]) for the
/// orthonormal frame e. Daughter k takes the sign - or + on axis b as bit b of k is 0 or 1.
template <int D>
std::array<std::array<double, D>, (1 << D)> daughter_offsets(double a, const std::array<std::array<double, D>, D>& e) {
  std::array<std::array<double, D>, (1 << D)> out{};
  const double q = 0.25 * a;
  for (int k = 0; k < (1 << D); ++k)
    for (int b = 0; b < D; ++b) {
      const double sign = (k >> b) & 1 ? 1.0 : -1.0;
      for (int d = 0; d < D; ++d) out[k][d] += sign * q * e[b][d];
    }
  return out;
}

/// The coordinate axes.
template <int D>
std::array<std::array<double, D>, D> axis_frame() {
  std::array<std::array<double, D>, D> e{};
  for (int d = 0; d < D; ++d) e[d][d] = 1.0;
  return e;
}

/// A frame whose first axis is the unit normal n (a wall's), the others tangent to the wall. A
/// normal along a coordinate axis gives the coordinate axes (in another order, with signs), so a
/// lattice wall splits as the lattice does.
template <int D>
std::array<std::array<double, D>, D> normal_frame(const std::array<double, D>& n) {
  double nn = 0.0;
  for (int d = 0; d < D; ++d) nn += n[d] * n[d];
  if (!(nn > 0.0)) return axis_frame<D>();
  std::array<std::array<double, D>, D> e{};
  for (int d = 0; d < D; ++d) e[0][d] = n[d] / std::sqrt(nn);
  if constexpr (D == 2) {
    e[1] = {-e[0][1], e[0][0]};
  } else {
    // The coordinate axis least aligned with n, made orthogonal to it; the third by a cross product.
    int least = 0;
    for (int d = 1; d < 3; ++d)
      if (std::abs(e[0][d]) < std::abs(e[0][least])) least = d;
    std::array<double, 3> t{};
    t[least] = 1.0;
    const double tn = e[0][least];
    double tt = 0.0;
    for (int d = 0; d < 3; ++d) t[d] -= tn * e[0][d], tt += t[d] * t[d];
    for (int d = 0; d < 3; ++d) e[1][d] = t[d] / std::sqrt(tt);
    e[2] = {e[0][1] * e[1][2] - e[0][2] * e[1][1], e[0][2] * e[1][0] - e[0][0] * e[1][2],
            e[0][0] * e[1][1] - e[0][1] * e[1][0]};
  }
  return e;
}

/// Split particle i of `ps` (owned, at level l) into 2^D daughters of level l + 1: daughter 0
/// takes slot i, the others are appended with the ids `new_ids`. Each daughter is a copy of the
/// parent (velocity, stress, density, plastic strain, normal) at its offset (daughter_offsets):
/// material along the coordinate axes with its volume's side as spacing, walls along their
/// normal's frame with their layers' spacing dx 2^-l (`dx`: the level-0 spacing). Masses are
/// equal shares, 2^-D each (exact, so mass and linear momentum are kept to the last bit); in the
/// axisymmetric model rings in proportion to their radii, which keeps each daughter's section and
/// density the parent's (mass then kept to round-off). Daughters stay on the model's side of the
/// mirror planes `mirror_axes` (reflected; in the axisymmetric model at least a/8 off the axis).
/// A material daughter's marker (an initial height) is its parent's plus its vertical offset.
template <int D, bool axisymmetric>
void split_particle(ParticleSet<D>& ps, std::size_t i, double dx, const std::vector<int>& mirror_axes,
                    const std::array<std::int64_t, (1 << D) - 1>& new_ids) {
  constexpr int kids = 1 << D;
  const bool wall = ps.kind[i] == Kind::Wall;
  double a = dx * level_scale(ps.level[i]);
  if (!wall) {
    const double volume = ps.mass[i] / ps.rho[i];
    if constexpr (axisymmetric)
      a = std::sqrt(volume / (2.0 * std::numbers::pi * std::max(std::abs(ps.x[0][i]), 0.5 * a)));
    else if constexpr (D == 3)
      a = std::cbrt(volume);
    else
      a = std::sqrt(volume);  // plane strain: the volume per unit depth
  }
  std::array<double, D> normal;
  for (int d = 0; d < D; ++d) normal[d] = ps.n[d][i];
  const auto offsets = daughter_offsets<D>(a, wall ? normal_frame<D>(normal) : axis_frame<D>());
  std::array<std::array<double, D>, kids> pos;
  for (int k = 0; k < kids; ++k) {
    for (int d = 0; d < D; ++d) pos[k][d] = ps.x[d][i] + offsets[k][d];
    for (int ax : mirror_axes) pos[k][ax] = std::abs(pos[k][ax]);
    if constexpr (axisymmetric) pos[k][0] = std::max(pos[k][0], 0.125 * a);
  }
  std::array<double, kids> mass;
  const double m = ps.mass[i];
  if constexpr (axisymmetric) {
    double sum_r = 0.0;
    for (int k = 0; k < kids; ++k) sum_r += pos[k][0];
    double given = 0.0;
    for (int k = 0; k + 1 < kids; ++k) mass[k] = m * pos[k][0] / sum_r, given += mass[k];
    mass[kids - 1] = m - given;
  } else {
    mass.fill(m / kids);
  }
  const double marker = ps.marker[i];
  const auto level = static_cast<std::uint8_t>(ps.level[i] + 1);
  std::array<std::size_t, kids> slot;
  slot[0] = i;
  for (int k = 1; k < kids; ++k) {
    slot[k] = ps.size();
    ps.push_back_from(ps, i);
    ps.gid[slot[k]] = new_ids[k - 1];
  }
  for (int k = 0; k < kids; ++k) {
    const std::size_t j = slot[k];
    for (int d = 0; d < D; ++d) ps.x[d][j] = pos[k][d], ps.x_ref[d][j] = static_cast<float>(pos[k][d]);
    ps.mass[j] = mass[k];
    ps.marker[j] = wall ? marker : marker + offsets[k][D - 1];
    ps.level[j] = level;
  }
}

}  // namespace gransph
