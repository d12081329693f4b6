// Cell-list neighbour search equals brute force on random particles, and visits each cell's
// particles in global-id order.
#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <set>

#include "gransph/neighbours/cell_list.hpp"
#include "gransph/core/settings.hpp"
#include "gransph/neighbours/mirror_ghosts.hpp"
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
// among the material, and particles beyond the grid (clamped into its edge cells). With
// `sorted_by_sub_cell` the particles are ordered by sub-cell within their cell, as a refined
// run orders them (each cell's groups then come in index order); without, by global id within
// the cell, and the search puts each cell's finds back in order itself.
template <int D>
void check_sub_cell_lists(unsigned seed, bool sorted_by_sub_cell) {
  std::mt19937 rng(seed);
  ParticleSet<D> ps;
  const double radius = 0.2;
  CellGrid<D> grid = scattered_particles<D>(rng, 3000, -0.05, 1.05, true, radius, ps);
  grid.sub_divisions = 4;
  if (sorted_by_sub_cell) sort_by_cell(grid, ps, 0, ps.size());
  std::vector<double> scale(ps.size());
  for (std::size_t i = 0; i < ps.size(); ++i) scale[i] = ps.x[0][i] < 0.3 ? 0.25 : ps.x[0][i] < 0.6 ? 0.5 : 1.0;
  CellList<D> cells;
  cells.build(grid, ps);
  NeighbourList plain, sub;
  build_neighbour_list(ps, cells, radius, plain, scale.data());
  ASSERT_FALSE(cells.has_sub_cells());
  cells.index_sub_cells(grid, ps, scale.data());
  ASSERT_TRUE(cells.has_sub_cells());
  build_neighbour_list(ps, cells, radius, sub, scale.data());
  ASSERT_EQ(sub.flattened(), plain.flattened());
  std::size_t pairs = 0;
  for (std::size_t i = 0; i < ps.size(); ++i) {
    const auto entries = sub.entries(i);
    std::set<std::size_t> listed(entries.begin(), entries.end()), brute;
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

TEST(Neighbours, SubCellListsEqualThePlainScan2D) {
  check_sub_cell_lists<2>(4, true);
  check_sub_cell_lists<2>(4, false);
}
TEST(Neighbours, SubCellListsEqualThePlainScan3D) {
  check_sub_cell_lists<3>(5, true);
  check_sub_cell_lists<3>(5, false);
}

// Sorted on a grid with sub-cells, each cell's particles are grouped by sub-cell, each group in
// global-id order; the cells themselves stay contiguous, in Morton order.
TEST(Neighbours, SortByCellGroupsSubCells3D) {
  std::mt19937 rng(6);
  ParticleSet<3> ps;
  CellGrid<3> grid = scattered_particles<3>(rng, 2000, 0.0, 1.0, false, 0.2, ps);
  grid.sub_divisions = 4;
  sort_by_cell(grid, ps, 0, ps.size());
  std::set<std::int64_t> cells_seen;
  std::int64_t last_cell = -1, last_gid = -1;
  int last_sub = -1;
  for (std::size_t i = 0; i < ps.size(); ++i) {
    std::array<int, 3> c;
    std::array<double, 3> p;
    for (int d = 0; d < 3; ++d) p[d] = ps.x_ref[d][i], c[d] = grid.coord(d, p[d]);
    const std::int64_t cell = grid.key(c);
    const int sub = grid.sub_cell(c, p);
    if (cell != last_cell) {
      ASSERT_TRUE(cells_seen.insert(cell).second) << "cell " << cell << " is split";
    } else {
      ASSERT_GE(sub, last_sub) << "particle " << ps.gid[i];
      if (sub == last_sub) {
        ASSERT_GT(ps.gid[i], last_gid);
      }
    }
    last_cell = cell, last_sub = sub, last_gid = ps.gid[i];
  }
}

namespace {

/// Pair lists compacted from the neighbour lists after the particles have moved: each must be
/// exactly the entries of its neighbour list within the pair radius at x_pair (scaled by the
/// pair's mean scale where `refined`), in the neighbour list's order, material part and wall
/// part apart.
template <int D>
void check_pair_lists(unsigned seed, bool refined) {
  std::mt19937 rng(seed);
  ParticleSet<D> ps;
  const double radius = 0.1;
  const CellGrid<D> grid = scattered_particles<D>(rng, 2500, -0.05, 1.05, true, radius, ps);
  std::vector<double> scale(ps.size(), 1.0);
  if (refined)
    for (std::size_t i = 0; i < ps.size(); ++i) scale[i] = ps.x[0][i] < 0.5 ? 0.5 : 1.0;
  CellList<D> cells;
  cells.build(grid, ps);
  NeighbourList lists, pairs;
  build_neighbour_list(ps, cells, radius, lists, refined ? scale.data() : nullptr);
  // Moved by up to a few percent of the radius since the lists were built, as between rebuilds.
  std::uniform_real_distribution<double> jiggle(-0.02, 0.02);
  for (int d = 0; d < D; ++d)
    for (std::size_t i = 0; i < ps.size(); ++i) ps.x_pair[d][i] = ps.x[d][i] + jiggle(rng);
  const double pair_radius = 0.8 * radius;
  compact_in_range(ps, lists, pair_radius, refined ? scale.data() : nullptr, pairs);
  ASSERT_EQ(pairs.size(), lists.size());
  std::size_t kept = 0;
  for (std::size_t i = 0; i < ps.n_owned; ++i) {
    std::vector<std::uint32_t> expect[2], got[2];
    const auto listed = lists.entries(i);
    for (std::size_t q = 0; q < listed.size(); ++q) {
      const std::size_t j = listed[q];
      double r2 = 0.0;
      for (int d = 0; d < D; ++d) r2 += std::pow(ps.x_pair[d][i] - ps.x_pair[d][j], 2);
      const double s = 0.5 * (scale[i] + scale[j]);
      if (r2 < pair_radius * pair_radius * s * s) expect[q >= static_cast<std::size_t>(lists.material_count(i))].push_back(listed[q]);
    }
    got[0] = pairs.material_entries(i);
    got[1] = pairs.wall_entries(i);
    ASSERT_EQ(got[0], expect[0]) << "material part of particle " << ps.gid[i];
    ASSERT_EQ(got[1], expect[1]) << "wall part of particle " << ps.gid[i];
    kept += got[0].size() + got[1].size();
  }
  // Some entries left out, most kept: the check saw both outcomes.
  EXPECT_GT(kept, lists.total_entries() / 4);
  EXPECT_LT(kept, lists.total_entries());
  EXPECT_EQ(kept, pairs.total_entries());
  // The pair loops may read a block of lanes past any list: valid indices there.
  std::vector<std::uint32_t> decoded(static_cast<std::size_t>(pairs.max_count()) + kLanes);
  for (std::size_t i = 0; i < ps.n_owned; ++i) {
    const std::uint32_t* list = pairs.decode(i, decoded.data());
    for (int l = 0; l < kLanes; ++l) ASSERT_LT(list[pairs.count(i) + l], ps.size());
  }

  // Some particles move on (x_pair reset for them only, as between rebuilds): compacting afresh
  // only their lists and their neighbours', and keeping the rest, gives the full compaction's
  // lists exactly. Redoing only the moved particles' own lists does not: the test can fail.
  std::vector<char> moved(ps.size(), 0), redo(ps.n_owned, 0), own_only(ps.n_owned, 0);
  for (std::size_t j = 0; j < ps.size(); ++j)
    if (ps.x[0][j] < 0.3) {
      moved[j] = 1;
      for (int d = 0; d < D; ++d) ps.x_pair[d][j] += jiggle(rng);
    }
  std::size_t redone = 0;
  for (std::size_t i = 0; i < ps.n_owned; ++i) {
    own_only[i] = moved[i];
    redo[i] = moved[i];
    lists.for_each(i, [&](std::size_t j) { redo[i] |= moved[j]; });
    redone += redo[i] != 0;
  }
  NeighbourList full, incremental, wrong;
  compact_in_range(ps, lists, pair_radius, refined ? scale.data() : nullptr, full);
  compact_in_range(ps, lists, pair_radius, refined ? scale.data() : nullptr, incremental, &pairs, redo.data());
  compact_in_range(ps, lists, pair_radius, refined ? scale.data() : nullptr, wrong, &pairs, own_only.data());
  EXPECT_GT(redone, ps.n_owned / 10);
  EXPECT_LT(redone, ps.n_owned * 3 / 4);
  EXPECT_EQ(incremental.flattened(), full.flattened());
  EXPECT_NE(wrong.flattened(), full.flattened());
}

}  // namespace

TEST(Neighbours, PairListsAreTheListsEntriesInRange2D) { check_pair_lists<2>(6, false); }
TEST(Neighbours, PairListsAreTheListsEntriesInRange3D) { check_pair_lists<3>(7, false); }
TEST(Neighbours, PairListsAreTheListsEntriesInRangeRefined2D) { check_pair_lists<2>(8, true); }

// A particle a few 1e-18 m off a mirror plane (a split daughter of a particle on it, in the
// flowing 3D Edinburgh quarter) has its image as close on the other side. p - origin rounds
// both onto the cell boundary, so the image fell into its source's cell, whose particles then
// were no longer consecutive: each search through that cell visited every particle stored
// between the two (tens of thousands), and the sub-cell index overlapped the next cell's. The
// grid now puts a position below a mirror plane in a cell below it, and a cell list refuses a
// cell whose particles are not consecutive.
TEST(Neighbours, ParticlesAHairOffAMirrorPlaneAreInOtherCellsThanTheirImages) {
  const double radius = 0.1;
  auto scene = [&](bool planes, ParticleSet<3>& ps) {
    std::mt19937 rng(11);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    for (int i = 0; i < 400; ++i) ps.push_back(i, Kind::Material, {u(rng), u(rng), u(rng)}, 1.0, 1.0, 0.0);
    ps.push_back(400, Kind::Material, {0.27497930642311719, 3.4694370259152007e-18, 0.5}, 1.0, 1.0, 0.0);
    ps.push_back(401, Kind::Material, {1e-17, 0.5, 0.5}, 1.0, 1.0, 0.0);
    ps.n_owned = ps.size();
    CellGrid<3> grid({-radius, -radius, 0.0}, {1.0, 1.0, 1.0}, radius);
    if (planes) grid.set_mirror_plane(0), grid.set_mirror_plane(1);
    sort_by_cell(grid, ps, 0, ps.size());
    MirrorGhosts<3> mirrors({0, 1});
    mirrors.build(ps, grid, radius);
    return grid;
  };
  {
    ParticleSet<3> ps;
    const CellGrid<3> grid = scene(false, ps);
    EXPECT_EQ(grid.coord(1, -3.4694370259152007e-18), grid.coord(1, 3.4694370259152007e-18));
    CellList<3> cells;  // the source's cell holds its image, stored after the other particles
    EXPECT_THROW(cells.build(grid, ps), std::logic_error);
  }
  ParticleSet<3> ps;
  const CellGrid<3> grid = scene(true, ps);
  EXPECT_EQ(grid.coord(1, -3.4694370259152007e-18), 0);
  EXPECT_EQ(grid.coord(1, 3.4694370259152007e-18), 1);
  EXPECT_EQ(grid.coord(1, -0.0), 0);
  EXPECT_EQ(grid.coord(1, 0.0), 1);
  EXPECT_GT(ps.size(), ps.n_owned + 50);  // images of both planes and of the corner
  CellList<3> cells;
  ASSERT_NO_THROW(cells.build(grid, ps));
  for (std::size_t i = 0; i < ps.n_owned; ++i) {
    std::vector<std::size_t> fast, brute;
    cells.for_each_candidate(i, [&](std::size_t j) {
      double r2 = 0.0;
      for (int d = 0; d < 3; ++d) r2 += std::pow(ps.x_ref[d][i] - ps.x_ref[d][j], 2);
      if (r2 < radius * radius) fast.push_back(j);
    });
    for (std::size_t j = 0; j < ps.size(); ++j) {
      double r2 = 0.0;
      for (int d = 0; d < 3; ++d) r2 += std::pow(ps.x_ref[d][i] - ps.x_ref[d][j], 2);
      if (r2 < radius * radius) brute.push_back(j);
    }
    std::sort(fast.begin(), fast.end());
    ASSERT_EQ(fast, brute) << "particle " << ps.gid[i];  // each once: no cell visited twice
  }
}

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

namespace {

/// Lists built with each particle's reach widened by its own skin over the bulk's
/// (-refine_neighbour_skin: reach s (1 + k(s)) / (1 + k_bulk), Simulation::fill_scales): after
/// every particle has moved just under its own half skin, k(s) s support / 2, in a random
/// direction, the pairs within the support (times the mean scale) that the lists miss. Scales 1,
/// 1/2 and 1/4 in bands; the finest zone's skin 1.0 against the bulk's 0.15.
template <int D>
long pairs_missed_after_moving(unsigned seed, bool widened) {
  std::mt19937 rng(seed);
  ParticleSet<D> ps;
  Settings s;
  s.neighbour_skin = 0.15;
  s.refine.radii = {0.6, 0.3};
  s.refine.neighbour_skin = {0.15, 1.0};
  const double support = 0.1, radius = support * (1.0 + s.neighbour_skin);
  CellGrid<D> grid = scattered_particles<D>(rng, 3000, 0.0, 1.0, true, radius, ps);
  grid.sub_divisions = 4;
  sort_by_cell(grid, ps, 0, ps.size());
  std::vector<double> scale(ps.size()), reach(ps.size());
  for (std::size_t i = 0; i < ps.size(); ++i) {
    scale[i] = ps.x[0][i] < 0.3 ? 0.25 : ps.x[0][i] < 0.6 ? 0.5 : 1.0;
    reach[i] = widened ? scale[i] * (1.0 + s.skin_at_scale(scale[i])) / (1.0 + s.neighbour_skin) : scale[i];
  }
  CellList<D> cells;
  cells.build(grid, ps);
  cells.index_sub_cells(grid, ps, reach.data());
  NeighbourList lists;
  build_neighbour_list(ps, cells, radius, lists, reach.data());
  std::normal_distribution<double> n01;
  for (std::size_t i = 0; i < ps.size(); ++i) {
    if (ps.kind[i] != Kind::Material) continue;  // walls stand still
    std::array<double, D> dir;
    double norm = 0.0;
    for (auto& c : dir) c = n01(rng), norm += c * c;
    const double step = 0.999 * 0.5 * s.skin_at_scale(scale[i]) * support * scale[i] / std::sqrt(norm);
    for (int d = 0; d < D; ++d) ps.x[d][i] += step * dir[d];
  }
  long missed = 0, in_range = 0;
  for (std::size_t i = 0; i < ps.n_owned; ++i) {
    if (ps.kind[i] != Kind::Material) continue;
    std::vector<std::uint32_t> listed = lists.entries(i);
    std::sort(listed.begin(), listed.end());
    for (std::size_t j = 0; j < ps.size(); ++j) {
      double r2 = 0.0;
      for (int d = 0; d < D; ++d) r2 += std::pow(ps.x[d][i] - ps.x[d][j], 2);
      const double range = support * 0.5 * (scale[i] + scale[j]);
      if (j == i || r2 >= range * range) continue;
      ++in_range;
      missed += !std::binary_search(listed.begin(), listed.end(), static_cast<std::uint32_t>(j));
    }
  }
  EXPECT_GT(in_range, static_cast<long>(ps.size())) << "the check saw pairs";
  return missed;
}

}  // namespace

// Zones with their own skins (-refine_neighbour_skin): a pair's list radius is the mean of the
// two reaches, so each particle may use up its own skin's half before a rebuild. Without the
// widening the same motion loses pairs (the check can fail).
TEST(Neighbours, ZoneSkinsListEveryPairWithinTheirParticlesSkins) {
  EXPECT_EQ(pairs_missed_after_moving<2>(9, true), 0);
  EXPECT_EQ(pairs_missed_after_moving<3>(10, true), 0);
  const long unwidened = pairs_missed_after_moving<2>(9, false);
  std::printf("pairs missed after the same motion with lists of the bulk's skin everywhere: %ld (2D)\n", unwidened);
  EXPECT_GT(unwidened, 0);
}

// The lists' 16-bit storage (neighbour_list.hpp): a list in one run of 32,768 indices, in two
// runs, and spread wider read back the same entries in order, with a valid index in every lane
// past their end; lists stored with shorter runs (more of them two-run or wide) hold the same.
TEST(Neighbours, NarrowTwoRunAndWideListsReadBackTheirEntries) {
  const std::vector<std::uint32_t> one_run = {7, 3, 32770, 9}, two_runs = {5, 100000, 6, 132000},
                                   wide = {5, 100000, 200000, 6}, walls = {99999, 4};
  NeighbourList nl;
  nl.begin(4, 16);
  nl.add(0, one_run.data(), one_run.size(), nullptr, 0);
  nl.add(1, two_runs.data(), two_runs.size(), walls.data(), walls.size());
  nl.add(2, wide.data(), wide.size(), walls.data(), walls.size());
  nl.add(3, nullptr, 0, nullptr, 0);
  nl.end();
  EXPECT_FALSE(nl.wide(0));
  EXPECT_FALSE(nl.wide(1));
  EXPECT_TRUE(nl.wide(2));
  EXPECT_EQ(nl.wide_lists(), 1u);
  EXPECT_EQ(nl.entries(0), one_run);
  EXPECT_EQ(nl.material_entries(1), two_runs);
  EXPECT_EQ(nl.wall_entries(1), walls);
  EXPECT_EQ(nl.material_entries(2), wide);
  EXPECT_EQ(nl.wall_entries(2), walls);
  EXPECT_EQ(nl.count(3), 0);
  EXPECT_EQ(nl.total_entries(), 4u + 6u + 6u);
  // Narrow lists take a slot per entry, the wide one two (and one of alignment at most).
  EXPECT_LE(nl.slots(), 4u + 6u + 2u * 6u + 1u + 2u * kLanes);
  std::vector<std::uint32_t> out(static_cast<std::size_t>(nl.max_count()) + kLanes);
  for (std::size_t i = 0; i < 3; ++i) {
    const std::uint32_t* e = nl.decode(i, out.data());
    for (int l = 0; l < kLanes; ++l) EXPECT_EQ(e[nl.count(i) + l], e[0]) << "lane past list " << i;
  }

  std::mt19937 rng(11);
  ParticleSet<3> ps;
  const double radius = 0.08;
  const CellGrid<3> grid = scattered_particles<3>(rng, 4000, -0.05, 1.05, true, radius, ps);
  CellList<3> cells;
  cells.build(grid, ps);
  NeighbourList plain, short_runs;
  short_runs.run_span = 100;
  build_neighbour_list(ps, cells, radius, plain);
  build_neighbour_list(ps, cells, radius, short_runs);
  EXPECT_EQ(plain.wide_lists(), 0u);
  EXPECT_GT(short_runs.wide_lists(), ps.size() / 20) << "wide lists with runs of 100";
  EXPECT_LT(short_runs.wide_lists(), ps.size());
  EXPECT_EQ(short_runs.flattened(), plain.flattened());
  NeighbourList pairs_plain, pairs_short;
  pairs_short.run_span = 100;
  compact_in_range(ps, plain, 0.8 * radius, nullptr, pairs_plain);
  compact_in_range(ps, short_runs, 0.8 * radius, nullptr, pairs_short);
  EXPECT_EQ(pairs_short.flattened(), pairs_plain.flattened());
  EXPECT_LT(pairs_plain.total_entries(), plain.total_entries());
}

// Runs without pair lists drop x_pair (particle_set.hpp): no visitor passes it, a set that
// keeps it takes x in its place, and a checkpoint still sees the full layout.
TEST(Neighbours, DroppedPairPositionsAreNeitherHeldNorMoved) {
  ParticleSet<3> full, dropped;
  for (int i = 0; i < 5; ++i) {
    full.push_back(i, Kind::Material, {0.1 * i, 0.2, 0.3}, 1.0, 1.0, 0.0);
    dropped.push_back(i, Kind::Material, {0.1 * i, 0.2, 0.3}, 1.0, 1.0, 0.0);
  }
  for (std::size_t i = 0; i < 5; ++i) full.x_pair[0][i] = -1.0;  // distinct from x
  dropped.drop_pair_positions();
  dropped.shrink_to_fit();
  full.shrink_to_fit();
  EXPECT_EQ(full.bytes() - dropped.bytes(), 5u * 3u * sizeof(double));
  int arrays_full = 0, arrays_dropped = 0, stored = 0;
  full.for_each_field([&](auto&) { ++arrays_full; });
  dropped.for_each_field([&](auto&) { ++arrays_dropped; });
  dropped.for_each_stored_field([&](const auto&) { ++stored; });
  EXPECT_EQ(arrays_full - arrays_dropped, 3);
  EXPECT_EQ(stored, arrays_full);
  // Moved between the two kinds of set, and reordered, each keeps what it holds.
  ParticleSet<3> keeps;
  keeps.push_back_from(dropped, 2);
  keeps.push_back_from(full, 3);
  EXPECT_EQ(keeps.x_pair[0], (std::vector<double>{0.2, -1.0}));
  dropped.push_back_from(full, 4);
  dropped.permute(0, {5, 0, 1, 2, 3, 4});
  EXPECT_TRUE(dropped.x_pair[0].empty());
  EXPECT_EQ(dropped.gid[0], 4);
  EXPECT_DOUBLE_EQ(dropped.x[0][0], 0.4);
}
