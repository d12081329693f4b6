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
#include <stdexcept>
#include <type_traits>
#include <vector>

#include "gransph/neighbours/cell_list.hpp"
#include "gransph/particles/particle_set.hpp"
#include "gransph/core/lanes.hpp"

namespace gransph {

/// The neighbours of each owned particle i: material neighbours first, then wall neighbours.
/// Material particles list every particle in range; wall particles list material only (they
/// only extrapolate from it).
///
/// The lists are the largest structure of a run, so they are stored in 16-bit slots. A
/// particle's neighbours lie in one or two runs of indices (particles are stored in cell order;
/// a list that crosses a seam of that order, or that holds ghosts, stored after the owned
/// particles, has a second run). A "narrow" list is two base indices and one slot per entry:
/// 15 bits of offset and one bit for the base it adds to, so each run may span 32,768 indices.
/// Any other list is "wide": two slots per entry, a plain 32-bit index at an even slot. Both
/// decode to the same indices in the same order, so no sum depends on which form a list took.
class NeighbourList {
 public:
  static constexpr std::uint32_t kWide = 0xffffffffu;

  /// How a list with these entries would be stored: wide, or narrow with its two bases.
  struct Form {
    bool wide;
    std::uint32_t base[2];
  };
  Form form_of(const std::uint32_t* material, std::size_t nm, const std::uint32_t* walls, std::size_t nw) const {
    std::uint32_t lo = kWide;
    for (std::size_t k = 0; k < nm; ++k) lo = std::min(lo, material[k]);
    for (std::size_t k = 0; k < nw; ++k) lo = std::min(lo, walls[k]);
    if (nm + nw == 0) return {false, {0u, 0u}};
    // The second run: the smallest index beyond the first's reach.
    std::uint32_t lo2 = kWide, hi2 = 0;
    auto second = [&](const std::uint32_t* e, std::size_t c) {
      for (std::size_t k = 0; k < c; ++k)
        if (e[k] - lo > run_span) lo2 = std::min(lo2, e[k]), hi2 = std::max(hi2, e[k]);
    };
    second(material, nm);
    second(walls, nw);
    if (lo2 == kWide) return {false, {lo, lo}};
    return {hi2 - lo2 > run_span, {lo, lo2}};
  }
  /// Slots a list takes (at most: a wide one may need one more for alignment).
  static std::size_t slots_of(const Form& f, std::size_t entries) { return f.wide ? 2 * entries + 1 : entries; }

