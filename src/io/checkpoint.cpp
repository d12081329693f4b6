#include "gransph/io/checkpoint.hpp"

#include <fcntl.h>
#include <petscsys.h>
#include <sys/statvfs.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <climits>
#include <cmath>
#include <csignal>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <limits>
#include <map>
#include <sstream>
#include <system_error>

#include "checkpoint_h5.hpp"
#include "gransph/core/error.hpp"
#include "gransph/core/version.hpp"
#include "gransph/io/output_dir.hpp"

namespace gransph {

namespace fs = std::filesystem;

std::string checkpoint_path(const std::string& dir, long step) {
  char name[64];
  std::snprintf(name, sizeof name, "checkpoint_%09ld.h5", step);
  return dir + "/" + name;
}

std::vector<std::string> list_checkpoints(const std::string& dir) {
  std::vector<std::pair<long, std::string>> found;
  std::error_code ec;
  for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    if (!it->is_regular_file(ec)) continue;
    const std::string name = it->path().filename().string();
    // checkpoint_<digits>.h5 exactly: not .part leftovers, not other files.
    if (name.size() < 15 || name.rfind("checkpoint_", 0) != 0 || name.substr(name.size() - 3) != ".h5") continue;
    const std::string digits = name.substr(11, name.size() - 14);
    if (digits.empty() || !std::all_of(digits.begin(), digits.end(), [](char c) { return c >= '0' && c <= '9'; }))
      continue;
    found.emplace_back(std::stol(digits), it->path().string());
  }
  std::sort(found.begin(), found.end());
  std::vector<std::string> out;
  for (auto& f : found) out.push_back(f.second);
  return out;
}

std::string resolve_restart(const std::string& arg, const std::string& output_dir) {
  if (arg != "latest") return arg;
  const auto all = list_checkpoints(output_dir);
  if (all.empty())
    throw InputError("option -restart: no checkpoint (checkpoint_*.h5) in -output_dir '" + output_dir +
                     "' to restart from");
  return all.back();
}

void prune_checkpoints(const std::string& dir, long keep) {
  if (keep <= 0) return;
  const auto all = list_checkpoints(dir);
  for (std::size_t i = 0; i + static_cast<std::size_t>(keep) < all.size(); ++i) {
    std::error_code ec;
    fs::remove(all[i], ec);
  }
}

namespace {

/// The options database as one string (identical on every rank: rank 0's is broadcast).
std::string all_options(MPI_Comm comm) {
  char* copts = nullptr;
  std::string out;
  if (PetscOptionsGetAll(nullptr, &copts) == 0 && copts) out = copts;
  PetscFree(copts);
  long n = static_cast<long>(out.size());
  MPI_Bcast(&n, 1, MPI_LONG, 0, comm);
  out.resize(static_cast<std::size_t>(n));
  MPI_Bcast(out.data(), static_cast<int>(n), MPI_CHAR, 0, comm);
  return out;
}

/// fsync a file or directory; false on failure.
bool sync_path(const std::string& path, bool directory) {
  const int fd = ::open(path.c_str(), directory ? O_RDONLY | O_DIRECTORY : O_RDONLY);
  if (fd < 0) return false;
  const bool ok = ::fsync(fd) == 0;
  ::close(fd);
  return ok;
}

/// Test hook: GRANSPH_TEST_KILL_IN_CHECKPOINT=k makes rank 0 kill itself (SIGKILL) half-way
/// through writing the k-th checkpoint of the process, to check that an interrupted write
/// leaves the previous checkpoint intact.
bool kill_hook_armed() {
  static int count = 0;
  static const char* env = std::getenv("GRANSPH_TEST_KILL_IN_CHECKPOINT");
  ++count;
  return env && std::atoi(env) == count;
}

}  // namespace

