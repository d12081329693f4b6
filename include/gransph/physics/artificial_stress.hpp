#pragma once
// Monaghan's artificial stress (Monaghan 2000; Gray, Monaghan & Swift 2001): where a principal
// stress is tensile, a repulsive term R = -eps sigma'/rho^2 (in the principal frame) is added to
// the pair force, weighted by f^n = (W(r)/W(dx))^n so that it acts mostly between particles
// closer than the initial spacing. It stops particles clumping under tension (the tensile
// instability) and vanishes where the material is in compression.
#include <cmath>

namespace gransph {

/// Eigen-decomposition of a symmetric D x D matrix a (row-major), eigenvectors as columns of v.
template <int D>
void symmetric_eigen(double a[D][D], double lambda[D], double v[D][D]) {
  for (int i = 0; i < D; ++i)
    for (int j = 0; j < D; ++j) v[i][j] = i == j ? 1.0 : 0.0;
  // Cyclic Jacobi rotations: exact in one rotation for D = 2, a few sweeps for D = 3.
  for (int sweep = 0; sweep < 12; ++sweep) {
    double off = 0.0, diag = 0.0;
    for (int p = 0; p < D; ++p) {
      diag += a[p][p] * a[p][p];
      for (int q = p + 1; q < D; ++q) off += a[p][q] * a[p][q];
    }
    if (off <= 1e-30 * diag || off == 0.0) break;
    for (int p = 0; p < D; ++p)
      for (int q = p + 1; q < D; ++q) {
        if (a[p][q] == 0.0) continue;
        const double theta = 0.5 * (a[q][q] - a[p][p]) / a[p][q];
        const double t = (theta >= 0.0 ? 1.0 : -1.0) / (std::abs(theta) + std::sqrt(theta * theta + 1.0));
        const double c = 1.0 / std::sqrt(t * t + 1.0), s = t * c;
        for (int k = 0; k < D; ++k) {  // a <- a J
          const double akp = a[k][p], akq = a[k][q];
          a[k][p] = c * akp - s * akq;
          a[k][q] = s * akp + c * akq;
        }
        for (int k = 0; k < D; ++k) {  // a <- J^T a
          const double apk = a[p][k], aqk = a[q][k];
          a[p][k] = c * apk - s * aqk;
          a[q][k] = s * apk + c * aqk;
        }
        for (int k = 0; k < D; ++k) {
          const double vkp = v[k][p], vkq = v[k][q];
          v[k][p] = c * vkp - s * vkq;
          v[k][q] = s * vkp + c * vkq;
        }
      }
  }
  for (int i = 0; i < D; ++i) lambda[i] = a[i][i];
}

/// The artificial-stress tensor from sigma/rho^2 of one particle, both packed as the upper
/// triangle (xx, xy, [xz,] yy, [yz, zz]): minus eps times the tensile part of the tensor.
template <int D>
void artificial_stress_tensor(const double* s_over_rho2, double eps, double* r) {
  double a[D][D], lambda[D], v[D][D];
  int k = 0;
  for (int i = 0; i < D; ++i)
    for (int j = i; j < D; ++j) a[i][j] = a[j][i] = s_over_rho2[k++];
  symmetric_eigen<D>(a, lambda, v);
  k = 0;
  for (int i = 0; i < D; ++i)
    for (int j = i; j < D; ++j) {
      double sum = 0.0;
      for (int e = 0; e < D; ++e)
        if (lambda[e] > 0.0) sum -= eps * lambda[e] * v[i][e] * v[j][e];
      r[k++] = sum;
    }
}

}  // namespace gransph