  /// Lists for n owned particles, in about `expected_slots` slots.
  void begin(std::size_t n, std::size_t expected_slots) {
    start_.resize(n + 1);
    first_wall_.resize(n);
    base_.resize(2 * n);
    const std::size_t expect = expected_slots + 2 * kLanes + 2;
    if (slots_.capacity() < expect) {
      std::vector<std::uint16_t>().swap(slots_);  // release first: the peak holds one buffer
      slots_.reserve(expect);
    }
    slots_.clear();
    wide_ = 0;
    entries_ = 0;
    max_count_ = 0;
  }
  /// Particle i's list (particles in order from 0): nm material then nw wall neighbours.
  void add(std::size_t i, const std::uint32_t* material, std::size_t nm, const std::uint32_t* walls, std::size_t nw) {
    const Form f = form_of(material, nm, walls, nw);
    // Grown by 1/16 when full, not doubled: the first build's estimate may fall a little short.
    const std::size_t need = slots_.size() + slots_of(f, nm + nw) + 2 * kLanes;
    if (need > slots_.capacity()) slots_.reserve(need + slots_.size() / 16);
    start_[i] = static_cast<std::uint32_t>(slots_.size());
    if (f.wide && slots_.size() % 2) slots_.push_back(0);  // a wide list's entries at an even slot
    base_[2 * i] = f.wide ? kWide : f.base[0];
    base_[2 * i + 1] = f.base[1];
    auto put = [&](const std::uint32_t* e, std::size_t c) {
      for (std::size_t k = 0; k < c; ++k) {
        if (f.wide) {
          slots_.push_back(static_cast<std::uint16_t>(e[k] & 0xffffu));
          slots_.push_back(static_cast<std::uint16_t>(e[k] >> 16));
        } else {
          const bool upper = e[k] - f.base[0] > run_span;
          slots_.push_back(static_cast<std::uint16_t>((e[k] - f.base[upper]) | (upper ? 0x8000u : 0u)));
        }
      }
    };
    put(material, nm);
    first_wall_[i] = static_cast<std::uint32_t>(slots_.size());
    put(walls, nw);
    wide_ += f.wide;
    entries_ += nm + nw;
    max_count_ = std::max(max_count_, static_cast<int>(nm + nw));
  }
  /// Particle i's list as it is in `from` (lists for the same particles).
  void copy_list(std::size_t i, const NeighbourList& from) {
    const std::uint32_t b = from.entries_at(i), w = from.first_wall_[i], e = from.start_[i + 1];
    const std::size_t need = slots_.size() + (e - b) + 1 + 2 * kLanes;
    if (need > slots_.capacity()) slots_.reserve(need + slots_.size() / 16);
    start_[i] = static_cast<std::uint32_t>(slots_.size());
    if (from.wide(i) && slots_.size() % 2) slots_.push_back(0);
    first_wall_[i] = static_cast<std::uint32_t>(slots_.size()) + (w - b);
    base_[2 * i] = from.base_[2 * i];
    base_[2 * i + 1] = from.base_[2 * i + 1];
    slots_.insert(slots_.end(), from.slots_.begin() + b, from.slots_.begin() + e);
    wide_ += from.wide(i);
    entries_ += static_cast<std::size_t>(from.count(i));
    max_count_ = std::max(max_count_, from.count(i));
  }
  /// After the last particle's list.
  void end() {
    start_.back() = static_cast<std::uint32_t>(slots_.size());
    slots_.insert(slots_.end(), 2 * kLanes, 0u);
    scratch_.resize(static_cast<std::size_t>(max_count_) + kLanes);
  }

  std::size_t size() const { return first_wall_.size(); }
  bool wide(std::size_t i) const { return base_[2 * i] == kWide; }
  int count(std::size_t i) const { return slots_in(entries_at(i), start_[i + 1], i); }
  int material_count(std::size_t i) const { return slots_in(entries_at(i), first_wall_[i], i); }
  /// The longest list's length.
  int max_count() const { return max_count_; }

