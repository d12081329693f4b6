#pragma once
// What a scene builder hands to the solver: the initial particles (each rank its share, or all
// on rank 0) and the fixed domain box; particles that leave the box end the run with an error.
#include <array>
#include <cstdint>
#include <functional>

#include "gransph/particles/particle_set.hpp"

namespace gransph {

template <int D>
struct Scene {
  ParticleSet<D> particles;
  std::array<double, D> lo{}, hi{};
  std::int64_t n_material = 0, n_wall = 0;
  double fill_height = 0.0;  // initial height of the material's free surface (m)
  /// How deep a wall point lies below any surface material can reach (m; at most the true
  /// distance, SiloGeometry::reach_depth): refined walls deeper than every reach are dropped
  /// when the scene is refined. Unset: every wall is kept.
  std::function<double(const std::array<double, D>&)> wall_depth;
};

/// The share of a lattice scene a rank lays. Every rank walks the whole lattice, so the
/// particles' ids and the scene's counts come out the same on every rank, and keeps the
/// particles of every ranks-th block of kBlock ids: no rank holds the whole scene (its peak
/// memory would otherwise be rank 0's), and the partition then sends each particle to its owner.
struct SceneShare {
  static constexpr std::int64_t kBlock = 4096;
  int rank = 0, ranks = 1;
  bool keeps(std::int64_t id) const { return (id / kBlock) % ranks == rank; }
  /// Number the lattice walk's next particle (`id`, and `count`, the scene's count of its kind)
  /// and, if this rank keeps it, lay it by add(id).
  template <class F>
  void lay(std::int64_t& id, std::int64_t& count, F&& add) const {
    if (keeps(id)) add(id);
    ++id, ++count;
  }
};

/// Call f(p) for every point p = (k + 1/2) dx of the lattice nlo <= k < nhi, the first axis
/// fastest: the order in which the lattice builders number their particles.
template <int D, class F>
void for_each_lattice_point(const std::array<int, D>& nlo, const std::array<int, D>& nhi, double dx, F&& f) {
  std::array<int, D> k = nlo;
  while (true) {
    std::array<double, D> p{};
    for (int d = 0; d < D; ++d) p[d] = (k[d] + 0.5) * dx;
    f(p);
    int d = 0;
    while (d < D && ++k[d] >= nhi[d]) k[d] = nlo[d], ++d;
    if (d == D) break;
  }
}

/// Particle i's stress in an elastic bed at rest under its weight in a laterally rigid container
/// (uniaxial strain): sigma_v = -rho0 g (surface - z), every horizontal (and hoop) component
/// K0 sigma_v. The -scene_geostatic start of the column and silo builders.
template <int D>
void set_geostatic_stress(ParticleSet<D>& ps, std::size_t i, double rho0, double gravity, double surface, double k0) {
  constexpr int up = D - 1;
  const double sv = -rho0 * gravity * (surface - ps.x[up][i]);
  for (int c = 0; c < 3; ++c) ps.s[c][i] = k0 * sv;
  ps.s[up][i] = sv;
}

}  // namespace gransph
