#include "gransph/parallel/exact_sum.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>

namespace gransph {

std::vector<double> exact_global_sums(const std::vector<double>& terms, int k, MPI_Comm comm) {
  const std::size_t n = k > 0 ? terms.size() / static_cast<std::size_t>(k) : 0;
  // A non-finite term makes its quantity's largest term infinite (NaN counts as infinite here):
  // the sum is then reported as it is, and the state check names the particle.
  std::vector<double> largest(k, 0.0);
  for (std::size_t j = 0; j < n; ++j)
    for (int c = 0; c < k; ++c) {
      const double t = std::abs(terms[j * k + c]);
      largest[c] = std::isfinite(t) ? std::max(largest[c], t) : HUGE_VAL;
    }
  MPI_Allreduce(MPI_IN_PLACE, largest.data(), k, MPI_DOUBLE, MPI_MAX, comm);  // exact
  // Per quantity, the scale 2^(96 - e) with largest < 2^e: every scaled term is below 2^96 and up
  // to 2^31 of them fit in a signed 128-bit sum.
  std::vector<int> shift(k, 0);
  for (int c = 0; c < k; ++c) {
    int e = 0;
    if (largest[c] > 0.0 && std::isfinite(largest[c])) std::frexp(largest[c], &e);
    shift[c] = 96 - e;
  }
  std::vector<__int128> local(k, 0);
  for (std::size_t j = 0; j < n; ++j)
    for (int c = 0; c < k; ++c)
      if (std::isfinite(largest[c])) local[c] += static_cast<__int128>(std::ldexp(terms[j * k + c], shift[c]));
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
  std::vector<double> sums(k, 0.0);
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
  return sums;
}

}  // namespace gransph
