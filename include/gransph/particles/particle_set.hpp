#pragma once
// The particles of one rank: a structure of arrays. Indices [0, n_owned) are particles this rank
// owns and integrates; [n_owned, size()) are ghost copies received from other ranks, read-only.
// Every particle carries a global id that never changes, so results can be ordered independently
// of which rank holds a particle.
#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <type_traits>
#include <vector>

namespace gransph {

enum class Kind : std::uint8_t { Material = 0, Wall = 1 };

template <int D>
struct ParticleSet {
  std::size_t n_owned = 0;

  std::vector<std::int64_t> gid;
  std::vector<Kind> kind;
  std::array<std::vector<double>, D> x;  // position (m)
  std::array<std::vector<float>, D> x_ref;  // position at the last neighbour-list rebuild (m), single precision
  std::array<std::vector<double>, D> x_pair;  // position at the last pair-list compaction (m)
  std::array<std::vector<double>, D> v;  // velocity (m/s); for walls: the extrapolated ghost velocity
  std::array<std::vector<float>, D> n;   // wall normal into the material (walls only), single precision
  std::vector<double> mass;              // kg (per unit depth in plane strain)
  std::vector<double> rho;               // kg/m^3
  std::array<std::vector<double>, 6> s;  // Cauchy stress [xx yy zz xy yz zx], tension positive (Pa)
  std::vector<double> plastic_strain;    // accumulated equivalent plastic shear strain (-)
  std::vector<float> marker;             // initial height, for level-marker colouring (m), single precision
  std::vector<std::uint8_t> level;       // refinement level: spacing dx 2^-level, smoothing length h 2^-level
  std::vector<std::uint8_t> time_bin;    // multi-rate steps: the particle's time bin (time_bins.hpp), else 0

  // Three fields are single precision (in 3D 28 bytes a particle instead of 56): none is
  // integrated, and their rounding (6e-8 relative) changes no guarantee.
  // x_ref decides the lists and cells only, and every test of a displacement is made against
  // the stored (rounded) value, so the skin's bound holds exactly; a wall normal's rounding is
  // far below the kernel's own error; the marker only colours output. Checkpoints store them
  // as doubles (exact), so their layout and older checkpoints stay readable.

  /// Per-particle arrays a stage keeps across the sub-steps of a multi-rate cycle (the stress
  /// update's strain rates and corrections, for the particles not active at a sub-step): carried
  /// through every reordering, migration and ghost exchange with the other fields, but not
  /// checkpointed (a cycle's first sub-step sets them all afresh). Empty in other runs.
  std::vector<std::vector<double>> carried;

  /// Whether x_pair is kept: only runs with pair lists read it (Settings::pair_skin()), so the
  /// others drop it (drop_pair_positions) and every visitor below passes it by. A checkpoint
  /// stores x in its place (for_each_stored_field), so every checkpoint has the one layout.
  bool pair_positions = true;

  std::size_t size() const { return gid.size(); }
  std::size_t n_ghost() const { return size() - n_owned; }
  bool is_wall(std::size_t i) const { return kind[i] == Kind::Wall; }

  /// Visit every per-particle array (the complete state: what migration, ghost exchange and
  /// reordering must carry; checkpoints store all but the carried arrays).
  template <class F>
  void for_each_field(F&& f) {
    for_each_member([&](auto member) {
      if (!pair_positions && is_pair_positions(member)) return;
      visit_arrays(this->*member, f);
    });
    for (auto& c : carried) f(c);
  }

  /// Every array of the full layout, in for_each_field's order with x_pair included; x stands
  /// for x_pair where it was dropped (what a compaction would take it to be). Not the carried
  /// arrays.
  template <class F>
  void for_each_stored_field(F&& f) const {
    for_each_member([&](auto member) {
      if (!pair_positions && is_pair_positions(member))
        visit_arrays(x, f);
      else
        visit_arrays(this->*member, f);
    });
  }

  /// Release x_pair (a run without pair lists).
  void drop_pair_positions() {
    pair_positions = false;
    for (auto& c : x_pair) std::vector<double>().swap(c);
  }

