#pragma once
// Pass 2 over neighbour pairs: acceleration from the divergence of the full stress tensor
// (thesis eq. 3.2.28, symmetric form) plus Monaghan artificial viscosity and, where enabled,
// Monaghan artificial stress (physics/artificial_stress.hpp). The part contributed
// by wall particles is also returned separately: the wall's normal force sets the Coulomb
// friction limit.
#include <array>
#include <cmath>
#include <vector>

#include "gransph/geometry/dimension.hpp"
#include "gransph/physics/artificial_stress.hpp"
#include "gransph/particles/particle_set.hpp"
#include "gransph/physics/rates.hpp"

namespace gransph {

struct ViscosityParams {
  double alpha, beta, sound_speed;
};

/// With shear_free (-wall_pair_shear_free, opt-in, for free-slip and Coulomb walls) a wall pair
/// transmits no shear on the wall plane, so Coulomb friction (walls.hpp, bounded by mu_w times
/// the normal force) is the only tangential wall force. Off, the particle's own shear stress
/// also acts across the wall (doc/relaxation.md).
struct WallPairParams {
  bool shear_free = false;
};

struct ArtificialStressParams {
  double epsilon = 0.0;  // 0: off
  long exponent = 4;
  double spacing = 0.0;  // dx, where the weight f = W(r)/W(dx) is one
};

template <int D>
struct Forces {
  std::array<std::vector<double>, D> a;       // total pair acceleration
  std::array<std::vector<double>, D> a_wall;  // contribution of wall particles
  std::array<std::vector<double>, D> n_wall;  // kernel-weighted wall normal seen by a particle
  std::array<std::vector<double>, D * (D + 1) / 2> s_over_rho2;  // sigma/rho^2 of every particle
  std::array<std::vector<double>, D * (D + 1) / 2> r_art;        // artificial stress, if on
};

// The optional terms are template switches, so the default pair loop carries no test for them.
template <bool kArtificialStress, bool kShearFreeWalls, class Geo, class Kernel, int D = Geo::dim>
void compute_forces_with(const ParticleSet<D>& ps, const NeighbourList& nl, const Kernel& kernel,
                         const ViscosityParams& visc, const ArtificialStressParams& art, Forces<D>& out) {
  const std::size_t n = ps.n_owned;
  for (int d = 0; d < D; ++d) {
    out.a[d].assign(n, 0.0);
    out.a_wall[d].assign(n, 0.0);
    out.n_wall[d].assign(n, 0.0);
  }
  // In-plane stress components over rho^2, once per particle (owned and ghosts): the pair loop
  // then reads D(D+1)/2 numbers per neighbour instead of dividing.
  constexpr int nc = D * (D + 1) / 2;
  int comp[nc];
  int c = 0;
  for (int a = 0; a < D; ++a)
    for (int b = a; b < D; ++b) comp[c++] = sym_index(a, b);
  auto tidx = [](int a, int b) {  // position of (a, b) in the packed in-plane list
    const int lo = a < b ? a : b, hi = a < b ? b : a;
    return lo * D - lo * (lo - 1) / 2 + (hi - lo);
  };
  for (int k = 0; k < nc; ++k) {
    auto& dst = out.s_over_rho2[k];
    dst.resize(ps.size());
    const auto& src = ps.s[comp[k]];
    for (std::size_t j = 0; j < ps.size(); ++j) dst[j] = src[j] / (ps.rho[j] * ps.rho[j] * Geo::ring(ps.x[0][j]));
  }
  const double inv_w_dx = kArtificialStress ? 1.0 / kernel.W(art.spacing) : 0.0;
  if constexpr (kArtificialStress) {
    for (auto& r : out.r_art) r.resize(ps.size());
    for (std::size_t j = 0; j < ps.size(); ++j) {
      double sj[nc], rj[nc];
      for (int k = 0; k < nc; ++k) sj[k] = out.s_over_rho2[k][j];
      artificial_stress_tensor<D>(sj, art.epsilon, rj);
      for (int k = 0; k < nc; ++k) out.r_art[k][j] = rj[k];
    }
  }
  const double h = kernel.h;
  const double r2max = Kernel::support * h * Kernel::support * h;
  for (std::size_t i = 0; i < n; ++i) {
    if (ps.kind[i] != Kind::Material) continue;
    std::array<double, D> xi, vi;
    for (int d = 0; d < D; ++d) xi[d] = ps.x[d][i], vi[d] = ps.v[d][i];
    double si[nc];
    double ri[nc] = {};
    for (int k = 0; k < nc; ++k) si[k] = out.s_over_rho2[k][i];
    if constexpr (kArtificialStress)
      for (int k = 0; k < nc; ++k) ri[k] = out.r_art[k][i];
    std::array<double, D> acc{}, accw{}, nw{};
    for (std::uint32_t q = nl.start[i]; q < nl.start[i + 1]; ++q) {
      const std::size_t j = nl.index[q];
      std::array<double, D> xij, vij;
      double r2 = 0.0, vdotx = 0.0;
      for (int d = 0; d < D; ++d) {
        xij[d] = xi[d] - ps.x[d][j];
        vij[d] = vi[d] - ps.v[d][j];
        r2 += xij[d] * xij[d];
        vdotx += vij[d] * xij[d];
      }
      if (r2 >= r2max) continue;
      const double r = std::sqrt(r2);
      const double F = kernel.F(r);
      const double rho_j = ps.rho[j];
      double pi_ij = 0.0;
      if (vdotx < 0.0) {
        const double mu = h * vdotx / (r2 + 0.01 * h * h);
        pi_ij = (-visc.alpha * visc.sound_speed * mu + visc.beta * mu * mu) / (0.5 * (ps.rho[i] + rho_j));
      }
      // Stress term with the particles' own masses (rings in axisymmetry: sigma/rho^2 was
      // divided by 2 pi r above), so every pair acts equally and oppositely; the viscous term
      // with the pair's mean ring.
      const double mF = ps.mass[j] * F;
      pi_ij /= Geo::pair_ring(ps.x[0][i], ps.x[0][j]);
      const bool wall = ps.kind[j] == Kind::Wall;
      // Against a shear-free wall the particle's own stress acts with its shear on the wall
      // plane removed, as the wall's extrapolated stress already is: otherwise the pair would
      // transmit the boundary layer's shear outside the Coulomb limit.
      double sw[nc];
      const double* s_own = si;
      if (kShearFreeWalls && wall) {
        double tr[D], tn = 0.0;
        for (int a = 0; a < D; ++a) {
          tr[a] = 0.0;
          for (int b = 0; b < D; ++b) tr[a] += si[tidx(a, b)] * ps.n[b][j];
          tn += tr[a] * ps.n[a][j];
        }
        for (int a = 0; a < D; ++a) tr[a] -= tn * ps.n[a][j];
        for (int a = 0; a < D; ++a)
          for (int b = a; b < D; ++b)
            sw[tidx(a, b)] = si[tidx(a, b)] - (ps.n[a][j] * tr[b] + tr[a] * ps.n[b][j]);
        s_own = sw;
      }
      double fn = 0.0;
      if constexpr (kArtificialStress) {
        const double f = kernel.W(r) * inv_w_dx;
        fn = 1.0;
        for (long e = 0; e < art.exponent; ++e) fn *= f;
      }
      for (int a = 0; a < D; ++a) {
        double t = -pi_ij * xij[a];
        for (int b = 0; b < D; ++b) {
          const int k = tidx(a, b);
          t += (s_own[k] + out.s_over_rho2[k][j]) * xij[b];
          if constexpr (kArtificialStress) t += fn * (ri[k] + out.r_art[k][j]) * xij[b];
        }
        acc[a] += mF * t;
        if (wall) accw[a] += mF * t;
      }
      if (wall) {
        const double w = kernel.W(r);
        for (int d = 0; d < D; ++d) nw[d] += ps.n[d][j] * w;
      }
    }
    for (int d = 0; d < D; ++d) {
      out.a[d][i] = acc[d];
      out.a_wall[d][i] = accw[d];
      out.n_wall[d][i] = nw[d];
    }
  }
}

template <class Geo, class Kernel, int D = Geo::dim>
void compute_forces(const ParticleSet<D>& ps, const NeighbourList& nl, const Kernel& kernel,
                    const ViscosityParams& visc, const ArtificialStressParams& art, const WallPairParams& walls,
                    Forces<D>& out) {
  if (art.epsilon > 0.0)
    walls.shear_free ? compute_forces_with<true, true, Geo>(ps, nl, kernel, visc, art, out)
                     : compute_forces_with<true, false, Geo>(ps, nl, kernel, visc, art, out);
  else
    walls.shear_free ? compute_forces_with<false, true, Geo>(ps, nl, kernel, visc, art, out)
                     : compute_forces_with<false, false, Geo>(ps, nl, kernel, visc, art, out);
}

}  // namespace gransph
