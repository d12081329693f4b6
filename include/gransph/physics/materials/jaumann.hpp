#pragma once
// The elastic predictor every law starts from: Jaumann-rate hypoelasticity (thesis eq. 3.2.18)
// with the pressure from the volumetric strain rate (3.2.23-25), on the deviator t and the
// pressure p separately so that a law can return t to its yield surface before reassembling.
#include <cmath>

namespace gransph {

/// Split s = [xx yy zz xy yz zx] into deviator t and pressure p, and advance both over dt with
/// the velocity gradient L (shear modulus G, bulk modulus K).
inline void jaumann_predict(const double s[6], const double L[3][3], double dt, double G, double K, double t[3][3],
                            double& p) {
  p = -(s[0] + s[1] + s[2]) / 3.0;
  const double t0[3][3] = {{s[0] + p, s[3], s[5]}, {s[3], s[1] + p, s[4]}, {s[5], s[4], s[2] + p}};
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
      for (int c = 0; c < 3; ++c) r += t0[a][c] * w[b][c] + w[a][c] * t0[c][b];
      rate[a][b] = r;
    }
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b) t[a][b] = t0[a][b] + dt * rate[a][b];
  p -= K * ev * dt;
}

/// s from deviator t and pressure p (t symmetrised).
inline void assemble_stress(const double t[3][3], double p, double s[6]) {
  s[0] = t[0][0] - p;
  s[1] = t[1][1] - p;
  s[2] = t[2][2] - p;
  s[3] = 0.5 * (t[0][1] + t[1][0]);
  s[4] = 0.5 * (t[1][2] + t[2][1]);
  s[5] = 0.5 * (t[2][0] + t[0][2]);
}

/// The von Mises stress q = sqrt(3 J2) of a deviator t.
inline double deviator_q(const double t[3][3]) {
  double j2 = 0.0;
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b) j2 += 0.5 * t[a][b] * t[a][b];
  return std::sqrt(3.0 * j2);
}

/// Tension cut-off of a cone law: below the apex pressure the material carries nothing (p set to
/// the apex, t to zero). Returns whether it cut.
inline bool cut_off_at_apex(double t[3][3], double& p, double apex) {
  if (!(p < apex)) return false;
  p = apex;
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b) t[a][b] = 0.0;
  return true;
}

}  // namespace gransph
