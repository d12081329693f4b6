#pragma once
// The wall groups: the floor, a 3D box's front and back walls and the other walls, each told
// apart by its wall particles' normals, may each have their own condition and friction.
#include <array>
#include <cmath>

#include "gransph/core/wall_condition.hpp"

namespace gransph {

/// A wall particle is part of the floor when its normal points up within 8 degrees: a flat
/// bottom and a column's floor (n = e_z exactly), the outlet's gate; not the edge and corner
/// particles where a floor meets a wall (diagonal normals), nor a hopper's walls.
inline bool is_floor_normal(double n_up) { return n_up >= 0.99; }

/// A wall particle is part of the front or back wall of a 3D box scene when its normal lies
/// along y within 8 degrees (not the edges where those walls meet the floor or the others).
inline bool is_side_normal(double n_y) { return std::abs(n_y) >= 0.99; }

/// The wall groups that may each have their own condition and friction (-wall_floor_*,
/// -wall_side_*): the walls (every wall particle in no other group), the floor and, in a 3D box
/// scene, the front and back walls.
struct WallGroups {
  enum Group : int { kWalls = 0, kFloor = 1, kSides = 2 };
  std::array<WallCondition, 3> condition{WallCondition::FreeSlip, WallCondition::FreeSlip, WallCondition::FreeSlip};
  std::array<double, 3> friction{};  // Coulomb coefficient of each group (0 where it is not Coulomb)
  bool sides = false;                // the front and back walls are a group of their own
  bool differ = false;               // some group's condition or friction differs from the walls'

  /// One condition and friction for every wall.
  static WallGroups uniform(WallCondition c, double mu = 0.0) {
    WallGroups g;
    g.condition = {c, c, c};
    g.friction.fill(c == WallCondition::Coulomb ? mu : 0.0);
    return g;
  }
  bool any(WallCondition c) const { return condition[0] == c || condition[1] == c || condition[2] == c; }

  /// The group of a wall particle with normal `n` (D components, the last one up).
  template <int D>
  int group(const double* n) const {
    if (is_floor_normal(n[D - 1])) return kFloor;
    if (D == 3 && sides && is_side_normal(n[1])) return kSides;
    return kWalls;
  }
};

}  // namespace gransph
