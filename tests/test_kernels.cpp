// Kernels: normalisation and the gradient of a linear field, in 2D and 3D, for every kernel.
#include <gtest/gtest.h>

#include <cmath>

#include "gransph/geometry/dimension.hpp"
#include "gransph/neighbours/cell_list.hpp"
#include "gransph/physics/kernels.hpp"
#include "gransph/physics/rates.hpp"

using namespace gransph;

namespace {

/// Integral of W over space by the midpoint rule on a fine lattice.
template <int D, class K>
double integral(const K& k) {
  const double h = k.h, dx = h / 40.0;
  const int n = static_cast<int>(std::ceil(K::support * h / dx)) + 1;
  double sum = 0.0;
  for (int i = -n; i < n; ++i)
    for (int j = -n; j < n; ++j) {
      if constexpr (D == 2) {
        sum += k.W(std::hypot((i + 0.5) * dx, (j + 0.5) * dx));
      } else {
        for (int l = -n; l < n; ++l)
          sum += k.W(std::sqrt(std::pow((i + 0.5) * dx, 2) + std::pow((j + 0.5) * dx, 2) +
                               std::pow((l + 0.5) * dx, 2)));
      }
    }
  return sum * std::pow(dx, D);
}

/// A lattice with a linear velocity field v = A x; returns the largest error of the velocity
/// gradient at the central particle, relative to the largest entry of A.
template <int D, class K>
double linear_gradient_error(double h_ratio, bool correct) {
  const double dx = 1.0;
  K kernel(h_ratio * dx);
  ParticleSet<D> ps;
  const int n = static_cast<int>(std::ceil(K::support * h_ratio)) + 1;  // full support at the centre
  double A[3][3] = {{0.3, -1.2, 0.5}, {0.7, 0.1, -0.4}, {-0.2, 0.9, 0.25}};
  std::size_t centre = 0;
  std::array<int, D> k{};
  k.fill(-n);
  std::int64_t id = 0;
  while (true) {
    std::array<double, D> p{};
    bool origin = true;
    for (int d = 0; d < D; ++d) p[d] = k[d] * dx, origin = origin && k[d] == 0;
    if (origin) centre = ps.size();
    ps.push_back(id++, Kind::Material, p, 1.0, 1.0, 0.0);
    for (int a = 0; a < D; ++a) {
      double va = 0.0;
      for (int b = 0; b < D; ++b) va += A[a][b] * p[b];
      ps.v[a].back() = va;
    }
    int d = 0;
    while (d < D && ++k[d] > n) k[d] = -n, ++d;
    if (d == D) break;
  }
  ps.n_owned = ps.size();
  std::array<double, D> lo, hi;
  lo.fill(-n - 1.0);
  hi.fill(n + 1.0);
  CellGrid<D> grid(lo, hi, K::support * kernel.h);
  sort_by_cell(grid, ps, 0, ps.size());
  const auto centre_id = static_cast<std::int64_t>(centre);
  for (std::size_t i = 0; i < ps.size(); ++i)
    if (ps.gid[i] == centre_id) centre = i;
  CellList<D> cells;
  cells.build(grid, ps);
  NeighbourList nl;
  build_neighbour_list(ps, cells, K::support * kernel.h, nl);
  Rates<D> rates;
  compute_rates(ps, nl, kernel, std::conditional_t<D == 2, PlaneStrain, ThreeD>{}, correct, false, rates);
  double err = 0.0, scale = 0.0;
  for (int a = 0; a < D; ++a)
    for (int b = 0; b < D; ++b) {
      err = std::max(err, std::abs(rates.grad_v[centre][a * D + b] - A[a][b]));
      scale = std::max(scale, std::abs(A[a][b]));
    }
  return err / scale;
}

}  // namespace

TEST(Kernels, NormalisedIn2DAnd3D) {
  EXPECT_NEAR(integral<2>(WendlandC2<2>(1.0)), 1.0, 1e-3);
  EXPECT_NEAR(integral<2>(CubicSpline<2>(1.0)), 1.0, 1e-3);
  EXPECT_NEAR(integral<2>(QuinticSpline<2>(1.0)), 1.0, 1e-3);
  EXPECT_NEAR(integral<3>(WendlandC2<3>(1.0)), 1.0, 1e-3);
  EXPECT_NEAR(integral<3>(CubicSpline<3>(1.0)), 1.0, 1e-3);
  EXPECT_NEAR(integral<3>(QuinticSpline<3>(1.0)), 1.0, 1e-3);
}

TEST(Kernels, GradientMatchesFiniteDifferenceOfW) {
  // F(r) = W'(r)/r: check against a central difference, away from the support edge.
  auto check = [](const auto& k) {
    for (double r = 0.1; r < std::decay_t<decltype(k)>::support * 0.98; r += 0.07) {
      const double e = 1e-6, fd = (k.W(r + e) - k.W(r - e)) / (2 * e);
      EXPECT_NEAR(k.F(r) * r, fd, 1e-6 * std::max(1.0, std::abs(fd))) << "r = " << r;
    }
  };
  check(WendlandC2<3>(1.0));
  check(CubicSpline<3>(1.0));
  check(QuinticSpline<3>(1.0));
  check(WendlandC2<2>(1.0));
}

TEST(Kernels, RawGradientOfLinearFieldOnLatticeAtTwiceSpacing) {
  // The plain SPH gradient is accurate on a lattice only with a wide kernel (h = 2 dx).
  EXPECT_LT((linear_gradient_error<2, WendlandC2<2>>(2.0, false)), 1e-3);
  EXPECT_LT((linear_gradient_error<2, CubicSpline<2>>(2.0, false)), 1e-3);
  EXPECT_LT((linear_gradient_error<2, QuinticSpline<2>>(2.0, false)), 1e-3);
  EXPECT_LT((linear_gradient_error<3, WendlandC2<3>>(2.0, false)), 1e-3);
  EXPECT_LT((linear_gradient_error<3, CubicSpline<3>>(2.0, false)), 1e-3);
  EXPECT_LT((linear_gradient_error<3, QuinticSpline<3>>(2.0, false)), 1e-3);
}

TEST(Kernels, RawGradientAtDefaultSpacingIsNotExact) {
  // Why the correction exists: at h = 1.3 dx the raw Wendland gradient is off by > 1e-3.
  EXPECT_GT((linear_gradient_error<2, WendlandC2<2>>(1.3, false)), 1e-3);
}

TEST(Kernels, CorrectedGradientOfLinearFieldIsExactAtDefaultSpacing) {
  EXPECT_LT((linear_gradient_error<2, WendlandC2<2>>(1.3, true)), 1e-10);
  EXPECT_LT((linear_gradient_error<2, CubicSpline<2>>(1.3, true)), 1e-10);
  EXPECT_LT((linear_gradient_error<2, QuinticSpline<2>>(1.3, true)), 1e-10);
  EXPECT_LT((linear_gradient_error<3, WendlandC2<3>>(1.3, true)), 1e-10);
  EXPECT_LT((linear_gradient_error<3, CubicSpline<3>>(1.3, true)), 1e-10);
  EXPECT_LT((linear_gradient_error<3, QuinticSpline<3>>(1.3, true)), 1e-10);
}