template <int D>
void write_checkpoint(const std::string& path, const Settings& s, const Scene<D>& box, const ParticleSet<D>& ps,
                      const Clock& clock, const CheckpointExtras& extras, MPI_Comm comm) {
  int rank = 0, size = 1;
  MPI_Comm_rank(comm, &rank);
  MPI_Comm_size(comm, &size);
  const auto names = h5::field_names<D>();
  const std::string tmp = path + ".part";
  const std::uint64_t n = ps.n_owned;
  std::uint64_t offset = 0, total = 0;
  MPI_Exscan(&n, &offset, 1, MPI_UINT64_T, MPI_SUM, comm);
  if (rank == 0) offset = 0;
  MPI_Allreduce(&n, &total, 1, MPI_UINT64_T, MPI_SUM, comm);
  const std::string options = all_options(comm);
  const bool kill = kill_hook_armed();
  double per_particle = 0.0;
  ParticleSet<D>{}.for_each_field([&](auto& field) {
    per_particle += sizeof(h5::stored_type<typename std::decay_t<decltype(field)>::value_type>);
  });
  h5::require_space(tmp, static_cast<double>(total) * per_particle + static_cast<double>(options.size()), comm);

  int ok = 1;
  {
    h5::Id file = h5::create_parallel(tmp, comm);
    if (!file.valid()) throw RunError("cannot create checkpoint file " + tmp);
    const hid_t f = file.get();
    auto attr = [&](const char* name, const auto& v) { ok &= h5::write_attr(f, name, v); };
    attr("format", std::string(checkpoint_format_tag));
    attr("format_version", checkpoint_format_version);
    attr("code_version", std::string(GRANSPH_VERSION));
    attr("code_git", std::string(git_describe()));
    attr("options", options);
    std::string shaping;
    for (const auto& [name, value] : scene_shaping_options(s)) shaping += name + " " + value + "\n";
    attr("scene_options", shaping);
    attr("dim", std::int64_t{D});
    attr("scene", s.scene);
    attr("kernel", std::string(to_string(s.kernel)));
    attr("particle_spacing", s.spacing);
    attr("kernel_h_ratio", s.h_ratio);
    attr("box_lo", std::vector<double>(box.lo.begin(), box.lo.end()));
    attr("box_hi", std::vector<double>(box.hi.begin(), box.hi.end()));
    attr("n_material_initial", box.n_material);
    attr("n_wall_initial", box.n_wall);
    attr("fill_height", box.fill_height);
    attr("particle_layout", h5::field_layout<D>());
    attr("n_particles", static_cast<std::int64_t>(total));
    attr("ranks", std::int64_t{size});
    attr("time", clock.time);
    attr("dt", clock.dt);
    attr("max_accel", clock.max_accel);
    attr("step", static_cast<std::int64_t>(clock.step));
    attr("rebalances", clock.rebalances);
    attr("removed_mass", clock.removed_mass);
    attr("removed_count", clock.removed_count);
    attr("split_count", clock.split_count);
    attr("peak_kinetic_energy", extras.peak_kinetic_energy);
    attr("scene_state", extras.scene_state);

    std::size_t k = 0;
    ps.for_each_stored_field([&](const auto& field) {
      auto write = [&](const auto& stored) {
        using T = typename std::decay_t<decltype(stored)>::value_type;
        ok &= h5::write_block(f, names[k], h5::native_type<T>(), stored.data(), n, offset, total);
        ok &= h5::write_dataset_attr(f, names[k], "checksum", h5::field_checksum(ps.gid, stored, n, comm));
      };
      if constexpr (std::is_same_v<typename std::decay_t<decltype(field)>::value_type, float>)
        write(std::vector<double>(field.begin(), field.begin() + static_cast<std::ptrdiff_t>(n)));
      else
        write(field);
      ++k;
      if (kill && rank == 0 && k == names.size() / 2) std::raise(SIGKILL);
    });
    ok &= H5Fflush(f, H5F_SCOPE_GLOBAL) >= 0;
  }  // closed here
  MPI_Allreduce(MPI_IN_PLACE, &ok, 1, MPI_INT, MPI_MIN, comm);

  // Rank 0 makes it durable and publishes it under its final name.
  char err[512] = "";
  if (rank == 0) {
    if (!ok) {
      std::snprintf(err, sizeof err, "writing checkpoint %s failed", tmp.c_str());
    } else if (!sync_path(tmp, false)) {
      std::snprintf(err, sizeof err, "cannot flush checkpoint %s: %s", tmp.c_str(), std::strerror(errno));
    } else {
      try {
        commit_file(tmp, path);
        sync_path(fs::path(path).parent_path().empty() ? "." : fs::path(path).parent_path().string(), true);
      } catch (const std::exception& e) {
        std::snprintf(err, sizeof err, "%s", e.what());
      }
    }
    if (err[0]) {
      std::error_code ec;
      fs::remove(tmp, ec);
    }
  }
  MPI_Bcast(err, sizeof err, MPI_CHAR, 0, comm);
  if (err[0]) throw RunError(err);
}

