#include "gransph/parallel/exact_sum.hpp"

#include <cstdint>

namespace gransph::detail {

void exact_sum_scales(double* largest, int* shift, int k, MPI_Comm comm) {
  MPI_Allreduce(MPI_IN_PLACE, largest, k, MPI_DOUBLE, MPI_MAX, comm);  // exact
  // Per quantity, the scale 2^(96 - e) with largest < 2^e: every scaled term is below 2^96 and up
  // to 2^31 of them fit in a signed 128-bit sum.
  for (int c = 0; c < k; ++c) {
    int e = 0;
    if (largest[c] > 0.0 && std::isfinite(largest[c])) std::frexp(largest[c], &e);
    shift[c] = 96 - e;
  }
}

void exact_sum_finish(const double* largest, const int* shift, const __int128* local, int k, double* sums,
                      MPI_Comm comm) {
  // The ranks' 128-bit partial sums as two 64-bit words each, added in one fixed order.
  int ranks = 1;
  MPI_Comm_size(comm, &ranks);
  std::vector<std::uint64_t> words(2 * k), all(2 * static_cast<std::size_t>(k) * ranks);
  for (int c = 0; c < k; ++c) {
    const auto u = static_cast<unsigned __int128>(local[c]);
    words[2 * c] = static_cast<std::uint64_t>(u >> 64);
    words[2 * c + 1] = static_cast<std::uint64_t>(u);
  }
  MPI_Allgather(words.data(), 2 * k, MPI_UINT64_T, all.data(), 2 * k, MPI_UINT64_T, comm);
  for (int c = 0; c < k; ++c) {
    if (!std::isfinite(largest[c])) {
      sums[c] = largest[c];  // a non-finite term: report it, the state check will name it
      continue;
    }
    unsigned __int128 total = 0;  // wraps like the signed sum it stands for
    for (int r = 0; r < ranks; ++r) {
      const std::size_t at = (static_cast<std::size_t>(r) * k + c) * 2;
      total += (static_cast<unsigned __int128>(all[at]) << 64) | all[at + 1];
    }
    sums[c] = std::ldexp(static_cast<double>(static_cast<__int128>(total)), -shift[c]);
  }
}

}  // namespace gransph::detail
