#pragma once
// Smoothing kernels. Each kernel gives W(r) and F(r) = (1/r) dW/dr, so that the gradient is
// grad_i W_ij = (x_i - x_j) F(r_ij) with no square root or division in the pair loop.
// q = r/h; `support` is the support radius in units of h.
#include <cmath>
#include <numbers>

namespace gransph {

/// Wendland C2 (support 2h): no pairing instability at any neighbour count.
template <int D>
struct WendlandC2 {
  static constexpr double support = 2.0;
  double h, inv_h, sigma;
  explicit WendlandC2(double h_) : h(h_), inv_h(1.0 / h_) {
    sigma = D == 2 ? 7.0 / (4.0 * std::numbers::pi * h * h) : 21.0 / (16.0 * std::numbers::pi * h * h * h);
  }
  double W(double r) const {
    const double q = r * inv_h;
    if (q >= 2.0) return 0.0;
    const double t = 1.0 - 0.5 * q;
    return sigma * t * t * t * t * (2.0 * q + 1.0);
  }
  double F(double r) const {
    const double q = r * inv_h;
    if (q >= 2.0) return 0.0;
    return F_inside(r);
  }
  /// W and F for r inside the support, without a branch (the pair loops mask the rest).
  double W_inside(double r) const {
    const double q = r * inv_h;
    const double t = 1.0 - 0.5 * q;
    return sigma * t * t * t * t * (2.0 * q + 1.0);
  }
  double F_inside(double r) const {
    const double t = 1.0 - 0.5 * r * inv_h;
    return -5.0 * sigma * t * t * t * inv_h * inv_h;
  }
};

/// Cubic B-spline M4 (support 2h).
template <int D>
struct CubicSpline {
  static constexpr double support = 2.0;
  double h, inv_h, sigma;
  explicit CubicSpline(double h_) : h(h_), inv_h(1.0 / h_) {
    sigma = D == 2 ? 10.0 / (7.0 * std::numbers::pi * h * h) : 1.0 / (std::numbers::pi * h * h * h);
  }
  double W(double r) const {
    const double q = r * inv_h;
    if (q >= 2.0) return 0.0;
    if (q < 1.0) return sigma * (1.0 - 1.5 * q * q + 0.75 * q * q * q);
    const double t = 2.0 - q;
    return sigma * 0.25 * t * t * t;
  }
  double F(double r) const {
    const double q = r * inv_h;
    if (q >= 2.0) return 0.0;
    if (q < 1.0) return sigma * (-3.0 + 2.25 * q) * inv_h * inv_h;
    const double t = 2.0 - q;
    return -0.75 * sigma * t * t / q * inv_h * inv_h;
  }
  double W_inside(double r) const {
    const double q = r * inv_h, t = 2.0 - q;
    return q < 1.0 ? sigma * (1.0 - 1.5 * q * q + 0.75 * q * q * q) : sigma * 0.25 * t * t * t;
  }
  double F_inside(double r) const {
    const double q = r * inv_h, t = 2.0 - q;
    return q < 1.0 ? sigma * (-3.0 + 2.25 * q) * inv_h * inv_h : -0.75 * sigma * t * t / q * inv_h * inv_h;
  }
};

/// Quintic spline M6 (support 3h), the reference thesis's kernel. Normalisation is the exact
/// one (1/(120 pi h^3) in 3D); the thesis's 3/(359 pi h^3) is an approximation of it.
template <int D>
struct QuinticSpline {
  static constexpr double support = 3.0;
  double h, inv_h, sigma;
  explicit QuinticSpline(double h_) : h(h_), inv_h(1.0 / h_) {
    sigma = D == 2 ? 7.0 / (478.0 * std::numbers::pi * h * h) : 1.0 / (120.0 * std::numbers::pi * h * h * h);
  }
  static double p5(double a) { return a > 0.0 ? a * a * a * a * a : 0.0; }
  static double p4(double a) { return a > 0.0 ? a * a * a * a : 0.0; }
  double W(double r) const {
    const double q = r * inv_h;
    if (q >= 3.0) return 0.0;
    return sigma * (p5(3.0 - q) - 6.0 * p5(2.0 - q) + 15.0 * p5(1.0 - q));
  }
  double F(double r) const {
    const double q = r * inv_h;
    if (q >= 3.0) return 0.0;
    return -5.0 * sigma * (p4(3.0 - q) - 6.0 * p4(2.0 - q) + 15.0 * p4(1.0 - q)) / q * inv_h * inv_h;
  }
  double W_inside(double r) const { return W(r); }
  double F_inside(double r) const { return F(r); }
};

/// Per-particle smoothing lengths (refinement, doc/adaptive.md): particle i has h_i = h s_i and
/// a pair the mean h_ij = h (s_i + s_j) / 2, so W_ij = W_ji and the pair forces stay equal and
/// opposite. With s = h_ij / h and inv_s = 1 / s the kernel of a pair is the reference kernel at
/// r / s: W(r; h s) = s^-D W(r / s; h) and F(r; h s) = s^-(D+2) F(r / s; h).
template <int D>
inline double kernel_scale_factor(double inv_s) {
  return D == 2 ? inv_s * inv_s : inv_s * inv_s * inv_s;
}
template <int D>
inline double gradient_scale_factor(double inv_s) {
  const double i2 = inv_s * inv_s;
  return D == 2 ? i2 * i2 : i2 * i2 * inv_s;
}
/// 1 / s_ij for scales s_i, s_j (the pair's h is their mean).
inline double pair_inv_scale(double s_i, double s_j) { return 2.0 / (s_i + s_j); }

}  // namespace gransph
