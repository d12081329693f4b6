// Checkpoint/restart tests. Run on 1 rank, on 2 ranks and on 3 (oversubscribed): whatever the
// world size, checkpoints are also written and read on sub-communicators of other sizes.
#include <gtest/gtest.h>
#include <hdf5.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <utility>

#include "gransph/core/error.hpp"
#include "gransph/geometry/dimension.hpp"
#include "gransph/io/checkpoint.hpp"
#include "gransph/physics/kernels.hpp"
#include "gransph/scene/chute.hpp"
#include "gransph/scene/column.hpp"
#include "gransph/time/simulation.hpp"
#include "test_support.hpp"

using namespace gransph;
namespace fs = std::filesystem;

namespace {

using Sim2 = Simulation<PlaneStrain, WendlandC2<2>>;
using Sim3 = Simulation<ThreeD, WendlandC2<3>>;

int rank_of(MPI_Comm c) {
  int r = 0;
  MPI_Comm_rank(c, &r);
  return r;
}
int size_of(MPI_Comm c) {
  int r = 0;
  MPI_Comm_size(c, &r);
  return r;
}

/// A fresh directory shared by all ranks of the world, removed at the end of the test.
class TempDir {
 public:
  TempDir() {
    char buf[256] = "";
    if (rank_of(MPI_COMM_WORLD) == 0) {
      std::snprintf(buf, sizeof buf, "%s/gransph_ckpt_XXXXXX", fs::temp_directory_path().c_str());
      if (!mkdtemp(buf)) buf[0] = '\0';
    }
    MPI_Bcast(buf, sizeof buf, MPI_CHAR, 0, MPI_COMM_WORLD);
    path_ = buf;
  }
  ~TempDir() {
    MPI_Barrier(MPI_COMM_WORLD);
    if (rank_of(MPI_COMM_WORLD) == 0) fs::remove_all(path_);
  }
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

/// Sub-communicator of the first n world ranks (MPI_COMM_NULL on the others).
MPI_Comm first_ranks(int n) {
  MPI_Comm sub;
  MPI_Comm_split(MPI_COMM_WORLD, rank_of(MPI_COMM_WORLD) < n ? 0 : MPI_UNDEFINED, rank_of(MPI_COMM_WORLD), &sub);
  return sub;
}

/// The column, or a chute.
template <int D>
Scene<D> build_scene_of(const Settings& s, int rank) {
  return s.is_chute() ? build_chute<D>(s, rank) : build_column<D>(s, rank);
}

template <class Sim>
std::vector<double> straight_run(const Settings& s, MPI_Comm comm, int steps) {
  Sim sim(s, build_scene_of<Sim::D>(s, rank_of(comm)), comm);
  for (int k = 0; k < steps; ++k) sim.step();
  return test::gathered_state(sim.particles(), comm);
}

/// Run `steps` on comm and write a checkpoint; returns its path.
template <class Sim>
std::string run_and_checkpoint(const Settings& s, MPI_Comm comm, int steps, const std::string& dir, Clock* clock = nullptr) {
  Sim sim(s, build_scene_of<Sim::D>(s, rank_of(comm)), comm);
  for (int k = 0; k < steps; ++k) sim.step();
  const std::string path = checkpoint_path(dir, sim.step_count());
  write_checkpoint<Sim::D>(path, s, sim.scene_info(), sim.particles(), sim.clock(), CheckpointExtras{1.5, {2.0, 3.0}},
                           comm);
  if (clock) *clock = sim.clock();
  return path;
}

/// Restart from `path` on comm, run `steps` more; returns the gathered state.
template <class Sim>
std::vector<double> restart_and_run(const Settings& s, MPI_Comm comm, const std::string& path, int steps,
                                    CheckpointHeader* header = nullptr) {
  CheckpointHeader h;
  Sim sim(s, read_checkpoint<Sim::D>(path, s, comm, h), comm);
  sim.restore_clock(h.clock);
  for (int k = 0; k < steps; ++k) sim.step();
  if (header) *header = h;
  return test::gathered_state(sim.particles(), comm);
}

void expect_same_clock(const Clock& a, const Clock& b) {
  EXPECT_EQ(a.time, b.time);
  EXPECT_EQ(a.dt, b.dt);
  EXPECT_EQ(a.max_accel, b.max_accel);
  EXPECT_EQ(a.step, b.step);
  EXPECT_EQ(a.rebalances, b.rebalances);
  EXPECT_EQ(a.removed_mass, b.removed_mass);
  EXPECT_EQ(a.removed_count, b.removed_count);
}

/// The message of the InputError that reading `path` throws (empty if none).
std::string read_error(const std::string& path, const Settings& s) {
  try {
    CheckpointHeader h;
    read_checkpoint<2>(path, s, MPI_COMM_WORLD, h);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

constexpr int N = 60;  // steps before and after the checkpoint

}  // namespace

TEST(Checkpoint, RestartContinuesBitIdentically2D) {
  TempDir dir;
  const Settings s = test::small_column(2);
  const auto reference = straight_run<Sim2>(s, MPI_COMM_WORLD, 2 * N);
  Clock written;
  const std::string path = run_and_checkpoint<Sim2>(s, MPI_COMM_WORLD, N, dir.path(), &written);
  CheckpointHeader h;
  const auto state = restart_and_run<Sim2>(s, MPI_COMM_WORLD, path, N, &h);
  expect_same_clock(h.clock, written);
  EXPECT_EQ(h.extras.peak_kinetic_energy, 1.5);
  EXPECT_EQ(h.extras.scene_state, (std::vector<double>{2.0, 3.0}));
  EXPECT_EQ(h.ranks, size_of(MPI_COMM_WORLD));
  EXPECT_EQ(h.version, GRANSPH_VERSION);
  if (rank_of(MPI_COMM_WORLD) == 0) {
    ASSERT_FALSE(reference.empty());
    EXPECT_TRUE(test::bitwise_equal(state, reference)) << "on " << size_of(MPI_COMM_WORLD) << " rank(s)";
  }
}

namespace {

/// The Coulomb-walled 3D column: 15 steps with pair skin `before`, a checkpoint, 15 more after a
/// restart with pair skin `after`, and 30 straight steps with `before`, all on the world.
/// Returns the restarted run's state and the straight run's.
std::pair<std::vector<double>, std::vector<double>> restart_3d(double before, double after) {
  TempDir dir;
  Settings s = test::small_column(3);
  s.wall = WallCondition::Coulomb;
  s.wall_friction = 0.4;
  s.neighbour_pair_skin = before;
  const int n = 15;
  const auto reference = straight_run<Sim3>(s, MPI_COMM_WORLD, 2 * n);
  const std::string path = run_and_checkpoint<Sim3>(s, MPI_COMM_WORLD, n, dir.path());
  s.neighbour_pair_skin = after;
  return {restart_and_run<Sim3>(s, MPI_COMM_WORLD, path, n), reference};
}

void check_restart_3d(double pair_skin) {
  const auto [state, reference] = restart_3d(pair_skin, pair_skin);
  if (rank_of(MPI_COMM_WORLD) == 0) {
    EXPECT_TRUE(test::bitwise_equal(state, reference));
  }
}

}  // namespace

TEST(Checkpoint, RestartContinuesBitIdentically3D) { check_restart_3d(0.0); }

// Pair lists (-neighbour_pair_skin): the restart must recompact from the positions of the last
// compaction (checkpointed), not from the positions of the restart. Here, in 3D, the round trip
// of those positions; the collapse is too slow in 15 steps for a recompaction to matter. In the
// multi-rate test below it does: compacting from the restart's positions fails that test.
TEST(Checkpoint, RestartWithPairListsContinuesBitIdentically3D) { check_restart_3d(0.002); }

// A checkpoint has one layout with pair lists or without (x stands in for x_pair where a run
// keeps none, particle_set.hpp): a run restarts from it with the pair lists switched on or off
// and goes on as the uninterrupted run does, to round-off (the pair lists change only the
// order of the lanes' sums).
TEST(Checkpoint, RestartsWithPairListsSwitchedOnOrOff) {
  for (const auto& [before, after] : {std::pair{0.0, 0.002}, std::pair{0.002, 0.0}}) {
    const auto [state, reference] = restart_3d(before, after);
    if (rank_of(MPI_COMM_WORLD) == 0) {
      ASSERT_EQ(state.size(), reference.size());
      constexpr std::size_t cols = 17;  // gathered_state in 3D: gid, x, v, rho, s, strain, mass, level
      double moved = 0.0, off = 0.0;
      for (std::size_t r = 0; r + cols <= state.size(); r += cols)
        for (std::size_t d = 1; d <= 3; ++d) {
          off = std::max(off, std::abs(state[r + d] - reference[r + d]));
          moved = std::max(moved, std::abs(reference[r + 3 + d]));  // the run is in motion
        }
      EXPECT_LT(off, 1e-12) << "pair skin " << before << " then " << after;
      EXPECT_GT(moved, 0.0);
    }
  }
}

// A flowing chute: the periodic images and the wrapped positions come back from the checkpoint
// as the uninterrupted run had them (reference positions included), on any rank count.
TEST(Checkpoint, ChuteRestartContinuesBitIdentically) {
  TempDir dir;
  Settings s = test::bagnold_chute(2, 0.0025);
  s.chute.length = 0.1;
  s.chute.depth = 0.02;
  // 2 x 1250 steps (0.11 s): the lists are rebuilt 10 times, and top-row particles pass the end
  // x = L and are wrapped (measured with the same settings through the command line).
  const int n = 1250;
  const auto reference = straight_run<Sim2>(s, MPI_COMM_WORLD, 2 * n);
  const std::string path = run_and_checkpoint<Sim2>(s, MPI_COMM_WORLD, n, dir.path());
  const auto state = restart_and_run<Sim2>(s, MPI_COMM_WORLD, path, n);
  if (rank_of(MPI_COMM_WORLD) == 0) {
    ASSERT_FALSE(reference.empty());
    EXPECT_TRUE(test::bitwise_equal(state, reference)) << "on " << size_of(MPI_COMM_WORLD) << " rank(s)";
  }
}

namespace {

/// `n` steps of the 3D small column with `s`'s options, a checkpoint, `n` more after a restart on
/// the world, against 2n straight steps on one rank: for options that keep no state between steps.
void check_stateless_restart(const Settings& s, int n = 15) {
  TempDir dir;
  std::vector<double> reference;
  if (rank_of(MPI_COMM_WORLD) == 0) reference = straight_run<Sim3>(s, MPI_COMM_SELF, 2 * n);
  const std::string path = run_and_checkpoint<Sim3>(s, MPI_COMM_WORLD, n, dir.path());
  const auto state = restart_and_run<Sim3>(s, MPI_COMM_WORLD, path, n);
  if (rank_of(MPI_COMM_WORLD) == 0) {
    EXPECT_TRUE(test::bitwise_equal(state, reference)) << "on " << size_of(MPI_COMM_WORLD) << " rank(s)";
  }
}

}  // namespace

// Hourglass control keeps no state between steps (the strain rates and weights are recomputed
// before the forces), so a restart and another rank count leave the run bit-identical too.
TEST(Checkpoint, RestartWithHourglassControlMatchesOneRankRun) {
  Settings s = test::small_column(3);
  s.viscosity_hourglass = 0.5;
  s.viscosity_hourglass_elastic = true;
  check_stateless_restart(s);
}

// The force correction is recomputed by every step's rates pass before the forces: no state
// between steps either.
TEST(Checkpoint, RestartWithForceCorrectionMatchesOneRankRun) {
  Settings s = test::small_column(3);
  s.force_correction = true;
  check_stateless_restart(s);
}

namespace {

/// The small column collapsing into refinement zones: `n` steps, a checkpoint, `n` more after a
/// restart on the world, against 2n straight steps on one rank; particles split before the
/// checkpoint (and go on splitting after it).
void check_refined_restart(bool multirate, int n, double pair_skin = 0.0, bool kept_fields = false) {
  TempDir dir;
  Settings s = test::small_column(2);
  s.neighbour_pair_skin = pair_skin;
  if (kept_fields) {
    s.force_correction = true;
    s.viscosity_hourglass = 0.2;
    s.gravity = 500.0;  // a fast collapse with a thin skin: rebuilds within the cycles
    s.neighbour_skin = 0.02;
  }
  s.refine.radii = {0.06, 0.03};
  s.refine.centre = {0.12, 0.0};
  s.time_multirate = multirate;
  std::vector<double> reference;
  if (rank_of(MPI_COMM_WORLD) == 0) reference = straight_run<Sim2>(s, MPI_COMM_SELF, 2 * n);
  Clock clock;
  const std::string path = run_and_checkpoint<Sim2>(s, MPI_COMM_WORLD, n, dir.path(), &clock);
  EXPECT_GT(clock.split_count, 0) << "particles split before the checkpoint";
  const auto state = restart_and_run<Sim2>(s, MPI_COMM_WORLD, path, n);
  if (rank_of(MPI_COMM_WORLD) == 0) {
    EXPECT_GT(reference.size(), 0u);
    EXPECT_TRUE(test::bitwise_equal(state, reference)) << "on " << size_of(MPI_COMM_WORLD) << " rank(s)";
  }
}

}  // namespace

// Refinement: particles keep splitting as the collapsing column's toe runs into the zones, before
// and after the checkpoint; a restart must split the same particles at the same steps with the
// same new ids (the checkpoint carries each particle's level and the count of splits so far).
TEST(Checkpoint, RestartWithRefinementMatchesOneRankRun) { check_refined_restart(false, 100); }

// Multi-rate steps: a checkpoint falls between cycles; the restart recomputes the time bins and
// the splits due at the next cycle's start as the uninterrupted run does.
TEST(Checkpoint, RestartWithMultirateMatchesOneRankRun) { check_refined_restart(true, 25); }
TEST(Checkpoint, RestartWithMultirateAndPairListsMatchesOneRankRun) { check_refined_restart(true, 25, 0.002); }
// With the force correction and hourglass control the inactive particles' corrections and strain
// rates travel with them through a cycle; a checkpoint, between cycles, need not hold them (the
// next cycle's first sub-step sets them all).
TEST(Checkpoint, RestartWithMultirateForceCorrectionAndHourglassMatchesOneRankRun) {
  check_refined_restart(true, 25, 0.0, true);
}

TEST(Checkpoint, WrittenOnTwoRanksRestartsOnOtherRankCounts) {
  if (size_of(MPI_COMM_WORLD) < 2) GTEST_SKIP() << "needs 2 or more ranks";
  TempDir dir;
  const Settings s = test::small_column(2);
  std::vector<double> reference;
  if (rank_of(MPI_COMM_WORLD) == 0) reference = straight_run<Sim2>(s, MPI_COMM_SELF, 2 * N);
  // Written on 2 ranks...
  std::string path;
  if (MPI_Comm two = first_ranks(2); two != MPI_COMM_NULL) {
    path = run_and_checkpoint<Sim2>(s, two, N, dir.path());
    MPI_Comm_free(&two);
  }
  char buf[512] = "";
  std::snprintf(buf, sizeof buf, "%s", path.c_str());
  MPI_Bcast(buf, sizeof buf, MPI_CHAR, 0, MPI_COMM_WORLD);
  path = buf;
  // ...restarted on 1 rank, and on the whole world (2 or 3 ranks).
  if (rank_of(MPI_COMM_WORLD) == 0) {
    CheckpointHeader h;
    const auto one = restart_and_run<Sim2>(s, MPI_COMM_SELF, path, N, &h);
    EXPECT_EQ(h.ranks, 2);
    EXPECT_TRUE(test::bitwise_equal(one, reference)) << "restart on 1 rank";
  }
  const auto all = restart_and_run<Sim2>(s, MPI_COMM_WORLD, path, N);
  if (rank_of(MPI_COMM_WORLD) == 0) {
    EXPECT_TRUE(test::bitwise_equal(all, reference)) << "restart on " << size_of(MPI_COMM_WORLD) << " ranks";
  }
}

TEST(Checkpoint, FailedWriteKeepsThePreviousCheckpoint) {
  TempDir dir;
  Settings s = test::small_column(2);
  const auto reference = straight_run<Sim2>(s, MPI_COMM_WORLD, 2 * N);
  Sim2 sim(s, build_column<2>(s, rank_of(MPI_COMM_WORLD)), MPI_COMM_WORLD);
  for (int k = 0; k < N; ++k) sim.step();
  const std::string first = checkpoint_path(dir.path(), sim.step_count());
  write_checkpoint<2>(first, s, sim.scene_info(), sim.particles(), sim.clock(), {}, MPI_COMM_WORLD);
  for (int k = 0; k < 10; ++k) sim.step();
  // The rename of the next checkpoint fails: its final name is taken by a non-empty directory.
  const std::string second = checkpoint_path(dir.path(), sim.step_count());
  if (rank_of(MPI_COMM_WORLD) == 0) {
    fs::create_directories(second);
    std::ofstream(second + "/blocker") << "x";
  }
  MPI_Barrier(MPI_COMM_WORLD);
  EXPECT_THROW(write_checkpoint<2>(second, s, sim.scene_info(), sim.particles(), sim.clock(), {}, MPI_COMM_WORLD),
               RunError);
  MPI_Barrier(MPI_COMM_WORLD);
  EXPECT_FALSE(fs::exists(second + ".part")) << "temporary file left behind";
  // The previous checkpoint is still the latest, intact, and a restart from it is exact.
  EXPECT_EQ(resolve_restart("latest", dir.path()), first);
  const auto state = restart_and_run<Sim2>(s, MPI_COMM_WORLD, resolve_restart("latest", dir.path()), N);
  if (rank_of(MPI_COMM_WORLD) == 0) {
    EXPECT_TRUE(test::bitwise_equal(state, reference));
  }
}

TEST(Checkpoint, KeepsOnlyTheNewestAndIgnoresPartialFiles) {
  TempDir dir;
  const Settings s = test::small_column(2);
  Sim2 sim(s, build_column<2>(s, rank_of(MPI_COMM_WORLD)), MPI_COMM_WORLD);
  for (long step : {5L, 10L, 100L, 2000L}) {
    Clock c = sim.clock();
    c.step = step;
    write_checkpoint<2>(checkpoint_path(dir.path(), step), s, sim.scene_info(), sim.particles(), c, {},
                        MPI_COMM_WORLD);
  }
  if (rank_of(MPI_COMM_WORLD) == 0) {
    std::ofstream(checkpoint_path(dir.path(), 3000) + ".part") << "half-written";
    EXPECT_EQ(resolve_restart("latest", dir.path()), checkpoint_path(dir.path(), 2000));
    prune_checkpoints(dir.path(), 2);
    const auto left = list_checkpoints(dir.path());
    ASSERT_EQ(left.size(), 2u);
    EXPECT_EQ(left[0], checkpoint_path(dir.path(), 100));
    EXPECT_EQ(left[1], checkpoint_path(dir.path(), 2000));
  }
  MPI_Barrier(MPI_COMM_WORLD);
  CheckpointHeader h;
  read_checkpoint<2>(resolve_restart("latest", dir.path()), s, MPI_COMM_WORLD, h);
  EXPECT_EQ(h.clock.step, 2000);
}

// The arrays held in single precision (reference positions, wall normals, marker) are stored
// as doubles, so the file's layout does not depend on the precision a build holds them in:
// each dataset is 8-byte floating point, every value in it is a single-precision value (the
// write widened it exactly), and a restart reads back the same values.
TEST(Checkpoint, SinglePrecisionArraysAreStoredAsDoubles) {
  TempDir dir;
  const Settings s = test::small_column(2);
  const std::string path = run_and_checkpoint<Sim2>(s, MPI_COMM_WORLD, 3, dir.path());
  CheckpointHeader h;
  const auto scene = read_checkpoint<2>(path, s, MPI_COMM_WORLD, h);
  const auto& ps = scene.particles;
  const std::size_t total = static_cast<std::size_t>(h.n_particles);
  const std::size_t first = total * rank_of(MPI_COMM_WORLD) / size_of(MPI_COMM_WORLD);
  ASSERT_EQ(first + ps.size(), total * (rank_of(MPI_COMM_WORLD) + 1) / size_of(MPI_COMM_WORLD));
  const std::pair<const char*, const std::vector<float>*> arrays[] = {
      {"xref_x", &ps.x_ref[0]}, {"xref_y", &ps.x_ref[1]}, {"n_x", &ps.n[0]}, {"n_y", &ps.n[1]}, {"marker", &ps.marker}};
  hid_t f = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  ASSERT_GE(f, 0);
  for (const auto& [name, held] : arrays) {
    hid_t ds = H5Dopen2(f, name, H5P_DEFAULT);
    ASSERT_GE(ds, 0) << name;
    hid_t type = H5Dget_type(ds);
    EXPECT_EQ(H5Tget_class(type), H5T_FLOAT) << name;
    EXPECT_EQ(H5Tget_size(type), 8u) << name;
    H5Tclose(type);
    std::vector<double> stored(total);
    ASSERT_GE(H5Dread(ds, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, stored.data()), 0) << name;
    H5Dclose(ds);
    std::size_t not_single = 0, differ = 0, fractional = 0;
    for (std::size_t k = 0; k < total; ++k) {
      not_single += static_cast<double>(static_cast<float>(stored[k])) != stored[k];
      fractional += stored[k] != std::round(stored[k]);
    }
    for (std::size_t k = 0; k < ps.size(); ++k) differ += static_cast<double>((*held)[k]) != stored[first + k];
    EXPECT_EQ(not_single, 0u) << name;
    EXPECT_EQ(differ, 0u) << name << ": the restart read other values";
    // Not vacuous: positions and heights are not integers (the box's normals, 0 and 1, are).
    if (name[0] != 'n') {
      EXPECT_GT(fractional, total / 4) << name << " holds integers only";
    }
  }
  H5Fclose(f);
}

TEST(Checkpoint, BadFilesGiveOneLineErrorsNamingTheFile) {
  TempDir dir;
  Settings s = test::small_column(2);
  const std::string good = run_and_checkpoint<Sim2>(s, MPI_COMM_WORLD, 3, dir.path());
  const std::string d = dir.path();
  if (rank_of(MPI_COMM_WORLD) == 0) {
    std::ofstream(d + "/foreign.h5") << "this is not HDF5\n";
    {  // truncated: the first half of a good checkpoint
      const auto size = fs::file_size(good);
      std::ifstream in(good, std::ios::binary);
      std::string bytes(size / 2, '\0');
      in.read(bytes.data(), static_cast<std::streamsize>(bytes.size()));
      std::ofstream(d + "/truncated.h5", std::ios::binary) << bytes;
    }
    // Damaged data: flip bytes inside the density dataset (HDF5 reads it without complaint).
    fs::copy_file(good, d + "/damaged.h5");
    hid_t f = H5Fopen((d + "/damaged.h5").c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
    hid_t ds = H5Dopen2(f, "rho", H5P_DEFAULT);
    const haddr_t at = H5Dget_offset(ds);
    H5Dclose(ds);
    H5Fclose(f);
    {
      std::fstream io(d + "/damaged.h5", std::ios::in | std::ios::out | std::ios::binary);
      io.seekp(static_cast<std::streamoff>(at + 16));
      io.write("\x7f\x7f\x7f", 3);
    }
    // An HDF5 file that is not a checkpoint.
    hid_t g = H5Fcreate((d + "/other.h5").c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
    H5Fclose(g);
    // A checkpoint from a future format version.
    fs::copy_file(good, d + "/future.h5");
    hid_t fu = H5Fopen((d + "/future.h5").c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
    hid_t a = H5Aopen(fu, "format_version", H5P_DEFAULT);
    const std::int64_t v = 99;
    H5Awrite(a, H5T_NATIVE_INT64, &v);
    H5Aclose(a);
    H5Fclose(fu);
  }
  MPI_Barrier(MPI_COMM_WORLD);
  auto expect_error = [&](const std::string& name, const std::string& needle, const Settings& settings) {
    const std::string path = d + "/" + name;
    const std::string msg = read_error(path, settings);
    EXPECT_NE(msg.find(path), std::string::npos) << name << ": " << msg;
    EXPECT_NE(msg.find(needle), std::string::npos) << name << ": " << msg;
    EXPECT_EQ(msg.find('\n'), std::string::npos) << name << ": " << msg;
  };
  expect_error("missing.h5", "no such file", s);
  expect_error("foreign.h5", "not an HDF5 file", s);
  expect_error("truncated.h5", "truncated", s);
  expect_error("damaged.h5", "damaged", s);
  expect_error("other.h5", "not a gransph checkpoint", s);
  expect_error("future.h5", "format version 99", s);
  Settings finer = s;
  finer.spacing = 0.004;
  expect_error(fs::path(good).filename().string(), "-particle_spacing", finer);
  Settings cubic = s;
  cubic.kernel = KernelType::CubicSpline;
  expect_error(fs::path(good).filename().string(), "-kernel_type", cubic);
  Settings three = test::small_column(3);
  try {
    CheckpointHeader h;
    read_checkpoint<3>(good, three, MPI_COMM_WORLD, h);
    ADD_FAILURE() << "a 2D checkpoint was read by a 3D run";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("-scene_dim"), std::string::npos) << e.what();
  }
  EXPECT_THROW(resolve_restart("latest", d + "/empty-dir-that-does-not-exist"), InputError);
  // And the good one still reads.
  EXPECT_EQ(read_error(good, s), "");
}
