#pragma once
// The mu(I) rheology of dense granular flow (Jop, Forterre & Pouliquen 2006) with an elastic
// predictor: the Jaumann elastic trial stress, then the deviator returned radially onto
//   sqrt(J2) = mu(I) p,   mu(I) = mu_s + (mu_2 - mu_s) I / (I_0 + I),   I = gamma_dot d / sqrt(p / rho_s),
// with gamma_dot = sqrt(2 D':D') the shear rate of the step (D' the deviatoric strain rate), d
// the grain diameter and rho_s the grains' own density. A material at rest or creeping has
// I -> 0 and the static friction mu_s: the elastic predictor carries its stress, so the law
// needs no regularisation at small I (the viscous form's 1/gamma_dot never appears; I_0/I is
// written as I/(I_0 + I)), and the return map is unconditionally stable: the time step stays
// the elastic one. Cohesionless: no tension (p <= 0 carries nothing). Options -material_mui_*.
#include <algorithm>
#include <cmath>
#include <string>

#include "gransph/physics/material.hpp"
#include "gransph/physics/materials/jaumann.hpp"

namespace gransph {

class MuIMaterial final : public Material {
 public:
  // Glass beads of Jop, Forterre & Pouliquen (2006): d = 0.5 mm, rho_s = 2450 kg/m^3.
  static constexpr double default_mu_s = 0.38, default_mu_2 = 0.64, default_i0 = 0.279;
  static constexpr double default_grain_diameter = 0.5e-3, default_grain_density = 2450.0;

  explicit MuIMaterial(const MaterialSettings& m)
      : G(m.shear_modulus), K(m.bulk_modulus()), mu_s(m.law.get("mui_mu_s", default_mu_s)),
        mu_2(m.law.get("mui_mu_2", default_mu_2)), i0(m.law.get("mui_i0", default_i0)),
        d(m.law.get("mui_grain_diameter", default_grain_diameter)),
        rho_s(m.law.get("mui_grain_density", default_grain_density)) {}

  /// mu at inertial number I >= 0.
  double mu(double I) const { return mu_s + (mu_2 - mu_s) * I / (i0 + I); }

  /// Inertial number of shear rate gamma_dot at pressure p > 0.
  double inertial_number(double gamma_dot, double p) const { return gamma_dot * d / std::sqrt(p / rho_s); }

  double update(double s[6], const double L[3][3], double dt) const override {
    double t[3][3], p;
    jaumann_predict(s, L, dt, G, K, t, p);
    // Shear rate of the step: sqrt(2 D':D').
    double dd = 0.0, ev = L[0][0] + L[1][1] + L[2][2];
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b) {
        const double e = 0.5 * (L[a][b] + L[b][a]) - (a == b ? ev / 3.0 : 0.0);
        dd += e * e;
      }
    const double gamma_dot = std::sqrt(2.0 * dd);
    double j2 = 0.0;
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b) j2 += 0.5 * t[a][b] * t[a][b];
    const double tau = std::sqrt(j2);
    double dplastic = 0.0;
    if (p <= 0.0) {
      // Cohesionless grains apart: no stress.
      for (int a = 0; a < 3; ++a)
        for (int b = 0; b < 3; ++b) t[a][b] = 0.0;
      dplastic = std::sqrt(3.0) * tau / (3.0 * G);
      p = 0.0;
    } else {
      const double limit = mu(inertial_number(gamma_dot, p)) * p;
      if (tau > limit) {
        const double f = limit / tau;
        for (int a = 0; a < 3; ++a)
          for (int b = 0; b < 3; ++b) t[a][b] *= f;
        dplastic = std::sqrt(3.0) * (tau - limit) / (3.0 * G);  // q = sqrt(3) tau
      }
    }
    assemble_stress(t, p, s);
    return dplastic;
  }
  bool carries_tension() const override { return false; }
  std::string describe() const override;

  double G, K, mu_s, mu_2, i0, d, rho_s;
};

MaterialLaw mu_i_law();

}  // namespace gransph
