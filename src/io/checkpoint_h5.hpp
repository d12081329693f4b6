#pragma once
// Small parallel-HDF5 helpers shared by checkpoints and snapshots (private to src/io).
// Every function here is collective over the communicator the file was opened with: each rank
// writes or reads its own contiguous block [offset, offset + count) of a global 1-D (or N x k)
// dataset, with collective MPI-IO transfers.
#include <hdf5.h>
#include <mpi.h>

#include <cstdint>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "gransph/particles/particle_set.hpp"

namespace gransph::h5 {

/// Owning HDF5 identifier, closed with the matching H5?close on scope exit.
class Id {
 public:
  Id() = default;
  Id(hid_t id, herr_t (*close)(hid_t)) : id_(id), close_(close) {}
  Id(Id&& o) noexcept : id_(std::exchange(o.id_, H5I_INVALID_HID)), close_(o.close_) {}
  Id& operator=(Id&& o) noexcept {
    if (this != &o) {
      reset();
      id_ = std::exchange(o.id_, H5I_INVALID_HID);
      close_ = o.close_;
    }
    return *this;
  }
  Id(const Id&) = delete;
  Id& operator=(const Id&) = delete;
  ~Id() { reset(); }
  hid_t get() const { return id_; }
  bool valid() const { return id_ >= 0; }
  void reset() {
    if (id_ >= 0 && close_) close_(id_);
    id_ = H5I_INVALID_HID;
  }

