#pragma once
// The largest smoothing-length scale among particles of each occupied cell (refined runs). A
// pair's range is the list radius times the mean of its two scales, so this bounds how far
// from a cell a particle can still be a neighbour of one in it: the halo sends ghosts only that
// far (halo.hpp), and mirror images are made only that close to their planes
// (mirror_ghosts.hpp).
#include <algorithm>
#include <array>
#include <cstdint>
#include <vector>

#include "gransph/neighbours/cell_grid.hpp"
#include "gransph/particles/particle_set.hpp"

namespace gransph {

template <int D>
class CellScales {
 public:
  struct Entry {
    std::int64_t key;
    double s_max;
  };

  /// From particles [0, n) of ps, sorted by cell (of x_ref; in Morton order, so the entries
  /// are put in key order after), and their scales.
  void build(const CellGrid<D>& grid, const ParticleSet<D>& ps, std::size_t n, const double* scale) {
    entries_.clear();
    for (std::size_t i = 0; i < n; ++i) {
      std::array<int, D> c;
      for (int d = 0; d < D; ++d) c[d] = grid.coord(d, ps.x_ref[d][i]);
      const std::int64_t key = grid.key(c);
      if (entries_.empty() || entries_.back().key != key) entries_.push_back(Entry{key, scale[i]});
      else entries_.back().s_max = std::max(entries_.back().s_max, scale[i]);
    }
    sort_by_key();
  }
  /// Entries received from elsewhere, put in key order, one per cell: the largest where several
  /// ranks hold particles of one cell (a cell split into partition cells, partition_grid.hpp).
  void assign_largest(std::vector<Entry> entries) {
    entries_ = std::move(entries);
    sort_by_key();
    std::size_t kept = 0;
    for (std::size_t q = 0; q < entries_.size(); ++q) {
      if (kept > 0 && entries_[kept - 1].key == entries_[q].key)
        entries_[kept - 1].s_max = std::max(entries_[kept - 1].s_max, entries_[q].s_max);
      else
        entries_[kept++] = entries_[q];
    }
    entries_.resize(kept);
  }
  const std::vector<Entry>& entries() const { return entries_; }

  /// The largest scale in cell `key`, or `absent` where none is known.
  double at(std::int64_t key, double absent) const {
    const auto it = std::lower_bound(entries_.begin(), entries_.end(), key,
                                     [](const Entry& a, std::int64_t k) { return a.key < k; });
    return it != entries_.end() && it->key == key ? it->s_max : absent;
  }
  /// The largest scale in the 3^D cells around cell c (0 where they are all empty).
  double max_around(const CellGrid<D>& grid, const std::array<int, D>& c) const {
    double s = 0.0;
    for_each_cell_around<D>(grid, c, [&](const std::array<int, D>& nc) { s = std::max(s, at(grid.key(nc), 0.0)); });
    return s;
  }

 private:
  void sort_by_key() {
    std::sort(entries_.begin(), entries_.end(), [](const Entry& a, const Entry& b) { return a.key < b.key; });
  }

  std::vector<Entry> entries_;  // in key order
};

}  // namespace gransph
