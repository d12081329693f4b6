#pragma once
// Cell list over a rank's particles (owned and ghosts), by their reference positions x_ref
// (all neighbour structure follows x_ref; see neighbour_list.hpp). Particles must be sorted so that each
// cell's particles are contiguous and in global-id order; a neighbour loop then visits
// candidate cells in a fixed order and, within a cell, particles by global id. The sum over
// neighbours is therefore the same sequence of additions whichever rank owns a particle.
#include <algorithm>
#include <array>
#include <cstdint>
#include <utility>
#include <vector>

#include "gransph/neighbours/cell_grid.hpp"
#include "gransph/particles/particle_set.hpp"

namespace gransph {

template <int D>
class CellList {
 public:
  /// Index particles of `ps` (already sorted by cell) on `grid`.
  void build(const CellGrid<D>& grid, const ParticleSet<D>& ps) {
    const std::size_t n = ps.size();
    cell_.resize(n * D);
    lo_.fill(0);
    hi_.fill(-1);
    for (std::size_t i = 0; i < n; ++i)
      for (int d = 0; d < D; ++d) {
        const int c = grid.coord(d, ps.x_ref[d][i]);
        cell_[i * D + d] = c;
        if (i == 0 || c < lo_[d]) lo_[d] = c;
        if (i == 0 || c > hi_[d]) hi_[d] = c;
      }
    std::size_t cells = 1;
    for (int d = 0; d < D; ++d) {
      ext_[d] = n ? hi_[d] - lo_[d] + 1 : 0;
      cells *= static_cast<std::size_t>(ext_[d]);
    }
    begin_.assign(cells, 0);
    end_.assign(cells, 0);
    for (std::size_t i = 0; i < n; ++i) {
      const std::size_t w = window_index(&cell_[i * D]);
      if (begin_[w] == end_[w]) begin_[w] = static_cast<std::uint32_t>(i);
      end_[w] = static_cast<std::uint32_t>(i + 1);
    }
  }

  /// Call f(j) for every particle j in the 3^D cells around particle i (i itself included),
  /// in the fixed order described above. Distances are left to the caller.
  template <class F>
  void for_each_candidate(std::size_t i, F&& f) const {
    const int* c = &cell_[i * D];
    if constexpr (D == 2) {
      for (int dy = -1; dy <= 1; ++dy) {
        const int y = c[1] + dy - lo_[1];
        if (y < 0 || y >= ext_[1]) continue;
        for (int dx = -1; dx <= 1; ++dx) {
          const int x = c[0] + dx - lo_[0];
          if (x < 0 || x >= ext_[0]) continue;
          const std::size_t w = static_cast<std::size_t>(y) * ext_[0] + x;
          for (std::uint32_t j = begin_[w]; j < end_[w]; ++j) f(j);
        }
      }
    } else {
      for (int dz = -1; dz <= 1; ++dz) {
        const int z = c[2] + dz - lo_[2];
        if (z < 0 || z >= ext_[2]) continue;
        for (int dy = -1; dy <= 1; ++dy) {
          const int y = c[1] + dy - lo_[1];
          if (y < 0 || y >= ext_[1]) continue;
          for (int dx = -1; dx <= 1; ++dx) {
            const int x = c[0] + dx - lo_[0];
            if (x < 0 || x >= ext_[0]) continue;
            const std::size_t w = (static_cast<std::size_t>(z) * ext_[1] + y) * ext_[0] + x;
            for (std::uint32_t j = begin_[w]; j < end_[w]; ++j) f(j);
          }
        }
      }
    }
  }

  /// Bytes held by the index.
  std::size_t bytes() const {
    return cell_.capacity() * sizeof(int) + (begin_.capacity() + end_.capacity()) * sizeof(std::uint32_t);
  }

 private:
  std::size_t window_index(const int* c) const {
    std::size_t w = static_cast<std::size_t>(c[D - 1] - lo_[D - 1]);
    for (int d = D - 2; d >= 0; --d) w = w * ext_[d] + (c[d] - lo_[d]);
    return w;
  }
  std::vector<int> cell_;
  std::array<int, D> lo_{}, hi_{}, ext_{};
  std::vector<std::uint32_t> begin_, end_;
};

/// Sort particles [first, last) by (Morton code of the cell of x_ref, global id). Returns the order
/// applied: new slot k holds the particle that was at first + order[k].
template <int D>
std::vector<std::size_t> sort_by_cell(const CellGrid<D>& grid, ParticleSet<D>& ps, std::size_t first, std::size_t last) {
  const std::size_t n = last - first;
  std::vector<std::pair<std::uint64_t, std::int64_t>> key(n);
  for (std::size_t k = 0; k < n; ++k) {
    std::array<int, D> c{};
    for (int d = 0; d < D; ++d) c[d] = grid.coord(d, ps.x_ref[d][first + k]);
    key[k] = {morton<D>(c), ps.gid[first + k]};
  }
  std::vector<std::size_t> order(n);
  for (std::size_t k = 0; k < n; ++k) order[k] = k;
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return key[a] < key[b]; });
  ps.permute(first, order);
  return order;
}

}  // namespace gransph
