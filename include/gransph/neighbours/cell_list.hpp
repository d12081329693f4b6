#pragma once
// Cell list over a rank's particles (owned and ghosts), by their reference positions x_ref
// (all neighbour structure follows x_ref; see neighbour_list.hpp). Particles must be sorted so that each
// cell's particles are contiguous and in global-id order (in refined runs: by sub-cell, then
// global id); a neighbour loop then visits candidate cells in a fixed order and, within a cell,
// particles in that order. The sum over neighbours is therefore the same sequence of additions
// whichever rank owns a particle.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <tuple>
#include <utility>
#include <vector>

#include "gransph/neighbours/cell_grid.hpp"
#include "gransph/particles/particle_set.hpp"

namespace gransph {

template <int D>
class CellList {
 public:
  /// Index particles of `ps` (already sorted by cell) on `grid`. With `cells_may_split` (a
  /// partition by sub-cells, partition_grid.hpp) a cell may hold owned particles and ghosts,
  /// two runs or more: such a cell is visited only by its sub-cells (index_sub_cells), each one
  /// run in the order sort_by_cell gave it.
  void build(const CellGrid<D>& grid, const ParticleSet<D>& ps, bool cells_may_split = false) {
    sub_k_ = 1;  // a sub-cell index belongs to one build (index_sub_cells)
    const std::size_t n = ps.size();
    lo_.fill(0);
    hi_.fill(-1);
    for (std::size_t i = 0; i < n; ++i)
      for (int d = 0; d < D; ++d) {
        const int c = grid.coord(d, ps.x_ref[d][i]);
        if (i == 0 || c < lo_[d]) lo_[d] = c;
        if (i == 0 || c > hi_[d]) hi_[d] = c;
      }
    std::size_t cells = 1;
    for (int d = 0; d < D; ++d) {
      ext_[d] = n ? hi_[d] - lo_[d] + 1 : 0;
      cells *= static_cast<std::size_t>(ext_[d]);
    }
    // One 32-bit window index per particle, not D coordinates: the coordinates are decoded
    // once per query (cell_coords), and the index is a third of the memory.
    if (cells > std::numeric_limits<std::uint32_t>::max())
      throw std::length_error("cell list: more than 2^32 cells in one rank's window");
    begin_.assign(cells, 0);
    end_.assign(cells, 0);
    split_.assign(cells, 0);
    any_split_ = false;
    cell_.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
      int c[D];
      for (int d = 0; d < D; ++d) c[d] = grid.coord(d, ps.x_ref[d][i]);
      const std::size_t w = window_index(c);
      cell_[i] = static_cast<std::uint32_t>(w);
      // A cell's particles must be consecutive: a run that resumed later would span, and
      // visit, every particle in between (and the sub-cell index would overlap the next cell's).
      if (begin_[w] != end_[w] && end_[w] != i) {
        if (!cells_may_split)
          throw std::logic_error("cell list: the particles of a cell are not consecutive (not sorted by cell)");
        split_[w] = 1;
        any_split_ = true;
      }
      if (begin_[w] == end_[w]) begin_[w] = static_cast<std::uint32_t>(i);
      end_[w] = static_cast<std::uint32_t>(i + 1);
    }
    max_span_ = 0;
    for (std::size_t w = 0; w < cells; ++w) max_span_ = std::max<std::size_t>(max_span_, end_[w] - begin_[w]);
  }

  /// At least the number of candidates any particle's 3^D cells hold (a split cell counted with
  /// the particles stored between its runs): room enough for one particle's search.
  std::size_t max_candidates() const { return (D == 2 ? 9 : 27) * max_span_; }

  /// Call f(j) for every particle j in the 3^D cells around particle i (i itself included),
  /// in the fixed order described above. Distances are left to the caller.
  template <class F>
  void for_each_candidate(std::size_t i, F&& f) const {
    for_each_candidate_cell(i, [&](std::size_t w) {
      for (std::uint32_t j = begin_[w]; j < end_[w]; ++j) f(j);
    });
  }

