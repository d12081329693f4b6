#pragma once
// The state of a run besides the per-particle arrays: its clock (what a restart restores) and
// the global diagnostics of the particles (what time series and end conditions read). Plain
// data, shared by the time integration that fills them and the outputs that write them.
#include <array>
#include <cstdint>

namespace gransph {

/// Everything besides the particles that a step depends on: restoring it (with the particles)
/// continues a run exactly.
struct Clock {
  double time = 0.0;
  double dt = 0.0;         // last step's dt
  double max_accel = 0.0;  // last step's largest acceleration: it limits the next dt
  long step = 0;
  std::int64_t rebalances = 0;
  double removed_mass = 0.0;      // material removed through an outflow (kg), all ranks
  std::int64_t removed_count = 0; // material particles removed, all ranks
  std::int64_t split_count = 0;   // axisymmetric rings split in two, all ranks (new ids follow from it)
};

/// Global (all-rank) summary of the state, for time series and end conditions.
struct Diagnostics {
  double time = 0.0, dt = 0.0;
  long step = 0;
  double kinetic_energy = 0.0;
  std::array<double, 3> momentum{};
  double mass = 0.0;               // material mass (kg, per metre depth in plane strain)
  std::int64_t n_material = 0, n_total = 0;
  double max_speed = 0.0;
  // RMS of p_i minus its Shepard average over interior material particles (Pa), measured at the
  // last step that ended on a multiple of -output_series_every with -output_pressure_noise
  // (stability diagnostic; 0 without it).
  double pressure_noise = 0.0;
};

}  // namespace gransph