template <int D>
Scene<D> read_checkpoint(const std::string& path, const Settings& s, MPI_Comm comm, CheckpointHeader& h) {
  int rank = 0, size = 1;
  MPI_Comm_rank(comm, &rank);
  MPI_Comm_size(comm, &size);
  auto fail = [&](const std::string& why) -> void { throw InputError("checkpoint '" + path + "': " + why); };
  h5::quiet();
  int status = 0;
  if (rank == 0) {
    std::error_code ec;
    if (!fs::is_regular_file(path, ec)) status = 1;
    else if (FILE* fp = std::fopen(path.c_str(), "rb")) std::fclose(fp);
    else status = 2;
    if (status == 0 && H5Fis_hdf5(path.c_str()) <= 0) status = 3;
  }
  MPI_Bcast(&status, 1, MPI_INT, 0, comm);
  if (status == 1) fail("no such file");
  if (status == 2) fail(std::string("cannot read the file: ") + std::strerror(EACCES));
  if (status == 3) fail("not an HDF5 file (foreign or damaged)");

  h5::Id file = h5::open_parallel(path, comm);
  if (!file.valid()) fail("cannot be opened: truncated or damaged HDF5 file");
  const hid_t f = file.get();
  std::string format;
  if (!h5::read_attr(f, "format", format) || format != checkpoint_format_tag)
    fail("not a gransph checkpoint (no 'format' attribute '" + std::string(checkpoint_format_tag) + "')");
  std::int64_t version = 0;
  if (!h5::read_attr(f, "format_version", version) || version != checkpoint_format_version)
    fail("checkpoint format version " + std::to_string(version) + ", this build of gransph reads version " +
         std::to_string(checkpoint_format_version));
  auto need = [&](const char* name, auto& v) {
    if (!h5::read_attr(f, name, v)) fail(std::string("attribute '") + name + "' is missing or unreadable");
  };
  std::string scene_name;
  std::int64_t step = 0;
  std::vector<double> lo, hi;
  Scene<D> sc;
  need("code_version", h.version);
  need("code_git", h.git);
  need("options", h.options);
  need("dim", h.dim);
  need("scene", scene_name);
  need("kernel", h.kernel);
  need("particle_spacing", h.spacing);
  need("kernel_h_ratio", h.h_ratio);
  need("box_lo", lo);
  need("box_hi", hi);
  need("n_material_initial", sc.n_material);
  need("n_wall_initial", sc.n_wall);
  need("fill_height", sc.fill_height);
  need("n_particles", h.n_particles);
  need("ranks", h.ranks);
  need("time", h.clock.time);
  need("dt", h.clock.dt);
  need("max_accel", h.clock.max_accel);
  need("step", step);
  need("rebalances", h.clock.rebalances);
  need("removed_mass", h.clock.removed_mass);
  need("removed_count", h.clock.removed_count);
  // Written since rings can split; a checkpoint without it comes from a run that split none.
  if (!h5::read_attr(f, "split_count", h.clock.split_count)) h.clock.split_count = 0;
  need("peak_kinetic_energy", h.extras.peak_kinetic_energy);
  need("scene_state", h.extras.scene_state);
  h.clock.step = static_cast<long>(step);

  // The run must be the same problem: the same dimension, scene, kernel and resolution.
  auto mismatch = [&](const char* option, const std::string& theirs, const std::string& ours) {
    fail(std::string("written with ") + option + " " + theirs + " but this run has " + option + " " + ours +
         " (a restart must keep it)");
  };
  const auto num = format_exact;
  if (h.dim != D) mismatch("-scene_dim", std::to_string(h.dim), std::to_string(D));
  if (scene_name != s.scene) mismatch("-scene_type", scene_name, s.scene);
  if (h.kernel != to_string(s.kernel)) mismatch("-kernel_type", h.kernel, to_string(s.kernel));
  if (h.spacing != s.spacing) mismatch("-particle_spacing", num(h.spacing), num(s.spacing));
  if (h.h_ratio != s.h_ratio) mismatch("-kernel_h_ratio", num(h.h_ratio), num(s.h_ratio));
  // Every option that shaped the scene (written since format 1 gained it; older files have
  // only the checks above).
  std::string shaping;
  if (h5::read_attr(f, "scene_options", shaping)) {
    std::map<std::string, std::string> theirs;
    std::istringstream in(shaping);
    std::string line;
    while (std::getline(in, line)) {
      const auto sp = line.find(' ');
      if (sp != std::string::npos) theirs[line.substr(0, sp)] = line.substr(sp + 1);
    }
    for (const auto& [name, value] : scene_shaping_options(s)) {
      const auto it = theirs.find(name);
      if (it != theirs.end() && it->second != value) mismatch(name.c_str(), it->second, value);
    }
  }
  if (lo.size() != D || hi.size() != D) fail("attribute 'box_lo'/'box_hi' has the wrong size");
  if (h.n_particles < 0) fail("attribute 'n_particles' is negative");
  for (int d = 0; d < D; ++d) sc.lo[d] = lo[d], sc.hi[d] = hi[d];

  // This rank's block of particles: the same arrays as this build has, dataset by dataset.
  std::string layout;
  need("particle_layout", layout);
  if (layout != h5::field_layout<D>())
    fail("written by a build with other particle arrays (" + layout + "; this build has " +
         h5::field_layout<D>() + ")");
  const auto names = h5::field_names<D>();
  const std::uint64_t total = static_cast<std::uint64_t>(h.n_particles);
  const std::uint64_t first = total * rank / size, last = total * (rank + 1) / size, count = last - first;
  auto& ps = sc.particles;
  ps.resize(count);
  ps.n_owned = count;
  std::size_t k = 0;
  int ok = 1;
  std::string why;
  // Single-precision arrays are read as the doubles they are stored as, one at a time through
  // one buffer, their checksums taken there (collective: every rank visits the same fields),
  // then narrowed.
  std::vector<double> wide;
  std::vector<std::uint64_t> narrowed_sum(names.size());
  ps.for_each_field([&](auto& field) {
    using T = typename std::decay_t<decltype(field)>::value_type;
    std::string w;
    bool read;
    if constexpr (std::is_same_v<T, float>) {
      wide.resize(count);
      read = h5::read_block(f, names[k], h5::native_type<double>(), wide.data(), count, first, total, w);
      narrowed_sum[k] = h5::field_checksum(ps.gid, wide, count, comm);
      for (std::size_t i = 0; i < count; ++i) field[i] = static_cast<float>(wide[i]);
    } else {
      read = h5::read_block(f, names[k], h5::native_type<T>(), field.data(), count, first, total, w);
    }
    if (!read && why.empty()) why = w;
    ok &= read;
    ++k;
  });
  std::vector<double>().swap(wide);
  MPI_Allreduce(MPI_IN_PLACE, &ok, 1, MPI_INT, MPI_MIN, comm);
  if (!ok) {
    // Every rank fails, with rank 0's reason (or a generic one if rank 0 read its block).
    char buf[256] = "";
    if (rank == 0) std::snprintf(buf, sizeof buf, "%s", why.empty() ? "a dataset cannot be read" : why.c_str());
    MPI_Bcast(buf, sizeof buf, MPI_CHAR, 0, comm);
    fail(buf);
  }
  // Checksums catch damaged data that HDF5 itself reads without complaint.
  k = 0;
  std::string bad_field;
  ps.for_each_field([&](auto& field) {
    using T = typename std::decay_t<decltype(field)>::value_type;
    std::uint64_t sum;
    if constexpr (std::is_same_v<T, float>)
      sum = narrowed_sum[k];
    else
      sum = h5::field_checksum(ps.gid, field, count, comm);
    std::uint64_t stored = 0;
    if (!h5::read_dataset_attr(f, names[k], "checksum", stored) || stored != sum)
      if (bad_field.empty()) bad_field = names[k];
    ++k;
  });
  if (!bad_field.empty()) fail("dataset '" + bad_field + "' is damaged (checksum mismatch)");
  int bad_kind = 0;
  for (std::size_t i = 0; i < count; ++i)
    if (ps.kind[i] != Kind::Material && ps.kind[i] != Kind::Wall) bad_kind = 1;
  MPI_Allreduce(MPI_IN_PLACE, &bad_kind, 1, MPI_INT, MPI_MAX, comm);
  if (bad_kind) fail("dataset 'kind' holds an unknown particle kind");
  return sc;
}

