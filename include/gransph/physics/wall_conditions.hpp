#pragma once
// The wall conditions behind -wall_condition, in one registry (as the material laws are,
// physics/material.hpp), and the walls' own option section: the condition of the walls, of the
// floor and of a 3D box's front and back walls, the Coulomb friction of each, the friction of
// loose material on no-slip walls, the shear-free wall pair and the layers of wall particles.
// What each condition does to a wall particle is physics/walls.hpp; the stage is wall_model.hpp.
#include <vector>

#include "gransph/core/options.hpp"
#include "gransph/core/settings.hpp"

namespace gransph {

/// A registered wall condition.
struct WallConditionInfo {
  WallCondition value;
  const char* name;     // the value of -wall_condition and -wall_floor_condition
  const char* summary;  // one line for -help and doc/engine.md
  bool friction;        // takes a Coulomb coefficient (-wall_friction, -wall_floor_friction)
};

/// Every condition, in the order of the WallCondition enum (-wall_condition's values by index).
const std::vector<WallConditionInfo>& wall_conditions();

/// -wall_condition, -wall_friction, -wall_floor_condition, -wall_floor_friction,
/// -wall_side_condition, -wall_side_friction, -wall_hopper_condition, -wall_hopper_friction,
/// -wall_friction_limit, -wall_loose_friction, -wall_pair_shear_free and -wall_layers, read and checked
/// (InputError naming the option).
OptionSection wall_options();

}  // namespace gransph