  /// Copy particle j of `other` to the end of this set (x for its x_pair if it has none).
  void push_back_from(const ParticleSet& other, std::size_t j) {
    for_each_member([&](auto member) {
      if (is_pair_positions(member)) {
        if (!pair_positions) return;
        const auto& from = other.pair_positions ? other.x_pair : other.x;
        for (int d = 0; d < D; ++d) x_pair[d].push_back(from[d][j]);
        return;
      }
      auto& mine = this->*member;
      const auto& theirs = other.*member;
      if constexpr (is_vector<std::decay_t<decltype(mine)>>::value) {
        mine.push_back(theirs[j]);
      } else {
        for (std::size_t c = 0; c < mine.size(); ++c) mine[c].push_back(theirs[c][j]);
      }
    });
    // A set without them (one held apart, a checkpoint's) gives zeros: a cycle's start sets them.
    for (std::size_t c = 0; c < carried.size(); ++c)
      carried[c].push_back(c < other.carried.size() ? other.carried[c][j] : 0.0);
  }

 private:
  template <class M>
  static bool is_pair_positions(M member) {
    if constexpr (std::is_same_v<M, decltype(&ParticleSet::x_pair)>)
      return member == &ParticleSet::x_pair;
    else
      return false;
  }
  template <class T>
  struct is_vector : std::false_type {};
  template <class T>
  struct is_vector<std::vector<T>> : std::true_type {};
  // A member is one array or a fixed set of arrays (the components of a vector or tensor).
  template <class M, class F>
  static void visit_arrays(M& m, F& f) {
    if constexpr (is_vector<std::decay_t<M>>::value)
      f(m);
    else
      for (auto& c : m) f(c);
  }
  // The one list of the fields: every visitor goes through it.
  template <class F>
  static void for_each_member(F&& f) {
    f(&ParticleSet::gid);
    f(&ParticleSet::kind);
    f(&ParticleSet::x);
    f(&ParticleSet::x_ref);
    f(&ParticleSet::x_pair);
    f(&ParticleSet::v);
    f(&ParticleSet::n);
    f(&ParticleSet::mass);
    f(&ParticleSet::rho);
    f(&ParticleSet::s);
    f(&ParticleSet::plastic_strain);
    f(&ParticleSet::marker);
    f(&ParticleSet::level);
    f(&ParticleSet::time_bin);
  }

 public:
  /// Bytes held by the arrays (their capacity).
  std::size_t bytes() const {
    std::size_t b = 0;
    const_cast<ParticleSet*>(this)->for_each_field([&b](const auto& field) {
      b += field.capacity() * sizeof(typename std::decay_t<decltype(field)>::value_type);
    });
    return b;
  }

  /// Resize every array. Growth keeps 1/32 in hand rather than the library's doubling: the
  /// particle state is, after the neighbour lists, the largest structure of a run.
  void resize(std::size_t count) {
    for_each_field([count](auto& field) {
      if (count > field.capacity()) field.reserve(count + count / 32);
      field.resize(count);
    });
  }

  /// Release spare capacity (after a scene is built by push_back).
  void shrink_to_fit() {
    for_each_field([](auto& field) { field.shrink_to_fit(); });
  }

  /// Append one particle with zero stress and velocity.
  void push_back(std::int64_t id, Kind k, const std::array<double, D>& pos, double m, double density,
                 double mark) {
    const std::size_t i = size();
    // Geometric growth while a scene is built, by a quarter: rank 0 builds the whole scene, and
    // doubling left it up to twice the scene's arrays at its peak.
    if (i == gid.capacity())
      for_each_field([i](auto& field) { field.reserve(std::max<std::size_t>(64, i + i / 4)); });
    resize(i + 1);
    gid[i] = id;
    kind[i] = k;
    for (int d = 0; d < D; ++d) x[d][i] = pos[d], x_ref[d][i] = static_cast<float>(pos[d]);
    if (pair_positions)
      for (int d = 0; d < D; ++d) x_pair[d][i] = pos[d];
    mass[i] = m;
    rho[i] = density;
    marker[i] = mark;
  }

  /// Reorder particles [first, first + order.size()) so that new slot k holds old particle
  /// first + order[k].
  void permute(std::size_t first, const std::vector<std::size_t>& order) {
    for_each_field([&](auto& field) {
      using T = typename std::decay_t<decltype(field)>::value_type;
      std::vector<T> tmp(order.size());
      for (std::size_t k = 0; k < order.size(); ++k) tmp[k] = field[first + order[k]];
      for (std::size_t k = 0; k < order.size(); ++k) field[first + k] = tmp[k];
    });
  }
};

}  // namespace gransph
