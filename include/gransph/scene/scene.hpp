#pragma once
// What a scene builder hands to the solver: the initial particles (on the rank that built
// them) and the fixed domain box; particles that leave the box end the run with an error.
#include <array>
#include <cstdint>

#include "gransph/particles/particle_set.hpp"

namespace gransph {

template <int D>
struct Scene {
  ParticleSet<D> particles;
  std::array<double, D> lo{}, hi{};
  std::int64_t n_material = 0, n_wall = 0;
  double fill_height = 0.0;  // initial height of the material's free surface (m)
};

}  // namespace gransph
