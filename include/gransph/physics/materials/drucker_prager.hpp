#pragma once
// Elastic-perfectly-plastic granular law: the Jaumann elastic predictor, Drucker-Prager yield
// q = c1 p + c2 with the radial return of the deviatoric stress (thesis 3.2.26-27) and a
// tension cut-off at the apex. Options -material_dp_c1, -material_dp_c2, or a Mohr-Coulomb
// match from -material_friction_angle, -material_cohesion and -material_dp_fit.
#include <cmath>
#include <string>

#include "gransph/core/settings.hpp"
#include "gransph/physics/material.hpp"
#include "gransph/physics/materials/jaumann.hpp"

namespace gransph {

/// How the Drucker-Prager cone meets the Mohr-Coulomb pyramid: through its compression meridian
/// (outer cone), with the same plane-strain collapse load, or halfway between the compression
/// and extension cones (the mean cone of MPM and FEM silo codes).
enum class DruckerPragerFit { Compression, PlaneStrain, Mean };

/// Drucker-Prager (c1, c2) matched to Mohr-Coulomb (friction angle in degrees, cohesion in Pa).
void drucker_prager_from_mohr_coulomb(double friction_angle_deg, double cohesion, DruckerPragerFit fit,
                                      double& c1, double& c2);

/// Set the law of m to Drucker-Prager with these parameters.
void set_drucker_prager(MaterialSettings& m, double c1, double c2);

class DruckerPragerMaterial final : public Material {
 public:
  static constexpr double default_c1 = 1.05;  // thesis pellets
  static constexpr double default_c2 = 0.0;   // Pa

  explicit DruckerPragerMaterial(const MaterialSettings& m)
      : G(m.shear_modulus), K(m.bulk_modulus()), c1(m.law.get("dp_c1", default_c1)),
        c2(m.law.get("dp_c2", default_c2)) {}

  double update(double s[6], const double L[3][3], double dt) const override {
    double t[3][3], p;
    jaumann_predict(s, L, dt, G, K, t, p);
    const double dplastic = return_to_yield(t, p);
    assemble_stress(t, p, s);
    return dplastic;
  }
  bool carries_tension() const override { return c2 > 0.0; }
  std::string describe() const override;

  /// Pressure at the cone apex, below which the material cannot carry load (tension cut-off).
  double apex_pressure() const { return c1 > 0.0 ? -c2 / c1 : -1e300; }

  /// Scale the deviator t back onto the yield surface; cut off tension beyond the apex.
  double return_to_yield(double t[3][3], double& p) const {
    const double q = deviator_q(t);
    if (cut_off_at_apex(t, p, apex_pressure())) return q / (3.0 * G);
    const double y = c1 * p + c2;
    if (q <= y) return 0.0;
    const double f = y / q;
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b) t[a][b] *= f;
    return (q - y) / (3.0 * G);
  }

  double G, K, c1, c2;
};

MaterialLaw drucker_prager_law();

}  // namespace gransph
