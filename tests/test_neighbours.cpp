// Cell-list neighbour search equals brute force on random particles, and visits each cell's
// particles in global-id order.
#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <set>

#include "gransph/neighbours/cell_list.hpp"

using namespace gransph;

template <int D>
void check_against_brute_force(unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  ParticleSet<D> ps;
  for (int i = 0; i < 1500; ++i) {
    std::array<double, D> p;
    for (auto& c : p) c = u(rng);
    ps.push_back(i, Kind::Material, p, 1.0, 1.0, 0.0);
  }
  ps.n_owned = ps.size();
  const double radius = 0.09;
  std::array<double, D> lo, hi;
  lo.fill(0.0);
  hi.fill(1.0);
  CellGrid<D> grid(lo, hi, radius);
  sort_by_cell(grid, ps, 0, ps.size());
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
