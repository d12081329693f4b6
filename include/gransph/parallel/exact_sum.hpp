#pragma once
// Global sums that do not depend on how the terms are split over ranks. A floating-point
// MPI_SUM adds the ranks' partial sums in an order set by the decomposition, so totals such as
// the kinetic energy differed in their last bits between rank counts while every particle was
// identical. Here each term becomes an integer multiple of 2^-96 of the largest |term|
// (a 128-bit integer; terms below that resolution, 1e-29 of the largest, are dropped) and
// integers add in any order to the same result.
#include <mpi.h>

#include <cstddef>
#include <vector>

namespace gransph {

/// Sums over all ranks of k quantities: terms[j * k + c] is this rank's j-th term of quantity c.
/// Collective; the same result on every rank and for every decomposition of the terms.
std::vector<double> exact_global_sums(const std::vector<double>& terms, int k, MPI_Comm comm);

}  // namespace gransph
