#pragma once
// The run driver: builds the scene, advances the simulation to its end condition, writes the
// time series, progress lines and final particle file, and returns a summary.
#include <mpi.h>

#include <optional>
#include <string>

#include "gransph/core/settings.hpp"
#include "gransph/scene/silo_control.hpp"
#include "gransph/time/simulation.hpp"

namespace gransph {

struct RunSummary {
  Diagnostics final_state;
  std::string stop_reason;
  double wall_seconds = 0.0;
  double particle_steps_per_core_second = 0.0;  // material particles x steps / (wall x ranks)
  double runout = 0.0;        // column: furthest material from the back wall, or a cylinder's axis (m)
  double final_height = 0.0;  // column: highest material (m)
  double chute_mean_velocity = 0.0;  // chute: the layer's mass-weighted mean velocity down the slope (m/s)
  std::int64_t rebalances = 0;
  double mean_neighbours = 0.0;        // material particles within the kernel support
  double ghosts_per_rebuild = 0.0;     // ghosts and images held after a rebuild, all ranks, mean over rebuilds
  double pair_lists_redone_share = 0.0;  // of the pair lists at compactions between rebuilds, the share compacted afresh
  double wide_list_share = 0.0;  // of the neighbour lists at the end, the share stored wide (neighbour_list.hpp)
  std::int64_t finer_than_zone = 0;    // refined material that has left its zone (stays fine)
  double peak_memory_per_particle = 0.0;  // bytes: max over ranks of peak RSS / particles held
  double marginal_memory_per_particle = 0.0;  // the same less the process's size before the scene
  MemoryUse memory_per_particle;              // main structures / particles held, all ranks
  std::optional<SiloReport> silo;  // silo scenes only
};

RunSummary run_simulation(const Settings& settings, MPI_Comm comm);

}  // namespace gransph
