#pragma once
// Model no more than a scene needs: from the scene description pick the cheapest model that
// answers it — 2D axisymmetric, a quarter or half 3D domain with mirror planes, or full 3D —
// or check that a forced choice (-model) is allowed by the scene's symmetry.
#include <string>
#include <vector>

#include "gransph/core/settings.hpp"

namespace gransph {

struct ModelChoice {
  Model model = Model::ThreeD;
  std::string reason;
  std::vector<int> mirror_axes;  // symmetry planes x_a = 0
  double symmetry_factor = 1.0;  // full-scene mass over simulated mass (4 quarter, 2 half)
};

/// Throws InputError naming -model when the forced model does not fit the scene.
ModelChoice choose_model(const Settings& s);

const char* to_string(Model m);

/// The option section that checks -model against the scene once all options are read.
OptionSection model_check();

}  // namespace gransph
