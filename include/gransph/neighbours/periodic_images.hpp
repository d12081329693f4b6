#pragma once
// Periodic boundaries: along a periodic axis a the domain is [0, L_a) and repeats. Every particle
// (owned or MPI ghost) within one list radius of either end gets an image shifted by L_a (by
// L_a along each of two axes too, near a corner of a doubly periodic chute). Images sit after the
// MPI ghosts (and mirrors), sorted by cell and (encoded) id like them, and are refreshed from their
// sources whenever the ghosts are. Owned particles that leave [0, L_a) are wrapped back at the
// rebuilds that reset the reference positions.
//
// The cell list needs each cell's particles in one contiguous range: the grid has one margin
// cell beyond each periodic end, cell boundaries at 0 and L_a (the cell edge along a is L_a / n), and
// reference positions are kept clear of those boundaries by a hair (1e-6 of the period, eight
// times the rounding of the single-precision reference positions), so a real particle is always
// in an interior cell and an image always in a margin cell. Reference positions only decide the
// lists, which carry a skin: the hair changes no guarantee.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <vector>

#include "gransph/neighbours/cell_grid.hpp"
#include "gransph/neighbours/cell_list.hpp"
#include "gransph/particles/particle_set.hpp"

namespace gransph {

/// The period of each axis (0: not periodic).
template <int D>
struct Periodicity {
  std::array<double, D> length{};
  bool active() const {
    return std::any_of(length.begin(), length.end(), [](double l) { return l > 0.0; });
  }
  bool periodic(int a) const { return length[a] > 0.0; }
};

template <int D>
class PeriodicImages {
 public:
  PeriodicImages() = default;
  explicit PeriodicImages(const Periodicity<D>& p) : period_(p) {}
  bool active() const { return period_.active(); }
  const Periodicity<D>& periodicity() const { return period_; }

  /// The cell edges for a list radius: along a periodic axis the shortest that is at least the
  /// radius and divides the period into whole cells; the radius itself along the others.
  static std::array<double, D> cell_edges(const Periodicity<D>& p, double radius) {
    std::array<double, D> e;
    for (int a = 0; a < D; ++a)
      e[a] = p.periodic(a) ? p.length[a] / std::max(1.0, std::floor(p.length[a] / radius)) : radius;
    return e;
  }

  /// Wrap owned particle i back into [0, L) along each periodic axis (position only; the
  /// reference position follows at the rebuild). Called where x_ref is reset.
  void wrap(ParticleSet<D>& ps, std::size_t i) const {
    for (int a = 0; a < D; ++a) {
      if (!period_.periodic(a)) continue;
      const double L = period_.length[a];
      if (ps.x[a][i] >= L) ps.x[a][i] -= L;
      else if (ps.x[a][i] < 0.0) ps.x[a][i] += L;
    }
  }

  /// Keep owned particle i's reference position inside the interior cells (see above).
  void keep_reference_inside(ParticleSet<D>& ps, std::size_t i) const {
    for (int a = 0; a < D; ++a) {
      if (!period_.periodic(a)) continue;
      const double L = period_.length[a];
      // Clamped in double, then rounded: float(L - hair) stays below L.
      ps.x_ref[a][i] = static_cast<float>(std::clamp(static_cast<double>(ps.x_ref[a][i]), hair(a), L - hair(a)));
    }
  }

  /// Call f(s) for each shift s (per axis -1, 0 or +1 periods, not all 0) under which a particle
  /// at reference position r is within `radius` of the domain seen across the periodic ends:
  /// +1 near 0, -1 near L, along one or (near a corner) more axes.
  template <class F>
  void for_each_shift(const std::array<double, D>& r, double radius, F&& f) const {
    std::array<int, D> choice{};
    int options = 1;
    for (int a = 0; a < D; ++a) {
      if (!period_.periodic(a)) continue;
      choice[a] = r[a] < radius ? 1 : r[a] >= period_.length[a] - radius ? -1 : 0;
      if (choice[a] != 0) options *= 2;
    }
    // Every non-empty subset of the axes with a shift: one image each.
    for (int m = 1; m < options; ++m) {
      std::array<int, D> s{};
      for (int a = 0, bit = 0; a < D; ++a)
        if (choice[a] != 0) s[a] = ((m >> bit++) & 1) ? choice[a] : 0;
      f(s);
    }
  }

