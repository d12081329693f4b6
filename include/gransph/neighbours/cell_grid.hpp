#pragma once
// The global background grid of cells (edge >= the neighbour-list radius). It is fixed for the whole run
// and the same on every rank, so a cell's key does not depend on the decomposition: the
// decomposition assigns cells to ranks, and the neighbour search visits cells in key order.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>

namespace gransph {

/// The key of cell coordinates c on a grid of `dims` cells (x fastest), and back.
template <int D>
std::int64_t grid_key(const std::array<int, D>& dims, const std::array<int, D>& c) {
  std::int64_t k = c[D - 1];
  for (int d = D - 2; d >= 0; --d) k = k * dims[d] + c[d];
  return k;
}
template <int D>
std::array<int, D> grid_coords(const std::array<int, D>& dims, std::int64_t k) {
  std::array<int, D> c{};
  for (int d = 0; d < D; ++d) {
    c[d] = static_cast<int>(k % dims[d]);
    k /= dims[d];
  }
  return c;
}

template <int D>
struct CellGrid {
  std::array<double, D> origin{};
  std::array<int, D> dims{};
  std::array<double, D> edge{};  // cell edge along each axis (all equal but along a periodic axis)
  std::array<double, D> inv_edge{};
  double cell_size = 0.0;        // the shortest edge: at least the list radius
  // Refined runs: sub-cells per axis of each cell (CellList::index_sub_cells). Particles are
  // ordered by sub-cell within their cell (sort_by_cell), so a sub-cell's particles are one run.
  int sub_divisions = 1;
  // Mirror planes x_d = 0 (set_mirror_plane): the index of the first cell above the plane, or -1.
  std::array<int, D> plane_cell = [] {
    std::array<int, D> none;
    none.fill(-1);
    return none;
  }();

  CellGrid() = default;
  CellGrid(const std::array<double, D>& lo, const std::array<double, D>& hi, double min_cell) {
    std::array<double, D> edges;
    edges.fill(min_cell);
    *this = CellGrid(lo, hi, edges);
  }
  /// Edges per axis (a periodic axis's divides its period into whole cells).
  CellGrid(const std::array<double, D>& lo, const std::array<double, D>& hi, const std::array<double, D>& edges) {
    cell_size = edges[0];
    for (int d = 0; d < D; ++d) {
      edge[d] = edges[d];
      inv_edge[d] = 1.0 / edges[d];
      cell_size = std::min(cell_size, edges[d]);
      origin[d] = lo[d];
      dims[d] = std::max(1, static_cast<int>(std::ceil((hi[d] - lo[d]) * inv_edge[d])));
    }
  }

  std::int64_t num_cells() const {
    std::int64_t n = 1;
    for (int d = 0; d < D; ++d) n *= dims[d];
    return n;
  }
  bool contains(const std::array<double, D>& p) const {
    for (int d = 0; d < D; ++d) {
      const double c = (p[d] - origin[d]) * inv_edge[d];
      if (!(c >= 0.0 && c < dims[d])) return false;
    }
    return true;
  }
  /// The plane x_axis = 0 is a mirror plane and a cell boundary (origin a whole number of
  /// cells below it): a position below the plane, however close, then lies in a cell below it.
  /// Arithmetic alone would round p - origin for |p| below half an ulp of the origin onto the
  /// boundary, and put a particle a few 1e-18 m off the plane in the same cell as its image.
  void set_mirror_plane(int axis) { plane_cell[axis] = static_cast<int>(std::lround(-origin[axis] * inv_edge[axis])); }
  /// Cell coordinate along axis d, clamped into the grid.
  int coord(int d, double p) const {
    int c = static_cast<int>(std::floor((p - origin[d]) * inv_edge[d]));
    if (plane_cell[d] >= 0) c = std::signbit(p) ? std::min(c, plane_cell[d] - 1) : std::max(c, plane_cell[d]);
    return std::clamp(c, 0, dims[d] - 1);
  }
  /// Sub-cell coordinate (of sub_divisions) of position p along axis d within the cell of
  /// coordinate c, clamped into the cell: monotone in p, so a box's two ends bound every particle
  /// inside it (and a particle that coord() clamped into an edge cell lands in its edge sub-cell).
  int sub_coord(int d, int c, double p) const {
    const double cell_lo = origin[d] + c * edge[d];
    const double q = std::floor((p - cell_lo) * (sub_divisions * inv_edge[d]));
    return q < 0.0 ? 0 : q > sub_divisions - 1 ? sub_divisions - 1 : static_cast<int>(q);
  }
  /// The sub-cell of position p within its cell c (c = coord() along each axis).
  int sub_cell(const std::array<int, D>& c, const std::array<double, D>& p) const {
    int sub = 0;
    for (int d = D - 1; d >= 0; --d) sub = sub * sub_divisions + sub_coord(d, c[d], p[d]);
    return sub;
  }
  std::int64_t key(const std::array<int, D>& c) const { return grid_key<D>(dims, c); }
  std::array<int, D> coords(std::int64_t k) const { return grid_coords<D>(dims, k); }
};

/// Call f(nc) for each cell nc of the 3^D block around cell c (c itself included) that lies in
/// the grid.
template <int D, class F>
void for_each_cell_around(const CellGrid<D>& grid, const std::array<int, D>& c, F&& f) {
  for (int k = 0; k < (D == 2 ? 9 : 27); ++k) {
    int rem = k;
    bool inside = true;
    std::array<int, D> nc{};
    for (int d = 0; d < D; ++d) {
      nc[d] = c[d] + rem % 3 - 1;
      rem /= 3;
      if (nc[d] < 0 || nc[d] >= grid.dims[d]) inside = false;
    }
    if (inside) f(nc);
  }
}

/// Morton (Z-order) code of cell coordinates: sorting particles by it keeps spatial
/// neighbours close in memory.
template <int D>
std::uint64_t morton(const std::array<int, D>& c) {
  std::uint64_t code = 0;
  constexpr int bits = D == 2 ? 32 : 21;
  for (int b = 0; b < bits; ++b)
    for (int d = 0; d < D; ++d)
      code |= static_cast<std::uint64_t>((c[d] >> b) & 1) << (b * D + d);
  return code;
}

}  // namespace gransph
