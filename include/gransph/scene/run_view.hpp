#pragma once
// The narrow view of a run that outputs (checkpoints, snapshots, series) observe: the owned
// particles, the scene's box and counts, and the clock. io/ sees a run only through it, never
// the simulation itself.
#include "gransph/particles/particle_set.hpp"
#include "gransph/particles/run_state.hpp"
#include "gransph/scene/scene.hpp"

namespace gransph {

template <int D>
struct RunView {
  const ParticleSet<D>& particles;  // owned particles first (n_owned), ghosts after
  const Scene<D>& scene;            // box and counts (its particle set is empty)
  Clock clock;
};

}  // namespace gransph
