#pragma once
// Elastic-perfectly-plastic granular law: Jaumann-rate hypoelasticity (thesis eq. 3.2.18),
// pressure from the volumetric strain rate (3.2.23-25), Drucker-Prager yield q = c1 p + c2 with
// the radial return of the deviatoric stress (3.2.26-27) and a tension cut-off at the apex.
// One particle at a time, no neighbours. With -material_model elastic the yield and the
// cut-off are skipped (linear Jaumann elasticity, for the tensile-instability benchmarks).
#include <cmath>

#include "gransph/core/settings.hpp"

namespace gransph {

struct DruckerPragerMaterial {
  double G, K, c1, c2;
  bool elastic;

  explicit DruckerPragerMaterial(const MaterialSettings& m)
      : G(m.shear_modulus), K(m.bulk_modulus()), c1(m.dp_c1), c2(m.dp_c2),
        elastic(m.model == MaterialModel::Elastic) {}

  /// Pressure at the cone apex, below which the material cannot carry load (tension cut-off).
  double apex_pressure() const { return c1 > 0.0 ? -c2 / c1 : -1e300; }

  /// Advance stress s = [xx yy zz xy yz zx] (tension positive) over dt with the velocity
  /// gradient L[a][b] = dv_a/dx_b (3x3; zero rows/columns for unused directions).
  /// Returns the equivalent plastic shear strain increment.
  double update(double s[6], const double L[3][3], double dt) const {
    double p = -(s[0] + s[1] + s[2]) / 3.0;
    double t[3][3] = {{s[0] + p, s[3], s[5]}, {s[3], s[1] + p, s[4]}, {s[5], s[4], s[2] + p}};
    double e[3][3], w[3][3];
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b) {
        e[a][b] = 0.5 * (L[a][b] + L[b][a]);
        w[a][b] = 0.5 * (L[a][b] - L[b][a]);
      }
    const double ev = e[0][0] + e[1][1] + e[2][2];
    double rate[3][3];
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b) {
        double r = 2.0 * G * (e[a][b] - (a == b ? ev / 3.0 : 0.0));
        for (int c = 0; c < 3; ++c) r += t[a][c] * w[b][c] + w[a][c] * t[c][b];
        rate[a][b] = r;
      }
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b) t[a][b] += dt * rate[a][b];
    p -= K * ev * dt;
    const double dplastic = elastic ? 0.0 : return_to_yield(t, p);
    s[0] = t[0][0] - p;
    s[1] = t[1][1] - p;
    s[2] = t[2][2] - p;
    s[3] = 0.5 * (t[0][1] + t[1][0]);
    s[4] = 0.5 * (t[1][2] + t[2][1]);
    s[5] = 0.5 * (t[2][0] + t[0][2]);
    return dplastic;
  }

  /// Scale the deviator t back onto the yield surface; cut off tension beyond the apex.
  double return_to_yield(double t[3][3], double& p) const {
    double j2 = 0.0;
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b) j2 += 0.5 * t[a][b] * t[a][b];
    const double q = std::sqrt(3.0 * j2);
    if (p < apex_pressure()) {
      p = apex_pressure();
      for (int a = 0; a < 3; ++a)
        for (int b = 0; b < 3; ++b) t[a][b] = 0.0;
      return q / (3.0 * G);
    }
    const double y = c1 * p + c2;
    if (q <= y) return 0.0;
    const double f = y / q;
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b) t[a][b] *= f;
    return (q - y) / (3.0 * G);
  }

  /// von Mises equivalent stress q = sqrt(3 J2) and pressure p of a stored stress.
  static double von_mises(const double s[6]) {
    const double p = -(s[0] + s[1] + s[2]) / 3.0;
    const double a = s[0] + p, b = s[1] + p, c = s[2] + p;
    return std::sqrt(1.5 * (a * a + b * b + c * c + 2.0 * (s[3] * s[3] + s[4] * s[4] + s[5] * s[5])));
  }
  static double pressure(const double s[6]) { return -(s[0] + s[1] + s[2]) / 3.0; }
};

}  // namespace gransph
