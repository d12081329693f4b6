#pragma once
// One part of a pair pass split around a ghost refresh (doc/parallel.md, "Overlap"): the owned
// particles it visits and the particles (owned and ghosts) whose per-particle data it prepares.
// A pass run as an interior part (lists that hold no ghost, visited while the ghosts' new values
// are in flight) and then a boundary part gives every particle the sums of the whole pass, bit
// for bit: each particle's sums run over its own list in the list's order.
#include <cstddef>
#include <cstdint>
#include <limits>

namespace gransph {

struct PassPart {
  bool subset = false;                   // visit only visit[0, count); else every owned particle
  const std::uint32_t* visit = nullptr;  // the owned particles to visit, in order
  std::size_t count = 0;
  std::size_t prepare_begin = 0;         // per-particle data prepared for [prepare_begin, prepare_end)
  std::size_t prepare_end = std::numeric_limits<std::size_t>::max();
  bool first = true;                     // the pass's set-up runs with its first part
  bool last = true;                      // and what it finishes after all particles with its last

  /// The whole pass in one part.
  static PassPart whole() { return {}; }
  std::size_t size(std::size_t n_owned) const { return subset ? count : n_owned; }
  std::size_t operator[](std::size_t q) const { return subset ? visit[q] : q; }
  std::size_t prepare_to(std::size_t n) const { return prepare_end < n ? prepare_end : n; }
};

}  // namespace gransph
