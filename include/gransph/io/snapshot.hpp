#pragma once
// Particle snapshots for viewing: one parallel-HDF5 file per snapshot under
// <output_dir>/snapshots/snap_<step>.h5 (position and velocity as N x 3, pressure, von Mises
// stress, density, plastic strain, level marker, particle kind, owning rank, global id), each
// with an XDMF 3 description snap_<step>.xmf, and <output_dir>/snapshots.xmf: a temporal
// collection of all snapshots of the run, which ParaView opens directly (Xdmf3ReaderS).
#include <mpi.h>

#include <cstdint>
#include <string>
#include <vector>

#include "gransph/core/settings.hpp"
#include "gransph/particles/particle_set.hpp"

namespace gransph {

inline constexpr const char* snapshot_format_tag = "gransph-snapshot";

/// Write one snapshot of the owned particles (collective); returns the HDF5 file path. The
/// per-snapshot .xmf is written next to it (rank 0).
template <int D>
std::string write_snapshot(const std::string& dir, const ParticleSet<D>& ps, double time, long step, MPI_Comm comm);

/// XDMF 3 text of one snapshot grid (a Uniform Polyvertex grid with its time), data paths
/// prefixed with `prefix` (relative to the .xmf that includes it).
std::string snapshot_grid_xml(const std::string& prefix, const std::string& h5_name, std::int64_t n, double time,
                              const std::string& indent);

/// Writes snapshots every -snapshot_every_time simulated seconds and keeps snapshots.xmf up to
/// date. On a restart it re-indexes the snapshots already written up to the restart step.
class SnapshotSeries {
 public:
  SnapshotSeries(const Settings& s, MPI_Comm comm, double time_now, long step_now, bool restarting);

  bool enabled() const { return enabled_; }
  bool due(double time) const { return enabled_ && time >= next_time_; }
  long last_written() const { return last_step_; }

  template <int D>
  void write(const ParticleSet<D>& ps, double time, long step);

 private:
  struct Entry {
    double time;
    long step;
    std::int64_t n;
  };
  void write_index() const;

  std::string dir_, index_;
  MPI_Comm comm_;
  bool enabled_ = false;
  double every_ = 0.0, next_time_ = 0.0;
  long last_step_ = -1;
  std::vector<Entry> entries_;
};

}  // namespace gransph