template void write_checkpoint<2>(const std::string&, const Settings&, const Scene<2>&, const ParticleSet<2>&,
                                  const Clock&, const CheckpointExtras&, MPI_Comm);
template void write_checkpoint<3>(const std::string&, const Settings&, const Scene<3>&, const ParticleSet<3>&,
                                  const Clock&, const CheckpointExtras&, MPI_Comm);
template Scene<2> read_checkpoint<2>(const std::string&, const Settings&, MPI_Comm, CheckpointHeader&);
template Scene<3> read_checkpoint<3>(const std::string&, const Settings&, MPI_Comm, CheckpointHeader&);

// ---- schedule and signals ----

namespace {

volatile std::sig_atomic_t g_signal = 0;

extern "C" void on_checkpoint_signal(int sig) { g_signal = sig; }

struct sigaction g_old_term, g_old_usr1;
int g_installed = 0;

}  // namespace

CheckpointSchedule::CheckpointSchedule(const Settings& s, MPI_Comm comm, double time_now, long written_step)
    : s_(s), comm_(comm), enabled_(s.write_output), last_step_written_(written_step) {
  const double T = s.checkpoint_every_time;
  next_time_ = T > 0.0 ? T * (std::floor(time_now / T) + 1.0) : std::numeric_limits<double>::infinity();
  last_wall_ = MPI_Wtime();
  if (g_installed++ == 0) {
    g_signal = 0;
    struct sigaction sa {};
    sa.sa_handler = on_checkpoint_signal;
    sigemptyset(&sa.sa_mask);
    sa.sa_flags = SA_RESTART;
    sigaction(SIGTERM, &sa, &g_old_term);
    sigaction(SIGUSR1, &sa, &g_old_usr1);
  }
}

