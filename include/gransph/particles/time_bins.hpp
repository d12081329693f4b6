#pragma once
// Multi-rate time steps (-time_multirate, doc/adaptive.md): a refined run's particles advance in
// a power-of-two hierarchy of steps. A cycle (one step of the coarsest particles) is 2^L
// sub-steps of the finest step dt; a particle in time bin b advances by dt 2^(L - b) at the
// sub-steps k with k mod 2^(L - b) = 0, so bin L is active at every sub-step and bin 0 once per
// cycle. Every particle drifts at every sub-step with the velocity of its last kick, so the
// positions its neighbours see are always current. ActiveSet tells the stages of one sub-step
// which particles are active and by how much each advances.
#include <cmath>
#include <cstddef>
#include <cstdint>

namespace gransph {

struct ActiveSet {
  const std::uint8_t* bin = nullptr;  // each particle's time bin (owned); null: single rate
  int lowest = 0;                     // bins >= lowest are active at this sub-step
  int finest = 0;                     // L: bin L takes the sub-step dt
  double dt = 0.0;                    // the sub-step (the finest particles' step) (s)

  /// Single rate: every particle active, all with step dt.
  static ActiveSet single_rate(double dt) { return ActiveSet{nullptr, 0, 0, dt}; }

  bool active(std::size_t i) const { return bin == nullptr || bin[i] >= lowest; }
  /// The step particle i takes when it is active.
  double step(std::size_t i) const { return bin == nullptr ? dt : std::ldexp(dt, finest - bin[i]); }
};

/// The lowest bin active at sub-step k (0 <= k < 2^finest) of a cycle: all at k = 0, and bins
/// >= finest - t where 2^t is the largest power of two dividing k.
inline int lowest_active_bin(long k, int finest) {
  if (k == 0) return 0;
  int t = 0;
  while (t < finest && (k >> t & 1) == 0) ++t;
  return finest - t;
}

/// The time bin of a particle whose step may be r times the finest (r >= 1, the ratio of its
/// finest pair's smoothing length to the finest in the run): the largest 2^(L - b) <= r, and no
/// coarser than bin 0.
inline int time_bin_for_ratio(double r, int finest) {
  int m = 0;
  while (m < finest && std::ldexp(1.0, m + 1) <= r * (1.0 + 1e-12)) ++m;
  return finest - m;
}

}  // namespace gransph
