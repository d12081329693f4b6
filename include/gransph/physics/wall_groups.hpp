#pragma once
// The wall groups: the floor, a 3D box's front and back walls, a silo's hopper and the other
// walls, told apart by each wall particle's normal (and, for the hopper, its height), may each
// have their own condition and friction.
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

/// A wall particle is part of a silo's hopper when it lies below the hopper's top and is not
/// part of the floor (the outlet's gate): the hopper's inclined walls and their shell, the edge
/// where they meet the vertical walls below its top.
inline bool is_hopper_height(double z, double hopper_top) { return z < hopper_top; }

/// The wall groups that may each have their own condition and friction (-wall_floor_*,
/// -wall_side_*, -wall_hopper_*): the walls (every wall particle in no other group), the floor,
/// in a 3D box scene the front and back walls and in a silo with a hopper bottom the hopper.
/// A wall particle in two (a box's front wall below the hopper's top) takes the first of
/// floor, front and back, hopper.
struct WallGroups {
  enum Group : int { kWalls = 0, kFloor = 1, kSides = 2, kHopper = 3 };
  static constexpr int kGroups = 4;
  std::array<WallCondition, kGroups> condition{WallCondition::FreeSlip, WallCondition::FreeSlip,
                                               WallCondition::FreeSlip, WallCondition::FreeSlip};
  std::array<double, kGroups> friction{};  // Coulomb coefficient of each group (0 where it is not Coulomb)
  bool sides = false;                // the front and back walls are a group of their own
  bool hopper = false;               // the hopper is a group of its own
  double hopper_top = 0.0;           // m above the outlet level: the hopper's top (with `hopper`)
  bool differ = false;               // some group's condition or friction differs from the walls'

  /// One condition and friction for every wall.
  static WallGroups uniform(WallCondition c, double mu = 0.0) {
    WallGroups g;
    g.condition.fill(c);
    g.friction.fill(c == WallCondition::Coulomb ? mu : 0.0);
    return g;
  }
  bool any(WallCondition c) const {
    for (WallCondition k : condition)
      if (k == c) return true;
    return false;
  }

  /// A wall particle's group as weights, 1 for its group and 0 for the others (normal `n_up`
  /// and, in 3D, `n_y`; height z): the one statement of the precedence. Arithmetic, not a
  /// branch, so the force pass's lanes (forces.hpp) blend each group's friction by them.
  struct Weights {
    double floor, sides, hopper, walls;
  };
  template <int D>
  Weights weights(double n_up, double n_y, double z) const {
    const double floor = is_floor_normal(n_up) ? 1.0 : 0.0;
    const double side = (1.0 - floor) * (D == 3 && sides ? 1.0 : 0.0) * (is_side_normal(n_y) ? 1.0 : 0.0);
    const double in_hopper = (1.0 - floor - side) * (hopper ? 1.0 : 0.0) * (is_hopper_height(z, hopper_top) ? 1.0 : 0.0);
    return {floor, side, in_hopper, 1.0 - floor - side - in_hopper};
  }
  /// The group of a wall particle with normal `n` (D components, the last one up) at height z.
  template <int D>
  int group(const double* n, double z) const {
    const Weights w = weights<D>(n[D - 1], n[D == 3 ? 1 : 0], z);
    return w.floor > 0.0 ? kFloor : w.sides > 0.0 ? kSides : w.hopper > 0.0 ? kHopper : kWalls;
  }
};

}  // namespace gransph
