#pragma once
// Verlet neighbour lists with a skin. Built from the reference positions x_ref (the positions
// at the last rebuild) with radius support * (1 + skin), and reused until some particle has
// moved more than half the skin, so the pair passes between rebuilds test only ~(1+skin)^D
// times the true neighbours instead of the 3^D cells' worth of candidates. A list keeps the
// cell list's visiting order (cells in a fixed order, global-id order within a cell), material
// neighbours first and wall neighbours after them, which makes every particle's sum over
// neighbours independent of the decomposition.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <type_traits>
#include <vector>

#include "gransph/neighbours/cell_list.hpp"
#include "gransph/particles/particle_set.hpp"
#include "gransph/core/lanes.hpp"

namespace gransph {

/// CSR layout: the neighbours of owned particle i are index[start[i] .. start[i+1]), its wall
/// neighbours the tail from first_wall[i] (so the force pass keeps the wall-only terms out of
/// the long material part). Material particles list every particle in range; wall particles
/// list material only (they only extrapolate from it). `index` has kLanes spare entries past
/// the last list, so a pair loop may read a whole block of lanes past the end of any list.
struct NeighbourList {
  std::vector<std::uint32_t> start, first_wall, index;
  std::size_t bytes() const {
    return (start.capacity() + first_wall.capacity() + index.capacity()) * sizeof(std::uint32_t);
  }
};

namespace detail {
// With `scale` (refined runs) the range of a pair is the radius times (s_i + s_j) / 2.
// The candidates of each cell are collected without a branch on the test (each is written and
// the count advanced by the outcome): a branch on whether a candidate is in range is one that
// no predictor learns, and its misses were most of the cost of a rebuild.
template <int D, class F>
void for_each_neighbour_in_range(const ParticleSet<D>& ps, const CellList<D>& cells, double r2max, std::size_t i,
                                 const double* scale, F&& f) {
  const bool wall = ps.kind[i] != Kind::Material;
  std::array<double, D> xi;
  // Raw pointers: through the vectors, every candidate would reload them (the buffer writes
  // might alias them, as far as the compiler knows).
  const double* X[D];
  for (int d = 0; d < D; ++d) xi[d] = ps.x_ref[d][i], X[d] = ps.x_ref[d].data();
  const Kind* kind = ps.kind.data();
  const double s_i = scale ? scale[i] : 1.0;
  auto in_range = [&](std::size_t j) {
    double r2 = 0.0;
    for (int d = 0; d < D; ++d) {
      const double dx = xi[d] - X[d][j];
      r2 += dx * dx;
    }
    const double s = scale ? 0.5 * (s_i + scale[j]) : 1.0;
    const bool near = scale ? r2 < r2max * s * s : r2 < r2max;
    return near & (j != i) & !(wall & (kind[j] != Kind::Material));
  };
  // Room for every particle: no candidate can overflow it.
  thread_local std::vector<std::uint32_t> found_buffer;
  if (found_buffer.size() < ps.size()) found_buffer.resize(ps.size());
  std::uint32_t* const found = found_buffer.data();
  std::size_t count = 0;
  auto take = [&](std::size_t j) {
    found[count] = static_cast<std::uint32_t>(j);
    count += in_range(j);
  };
  if (scale && cells.has_sub_cells()) {
    // Only the sub-cells within reach of their coarsest particle; those found are put back in
    // index order, which within a cell is the order of the plain scan, so the lists are the
    // same. The reach has a margin of 1e-9 over the acceptance test's range.
    const double radius = std::sqrt(r2max);
    cells.for_each_candidate_near(
        i, xi.data(), [&](double s_max) { return radius * 0.5 * (s_i + s_max) * (1.0 + 1e-9); }, take,
        [&](bool in_order) {
          if (!in_order) std::sort(found, found + count);
          for (std::size_t k = 0; k < count; ++k) f(found[k]);
          count = 0;
        });
    return;
  }
  cells.for_each_candidate(i, take);
  for (std::size_t k = 0; k < count; ++k) f(found[k]);
}
}  // namespace detail

/// `scale` (refined runs, else null): each particle's smoothing-length scale; `radius` is then
/// that of scale 1 and a pair's the radius times the mean of its scales.
template <int D>
void build_neighbour_list(const ParticleSet<D>& ps, const CellList<D>& cells, double radius,
                          NeighbourList& nl, const double* scale = nullptr) {
  const std::size_t n = ps.n_owned;
  const double r2max = radius * radius;
  // The lists are the largest structure of a run: size them to fit rather than let them grow
  // to up to twice their length. The first build counts the lists of every 16th particle (in
  // cell order, an even sample of the domain) and allows 6% more; later ones expect about the
  // last size (the number in range changes slowly). Either only grows past that if it must.
  std::size_t expect = 0;
  if (nl.index.capacity() == 0) {
    constexpr std::size_t stride = 16;
    std::size_t sampled = 0, found = 0;
    for (std::size_t i = 0; i < n; i += stride, ++sampled)
      detail::for_each_neighbour_in_range(ps, cells, r2max, i, scale, [&](std::size_t) { ++found; });
    expect = sampled ? static_cast<std::size_t>(1.06 * static_cast<double>(found) * n / sampled) : 0;
  } else {
    expect = nl.index.size() + nl.index.size() / 32;
  }
  expect += kLanes;
  if (nl.index.capacity() < expect) {
    std::vector<std::uint32_t>().swap(nl.index);  // release first: the peak holds one buffer
    nl.index.reserve(expect);
  }
  nl.start.resize(n + 1);
  nl.first_wall.resize(n);
  nl.index.clear();
  std::vector<std::uint32_t> walls;
  for (std::size_t i = 0; i < n; ++i) {
    nl.start[i] = static_cast<std::uint32_t>(nl.index.size());
    walls.clear();
    detail::for_each_neighbour_in_range(ps, cells, r2max, i, scale, [&](std::size_t j) {
      (ps.kind[j] == Kind::Material ? nl.index : walls).push_back(static_cast<std::uint32_t>(j));
    });
    nl.first_wall[i] = static_cast<std::uint32_t>(nl.index.size());
    nl.index.insert(nl.index.end(), walls.begin(), walls.end());
  }
  nl.start[n] = static_cast<std::uint32_t>(nl.index.size());
  nl.index.insert(nl.index.end(), kLanes, 0u);
}

/// Pair lists: the entries of the neighbour lists `lists` closer than `radius` (times the
/// pair's mean scale with `scale`, in a refined run) at the positions x_pair, in the lists'
/// order and with their material/wall split. With radius = support (1 + pair skin) and a pair
/// skin well below the lists' own, the pair passes visit ~((1 + pair skin) / (1 + skin))^D of
/// the entries, and the compaction, which reads only positions, is redone whenever a particle
/// has moved half the pair skin since x_pair (time/simulation_neighbours.cpp). The pairs left
/// out add exactly zero in the pair loops; only the order of the lanes' sums changes.
///
/// With `previous` and `redo` (one flag per owned particle): only the lists of the particles
/// flagged are compacted afresh; the others are copied from `previous` (the last compaction of the
/// same neighbour lists), which is what a compaction would give them where none of the positions
/// it reads has changed since.
template <int D>
void compact_in_range(const ParticleSet<D>& ps, const NeighbourList& lists, double radius, const double* scale,
                      NeighbourList& out, const NeighbourList* previous = nullptr, const char* redo = nullptr) {
  const std::size_t n = ps.n_owned;
  const double limit = radius * radius;
  out.start.resize(n + 1);
  out.first_wall.resize(n);
  // Room for the last compaction's pairs and a quarter more; it grows only if a list needs it.
  if (out.index.empty()) out.index.resize(lists.index.size() / 2 + kLanes);
  const double* X[D];
  for (int d = 0; d < D; ++d) X[d] = ps.x_pair[d].data();
  std::size_t m = 0;
  // Each part's in-range entries: the distances for a block of lanes at once, then the indices
  // written without a branch (each written, the count advanced by the outcome).
  auto part = [&](auto refined_tag, std::size_t i, std::uint32_t begin, std::uint32_t end) {
    constexpr bool refined = decltype(refined_tag)::value;
    const int count = static_cast<int>(end - begin);
    if (out.index.size() < m + count + 2 * kLanes)
      out.index.resize(std::max(m + count + 2 * kLanes, out.index.size() + out.index.size() / 4));
    const std::uint32_t* list = lists.index.data() + begin;
    std::uint32_t* dst = out.index.data();
    double xi[D];
    for (int d = 0; d < D; ++d) xi[d] = X[d][i];
    const double s_i = refined ? scale[i] : 1.0;
    for (int k0 = 0; k0 < count; k0 += kLanes) {
      int keep[kLanes];
#pragma omp simd
      for (int l = 0; l < kLanes; ++l) {
        const std::size_t j = list[k0 + l];  // past the part's end: a valid index (the lists are padded)
        double r2 = 0.0;
        for (int d = 0; d < D; ++d) {
          const double dx = xi[d] - X[d][j];
          r2 += dx * dx;
        }
        const double s = refined ? 0.5 * (s_i + scale[j]) : 1.0;
        keep[l] = (k0 + l < count) & (r2 < limit * s * s);
      }
      for (int l = 0; l < kLanes; ++l) {
        dst[m] = list[k0 + l];
        m += static_cast<std::size_t>(keep[l]);
      }
    }
  };
  // A list kept: its two parts copied as they were.
  auto copy = [&](std::size_t i) {
    const std::uint32_t b = previous->start[i], w = previous->first_wall[i], e = previous->start[i + 1];
    if (out.index.size() < m + (e - b) + 2 * kLanes)
      out.index.resize(std::max(m + (e - b) + 2 * kLanes, out.index.size() + out.index.size() / 4));
    std::copy(previous->index.begin() + b, previous->index.begin() + e, out.index.begin() + static_cast<std::ptrdiff_t>(m));
    out.first_wall[i] = static_cast<std::uint32_t>(m + (w - b));
    m += e - b;
  };
  for (std::size_t i = 0; i < n; ++i) {
    out.start[i] = static_cast<std::uint32_t>(m);
    if (redo != nullptr && !redo[i]) {
      copy(i);
      continue;
    }
    auto both = [&](auto refined_tag) {
      part(refined_tag, i, lists.start[i], lists.first_wall[i]);
      out.first_wall[i] = static_cast<std::uint32_t>(m);
      part(refined_tag, i, lists.first_wall[i], lists.start[i + 1]);
    };
    scale ? both(std::true_type{}) : both(std::false_type{});
  }
  out.start[n] = static_cast<std::uint32_t>(m);
  // The pair loops read whole blocks of lanes past the last list: valid indices there.
  std::fill_n(out.index.begin() + static_cast<std::ptrdiff_t>(m), kLanes, 0u);
}

}  // namespace gransph