  /// Particle i's list as plain indices in `out` (room for max_count() + kLanes), followed by
  /// kLanes copies of its first entry, so a pair loop may read whole blocks of lanes past the
  /// end. The pair loops read the decoded list: a lane loop that decoded its own indices would
  /// have to move each one from a vector register to the scalar loads that gather the
  /// neighbour's data (on cores that emulate gathers), which made both passes 1.7x slower.
  const std::uint32_t* decode(std::size_t i, std::uint32_t* out) const {
    const int c = count(i);
    if (wide(i)) {
      const AliasedU32* e = reinterpret_cast<const AliasedU32*>(slots_.data() + entries_at(i));
      for (int k = 0; k < c; ++k) out[k] = e[k];
    } else {
      const std::uint16_t* o = slots_.data() + start_[i];
      const std::uint32_t b0 = base_[2 * i], b1 = base_[2 * i + 1];
      for (int k = 0; k < c; ++k) out[k] = narrow_entry(o[k], b0, b1);
    }
    const std::uint32_t pad = c > 0 ? out[0] : 0u;
    for (int k = c; k < c + kLanes; ++k) out[k] = pad;
    return out;
  }
  /// Particle i's list decoded (as decode) into the list's own buffer: valid until the list
  /// decodes again (any of decoded, for_each, for_each_wall, entries).
  const std::uint32_t* decoded(std::size_t i) const { return decode(i, buffer()); }
  /// f(j) for each neighbour of i, in order; for_each_wall: its wall neighbours only.
  template <class F>
  void for_each(std::size_t i, F&& f) const {
    const std::uint32_t* e = decode(i, buffer());
    for (int k = 0, c = count(i); k < c; ++k) f(static_cast<std::size_t>(e[k]));
  }
  template <class F>
  void for_each_wall(std::size_t i, F&& f) const {
    const std::uint32_t* e = decode(i, buffer());
    for (int k = material_count(i), c = count(i); k < c; ++k) f(static_cast<std::size_t>(e[k]));
  }
  /// Whether any neighbour of i meets `test` (stops at the first). Read from the slots as it
  /// goes: a decode would write the whole list first.
  template <class F>
  bool any_of(std::size_t i, F&& test) const {
    const int c = count(i);
    if (wide(i)) {
      const AliasedU32* e = reinterpret_cast<const AliasedU32*>(slots_.data() + entries_at(i));
      for (int k = 0; k < c; ++k)
        if (test(static_cast<std::size_t>(e[k]))) return true;
      return false;
    }
    const std::uint16_t* o = slots_.data() + start_[i];
    const std::uint32_t b0 = base_[2 * i], b1 = base_[2 * i + 1];
    for (int k = 0; k < c; ++k)
      if (test(static_cast<std::size_t>(narrow_entry(o[k], b0, b1)))) return true;
    return false;
  }
  std::vector<std::uint32_t> entries(std::size_t i) const {
    const std::uint32_t* e = decode(i, buffer());
    return std::vector<std::uint32_t>(e, e + count(i));
  }
  std::vector<std::uint32_t> material_entries(std::size_t i) const {
    std::vector<std::uint32_t> e = entries(i);
    e.resize(static_cast<std::size_t>(material_count(i)));
    return e;
  }
  std::vector<std::uint32_t> wall_entries(std::size_t i) const {
    std::vector<std::uint32_t> e = entries(i);
    e.erase(e.begin(), e.begin() + material_count(i));
    return e;
  }
  /// Every list's entries, material part then wall part, with a separator after each part.
  std::vector<std::uint32_t> flattened() const {
    std::vector<std::uint32_t> all;
    for (std::size_t i = 0; i < size(); ++i) {
      const auto m = material_entries(i), w = wall_entries(i);
      all.insert(all.end(), m.begin(), m.end());
      all.push_back(kWide);
      all.insert(all.end(), w.begin(), w.end());
      all.push_back(kWide);
    }
    return all;
  }
  std::size_t total_entries() const { return entries_; }
  std::size_t wide_lists() const { return wide_; }
  std::size_t slots() const { return slots_.size(); }
  std::size_t bytes() const {
    return (start_.capacity() + first_wall_.capacity() + base_.capacity()) * sizeof(std::uint32_t) +
           slots_.capacity() * sizeof(std::uint16_t);
  }

  /// The span of one run of a narrow list: 32,767; smaller only in tests, to make two-run and
  /// wide lists where a small scene would have none.
  std::uint32_t run_span = 0x7fffu;

 private:
  /// GCC's may_alias: a wide list's 32-bit entries are read from the 16-bit slots they are stored in
  /// (little-endian: the low half first; x86-64 and AArch64).
  using AliasedU32 = std::uint32_t __attribute__((may_alias));
  static_assert(sizeof(std::uint32_t) == 2 * sizeof(std::uint16_t));

  /// A narrow list's entry: 15 bits of offset from the base its top bit chooses.
  static std::uint32_t narrow_entry(std::uint16_t slot, std::uint32_t b0, std::uint32_t b1) {
    return (slot & 0x7fffu) + (slot & 0x8000u ? b1 : b0);
  }
  /// The slot of i's first entry: a wide list's start may hold one slot of padding before it.
  std::uint32_t entries_at(std::size_t i) const { return start_[i] + (wide(i) ? start_[i] % 2 : 0u); }
  int slots_in(std::uint32_t b, std::uint32_t e, std::size_t i) const {
    return static_cast<int>(wide(i) ? (e - b) / 2 : e - b);
  }
  // The one-list scratch of for_each and the like (a rank runs one thread).
  std::uint32_t* buffer() const { return scratch_.data(); }

