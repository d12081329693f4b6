#pragma once
// Checkpoints: one parallel-HDF5 file per checkpoint holding everything a run needs to continue
// exactly — every per-particle array of the owned particles (ParticleSet::for_each_field, one
// dataset each, with the global ids in dataset "gid"), the simulation clock, the run driver's
// accumulators, the domain box, the options and the code version (root attributes).
//
// Files are written collectively under `<name>.part`, flushed to disk, then renamed, so a run
// killed in the middle of a write leaves the previous checkpoint intact. Reading re-checks the
// format tag, the shape and type of every dataset and an order-independent checksum of each,
// and throws InputError (one line naming the file) for anything foreign, truncated or damaged.
// A checkpoint may be read on any number of ranks: each reads a block of particles and the
// Simulation constructor re-partitions them.
#include <mpi.h>

#include <cstdint>
#include <string>
#include <vector>

#include "gransph/core/settings.hpp"
#include "gransph/scene/scene.hpp"
#include "gransph/particles/run_state.hpp"
#include "gransph/scene/run_view.hpp"

namespace gransph {

inline constexpr const char* checkpoint_format_tag = "gransph-checkpoint";
inline constexpr std::int64_t checkpoint_format_version = 1;

/// Run-driver state beside the particles and the clock.
struct CheckpointExtras {
  double peak_kinetic_energy = 0.0;  // reference for -stop_at_rest
  std::vector<double> scene_state;   // opaque state of a scene's controller (same on all ranks)
};

/// What a checkpoint says about itself (root attributes).
struct CheckpointHeader {
  Clock clock;
  CheckpointExtras extras;
  std::int64_t dim = 0, n_particles = 0, ranks = 0;
  std::string kernel, version, git, options;
  double spacing = 0.0, h_ratio = 0.0;
};

/// `dir`/checkpoint_<step, 9 digits>.h5
std::string checkpoint_path(const std::string& dir, long step);

/// The checkpoints in `dir`, oldest (lowest step) first. Leftover `.part` files are ignored.
std::vector<std::string> list_checkpoints(const std::string& dir);

/// The file a `-restart` argument names: a path, or `latest` (the newest checkpoint in
/// `output_dir`). Throws InputError naming -restart when there is none.
std::string resolve_restart(const std::string& arg, const std::string& output_dir);

/// Write the owned particles of every rank to `path` (collective on comm). `box` supplies the
/// domain and counts (a Simulation's scene_info()). Throws RunError on failure; the file under
/// `path` is then untouched.
template <int D>
void write_checkpoint(const std::string& path, const Settings& s, const Scene<D>& box, const ParticleSet<D>& ps,
                      const Clock& clock, const CheckpointExtras& extras, MPI_Comm comm);

/// Read a checkpoint on comm: returns a Scene whose particles are this rank's block of them
/// (any rank count), and fills `header`. Throws InputError for a missing, foreign, truncated,
/// damaged or incompatible file (dimension, kernel, spacing, smoothing length must match `s`).
template <int D>
Scene<D> read_checkpoint(const std::string& path, const Settings& s, MPI_Comm comm, CheckpointHeader& header);

/// Delete all but the newest `keep` checkpoints in `dir` (keep <= 0: keep all). Rank 0 only.
void prune_checkpoints(const std::string& dir, long keep);

/// Decides when the run driver writes a checkpoint: every -checkpoint_every_steps steps, every
/// -checkpoint_every_time simulated seconds, every -checkpoint_every_wall_minutes, and when the
/// process receives SIGTERM or SIGUSR1 (then the run stops after writing). Installs the signal
/// handlers for its lifetime.
class CheckpointSchedule {
 public:
  /// `written_step`: the step of the checkpoint the run restarted from (-1: none).
  CheckpointSchedule(const Settings& s, MPI_Comm comm, double time_now, long written_step = -1);
  ~CheckpointSchedule();
  CheckpointSchedule(const CheckpointSchedule&) = delete;
  CheckpointSchedule& operator=(const CheckpointSchedule&) = delete;

  /// Collective (one small allreduce): is a checkpoint due after the step that reached
  /// (time, step)? Sets stop_requested() when a signal has arrived on any rank.
  bool due(double time, long step);
  bool stop_requested() const { return signal_ != 0; }
  int signal_number() const { return signal_; }
  const char* signal_name() const;  // SIGTERM or SIGUSR1
  bool enabled() const { return enabled_; }
  /// Step of the last checkpoint written (or restarted from); -1 if none.
  long last_written() const { return last_step_written_; }

  /// Write the checkpoint of the run into the output directory, prune old ones, print a line.
  template <int D>
  void write(const RunView<D>& run, const CheckpointExtras& extras) {
    const std::string path = checkpoint_path(s_.output_dir, run.clock.step);
    const double t0 = MPI_Wtime();
    write_checkpoint<D>(path, s_, run.scene, run.particles, run.clock, extras, comm_);
    after_write(path, MPI_Wtime() - t0, run.clock.step);
  }

 private:
  void after_write(const std::string& path, double seconds, long step);

  Settings s_;
  MPI_Comm comm_;
  bool enabled_ = false;
  double next_time_ = 0.0, last_wall_ = 0.0;
  long last_step_written_ = -1;
  int signal_ = 0;
};

}  // namespace gransph
