// Cell-list neighbour search equals brute force on random particles, and visits each cell's
// particles in global-id order.
#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <set>

#include "gransph/neighbours/cell_list.hpp"
#include "gransph/neighbours/neighbour_list.hpp"

using namespace gransph;

// `count` particles scattered uniformly over [lo, hi)^D (every 7th a wall where `walls`), sorted
// by cell on the unit cube's grid of edge `radius`; returns that grid.
template <int D>
CellGrid<D> scattered_particles(std::mt19937& rng, int count, double lo_coord, double hi_coord, bool walls,
                                double radius, ParticleSet<D>& ps) {
  std::uniform_real_distribution<double> u(lo_coord, hi_coord);
  for (int i = 0; i < count; ++i) {
    std::array<double, D> p;
    for (auto& c : p) c = u(rng);
    ps.push_back(i, walls && i % 7 == 0 ? Kind::Wall : Kind::Material, p, 1.0, 1.0, 0.0);
  }
  ps.n_owned = ps.size();
  std::array<double, D> lo, hi;
  lo.fill(0.0);
  hi.fill(1.0);
  CellGrid<D> grid(lo, hi, radius);
  sort_by_cell(grid, ps, 0, ps.size());
  return grid;
}

template <int D>
void check_against_brute_force(unsigned seed) {
  std::mt19937 rng(seed);
  ParticleSet<D> ps;
  const double radius = 0.09;
  const CellGrid<D> grid = scattered_particles<D>(rng, 1500, 0.0, 1.0, false, radius, ps);
  CellList<D> cells;
  cells.build(grid, ps);
  for (std::size_t i = 0; i < ps.size(); ++i) {
    std::set<std::int64_t> fast, brute;
    std::int64_t last_gid = -1;
    std::size_t last_j = 0;
    cells.for_each_candidate(i, [&](std::size_t j) {
      // Within one cell, candidates come in increasing global id.
      bool same_cell = j == last_j + 1;
      for (int d = 0; d < D; ++d)
        same_cell = same_cell && grid.coord(d, ps.x[d][j]) == grid.coord(d, ps.x[d][last_j]);
      if (same_cell) {
        EXPECT_GT(ps.gid[j], last_gid);
      }
      last_gid = ps.gid[j];
      last_j = j;
      double r2 = 0.0;
      for (int d = 0; d < D; ++d) r2 += std::pow(ps.x[d][i] - ps.x[d][j], 2);
      if (r2 < radius * radius) fast.insert(ps.gid[j]);
    });
    for (std::size_t j = 0; j < ps.size(); ++j) {
      double r2 = 0.0;
      for (int d = 0; d < D; ++d) r2 += std::pow(ps.x[d][i] - ps.x[d][j], 2);
      if (r2 < radius * radius) brute.insert(ps.gid[j]);
    }
    ASSERT_EQ(fast, brute) << "particle " << ps.gid[i];
  }
}

TEST(Neighbours, CellListEqualsBruteForce2D) { check_against_brute_force<2>(1); }
TEST(Neighbours, CellListEqualsBruteForce3D) { check_against_brute_force<3>(2); }

// Refined runs search sub-cells (CellList::index_sub_cells) and must find the very lists of the
// plain scan, in the same order (the sums over neighbours depend on it), and exactly the pairs
// within the mean of their scales times the radius. Scales 1, 1/2 and 1/4 in bands, walls
// among the material, and particles beyond the grid (clamped into its edge cells).
template <int D>
void check_sub_cell_lists(unsigned seed) {
  std::mt19937 rng(seed);
  ParticleSet<D> ps;
  const double radius = 0.2;
  const CellGrid<D> grid = scattered_particles<D>(rng, 3000, -0.05, 1.05, true, radius, ps);
  std::vector<double> scale(ps.size());
  for (std::size_t i = 0; i < ps.size(); ++i) scale[i] = ps.x[0][i] < 0.3 ? 0.25 : ps.x[0][i] < 0.6 ? 0.5 : 1.0;
  CellList<D> cells;
  cells.build(grid, ps);
  NeighbourList plain, sub;
  build_neighbour_list(ps, cells, radius, plain, scale.data());
  ASSERT_FALSE(cells.has_sub_cells());
  cells.index_sub_cells(grid, ps, scale.data(), 4);
  ASSERT_TRUE(cells.has_sub_cells());
  build_neighbour_list(ps, cells, radius, sub, scale.data());
  ASSERT_EQ(sub.start, plain.start);
  ASSERT_EQ(sub.first_wall, plain.first_wall);
  ASSERT_EQ(sub.index, plain.index);
  std::size_t pairs = 0;
  for (std::size_t i = 0; i < ps.size(); ++i) {
    std::set<std::size_t> listed(sub.index.begin() + sub.start[i], sub.index.begin() + sub.start[i + 1]), brute;
    for (std::size_t j = 0; j < ps.size(); ++j) {
      if (j == i || (ps.kind[i] == Kind::Wall && ps.kind[j] == Kind::Wall)) continue;
      double r2 = 0.0;
      for (int d = 0; d < D; ++d) r2 += std::pow(ps.x[d][i] - ps.x[d][j], 2);
      const double s = 0.5 * (scale[i] + scale[j]);
      if (r2 < radius * radius * s * s) brute.insert(j);
    }
    ASSERT_EQ(listed, brute) << "particle " << ps.gid[i];
    pairs += listed.size();
  }
  EXPECT_GT(pairs, ps.size());  // the check saw pairs, not empty lists
}

TEST(Neighbours, SubCellListsEqualThePlainScan2D) { check_sub_cell_lists<2>(4); }
TEST(Neighbours, SubCellListsEqualThePlainScan3D) { check_sub_cell_lists<3>(5); }

TEST(Neighbours, SortKeepsEveryParticleOnce) {
  ParticleSet<3> ps;
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int i = 0; i < 500; ++i) ps.push_back(i, Kind::Material, {u(rng), u(rng), u(rng)}, 1.0, 1.0, 0.0);
  ps.n_owned = ps.size();
  CellGrid<3> grid({0, 0, 0}, {1, 1, 1}, 0.1);
  sort_by_cell(grid, ps, 0, ps.size());
  std::vector<std::int64_t> ids = ps.gid;
  std::sort(ids.begin(), ids.end());
  for (int i = 0; i < 500; ++i) ASSERT_EQ(ids[i], i);
}
