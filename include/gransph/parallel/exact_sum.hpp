#pragma once
// Global sums that do not depend on how the terms are split over ranks. A floating-point
// MPI_SUM adds the ranks' partial sums in an order set by the decomposition, so totals such as
// the kinetic energy differed in their last bits between rank counts while every particle was
// identical. Here each term becomes an integer multiple of 2^-96 of the largest |term|
// (a 128-bit integer; terms below that resolution, 1e-29 of the largest, are dropped) and
// integers add in any order to the same result.
#include <mpi.h>

#include <array>
#include <cmath>
#include <cstddef>
#include <vector>

namespace gransph {

namespace detail {
/// The scale of each quantity from its largest |term| over all ranks (collective; exact).
void exact_sum_scales(double* largest, int* shift, int k, MPI_Comm comm);
/// The ranks' 128-bit partial sums added in one fixed order, and scaled back (collective).
void exact_sum_finish(const double* largest, const int* shift, const __int128* local, int k, double* sums,
                      MPI_Comm comm);
}  // namespace detail

/// Sums over all ranks of K quantities. `for_each_term(f)` calls f(t) with each of this rank's
/// terms, t[c] the term of quantity c; it is called twice (the largest term first, then the sum),
/// so no term is stored. Collective; the same result on every rank and for every decomposition.
template <int K, class ForEachTerm>
std::array<double, K> exact_global_sums(ForEachTerm&& for_each_term, MPI_Comm comm) {
  // A non-finite term makes its quantity's largest term infinite (NaN counts as infinite here):
  // the sum is then reported as it is, and the state check names the particle.
  double largest[K] = {};
  for_each_term([&](const std::array<double, K>& t) {
    for (int c = 0; c < K; ++c) {
      const double a = std::abs(t[c]);
      largest[c] = std::isfinite(a) ? std::max(largest[c], a) : HUGE_VAL;
    }
  });
  int shift[K];
  detail::exact_sum_scales(largest, shift, K, comm);
  __int128 local[K] = {};
  for_each_term([&](const std::array<double, K>& t) {
    for (int c = 0; c < K; ++c)
      if (std::isfinite(largest[c])) local[c] += static_cast<__int128>(std::ldexp(t[c], shift[c]));
  });
  std::array<double, K> sums{};
  detail::exact_sum_finish(largest, shift, local, K, sums.data(), comm);
  return sums;
}

}  // namespace gransph
