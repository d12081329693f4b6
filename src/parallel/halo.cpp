#include "gransph/parallel/halo.hpp"

#include <cstring>
#include <numeric>

#include "gransph/neighbours/cell_list.hpp"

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

/// All-to-all of byte buffers with per-rank counts given in records of `rec` bytes.
void exchange(MPI_Comm comm, const std::vector<int>& send_records, std::size_t rec,
              const std::vector<char>& sendbuf, std::vector<int>& recv_records, std::vector<char>& recvbuf) {
  int size = 0;
  MPI_Comm_size(comm, &size);
  recv_records.assign(size, 0);
  MPI_Alltoall(send_records.data(), 1, MPI_INT, recv_records.data(), 1, MPI_INT, comm);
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

template <int D>
std::int64_t cell_key(const CellGrid<D>& grid, const ParticleSet<D>& ps, std::size_t i) {
  std::array<int, D> c{};
  for (int d = 0; d < D; ++d) c[d] = grid.coord(d, ps.x_ref[d][i]);
  return grid.key(c);
}

}  // namespace

template <int D>
std::size_t Halo<D>::migrate(ParticleSet<D>& ps, const CellGrid<D>& grid, const Decomposition& decomp) {
  ps.resize(ps.n_owned);
  if (decomp.size() == 1) return 0;
  const int size = decomp.size(), me = decomp.rank();
  std::vector<std::vector<std::size_t>> out(size);
  std::vector<std::size_t> keep;
  keep.reserve(ps.n_owned);
  for (std::size_t i = 0; i < ps.n_owned; ++i) {
    const int o = decomp.owner(cell_key(grid, ps, i));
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
  pack(ps, idx, sendbuf_);
  std::vector<int> rcounts;
  exchange(decomp.comm(), counts, record_size(ps), sendbuf_, rcounts, recvbuf_);
  if (sent > 0) {
    ps.permute(0, keep);
    ps.resize(keep.size());
  }
  ps.n_owned = ps.size();
  unpack_append(ps, recvbuf_);
  ps.n_owned = ps.size();
  return sent;
}

template <int D>
void Halo<D>::exchange_ghosts(ParticleSet<D>& ps, const CellGrid<D>& grid, const Decomposition& decomp,
                              const PeriodicImages<D>* periodic, double radius) {
  ps.resize(ps.n_owned);
  if (decomp.size() == 1) {
    send_index_.clear();
    ghost_slot_.clear();
    return;
  }
  const int size = decomp.size(), me = decomp.rank();
  std::vector<std::vector<std::size_t>> out(size);
  std::vector<int> dest;
  // The ranks owning a cell next to the cell of c, other than this one, into dest.
  auto add_owners_around = [&](const std::array<int, D>& c) {
    const int total = D == 2 ? 9 : 27;
    for (int k = 0; k < total; ++k) {
      int rem = k;
      bool inside = true;
      std::array<int, D> nc{};
      for (int d = 0; d < D; ++d) {
        nc[d] = c[d] + rem % 3 - 1;
        rem /= 3;
        if (nc[d] < 0 || nc[d] >= grid.dims[d]) inside = false;
      }
      if (!inside) continue;
      const int o = decomp.owner(grid.key(nc));
      if (o != me && std::find(dest.begin(), dest.end(), o) == dest.end()) dest.push_back(o);
    }
  };
  for (std::size_t i = 0; i < ps.n_owned; ++i) {
    dest.clear();
    if (periodic && periodic->active()) {
      std::array<double, D> r;
      for (int d = 0; d < D; ++d) r[d] = ps.x_ref[d][i];
      periodic->for_each_seen_position(r, radius, [&](const std::array<double, D>& p) {
        std::array<int, D> c;
        for (int d = 0; d < D; ++d) c[d] = grid.coord(d, p[d]);
        add_owners_around(c);
      });
    } else {
      add_owners_around(grid.coords(cell_key(grid, ps, i)));
    }
    for (int o : dest) out[o].push_back(i);
  }
  send_count_.assign(size, 0);
  send_index_.clear();
  for (int r = 0; r < size; ++r) {
    send_count_[r] = static_cast<int>(out[r].size());
    send_index_.insert(send_index_.end(), out[r].begin(), out[r].end());
  }
  pack(ps, send_index_, sendbuf_);
  exchange(decomp.comm(), send_count_, record_size(ps), sendbuf_, recv_count_, recvbuf_);
  unpack_append(ps, recvbuf_);
  const auto order = sort_by_cell(grid, ps, ps.n_owned, ps.size());
  ghost_slot_.resize(order.size());
  for (std::size_t k = 0; k < order.size(); ++k) ghost_slot_[order[k]] = ps.n_owned + k;
}

template <int D>
void Halo<D>::update_ghosts(ParticleSet<D>&, const std::vector<std::vector<double>*>& fields,
                            const Decomposition& decomp) {
  if (decomp.size() == 1) return;
  const std::size_t nf = fields.size(), rec = nf * sizeof(double);
  sendbuf_.resize(send_index_.size() * rec);
  double* out = reinterpret_cast<double*>(sendbuf_.data());
  for (std::size_t i : send_index_)
    for (const auto* f : fields) *out++ = (*f)[i];
  std::vector<int> rcounts;
  exchange(decomp.comm(), send_count_, rec, sendbuf_, rcounts, recvbuf_);
  const double* in = reinterpret_cast<const double*>(recvbuf_.data());
  for (std::size_t k = 0; k < ghost_slot_.size(); ++k)
    for (auto* f : fields) (*f)[ghost_slot_[k]] = *in++;
}

template class Halo<2>;
template class Halo<3>;

}  // namespace gransph
