#pragma once
// Verlet neighbour lists with a skin. Built from the reference positions x_ref (the positions
// at the last rebuild) with radius support * (1 + skin), and reused until some particle has
// moved more than half the skin, so the pair passes between rebuilds test only ~(1+skin)^D
// times the true neighbours instead of the 3^D cells' worth of candidates. A list keeps the
// cell list's visiting order (cells in a fixed order, global-id order within a cell), which
// makes every particle's sum over neighbours independent of the decomposition.
#include <cstdint>
#include <vector>

#include "gransph/neighbours/cell_list.hpp"
#include "gransph/particles/particle_set.hpp"

namespace gransph {

/// CSR layout: the neighbours of owned particle i are index[start[i] .. start[i+1]).
/// Material particles list every particle in range; wall particles list material only (they
/// only extrapolate from it).
struct NeighbourList {
  std::vector<std::uint32_t> start, index;
};

template <int D>
void build_neighbour_list(const ParticleSet<D>& ps, const CellList<D>& cells, double radius,
                          NeighbourList& nl) {
  const std::size_t n = ps.n_owned;
  const double r2max = radius * radius;
  nl.start.resize(n + 1);
  nl.index.clear();
  for (std::size_t i = 0; i < n; ++i) {
    nl.start[i] = static_cast<std::uint32_t>(nl.index.size());
    const bool wall = ps.kind[i] != Kind::Material;
    std::array<double, D> xi;
    for (int d = 0; d < D; ++d) xi[d] = ps.x_ref[d][i];
    cells.for_each_candidate(i, [&](std::size_t j) {
      if (j == i || (wall && ps.kind[j] != Kind::Material)) return;
      double r2 = 0.0;
      for (int d = 0; d < D; ++d) {
        const double dx = xi[d] - ps.x_ref[d][j];
        r2 += dx * dx;
      }
      if (r2 < r2max) nl.index.push_back(static_cast<std::uint32_t>(j));
    });
  }
  nl.start[n] = static_cast<std::uint32_t>(nl.index.size());
}

}  // namespace gransph