  /// f(w) for the window index w of each of the 3^D cells around particle i that holds
  /// particles, in the fixed order.
  template <class F>
  void for_each_candidate_cell(std::size_t i, F&& f) const {
    const std::array<int, D> c = cell_coords(cell_[i]);
    if constexpr (D == 2) {
      for (int dy = -1; dy <= 1; ++dy) {
        const int y = c[1] + dy - lo_[1];
        if (y < 0 || y >= ext_[1]) continue;
        for (int dx = -1; dx <= 1; ++dx) {
          const int x = c[0] + dx - lo_[0];
          if (x < 0 || x >= ext_[0]) continue;
          const std::size_t w = static_cast<std::size_t>(y) * ext_[0] + x;
          if (begin_[w] < end_[w]) f(w);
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
            if (begin_[w] < end_[w]) f(w);
          }
        }
      }
    }
  }

  /// Refined runs: a fine particle's range is a fraction of a cell, yet it would test all 3^D
  /// cells around it. This splits each cell into k^D sub-cells, k = grid.sub_divisions (its
  /// particles grouped by sub-cell, each group in index order), and keeps each cell's and
  /// sub-cell's extreme smoothing-length scales and each sub-cell's bounding box, so a search
  /// can skip the sub-cells out of its reach. k = 1 drops the index. `grid` must outlive it.
  void index_sub_cells(const CellGrid<D>& grid, const ParticleSet<D>& ps, const double* scale) {
    const int k = grid.sub_divisions;
    sub_k_ = k;
    if (k <= 1) {
      if (any_split_) throw std::logic_error("cell list: cells split between ranks need sub-cells");
      return;
    }
    grid_ = &grid;
    int kd = 1;
    for (int d = 0; d < D; ++d) kd *= k;
    const std::size_t cells = begin_.size(), n = cell_.size();
    cell_max_scale_.assign(cells, 0.0);
    cell_min_scale_.assign(cells, std::numeric_limits<double>::infinity());
    sub_begin_.assign(cells * kd, 0);
    sub_end_.assign(cells * kd, 0);
    sub_of_.resize(n);
    sub_max_scale_.assign(cells * kd, 0.0);
    sub_lo_.assign(cells * kd * D, std::numeric_limits<double>::infinity());
    sub_hi_.assign(cells * kd * D, -std::numeric_limits<double>::infinity());
    groups_in_order_ = true;
    for (std::size_t i = 0; i < n; ++i) {
      const std::size_t w = cell_[i];
      const std::array<int, D> cc = cell_coords(w);
      std::array<double, D> p;
      for (int d = 0; d < D; ++d) p[d] = ps.x_ref[d][i];
      const std::size_t c = w * kd + grid.sub_cell(cc, p);
      // Sorted by sub-cell within each cell (sort_by_cell): the groups follow in index order.
      if (i > 0 && c < sub_of_[i - 1] && cell_[i - 1] == w) groups_in_order_ = false;
      sub_of_[i] = static_cast<std::uint32_t>(c);
      ++sub_end_[c];  // a count for now
      cell_max_scale_[w] = std::max(cell_max_scale_[w], scale[i]);
      cell_min_scale_[w] = std::min(cell_min_scale_[w], scale[i]);
      sub_max_scale_[c] = std::max(sub_max_scale_[c], scale[i]);
      for (int d = 0; d < D; ++d) {
        sub_lo_[c * D + d] = std::min(sub_lo_[c * D + d], p[d]);
        sub_hi_[c * D + d] = std::max(sub_hi_[c * D + d], p[d]);
      }
    }
    // The groups one after another in cell order (a split cell's particles are not one run
    // from begin_, so the groups cannot start there).
    std::uint32_t at = 0;
    for (std::size_t w = 0; w < cells; ++w) {
      for (int q = 0; q < kd; ++q) {
        const std::size_t c = w * kd + q;
        sub_begin_[c] = at;
        at += sub_end_[c];
        sub_end_[c] = sub_begin_[c];  // the fill below moves it to the group's end
      }
    }
    sub_index_.resize(n);
    for (std::size_t i = 0; i < n; ++i) sub_index_[sub_end_[sub_of_[i]]++] = static_cast<std::uint32_t>(i);
  }
  bool has_sub_cells() const { return sub_k_ > 1; }
  /// Whether a cell holds particles in more than one run (build's cells_may_split).
  bool has_split_cells() const { return any_split_; }

  /// With sub-cells: for each of the 3^D cells around particle i, in the order of
  /// for_each_candidate, call f(j) for the particles of the sub-cells that meet the box
  /// x ± reach(largest scale in the cell) and, in a cell of more than one scale, whose
  /// particles' bounding box comes within reach(largest scale in the sub-cell) of x, then
  /// cell_done(in_order). Every particle j
  /// within reach(scale of j) of x is visited: next to a level's edge a fine particle skips the
  /// sub-cells of fine particles beyond its reach, though a coarse one shares their cell. The
  /// particles come in index order (in_order true) where the particles are sorted by sub-cell
  /// within their cell (sort_by_cell on a grid with these sub-cells), or where the box holds the
  /// whole cell even at the cell's smallest scale (the cell is then visited as one run).
  template <class Reach, class F, class CellDone>
  void for_each_candidate_near(std::size_t i, const double* x, Reach&& reach, F&& f, CellDone&& cell_done) const {
    int kd = 1;
    for (int d = 0; d < D; ++d) kd *= sub_k_;
    for_each_candidate_cell(i, [&](std::size_t w) {
      const double r = reach(cell_max_scale_[w]);
      int lo[D], hi[D], cw[D];
      std::size_t rest = w;
      for (int d = 0; d < D; ++d) {
        cw[d] = static_cast<int>(rest % ext_[d]) + lo_[d];
        rest /= ext_[d];
        lo[d] = grid_->sub_coord(d, cw[d], x[d] - r);
        hi[d] = grid_->sub_coord(d, cw[d], x[d] + r);
      }
      // The box holds the whole cell even at the cell's finest scale: no sub-cell could be
      // skipped, so the cell's particles are taken as one run, in index order.
      bool whole = true;
      for (int d = 0; d < D; ++d) whole = whole && lo[d] == 0 && hi[d] == sub_k_ - 1;
      if (whole) {
        const double r_min = reach(cell_min_scale_[w]);
        for (int d = 0; d < D; ++d)
          whole = whole && grid_->sub_coord(d, cw[d], x[d] - r_min) == 0 &&
                  grid_->sub_coord(d, cw[d], x[d] + r_min) == sub_k_ - 1;
      }
      if (whole && !split_[w]) {
        for (std::uint32_t j = begin_[w]; j < end_[w]; ++j) f(j);
        cell_done(true);
        return;
      }
      const bool mixed = cell_min_scale_[w] < cell_max_scale_[w];
      // In a cell of one scale the box test above is the sub-cells' too (a test per sub-cell
      // costs more than it saves there).
      auto beyond_reach = [&](std::size_t c) {
        double gap2 = 0.0;
        for (int d = 0; d < D; ++d) {
          const double below = sub_lo_[c * D + d] - x[d], above = x[d] - sub_hi_[c * D + d];
          const double gap = below > 0.0 ? below : above > 0.0 ? above : 0.0;
          gap2 += gap * gap;
        }
        const double r_sub = reach(sub_max_scale_[c]);
        return gap2 > r_sub * r_sub;
      };
      auto group = [&](int sub) {
        const std::size_t c = w * kd + sub;
        if (mixed && (sub_begin_[c] == sub_end_[c] || beyond_reach(c))) return;
        for (std::uint32_t q = sub_begin_[c]; q < sub_end_[c]; ++q) f(sub_index_[q]);
      };
      if constexpr (D == 2) {
        for (int b = lo[1]; b <= hi[1]; ++b)
          for (int a = lo[0]; a <= hi[0]; ++a) group(b * sub_k_ + a);
      } else {
        for (int c = lo[2]; c <= hi[2]; ++c)
          for (int b = lo[1]; b <= hi[1]; ++b)
            for (int a = lo[0]; a <= hi[0]; ++a) group((c * sub_k_ + b) * sub_k_ + a);
      }
      // A split cell's groups are in sort_by_cell's order (sub-cell, then global id) whatever
      // their indices: that is the order of the cell on one rank.
      cell_done(groups_in_order_ || split_[w]);
    });
  }

  /// Bytes held by the index.
  std::size_t bytes() const {
    return cell_.capacity() * sizeof(std::uint32_t) + (begin_.capacity() + end_.capacity()) * sizeof(std::uint32_t) +
           (sub_begin_.capacity() + sub_end_.capacity() + sub_of_.capacity() + sub_index_.capacity()) *
               sizeof(std::uint32_t) +
           (cell_max_scale_.capacity() + cell_min_scale_.capacity() + sub_max_scale_.capacity() + sub_lo_.capacity() + sub_hi_.capacity()) *
               sizeof(double);
  }

 private:
  std::size_t window_index(const int* c) const {
    std::size_t w = static_cast<std::size_t>(c[D - 1] - lo_[D - 1]);
    for (int d = D - 2; d >= 0; --d) w = w * ext_[d] + (c[d] - lo_[d]);
    return w;
  }
  std::array<int, D> cell_coords(std::size_t w) const {
    std::array<int, D> c;
    for (int d = 0; d < D; ++d) {
      c[d] = static_cast<int>(w % ext_[d]) + lo_[d];
      w /= ext_[d];
    }
    return c;
  }
  std::vector<std::uint32_t> cell_;  // each particle's window index
  std::array<int, D> lo_{}, hi_{}, ext_{};
  std::vector<std::uint32_t> begin_, end_;
  std::vector<std::uint8_t> split_;  // the cell's particles are more than one run (build)
  std::size_t max_span_ = 0;         // the most indices one cell's particles span
  bool any_split_ = false;
  // Sub-cells (index_sub_cells): the cells' and sub-cells' largest scales, each sub-cell's
  // bounding box of reference positions (lo, hi: D per sub-cell), each (cell, sub-cell)'s range
  // in sub_index_, and each particle's (cell, sub-cell).
  int sub_k_ = 1;
  bool groups_in_order_ = false;  // the groups of a cell follow in index order (see index_sub_cells)
  const CellGrid<D>* grid_ = nullptr;
  std::vector<double> cell_max_scale_, cell_min_scale_, sub_max_scale_, sub_lo_, sub_hi_;
  std::vector<std::uint32_t> sub_begin_, sub_end_, sub_of_, sub_index_;
};

/// Sort particles [first, last) by (Morton code of the cell of x_ref, sub-cell within it where the
/// grid has sub-cells, global id). Returns the order
/// applied: new slot k holds the particle that was at first + order[k].
template <int D>
std::vector<std::size_t> sort_by_cell(const CellGrid<D>& grid, ParticleSet<D>& ps, std::size_t first, std::size_t last) {
  const std::size_t n = last - first;
  std::vector<std::tuple<std::uint64_t, int, std::int64_t>> key(n);
  for (std::size_t k = 0; k < n; ++k) {
    std::array<int, D> c{};
    std::array<double, D> p{};
    for (int d = 0; d < D; ++d) p[d] = ps.x_ref[d][first + k], c[d] = grid.coord(d, p[d]);
    key[k] = {morton<D>(c), grid.sub_divisions > 1 ? grid.sub_cell(c, p) : 0, ps.gid[first + k]};
  }
  std::vector<std::size_t> order(n);
  for (std::size_t k = 0; k < n; ++k) order[k] = k;
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return key[a] < key[b]; });
  ps.permute(first, order);
  return order;
}

}  // namespace gransph
