#pragma once
// Elastic-viscoplastic Drucker-Prager (Perzyna overstress): the Jaumann elastic predictor, then,
// where the trial state lies outside the cone q = c1 p + c2, plastic shear flow at the rate
//   d(eps_p)/dt = gamma <(q - c1 p - c2) / G>^N
// (fluidity gamma in 1/s, exponent N >= 1, overstress measured in units of the shear modulus),
// integrated backward in time on the deviator (radial, no dilatancy, as the rate-independent
// law). For N = 1 an overstress relaxes as exp(-3 gamma t); as gamma -> infinity the law becomes
// the rate-independent Drucker-Prager. Tension cut-off at the apex as there. Options
// -material_vp_c1, -material_vp_c2, -material_vp_fluidity, -material_vp_exponent.
#include <cmath>
#include <string>

#include "gransph/physics/material.hpp"
#include "gransph/physics/materials/jaumann.hpp"

namespace gransph {

class ViscoplasticDruckerPragerMaterial final : public Material {
 public:
  static constexpr double default_c1 = 1.05, default_c2 = 0.0;  // thesis pellets
  static constexpr double default_fluidity = 1e3;                // 1/s
  static constexpr double default_exponent = 1.0;

  explicit ViscoplasticDruckerPragerMaterial(const MaterialSettings& m)
      : G(m.shear_modulus), K(m.bulk_modulus()), c1(m.law.get("vp_c1", default_c1)), c2(m.law.get("vp_c2", default_c2)),
        fluidity(m.law.get("vp_fluidity", default_fluidity)), exponent(m.law.get("vp_exponent", default_exponent)) {}

  double update(double s[6], const double L[3][3], double dt) const override {
    double t[3][3], p;
    jaumann_predict(s, L, dt, G, K, t, p);
    const double dplastic = flow(t, p, dt);
    assemble_stress(t, p, s);
    return dplastic;
  }
  bool carries_tension() const override { return c2 > 0.0; }
  std::string describe() const override;

  double apex_pressure() const { return c1 > 0.0 ? -c2 / c1 : -1e300; }

  /// The overstress u = (q - y)/G after a step from the trial value u_trial: the root of
  /// u + 3 gamma dt u^N = u_trial in [0, u_trial] (Newton from above; the left side is convex
  /// and increasing for N >= 1, so the iterates fall monotonically onto the root).
  double relaxed_overstress(double u_trial, double dt) const {
    const double a = 3.0 * fluidity * dt;
    if (exponent == 1.0) return u_trial / (1.0 + a);
    double u = u_trial;
    for (int it = 0; it < 60; ++it) {
      const double un = std::pow(u, exponent);
      const double h = u + a * un - u_trial;
      const double dh = 1.0 + a * exponent * un / u;
      const double next = u - h / dh;
      if (!(next > 0.0)) return 0.0;
      if (std::abs(next - u) <= 1e-14 * u_trial) return next;
      u = next;
    }
    return u;
  }

  /// Viscoplastic return of the deviator t; returns the plastic shear strain increment.
  double flow(double t[3][3], double& p, double dt) const {
    const double q = deviator_q(t);
    if (cut_off_at_apex(t, p, apex_pressure())) return q / (3.0 * G);
    const double y = c1 * p + c2;
    if (q <= y) return 0.0;
    const double q_new = y + G * relaxed_overstress((q - y) / G, dt);
    const double f = q_new / q;
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b) t[a][b] *= f;
    return (q - q_new) / (3.0 * G);
  }

  double G, K, c1, c2, fluidity, exponent;
};

MaterialLaw viscoplastic_drucker_prager_law();

}  // namespace gransph