  /// Append images of particles [0, size) within `radius` of a periodic end (by x_ref), then sort them.
  void build(ParticleSet<D>& ps, const CellGrid<D>& grid, double radius) {
    source_.clear();
    shift_.clear();
    first_ = ps.size();
    if (!active()) return;
    const std::size_t n = ps.size();
    for (std::size_t k = 0; k < n; ++k) {
      std::array<double, D> r;
      for (int a = 0; a < D; ++a) r[a] = ps.x_ref[a][k];
      for_each_shift(r, radius, [&](const std::array<int, D>& s) {
        source_.push_back(k);
        shift_.push_back(s);
      });
    }
    ps.resize(first_ + source_.size());
    for (std::size_t q = 0; q < source_.size(); ++q) copy_shifted(ps, source_[q], first_ + q, shift_[q]);
    const auto order = sort_by_cell(grid, ps, first_, ps.size());
    std::vector<std::size_t> src(order.size());
    std::vector<std::array<int, D>> sh(order.size());
    for (std::size_t q = 0; q < order.size(); ++q) src[q] = source_[order[q]], sh[q] = shift_[order[q]];
    source_ = std::move(src);
    shift_ = std::move(sh);
  }

  /// The index of the first image (the set's size before build) and each image's source.
  std::size_t first() const { return first_; }
  const std::vector<std::size_t>& sources() const { return source_; }

  /// Recompute the given fields of every image from its source (positions shifted); with
  /// `from`, only of the images whose source's index is at least that (those of ghosts).
  void refresh(ParticleSet<D>& ps, const std::vector<std::vector<double>*>& fields, std::size_t from = 0) const {
    for (auto* f : fields) {
      int axis = -1;
      for (int a = 0; a < D; ++a)
        if (f == &ps.x[a]) axis = a;
      for (std::size_t q = 0; q < source_.size(); ++q) {
        if (source_[q] < from) continue;
        const double v = (*f)[source_[q]];
        (*f)[first_ + q] = axis >= 0 && shift_[q][axis] != 0 ? v + shift_[q][axis] * period_.length[axis] : v;
      }
    }
  }

  /// Recompute the components of a tensor field of every image (copied: a shift turns nothing).
  template <std::size_t N>
  void refresh_tensor(std::array<std::vector<double>, N>& field, std::size_t from = 0) const {
    for (auto& f : field)
      for (std::size_t q = 0; q < source_.size(); ++q)
        if (source_[q] >= from) f[first_ + q] = f[source_[q]];
  }

  /// The positions at which a particle at reference position r is seen by the periodic ends
  /// (itself first): the halo sends it to the owners of the cells around each.
  template <class F>
  void for_each_seen_position(const std::array<double, D>& r, double radius, F&& f) const {
    f(r);
    if (!active()) return;
    for_each_shift(r, radius, [&](const std::array<int, D>& s) {
      std::array<double, D> p = r;
      for (int a = 0; a < D; ++a) p[a] += s[a] * period_.length[a];
      f(p);
    });
  }

 private:
  // The margin a reference position keeps from a periodic end: 1e-6 of the period, about eight
  // times the spacing of single-precision values near L (and far above the rounding of a cell
  // coordinate), so the rounded reference position still lies on its side of the end.
  double hair(int a) const { return 1e-6 * period_.length[a]; }

  void copy_shifted(ParticleSet<D>& ps, std::size_t from, std::size_t to, const std::array<int, D>& s) const {
    ps.for_each_field([&](auto& field) { field[to] = field[from]; });
    int code = 0;
    for (int a = 0; a < D; ++a) {
      code = code * 3 + (s[a] + 1);
      if (s[a] == 0) continue;
      const double L = period_.length[a];
      ps.x[a][to] += s[a] * L;
      if (ps.pair_positions) ps.x_pair[a][to] += s[a] * L;
      // In a margin cell whatever the rounding: beyond L, or below 0.
      const double r = ps.x_ref[a][to];
      ps.x_ref[a][to] = static_cast<float>(s[a] > 0 ? std::max(r + L, L + hair(a)) : std::min(r - L, -hair(a)));
    }
    // A distinct negative id per (shift, particle), apart from the mirrors' (codes below 16):
    // deterministic order within a cell.
    ps.gid[to] = -1 - ((static_cast<std::int64_t>(16 + code) << 48) + ps.gid[from]);
  }

  Periodicity<D> period_;
  std::size_t first_ = 0;
  std::vector<std::size_t> source_;
  std::vector<std::array<int, D>> shift_;
};

}  // namespace gransph
