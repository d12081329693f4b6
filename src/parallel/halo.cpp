#include "gransph/parallel/halo.hpp"

#include <algorithm>
#include <cstring>
#include <numeric>
#include <stdexcept>

#include "gransph/neighbours/cell_list.hpp"
#include "gransph/parallel/partition_grid.hpp"

namespace gransph {

namespace {

template <int D>
std::size_t record_size(ParticleSet<D>& ps) {
  std::size_t bytes = 0;
  ps.for_each_field([&](auto& f) { bytes += sizeof(typename std::decay_t<decltype(f)>::value_type); });
  return bytes;
}

template <int D>
void pack(ParticleSet<D>& ps, const std::vector<std::size_t>& idx, std::vector<char>& buf) {
  buf.resize(idx.size() * record_size(ps));
  char* out = buf.data();
  for (std::size_t i : idx)
    ps.for_each_field([&](auto& f) {
      std::memcpy(out, &f[i], sizeof(f[i]));
      out += sizeof(f[i]);
    });
}

template <int D>
void unpack_append(ParticleSet<D>& ps, const std::vector<char>& buf) {
  const std::size_t rec = record_size(ps);
  const std::size_t count = buf.size() / rec, first = ps.size();
  ps.resize(first + count);
  const char* in = buf.data();
  for (std::size_t i = first; i < first + count; ++i)
    ps.for_each_field([&](auto& f) {
      std::memcpy(&f[i], in, sizeof(f[i]));
      in += sizeof(f[i]);
    });
}

/// All-to-all of byte buffers whose per-rank counts, in records of `rec` bytes, both sides know.
void alltoall_records(MPI_Comm comm, const std::vector<int>& send_records, const std::vector<int>& recv_records,
                      std::size_t rec, const std::vector<char>& sendbuf, std::vector<char>& recvbuf) {
  const int size = static_cast<int>(send_records.size());
  std::vector<int> sc(size), sd(size), rc(size), rd(size);
  int so = 0, ro = 0;
  for (int r = 0; r < size; ++r) {
    sc[r] = static_cast<int>(send_records[r] * rec);
    rc[r] = static_cast<int>(recv_records[r] * rec);
    sd[r] = so;
    rd[r] = ro;
    so += sc[r];
    ro += rc[r];
  }
  recvbuf.resize(static_cast<std::size_t>(ro));
  MPI_Alltoallv(sendbuf.data(), sc.data(), sd.data(), MPI_BYTE, recvbuf.data(), rc.data(), rd.data(),
                MPI_BYTE, comm);
}

/// The records each rank receives from each, from what each sends.
void exchange_counts(MPI_Comm comm, const std::vector<int>& send_records, std::vector<int>& recv_records) {
  recv_records.assign(send_records.size(), 0);
  MPI_Alltoall(send_records.data(), 1, MPI_INT, recv_records.data(), 1, MPI_INT, comm);
}

/// The same, the receive counts first exchanged.
void exchange(MPI_Comm comm, const std::vector<int>& send_records, std::size_t rec,
              const std::vector<char>& sendbuf, std::vector<int>& recv_records, std::vector<char>& recvbuf) {
  exchange_counts(comm, send_records, recv_records);
  alltoall_records(comm, send_records, recv_records, rec, sendbuf, recvbuf);
}

template <int D>
std::int64_t cell_key(const PartitionGrid<D>& parts, const ParticleSet<D>& ps, std::size_t i) {
  std::array<int, D> c{};
  for (int d = 0; d < D; ++d) c[d] = parts.coord(d, ps.x_ref[d][i]);
  return parts.key(c);
}

/// Squared distance from p to the box of partition cell c; a cell on the grid's edge reaches on
/// beyond it (the grid clamps positions outside it into its edge cells).
template <int D>
double distance_squared_to_cell(const PartitionGrid<D>& parts, const std::array<int, D>& c, const std::array<double, D>& p) {
  double d2 = 0.0;
  for (int d = 0; d < D; ++d) {
    const double lo = parts.lo(d, c[d]), hi = parts.hi(d, c[d]);
    if (p[d] < lo && c[d] > 0) d2 += (lo - p[d]) * (lo - p[d]);
    else if (p[d] > hi && c[d] < parts.dims[d] - 1) d2 += (p[d] - hi) * (p[d] - hi);
  }
  return d2;
}

/// The partition cells around one background cell that other ranks own (with their owners and
/// the background cell each lies in), remembered for the last background cell asked about: the
/// owned particles come sorted by cell.
template <int D>
class ForeignCellsAround {
 public:
  struct Cell {
    std::array<int, D> coords;
    int owner;
    std::int64_t background_key;
  };
  ForeignCellsAround(const CellGrid<D>& grid, const PartitionGrid<D>& parts, const Decomposition& decomp)
      : grid_(grid), parts_(parts), decomp_(decomp) {}
  const std::vector<Cell>& of(const std::array<int, D>& c) {
    const std::int64_t key = grid_.key(c);
    if (key == key_) return cells_;
    key_ = key;
    cells_.clear();
    parts_.for_each_cell_around(c, [&](const std::array<int, D>& pc) {
      const int o = decomp_.owner(parts_.key(pc));
      if (o != decomp_.rank()) cells_.push_back(Cell{pc, o, grid_.key(parts_.background_cell(pc))});
    });
    return cells_;
  }