  std::vector<std::uint32_t> start_, first_wall_;  // slot of each list and of its wall part
  std::vector<std::uint32_t> base_;                // two per list: narrow lists' bases; kWide first for a wide one
  std::vector<std::uint16_t> slots_;
  mutable std::vector<std::uint32_t> scratch_;
  std::size_t wide_ = 0, entries_ = 0;
  int max_count_ = 0;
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
  const float* X[D];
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
  // Room for every candidate of one particle (not one slot per particle held: 4 bytes per
  // particle for the whole run).
  thread_local std::vector<std::uint32_t> found_buffer;
  if (found_buffer.size() < cells.max_candidates()) found_buffer.resize(cells.max_candidates());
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
  if (cells.has_split_cells()) throw std::logic_error("neighbour search: cells split between ranks need the sub-cell search");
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
  thread_local std::vector<std::uint32_t> material, walls;
  if (nl.slots() == 0) {
    constexpr std::size_t stride = 16;
    std::size_t sampled = 0, found = 0;
    for (std::size_t i = 0; i < n; i += stride, ++sampled) {
      material.clear();
      detail::for_each_neighbour_in_range(ps, cells, r2max, i, scale,
                                          [&](std::size_t j) { material.push_back(static_cast<std::uint32_t>(j)); });
      found += NeighbourList::slots_of(nl.form_of(material.data(), material.size(), nullptr, 0), material.size());
    }
    expect = sampled ? static_cast<std::size_t>(1.06 * static_cast<double>(found) * n / sampled) : 0;
  } else {
    expect = nl.slots() + nl.slots() / 32;
  }
  nl.begin(n, expect);
  for (std::size_t i = 0; i < n; ++i) {
    material.clear();
    walls.clear();
    detail::for_each_neighbour_in_range(ps, cells, r2max, i, scale, [&](std::size_t j) {
      (ps.kind[j] == Kind::Material ? material : walls).push_back(static_cast<std::uint32_t>(j));
    });
    nl.add(i, material.data(), material.size(), walls.data(), walls.size());
  }
  nl.end();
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
  // Room for the last compaction's pairs and a little more; it grows only if a list needs it.
  out.begin(n, out.slots() ? out.slots() + out.slots() / 32 : lists.slots() / 2);
  const double* X[D];
  for (int d = 0; d < D; ++d) X[d] = ps.x_pair[d].data();
  thread_local std::vector<std::uint32_t> kept[2];
  // Each part's in-range entries: the distances for a block of lanes at once, then the indices
  // written without a branch (each written, the count advanced by the outcome).
  auto part = [&](auto refined_tag, std::size_t i, const std::uint32_t* list, int count,
                  std::vector<std::uint32_t>& into) {
    constexpr bool refined = decltype(refined_tag)::value;
    into.resize(static_cast<std::size_t>(count) + kLanes);
    std::uint32_t* dst = into.data();
    std::size_t m = 0;
    double xi[D];
    for (int d = 0; d < D; ++d) xi[d] = X[d][i];
    const double s_i = refined ? scale[i] : 1.0;
    for (int k0 = 0; k0 < count; k0 += kLanes) {
      int keep[kLanes];
#pragma omp simd
      for (int l = 0; l < kLanes; ++l) {
        const std::size_t j = list[k0 + l];  // past the part's end: a valid index (decode)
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
    into.resize(m);
  };
  for (std::size_t i = 0; i < n; ++i) {
    if (redo != nullptr && !redo[i]) {  // a list kept: copied as it was
      out.copy_list(i, *previous);
      continue;
    }
    const std::uint32_t* list = lists.decoded(i);
    const int m = lists.material_count(i), c = lists.count(i);
    auto both = [&](auto refined_tag) {
      part(refined_tag, i, list, m, kept[0]);
      part(refined_tag, i, list + m, c - m, kept[1]);
    };
    scale ? both(std::true_type{}) : both(std::false_type{});
    out.add(i, kept[0].data(), kept[0].size(), kept[1].data(), kept[1].size());
  }
  out.end();
}

}  // namespace gransph
