#pragma once
// The wall conditions (physics/wall_conditions.cpp registers their names and options): a header
// of its own, so the force pass's wall groups need not see the settings.

namespace gransph {

enum class WallCondition { NoSlip, FreeSlip, Coulomb };

}  // namespace gransph
