#pragma once
// The cells the decomposition hands to ranks: the background grid's cells, each split into k
// per axis (-decomp_subcells k; k = 1, the default, is the background grid itself). A refined
// zone holds most of a run's work in a few background cells (their edge follows the bulk's
// list radius), and whole cells cannot share that between ranks: the sub-cells can.
//
// A position's partition cell follows from its background cell and its place inside it (the
// same clamping as CellGrid::sub_coord), so a partition cell lies in exactly one background
// cell whatever the rounding, and the halo may take a background cell's facts (its largest
// scale) for each of its partition cells.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>

#include "gransph/neighbours/cell_grid.hpp"

namespace gransph {

template <int D>
struct PartitionGrid {
  CellGrid<D> background;
  int k = 1;                 // partition cells per background cell, per axis
  std::array<int, D> dims{};  // partition cells per axis

  PartitionGrid() = default;
  PartitionGrid(const CellGrid<D>& grid, int per_axis) : background(grid), k(per_axis) {
    for (int d = 0; d < D; ++d) dims[d] = grid.dims[d] * k;
  }

  std::int64_t num_cells() const {
    std::int64_t n = 1;
    for (int d = 0; d < D; ++d) n *= dims[d];
    return n;
  }
  /// Partition-cell coordinate of position p along axis d (clamped into the grid).
  int coord(int d, double p) const {
    const int c = background.coord(d, p);
    if (k == 1) return c;
    const double lo = background.origin[d] + c * background.edge[d];
    const double q = std::floor((p - lo) * (k * background.inv_edge[d]));
    return c * k + (q < 0.0 ? 0 : q > k - 1 ? k - 1 : static_cast<int>(q));
  }
  std::int64_t key(const std::array<int, D>& c) const { return grid_key<D>(dims, c); }
  std::array<int, D> coords(std::int64_t key) const { return grid_coords<D>(dims, key); }
  /// The background cell holding partition cell c.
  std::array<int, D> background_cell(const std::array<int, D>& c) const {
    std::array<int, D> b;
    for (int d = 0; d < D; ++d) b[d] = c[d] / k;
    return b;
  }
  /// The box of partition cell coordinate c along axis d (k = 1: the background cell's, by the
  /// same arithmetic).
  double lo(int d, int c) const {
    if (k == 1) return background.origin[d] + c * background.edge[d];
    return background.origin[d] + (c / k) * background.edge[d] + (c % k) * (background.edge[d] / k);
  }
  double hi(int d, int c) const {
    if (k == 1) return lo(d, c) + background.edge[d];
    return c % k == k - 1 ? background.origin[d] + (c / k + 1) * background.edge[d] : lo(d, c + 1);
  }
  /// Call f(pc) for each partition cell pc inside the 3^D background cells around background
  /// cell c (those in the grid).
  template <class F>
  void for_each_cell_around(const std::array<int, D>& c, F&& f) const {
    std::array<int, D> from, to, pc;
    for (int d = 0; d < D; ++d) {
      from[d] = std::max(0, (c[d] - 1) * k);
      to[d] = std::min(dims[d], (c[d] + 2) * k);
    }
    pc = from;
    while (true) {
      f(pc);
      int d = 0;
      while (d < D && ++pc[d] == to[d]) pc[d] = from[d], ++d;
      if (d == D) return;
    }
  }
};

}  // namespace gransph
