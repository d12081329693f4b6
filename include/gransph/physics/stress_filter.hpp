#pragma once
// Shepard (zeroth-order) kernel average of the stress over the material neighbourhood:
//   s~_i = sum_j s_j V_j W_ij / sum_j V_j W_ij   (j material, i included),
// used two ways: every few steps as a filter that removes the particle-to-particle pressure
// noise SPH stress integration builds up (-stress_filter_every), and as the reference from
// which that noise is measured (pressure_noise). Walls are left out, so a particle next to a
// wall is averaged over the material only.
#include <array>
#include <cmath>
#include <vector>

#include "gransph/neighbours/neighbour_list.hpp"
#include "gransph/particles/particle_set.hpp"
#include "gransph/physics/kernels.hpp"

namespace gransph {

template <int D>
struct ShepardAverage {
  std::array<std::vector<double>, 6> s;  // averaged stress of the owned particles
  std::vector<double> completeness;      // sum_j V_j W_ij: 1 with a full material neighbourhood
};

/// `scale`: each particle's smoothing-length scale in a refined run (kernels.hpp), else null.
template <class Geo, class Kernel, int D = Geo::dim>
void shepard_average_stress(const ParticleSet<D>& ps, const NeighbourList& nl, const Kernel& kernel, const Geo& geo,
                            ShepardAverage<D>& out, const double* scale = nullptr) {
  const std::size_t n = ps.n_owned;
  for (auto& c : out.s) c.assign(n, 0.0);
  out.completeness.assign(n, 0.0);
  const double r2max = Kernel::support * kernel.h * Kernel::support * kernel.h;
  const double w0 = kernel.W(0.0);
  for (std::size_t i = 0; i < n; ++i) {
    if (ps.kind[i] != Kind::Material) continue;
    double vi = geo.pair_mass(ps.mass[i], ps.x[0][i]) / ps.rho[i] * (scale ? w0 * kernel_scale_factor<D>(1.0 / scale[i]) : w0);
    double sum[6], weight = vi;
    for (int c = 0; c < 6; ++c) sum[c] = vi * ps.s[c][i];
    nl.for_each(i, [&](std::size_t j) {
      if (ps.kind[j] != Kind::Material) return;
      double r2 = 0.0;
      for (int d = 0; d < D; ++d) r2 += (ps.x[d][i] - ps.x[d][j]) * (ps.x[d][i] - ps.x[d][j]);
      const double inv_s = scale ? pair_inv_scale(scale[i], scale[j]) : 1.0;
      if (r2 * inv_s * inv_s >= r2max) return;
      const double kw = scale ? kernel.W(std::sqrt(r2) * inv_s) * kernel_scale_factor<D>(inv_s) : kernel.W(std::sqrt(r2));
      const double w = geo.pair_mass(ps.mass[j], ps.x[0][j]) / ps.rho[j] * kw;
      weight += w;
      for (int c = 0; c < 6; ++c) sum[c] += w * ps.s[c][j];
    });
    for (int c = 0; c < 6; ++c) out.s[c][i] = sum[c] / weight;
    out.completeness[i] = weight;
  }
}

}  // namespace gransph