 private:
  const CellGrid<D>& grid_;
  const PartitionGrid<D>& parts_;
  const Decomposition& decomp_;
  std::int64_t key_ = -1;
  std::vector<Cell> cells_;
};

}  // namespace

template <int D>
void Halo<D>::exchange_cell_scales(const CellGrid<D>& grid, const PartitionGrid<D>& parts, const Decomposition& decomp,
                                   const CellScales<D>& owned) {
  // Each occupied cell's largest scale to every other rank that owns a partition cell in the
  // cells next to it.
  const int size = decomp.size();
  using Entry = typename CellScales<D>::Entry;
  std::vector<std::vector<Entry>> out(size);
  std::vector<int> dest;
  ForeignCellsAround<D> foreign(grid, parts, decomp);
  for (const Entry& e : owned.entries()) {
    dest.clear();
    for (const auto& fc : foreign.of(grid.coords(e.key)))
      if (std::find(dest.begin(), dest.end(), fc.owner) == dest.end()) dest.push_back(fc.owner);
    for (int o : dest) out[o].push_back(e);
  }
  std::vector<int> counts(size, 0);
  std::vector<char> buf;
  for (int r = 0; r < size; ++r) {
    counts[r] = static_cast<int>(out[r].size());
    const std::size_t at = buf.size();
    buf.resize(at + out[r].size() * sizeof(Entry));
    if (!out[r].empty()) std::memcpy(buf.data() + at, out[r].data(), out[r].size() * sizeof(Entry));
  }
  std::vector<int> rcounts;
  std::vector<char> rbuf;
  exchange(decomp.comm(), counts, sizeof(Entry), buf, rcounts, rbuf);
  std::vector<Entry> received(rbuf.size() / sizeof(Entry));
  if (!rbuf.empty()) std::memcpy(received.data(), rbuf.data(), rbuf.size());
  neighbour_scales_.assign_largest(std::move(received));
}

template <int D>
std::size_t Halo<D>::migrate(ParticleSet<D>& ps, const PartitionGrid<D>& parts, const Decomposition& decomp) {
  ps.resize(ps.n_owned);
  if (decomp.size() == 1) return 0;
  const int size = decomp.size(), me = decomp.rank();
  std::vector<std::vector<std::size_t>> out(size);
  std::vector<std::size_t> keep;
  keep.reserve(ps.n_owned);
  for (std::size_t i = 0; i < ps.n_owned; ++i) {
    const int o = decomp.owner(cell_key(parts, ps, i));
    if (o == me) keep.push_back(i);
    else out[o].push_back(i);
  }
  std::vector<std::size_t> idx;
  std::vector<int> counts(size, 0);
  for (int r = 0; r < size; ++r) {
    counts[r] = static_cast<int>(out[r].size());
    idx.insert(idx.end(), out[r].begin(), out[r].end());
  }
  const std::size_t sent = idx.size();
  // The buffers are the migration's own, not the ghost refreshes': the first migration sends
  // most of the scene from rank 0, and member buffers would keep that size for the whole run.
  std::vector<char> sendbuf, recvbuf;
  pack(ps, idx, sendbuf);
  std::vector<int> rcounts;
  exchange(decomp.comm(), counts, record_size(ps), sendbuf, rcounts, recvbuf);
  std::vector<char>().swap(sendbuf);
  if (sent > 0) {
    ps.permute(0, keep);
    ps.resize(keep.size());
  }
  ps.n_owned = ps.size();
  unpack_append(ps, recvbuf);
  ps.n_owned = ps.size();
  return sent;
}

template <int D>
void Halo<D>::exchange_ghosts(ParticleSet<D>& ps, const CellGrid<D>& grid, const PartitionGrid<D>& parts,
                              const Decomposition& decomp, const PeriodicImages<D>* periodic, double radius,
                              bool reach, const double* scale, const CellScales<D>* owned) {
  ps.resize(ps.n_owned);
  if (decomp.size() == 1) {
    send_index_.clear();
    ghost_slot_.clear();
    return;
  }
  const int size = decomp.size();
  if (scale) exchange_cell_scales(grid, parts, decomp, *owned);
  std::vector<std::vector<std::size_t>> out(size);
  std::vector<int> dest;
  ForeignCellsAround<D> foreign(grid, parts, decomp);
  // The ranks owning a partition cell in the cells next to position p's cell (other than this
  // one) whose box lies within reach of p: a particle there may pair with this one (halo.hpp),
  // into dest.
  auto add_owners_within_reach = [&](const std::array<double, D>& p, double s_i) {
    std::array<int, D> c;
    for (int d = 0; d < D; ++d) c[d] = grid.coord(d, p[d]);
    for (const auto& fc : foreign.of(c)) {
      if (std::find(dest.begin(), dest.end(), fc.owner) != dest.end()) continue;
      // A cell no rank has reported (empty, or next to this rank only across a periodic end):
      // the largest scale there is, 1.
      const double r = radius * (scale ? 0.5 * (s_i + neighbour_scales_.at(fc.background_key, 1.0)) : 1.0) * (1.0 + 1e-9);
      if (!reach || distance_squared_to_cell<D>(parts, fc.coords, p) < r * r) dest.push_back(fc.owner);
    }
  };
  for (std::size_t i = 0; i < ps.n_owned; ++i) {
    dest.clear();
    const double s_i = scale ? scale[i] : 1.0;
    std::array<double, D> r;
    for (int d = 0; d < D; ++d) r[d] = ps.x_ref[d][i];
    if (periodic && periodic->active())
      periodic->for_each_seen_position(r, radius, [&](const std::array<double, D>& p) { add_owners_within_reach(p, s_i); });
    else
      add_owners_within_reach(r, s_i);
    for (int o : dest) out[o].push_back(i);
  }
  send_count_.assign(size, 0);
  send_index_.clear();
  for (int r = 0; r < size; ++r) {
    send_count_[r] = static_cast<int>(out[r].size());
    send_index_.insert(send_index_.end(), out[r].begin(), out[r].end());
  }
  std::vector<std::vector<std::size_t>>().swap(out);
  send_fields_in_batches(ps, decomp);
  const auto order = sort_by_cell(grid, ps, ps.n_owned, ps.size());
  ghost_slot_.resize(order.size());
  for (std::size_t k = 0; k < order.size(); ++k) ghost_slot_[order[k]] = ps.n_owned + k;
}

template <int D>
void Halo<D>::send_fields_in_batches(ParticleSet<D>& ps, const Decomposition& decomp) {
  exchange_counts(decomp.comm(), send_count_, recv_count_);
  std::size_t received = 0;
  for (int c : recv_count_) received += static_cast<std::size_t>(c);
  const std::size_t first = ps.size();
  ps.resize(first + received);
  // The fields' sizes in for_each_field's order, and batches of consecutive fields whose record
  // fits kBatchBytes (a field larger than that goes alone).
  std::vector<std::size_t> widths;
  ps.for_each_field([&](auto& f) { widths.push_back(sizeof(typename std::decay_t<decltype(f)>::value_type)); });
  for (std::size_t b0 = 0; b0 < widths.size();) {
    std::size_t b1 = b0, rec = 0;
    while (b1 < widths.size() && (b1 == b0 || rec + widths[b1] <= kBatchBytes)) rec += widths[b1++];
    // Record-major within the batch: particle k's fields at k * rec + their offset.
    sendbuf_.resize(send_index_.size() * rec);
    std::size_t field = 0, offset = 0;
    ps.for_each_field([&](auto& f) {
      const std::size_t w = sizeof(f[0]);
      if (field >= b0 && field < b1) {
        char* out = sendbuf_.data() + offset;
        for (std::size_t k = 0; k < send_index_.size(); ++k, out += rec) std::memcpy(out, &f[send_index_[k]], w);
        offset += w;
      }
      ++field;
    });
    alltoall_records(decomp.comm(), send_count_, recv_count_, rec, sendbuf_, recvbuf_);
    field = 0, offset = 0;
    ps.for_each_field([&](auto& f) {
      const std::size_t w = sizeof(f[0]);
      if (field >= b0 && field < b1) {
        const char* in = recvbuf_.data() + offset;
        for (std::size_t k = 0; k < received; ++k, in += rec) std::memcpy(&f[first + k], in, w);
        offset += w;
      }
      ++field;
    });
    b0 = b1;
  }
}

template <int D>
void Halo<D>::begin_update(ParticleSet<D>&, const std::vector<std::vector<double>*>& fields,
                           const Decomposition& decomp) {
  requests_.clear();
  if (decomp.size() == 1) return;
  // The counts come from the last exchange_ghosts: without one there is nothing to refresh from.
  if (recv_count_.size() != static_cast<std::size_t>(decomp.size()) ||
      send_count_.size() != static_cast<std::size_t>(decomp.size()))
    throw std::logic_error("Halo::begin_update called before exchange_ghosts");
  const std::size_t nf = fields.size(), rec = nf * sizeof(double);
  sendbuf_.resize(send_index_.size() * rec);
  double* out = reinterpret_cast<double*>(sendbuf_.data());
  for (std::size_t i : send_index_)
    for (const auto* f : fields) *out++ = (*f)[i];
  // Point to point with the counts the ghosts were built with (no count exchange): each rank's
  // records at its offset, in rank order, as the all-to-all of exchange_ghosts laid them out.
  std::size_t total = 0;
  for (int c : recv_count_) total += static_cast<std::size_t>(c);
  recvbuf_.resize(total * rec);
  const int tag = 7;
  std::size_t at = 0;
  for (int r = 0; r < decomp.size(); ++r) {
    const std::size_t bytes = static_cast<std::size_t>(recv_count_[r]) * rec;
    if (bytes > 0) {
      requests_.emplace_back();
      MPI_Irecv(recvbuf_.data() + at, static_cast<int>(bytes), MPI_BYTE, r, tag, decomp.comm(), &requests_.back());
    }
    at += bytes;
  }
  at = 0;
  for (int r = 0; r < decomp.size(); ++r) {
    const std::size_t bytes = static_cast<std::size_t>(send_count_[r]) * rec;
    if (bytes > 0) {
      requests_.emplace_back();
      MPI_Isend(sendbuf_.data() + at, static_cast<int>(bytes), MPI_BYTE, r, tag, decomp.comm(), &requests_.back());
    }
    at += bytes;
  }
}

template <int D>
void Halo<D>::finish_update(ParticleSet<D>&, const std::vector<std::vector<double>*>& fields) {
  if (requests_.empty() && ghost_slot_.empty()) return;
  MPI_Waitall(static_cast<int>(requests_.size()), requests_.data(), MPI_STATUSES_IGNORE);
  requests_.clear();
  const double* in = reinterpret_cast<const double*>(recvbuf_.data());
  for (std::size_t k = 0; k < ghost_slot_.size(); ++k)
    for (auto* f : fields) (*f)[ghost_slot_[k]] = *in++;
}

template class Halo<2>;
template class Halo<3>;

}  // namespace gransph
