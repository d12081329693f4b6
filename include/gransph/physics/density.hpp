#pragma once
// The density of a material particle after a step: continuity (rho (1 - div v dt)) or the
// summation the rates pass computed, never below the floor of a loosely packed grain; and the
// test for material dilated past its loosest packing, which carries no stress.
#include <algorithm>

#include "gransph/core/settings.hpp"
#include "gransph/physics/material.hpp"

namespace gransph {

class DensityModel {
 public:
  explicit DensityModel(const Settings& s)
      : summation_(s.density != DensityMethod::Continuity),
        normalised_(s.density == DensityMethod::NormalisedSummation),
        floor_(s.density_floor * s.material.density),
        // Only a cohesionless granular material falls apart when dilated; a solid or a cohesive
        // material carries the tension instead.
        loose_(carries_tension(s.material) ? 0.0 : s.material.loose_density * s.material.density) {}

  /// Summation density (plain or Shepard-normalised) instead of the continuity equation.
  bool summation() const { return summation_; }
  bool normalised() const { return normalised_; }

  /// The new density from the old one, the velocity divergence and the summation density.
  // A grain in a dilute stream (below an outlet) keeps dilating in the continuum sense and its
  // continuity density falls towards zero; its kernel volume m/rho and sigma/rho^2 then grow
  // without bound and one contact flings it out at hundreds of m/s. The floor keeps the volume
  // that of a loosely packed grain.
  double next(double rho, double div, double dt, double rho_sum) const {
    return std::max(summation_ ? rho_sum : rho * (1.0 - div * dt), floor_);
  }

  /// Dilated past its loosest packing: the grains have parted and carry nothing until the
  /// material is compacted again (the rate law alone would give a loose network the stiffness
  /// of the dense bed, and with it arches of loose material).
  bool loose(double rho) const { return rho < loose_; }
  /// The density below which material is loose (0 where it never is).
  double loose_below() const { return loose_; }

 private:
  bool summation_, normalised_;
  double floor_, loose_;
};

}  // namespace gransph
