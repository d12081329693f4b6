#pragma once
// Linear Jaumann-rate elasticity, no yield and no tension cut-off: the solid of the
// tensile-instability benchmarks (colliding rings). No options of its own.
#include <string>

#include "gransph/physics/material.hpp"
#include "gransph/physics/materials/jaumann.hpp"

namespace gransph {

class ElasticMaterial final : public Material {
 public:
  explicit ElasticMaterial(const MaterialSettings& m) : G(m.shear_modulus), K(m.bulk_modulus()) {}

  double update(double s[6], const double L[3][3], double dt) const override {
    double t[3][3], p;
    jaumann_predict(s, L, dt, G, K, t, p);
    assemble_stress(t, p, s);
    return 0.0;
  }
  bool carries_tension() const override { return true; }
  std::string describe() const override { return "elastic (no yield)"; }

  double G, K;
};

MaterialLaw elastic_law();

}  // namespace gransph