CheckpointSchedule::~CheckpointSchedule() {
  if (--g_installed == 0) {
    sigaction(SIGTERM, &g_old_term, nullptr);
    sigaction(SIGUSR1, &g_old_usr1, nullptr);
  }
}

bool CheckpointSchedule::due(double time, long step) {
  const double W = s_.checkpoint_every_wall_minutes;
  int flags[2] = {static_cast<int>(g_signal), W > 0.0 && MPI_Wtime() - last_wall_ >= 60.0 * W};
  MPI_Allreduce(MPI_IN_PLACE, flags, 2, MPI_INT, MPI_MAX, comm_);
  if (flags[0]) signal_ = flags[0];
  bool d = signal_ != 0 || flags[1] != 0;
  if (s_.checkpoint_every_steps > 0 && step % s_.checkpoint_every_steps == 0) d = true;
  if (time >= next_time_) {
    d = true;
    const double T = s_.checkpoint_every_time;
    next_time_ = T * (std::floor(time / T) + 1.0);
  }
  return enabled_ && d && step != last_step_written_;
}

const char* CheckpointSchedule::signal_name() const {
  return signal_ == SIGTERM ? "SIGTERM" : signal_ == SIGUSR1 ? "SIGUSR1" : "a signal";
}

void CheckpointSchedule::after_write(const std::string& path, double seconds, long step) {
  last_wall_ = MPI_Wtime();
  last_step_written_ = step;
  int rank = 0;
  MPI_Comm_rank(comm_, &rank);
  double mb = 0.0;
  if (rank == 0) {
    std::error_code ec;
    mb = static_cast<double>(fs::file_size(path, ec)) / 1.0e6;
    prune_checkpoints(s_.output_dir, s_.checkpoint_keep);
  }
  MPI_Barrier(comm_);
  PetscPrintf(comm_, "  checkpoint at step %ld: %s (%.3g MB, %.3g s)\n", step, path.c_str(), mb, seconds);
}

}  // namespace gransph
