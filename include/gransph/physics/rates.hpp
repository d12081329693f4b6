#pragma once
// Pass 1 over neighbour pairs: velocity gradient (thesis eqs. 3.2.30-31), continuity density
// rate (3.2.28) and, optionally, summation density (3.2.29). Gather form: each owned material
// particle sums over its neighbours, so there is no write conflict and the order is fixed.
#include <array>
#include <cmath>
#include <vector>

#include "gransph/neighbours/cell_list.hpp"
#include "gransph/particles/particle_set.hpp"

namespace gransph {

/// Neighbours of each owned particle within the kernel support (itself excluded), in the
/// fixed visiting order of the cell list: found once per step by the rates pass and reused by
/// the force pass. CSR layout: the neighbours of i are index[start[i] .. start[i+1]).
struct NeighbourList {
  std::vector<std::uint32_t> start, index;
};

template <int D>
struct Rates {
  std::vector<std::array<double, D * D>> grad_v;  // L[a*D+b] = dv_a/dx_b
  std::vector<double> rho_sum;                    // summation density (if requested)
  NeighbourList neighbours;                       // of owned material particles
};

template <int D>
bool invert(const std::array<double, D * D>& m, std::array<double, D * D>& inv, double min_det) {
  if constexpr (D == 2) {
    const double det = m[0] * m[3] - m[1] * m[2];
    if (!(det > min_det)) return false;
    inv = {m[3] / det, -m[1] / det, -m[2] / det, m[0] / det};
  } else {
    const double c00 = m[4] * m[8] - m[5] * m[7], c01 = m[5] * m[6] - m[3] * m[8],
                 c02 = m[3] * m[7] - m[4] * m[6];
    const double det = m[0] * c00 + m[1] * c01 + m[2] * c02;
    if (!(det > min_det)) return false;
    const double id = 1.0 / det;
    inv = {c00 * id, (m[2] * m[7] - m[1] * m[8]) * id, (m[1] * m[5] - m[2] * m[4]) * id,
           c01 * id, (m[0] * m[8] - m[2] * m[6]) * id, (m[2] * m[3] - m[0] * m[5]) * id,
           c02 * id, (m[1] * m[6] - m[0] * m[7]) * id, (m[0] * m[4] - m[1] * m[3]) * id};
  }
  return true;
}

/// Compute rates for owned material particles. With `correct`, the gradient is multiplied by
/// the inverse of the discrete gradient of position, which makes it exact for linear velocity
/// fields (also next to walls and the free surface); where that matrix is near singular (a
/// particle with too few neighbours) the raw SPH gradient is kept.
template <int D, class Kernel>
void compute_rates(const ParticleSet<D>& ps, const CellList<D>& cells, const Kernel& kernel,
                   bool correct, bool summation, Rates<D>& out) {
  const std::size_t n = ps.n_owned;
  out.grad_v.resize(n);
  if (summation) out.rho_sum.resize(n);
  auto& nl = out.neighbours;
  nl.start.resize(n + 1);
  nl.index.clear();
  const double r2max = Kernel::support * kernel.h * Kernel::support * kernel.h;
  for (std::size_t i = 0; i < n; ++i) {
    nl.start[i] = static_cast<std::uint32_t>(nl.index.size());
    if (ps.kind[i] != Kind::Material) continue;
    std::array<double, D * D> g{}, m{};
    double rho_sum = 0.0;
    std::array<double, D> xi, vi;
    for (int d = 0; d < D; ++d) xi[d] = ps.x[d][i], vi[d] = ps.v[d][i];
    cells.for_each_candidate(i, [&](std::size_t j) {
      std::array<double, D> xij;
      double r2 = 0.0;
      for (int d = 0; d < D; ++d) {
        xij[d] = xi[d] - ps.x[d][j];
        r2 += xij[d] * xij[d];
      }
      if (r2 >= r2max) return;
      const double r = std::sqrt(r2);
      if (summation) rho_sum += ps.mass[j] * kernel.W(r);
      if (j == i) return;
      nl.index.push_back(static_cast<std::uint32_t>(j));
      const double vf = ps.mass[j] / ps.rho[j] * kernel.F(r);  // V_j F(r): grad_i W = xij F
      for (int a = 0; a < D; ++a) {
        const double dva = ps.v[a][j] - vi[a];
        const double dxa = -xij[a];
        for (int b = 0; b < D; ++b) {
          g[a * D + b] += dva * xij[b] * vf;
          m[a * D + b] += dxa * xij[b] * vf;
        }
      }
    });
    std::array<double, D * D> minv;
    if (correct && invert<D>(m, minv, 0.5)) {
      std::array<double, D * D> c{};
      for (int a = 0; a < D; ++a)
        for (int b = 0; b < D; ++b)
          for (int k = 0; k < D; ++k) c[a * D + b] += g[a * D + k] * minv[k * D + b];
      g = c;
    }
    out.grad_v[i] = g;
    if (summation) out.rho_sum[i] = rho_sum;
  }
  nl.start[n] = static_cast<std::uint32_t>(nl.index.size());
}

}  // namespace gransph
