#pragma once
// Invariants of a stored stress [xx yy zz xy yz zx] (tension positive), shared by the laws and
// by the outputs.
#include <cmath>

namespace gransph {

/// Pressure p = -tr(sigma)/3 (compression positive).
inline double pressure(const double s[6]) { return -(s[0] + s[1] + s[2]) / 3.0; }

/// von Mises equivalent stress q = sqrt(3 J2).
inline double von_mises(const double s[6]) {
  const double p = pressure(s);
  const double a = s[0] + p, b = s[1] + p, c = s[2] + p;
  return std::sqrt(1.5 * (a * a + b * b + c * c + 2.0 * (s[3] * s[3] + s[4] * s[4] + s[5] * s[5])));
}

}  // namespace gransph
