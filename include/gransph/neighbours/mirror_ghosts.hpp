#pragma once
// Mirror ghosts across symmetry planes x_a = 0 (the axis of an axisymmetric model, the mirror
// planes of a half or quarter 3D model). Every particle (owned or MPI ghost) within one list
// radius of a plane (in a refined run: within its reach, build below) gets a mirror image:
// position and vector components along the plane's normal reflected, the shear stress
// components with one index along the normal negated. A
// particle near two planes (a quarter model's corner) also gets its double mirror. Mirrors sit
// after the MPI ghosts, sorted by cell and (encoded) id like them, and are refreshed from their
// sources whenever the ghosts are.
#include <algorithm>
#include <array>
#include <cstdint>
#include <numeric>
#include <vector>

#include "gransph/geometry/dimension.hpp"
#include "gransph/neighbours/cell_list.hpp"
#include "gransph/neighbours/cell_scales.hpp"
#include "gransph/particles/particle_set.hpp"

namespace gransph {

template <int D>
class MirrorGhosts {
 public:
  explicit MirrorGhosts(std::vector<int> axes = {}) : axes_(std::move(axes)) {}
  bool active() const { return !axes_.empty(); }
  const std::vector<int>& axes() const { return axes_; }

  /// Append mirrors of particles [0, size) within `radius` of a plane (by x_ref), then sort them.
  /// Refined runs (`scale` of every particle, `owned` the owned particles' largest per cell):
  /// within radius × (s_k + S) / 2 of it, S the largest scale among the owned particles in
  /// the cells around particle k's; no owned particle can pair with an image farther off (a
  /// plane is a cell boundary, and only owned particles have lists).
  void build(ParticleSet<D>& ps, const CellGrid<D>& grid, double radius, const double* scale = nullptr,
             const CellScales<D>* owned = nullptr) {
    source_.clear();
    mask_.clear();
    first_ = ps.size();
    if (!active()) return;
    const std::size_t n = ps.size();
    const int combos = 1 << axes_.size();
    for (std::size_t k = 0; k < n; ++k) {
      bool near_any = false;
      for (int a : axes_) near_any = near_any || (ps.x_ref[a][k] > 0.0 && ps.x_ref[a][k] < radius);
      if (!near_any) continue;
      double reach = radius;
      if (scale) {
        std::array<int, D> c;
        for (int d = 0; d < D; ++d) c[d] = grid.coord(d, ps.x_ref[d][k]);
        reach = radius * 0.5 * (scale[k] + owned->max_around(grid, c)) * (1.0 + 1e-9);
      }
      for (int m = 1; m < combos; ++m) {
        bool near = true;
        for (std::size_t b = 0; b < axes_.size(); ++b)
          if ((m >> b) & 1) near = near && ps.x_ref[axes_[b]][k] > 0.0 && ps.x_ref[axes_[b]][k] < reach;
        if (!near) continue;
        source_.push_back(k);
        mask_.push_back(axis_mask(m));
      }
    }
    ps.resize(first_ + source_.size());
    for (std::size_t q = 0; q < source_.size(); ++q) copy_reflected(ps, source_[q], first_ + q, mask_[q]);
    const auto order = sort_by_cell(grid, ps, first_, ps.size());
    std::vector<std::size_t> src(order.size());
    std::vector<int> msk(order.size());
    for (std::size_t q = 0; q < order.size(); ++q) src[q] = source_[order[q]], msk[q] = mask_[order[q]];
    source_ = std::move(src);
    mask_ = std::move(msk);
  }

  /// The index of the first image (the set's size before build) and each image's source.
  std::size_t first() const { return first_; }
  const std::vector<std::size_t>& sources() const { return source_; }

