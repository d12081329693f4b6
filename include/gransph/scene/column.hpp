#pragma once
// Granular column scene: a rectangular block of material on a floor, against a back wall at
// x = 0 (plane strain), or in a channel between two side walls (3D). With right_wall the
// column is confined on both sides (a column at rest). With -column_shape cylinder, a
// free-standing cylinder on a round floor, built for its axisymmetric (D = 2), quarter, half
// or full 3D model.
#include "gransph/core/settings.hpp"
#include "gransph/scene/scene.hpp"

namespace gransph {

/// Build the column: each rank its share of the particles (SceneShare), and the same box and
/// counts on every rank.
template <int D>
Scene<D> build_column(const Settings& s, const SceneShare& share);

/// The whole column on rank 0 (the other ranks: no particles, the same box and counts).
template <int D>
Scene<D> build_column(const Settings& s, int rank) {
  return build_column<D>(s, SceneShare{rank, 1});
}

}  // namespace gransph
