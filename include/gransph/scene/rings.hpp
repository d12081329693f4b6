#pragma once
// Two elastic rings moving at each other in plane strain (Gray, Monaghan & Swift 2001): the
// classic test of SPH's tensile instability. Particles sit on concentric circles one spacing
// apart; the rings start one gap apart along x, each with speed -rings_speed towards the other.
#include "gransph/core/settings.hpp"
#include "gransph/scene/scene.hpp"

namespace gransph {

/// Build the rings on rank 0 (other ranks get an empty particle set and the same box).
template <int D>
Scene<D> build_rings(const Settings& s, int rank);

}  // namespace gransph