 private:
  hid_t id_ = H5I_INVALID_HID;
  herr_t (*close_)(hid_t) = nullptr;
};

/// A write into a full disk does not fail cleanly in parallel HDF5: one rank's failed write
/// leaves the others waiting in a collective, and a file that cannot be flushed stays open and
/// crashes HDF5's exit handler inside MPI_Finalize. So the space a file of `bytes` of data needs
/// is checked first (rank 0, statvfs on its directory), and one that would not fit is refused
/// before HDF5 is called. Collective: every rank throws the same RunError naming `path`.
void require_space(const std::string& path, double bytes, MPI_Comm comm);

/// Turn off HDF5's automatic error-stack printing: failures are reported as one-line errors.
void quiet();

/// The HDF5 memory type of an element type (int64, uint8/Kind, int32, double).
template <class T>
hid_t native_type() {
  if constexpr (std::is_same_v<T, double>) return H5T_NATIVE_DOUBLE;
  else if constexpr (std::is_same_v<T, std::int64_t>) return H5T_NATIVE_INT64;
  else if constexpr (std::is_same_v<T, std::int32_t>) return H5T_NATIVE_INT32;
  else if constexpr (sizeof(T) == 1) return H5T_NATIVE_UINT8;  // Kind and other byte enums
  else static_assert(sizeof(T) == 0, "no HDF5 type for this element type");
}

/// Create (truncate) `path` for collective parallel writes on `comm`; invalid Id on failure.
Id create_parallel(const std::string& path, MPI_Comm comm);
/// Open `path` read-only for collective parallel reads; invalid Id on failure.
Id open_parallel(const std::string& path, MPI_Comm comm);
/// Open read-only on this rank alone (no MPI-IO).
Id open_serial(const std::string& path);

/// Create dataset `name` of shape [total, cols] (cols == 1: 1-D [total]) and write this rank's
/// `count` rows starting at global row `offset`. Returns false on failure.
bool write_block(hid_t file, const std::string& name, hid_t type, const void* data, std::uint64_t count,
                 std::uint64_t offset, std::uint64_t total, int cols = 1);
/// Read `count` rows at `offset` of the 1-D dataset `name`. `why` is set on failure
/// (missing, wrong shape or type, read error).
bool read_block(hid_t file, const std::string& name, hid_t type, void* data, std::uint64_t count,
                std::uint64_t offset, std::uint64_t total, std::string& why);

// Attributes on a file, group or dataset (scalar, fixed arrays of doubles, strings).
bool write_attr(hid_t loc, const std::string& name, double v);
bool write_attr(hid_t loc, const std::string& name, std::int64_t v);
bool write_attr(hid_t loc, const std::string& name, std::uint64_t v);
bool write_attr(hid_t loc, const std::string& name, const std::vector<double>& v);
bool write_attr(hid_t loc, const std::string& name, const std::string& v);
bool read_attr(hid_t loc, const std::string& name, double& v);
bool read_attr(hid_t loc, const std::string& name, std::int64_t& v);
bool read_attr(hid_t loc, const std::string& name, std::uint64_t& v);
bool read_attr(hid_t loc, const std::string& name, std::vector<double>& v);
bool read_attr(hid_t loc, const std::string& name, std::string& v);
bool read_dataset_attr(hid_t file, const std::string& dataset, const std::string& name, std::uint64_t& v);
bool write_dataset_attr(hid_t file, const std::string& dataset, const std::string& name, std::uint64_t v);

/// Order-independent checksum of one field: the sum over particles of a hash of (global id,
/// value bits). The same for any distribution of the particles over ranks (allreduced).
template <class T>
std::uint64_t field_checksum(const std::vector<std::int64_t>& gid, const std::vector<T>& f, std::size_t n,
                             MPI_Comm comm) {
  auto mix = [](std::uint64_t z) {  // splitmix64 finaliser
    z += 0x9e3779b97f4a7c15ULL;
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
  };
  std::uint64_t sum = 0;
  for (std::size_t i = 0; i < n; ++i) {
    std::uint64_t bits = 0;
    static_assert(sizeof(T) <= sizeof bits);
    __builtin_memcpy(&bits, &f[i], sizeof(T));
    sum += mix(mix(static_cast<std::uint64_t>(gid[i])) ^ bits);
  }
  MPI_Allreduce(MPI_IN_PLACE, &sum, 1, MPI_UINT64_T, MPI_SUM, comm);
  return sum;
}

/// The dataset name of each array visited by ParticleSet::for_each_field, in visiting order.
/// Arrays are recognised by address, so an array added to the particle set later still gets a
/// (generic, position-based) name: "field_<k>".
template <int D>
std::vector<std::string> field_names() {
  static const char* axes[] = {"x", "y", "z"};
  static const char* comps[] = {"s_xx", "s_yy", "s_zz", "s_xy", "s_yz", "s_zx"};
  ParticleSet<D> ps;
  std::vector<std::pair<const void*, std::string>> known{{&ps.gid, "gid"},   {&ps.kind, "kind"},
                                                         {&ps.mass, "mass"}, {&ps.rho, "rho"},
                                                         {&ps.plastic_strain, "plastic_strain"},
                                                         {&ps.marker, "marker"},
                                                         {&ps.level, "level"},
                                                         {&ps.time_bin, "time_bin"}};
  for (int d = 0; d < D; ++d) {
    known.emplace_back(&ps.x[d], std::string("x_") + axes[d]);
    known.emplace_back(&ps.x_ref[d], std::string("xref_") + axes[d]);
    known.emplace_back(&ps.x_pair[d], std::string("xpair_") + axes[d]);
    known.emplace_back(&ps.v[d], std::string("v_") + axes[d]);
    known.emplace_back(&ps.n[d], std::string("n_") + axes[d]);
  }
  for (int c = 0; c < 6; ++c) known.emplace_back(&ps.s[c], comps[c]);
  std::vector<std::string> names;
  ps.for_each_field([&](auto& f) {
    std::string name = "field_" + std::to_string(names.size());
    for (const auto& [addr, n] : known)
      if (addr == static_cast<const void*>(&f)) name = n;
    names.push_back(name);
  });
  return names;
}

/// The type an array is stored as: the single-precision ones as doubles (exact), so the layout
/// does not depend on which fields a build holds in single precision.
template <class T>
using stored_type = std::conditional_t<std::is_same_v<T, float>, double, T>;

/// The particle arrays as "name:type" in visiting order, e.g. "gid:i8 kind:u1 x_x:f8 ...": a
/// checkpoint is readable only by a build with the same layout.
template <int D>
std::string field_layout() {
  ParticleSet<D> ps;
  const auto names = field_names<D>();
  std::string out;
  std::size_t k = 0;
  ps.for_each_field([&](auto& f) {
    using T = stored_type<typename std::decay_t<decltype(f)>::value_type>;
    const char* kind = std::is_floating_point_v<T> ? "f" : std::is_signed_v<T> ? "i" : "u";
    out += (out.empty() ? "" : " ") + names[k++] + ":" + kind + std::to_string(sizeof(T));
  });
  return out;
}

/// Number of arrays ParticleSet::for_each_field visits.
template <int D>
std::size_t field_count() {
  return field_names<D>().size();
}

}  // namespace gransph::h5
