#pragma once
// How big a scene will be, from its description alone, before anything is allocated: a spacing
// mistyped by a few orders of magnitude must be refused in a second, not after minutes of
// allocation and an out-of-memory kill.
#include <cstdint>

#include "gransph/core/settings.hpp"

namespace gransph {

struct SceneSize {
  double material = 0.0, wall = 0.0;  // estimated particle counts (the simulated part of the scene)
  double total() const { return material + wall; }
};

/// Material from the filled volume, walls from the wall area times the layers (within some
/// tens of percent of the built counts).
SceneSize estimate_scene_size(const Settings& s);

/// Bytes per particle: the state rank 0 holds while it builds the whole scene (its arrays grow
/// by doubling), and the whole run's per particle (state, ghosts, lists, pair passes; measured
/// 588 B in 3D, doc/performance.md).
double build_bytes_per_particle(int dim);
double run_bytes_per_particle(int dim);

}  // namespace gransph
