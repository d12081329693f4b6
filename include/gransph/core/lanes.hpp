#pragma once
// The pair loops run over each particle's neighbours in blocks of kLanes, one partial sum per
// lane, and add the lanes up in a fixed order at the end. The compiler maps a block onto vector
// registers, and the sums stay bitwise reproducible: the order of additions depends only on the
// particle's neighbour list (itself independent of the decomposition), not on the vector width
// or on where the list happens to lie in memory.
namespace gransph {

inline constexpr int kLanes = 8;

/// Sum of the lanes in a fixed order.
inline double sum_lanes(const double (&v)[kLanes]) {
  double s = 0.0;
  for (int l = 0; l < kLanes; ++l) s += v[l];
  return s;
}

}  // namespace gransph