  /// Recompute the given fields of every mirror from its source; with `from`, only of the
  /// mirrors whose source's index is at least that (those of MPI ghosts).
  void refresh(ParticleSet<D>& ps, const std::vector<std::vector<double>*>& fields, std::size_t from = 0) const {
    for (auto* f : fields) {
      // The field's sign under each of the (at most 2^D) reflections, once per field.
      double sign[1 << D];
      for (int m = 0; m < (1 << D); ++m) sign[m] = field_sign(ps, f, m);
      double* values = f->data();
      for (std::size_t q = 0; q < source_.size(); ++q) {
        if (source_[q] < from) continue;
        values[first_ + q] = sign[mask_[q]] * values[source_[q]];
      }
    }
  }

  /// Recompute a symmetric D x D tensor field of every mirror (the upper triangle a <= b in
  /// row order): a component changes sign where exactly one of its two axes is reflected.
  void refresh_symmetric_tensor(std::array<std::vector<double>, D * (D + 1) / 2>& field, std::size_t from = 0) const {
    for (int a = 0, k = 0; a < D; ++a)
      for (int b = a; b < D; ++b, ++k) {
        auto& f = field[k];
        for (std::size_t q = 0; q < source_.size(); ++q) {
          if (source_[q] < from) continue;
          const bool ra = (mask_[q] >> a) & 1, rb = (mask_[q] >> b) & 1;
          f[first_ + q] = (ra != rb ? -1.0 : 1.0) * f[source_[q]];
        }
      }
  }

  /// Reflect an owned particle that crossed a plane back into the half-space.
  static void reflect_into_domain(ParticleSet<D>& ps, std::size_t i, const std::vector<int>& axes) {
    for (int a : axes)
      if (ps.x[a][i] < 0.0) {
        ps.x[a][i] = -ps.x[a][i];
        ps.v[a][i] = -ps.v[a][i];
      }
  }

 private:
  // Bit a of the returned mask: the mirror is reflected across the plane normal to axis a.
  int axis_mask(int combo) const {
    int m = 0;
    for (std::size_t b = 0; b < axes_.size(); ++b)
      if ((combo >> b) & 1) m |= 1 << axes_[b];
    return m;
  }
  static int shear_sign(int c, int mask) {
    // Component c of [xx yy zz xy yz zx]: negated if exactly one of its indices is reflected.
    static const int ia[6] = {0, 1, 2, 0, 1, 2}, ib[6] = {0, 1, 2, 1, 2, 0};
    const bool ra = (mask >> ia[c]) & 1, rb = (mask >> ib[c]) & 1;
    return ra != rb ? -1 : 1;
  }
  static double field_sign(const ParticleSet<D>& ps, const std::vector<double>* f, int mask) {
    auto is = [f](const auto& field) { return static_cast<const void*>(&field) == static_cast<const void*>(f); };
    for (int a = 0; a < D; ++a) {
      if ((mask >> a) & 1) {
        if (is(ps.x[a]) || is(ps.x_ref[a]) || is(ps.x_pair[a]) || is(ps.v[a]) || is(ps.n[a])) return -1.0;
      }
    }
    for (int c = 3; c < 6; ++c)
      if (f == &ps.s[c]) return shear_sign(c, mask);
    return 1.0;
  }
  void copy_reflected(ParticleSet<D>& ps, std::size_t from, std::size_t to, int mask) const {
    ps.for_each_field([&](auto& field) { field[to] = field[from]; });
    for (int a = 0; a < D; ++a)
      if ((mask >> a) & 1) {
        ps.x[a][to] = -ps.x[a][to];
        ps.x_ref[a][to] = -ps.x_ref[a][to];
        if (ps.pair_positions) ps.x_pair[a][to] = -ps.x_pair[a][to];
        ps.v[a][to] = -ps.v[a][to];
        ps.n[a][to] = -ps.n[a][to];
      }
    for (int c = 3; c < 6; ++c) ps.s[c][to] *= shear_sign(c, mask);
    // A distinct negative id per (mask, particle): deterministic order within a cell.
    ps.gid[to] = -1 - ((static_cast<std::int64_t>(mask) << 48) + ps.gid[from]);
  }

  std::vector<int> axes_;
  std::size_t first_ = 0;
  std::vector<std::size_t> source_;
  std::vector<int> mask_;
};

}  // namespace gransph
