#include "gransph/parallel/decomposition.hpp"

#include <metis.h>

#include <algorithm>
#include <deque>
#include <numeric>

#include "gransph/core/error.hpp"

namespace gransph {

Decomposition::Decomposition(MPI_Comm comm) : comm_(comm) {
  MPI_Comm_rank(comm, &rank_);
  MPI_Comm_size(comm, &size_);
}

namespace {

template <int D>
void for_each_neighbour_cell(const PartitionGrid<D>& grid, std::int64_t cell, auto&& f) {
  const auto c = grid.coords(cell);
  std::array<int, D> o{};
  const int total = D == 2 ? 9 : 27;
  for (int k = 0; k < total; ++k) {
    int rem = k;
    bool inside = true, self = true;
    std::array<int, D> nc{};
    for (int d = 0; d < D; ++d) {
      o[d] = rem % 3 - 1;
      rem /= 3;
      nc[d] = c[d] + o[d];
      if (o[d] != 0) self = false;
      if (nc[d] < 0 || nc[d] >= grid.dims[d]) inside = false;
    }
    if (inside && !self) f(grid.key(nc));
  }
}

}  // namespace

template <int D>
std::int64_t Decomposition::partition(const PartitionGrid<D>& grid, const ParticleSet<D>& ps,
                                      bool keep_close, const std::vector<int>* work) {
  const std::int64_t ncell = grid.num_cells();
  if (ncell > (std::int64_t{1} << 31)) throw InputError("option -decomp_subcells: the partition grid is too large for the partitioner (fewer sub-cells)");
  // Per cell, the weight of each balance constraint (one in a single-rate run).
  const int ncon = balance_constraints(ps, comm_);
  if (ncell * ncon > (std::int64_t{1} << 31)) throw InputError("option -decomp_subcells: the partition grid is too large for the partitioner (fewer sub-cells)");
  std::vector<int> weight(static_cast<std::size_t>(ncell * ncon), 0), totals;
  for (std::size_t i = 0; i < ps.n_owned; ++i) {
    std::array<int, D> c{};
    for (int d = 0; d < D; ++d) c[d] = grid.coord(d, ps.x_ref[d][i]);
    const std::size_t cell = static_cast<std::size_t>(grid.key(c));
    const int w = work ? (*work)[i] : particle_work(ps.kind[i]);
    for (int l = 0; l <= ps.time_bin[i]; ++l) weight[cell * ncon + l] += w;
  }
  if (rank_ == 0) totals.resize(weight.size());
  MPI_Reduce(weight.data(), totals.data(), static_cast<int>(ncell * ncon), MPI_INT, MPI_SUM, 0, comm_);
  // The first constraint, all particles, is the work that decides which cells are occupied.
  std::vector<int> total;
  if (rank_ == 0) {
    total.resize(static_cast<std::size_t>(ncell));
    for (std::int64_t c = 0; c < ncell; ++c) total[c] = totals[c * ncon];
  }

  std::vector<int> previous = owner_;
  std::vector<int> next(static_cast<std::size_t>(ncell), -1);
  if (rank_ == 0) {
    std::vector<idx_t> vertex_of(static_cast<std::size_t>(ncell), -1);
    std::vector<std::int64_t> cell_of;
    for (std::int64_t c = 0; c < ncell; ++c)
      if (total[c] > 0) {
        vertex_of[c] = static_cast<idx_t>(cell_of.size());
        cell_of.push_back(c);
      }
    const idx_t nv = static_cast<idx_t>(cell_of.size());
    std::vector<idx_t> part(cell_of.size(), 0);
    if (size_ > 1 && nv > size_) {
      std::vector<idx_t> xadj{0}, adj, vwgt;
      for (std::int64_t c : cell_of) {
        for_each_neighbour_cell<D>(grid, c, [&](std::int64_t nb) {
          if (vertex_of[nb] >= 0) adj.push_back(vertex_of[nb]);
        });
        xadj.push_back(static_cast<idx_t>(adj.size()));
        for (int l = 0; l < ncon; ++l) vwgt.push_back(totals[c * ncon + l]);
      }
      idx_t nvtx = nv, ncons = ncon, nparts = size_, objval = 0;
      idx_t options[METIS_NOPTIONS];
      METIS_SetDefaultOptions(options);
      options[METIS_OPTION_SEED] = 7;  // deterministic partitions
      const int status = METIS_PartGraphKway(&nvtx, &ncons, xadj.data(), adj.data(), vwgt.data(),
                                             nullptr, nullptr, &nparts, nullptr, nullptr, options,
                                             &objval, part.data());
      if (status != METIS_OK) throw RunError("METIS_PartGraphKway failed");
    } else if (size_ > 1) {
      for (idx_t v = 0; v < nv; ++v) part[v] = v % size_;
    }
    if (keep_close && !previous.empty() && size_ > 1) {
      // Renumber new parts to the old rank they overlap most (greedy on the overlap matrix).
      std::vector<std::int64_t> overlap(static_cast<std::size_t>(size_) * size_, 0);
      for (idx_t v = 0; v < nv; ++v)
        overlap[static_cast<std::size_t>(part[v]) * size_ + previous[cell_of[v]]] += total[cell_of[v]];
      std::vector<int> map(size_, -1);
      std::vector<bool> used(size_, false);
      for (int round = 0; round < size_; ++round) {
        std::int64_t best = -1;
        int bn = 0, bo = 0;
        for (int a = 0; a < size_; ++a)
          for (int b = 0; b < size_; ++b)
            if (map[a] < 0 && !used[b] && overlap[static_cast<std::size_t>(a) * size_ + b] > best)
              best = overlap[static_cast<std::size_t>(a) * size_ + b], bn = a, bo = b;
        map[bn] = bo;
        used[bo] = true;
      }
      for (auto& p : part) p = map[p];
    }
    std::deque<std::int64_t> queue;
    for (idx_t v = 0; v < nv; ++v) {
      next[cell_of[v]] = static_cast<int>(part[v]);
      queue.push_back(cell_of[v]);
    }
    if (queue.empty()) std::fill(next.begin(), next.end(), 0);
    while (!queue.empty()) {
      const std::int64_t c = queue.front();
      queue.pop_front();
      for_each_neighbour_cell<D>(grid, c, [&](std::int64_t nb) {
        if (next[nb] < 0) {
          next[nb] = next[c];
          queue.push_back(nb);
        }
      });
    }
  }
  MPI_Bcast(next.data(), static_cast<int>(ncell), MPI_INT, 0, comm_);

  std::int64_t moved = 0;
  for (std::size_t i = 0; i < ps.n_owned; ++i) {
    std::array<int, D> c{};
    for (int d = 0; d < D; ++d) c[d] = grid.coord(d, ps.x_ref[d][i]);
    if (next[static_cast<std::size_t>(grid.key(c))] != rank_) ++moved;
  }
  MPI_Allreduce(MPI_IN_PLACE, &moved, 1, MPI_INT64_T, MPI_SUM, comm_);
  owner_ = std::move(next);
  return moved;
}

template std::int64_t Decomposition::partition<2>(const PartitionGrid<2>&, const ParticleSet<2>&, bool, const std::vector<int>*);
template std::int64_t Decomposition::partition<3>(const PartitionGrid<3>&, const ParticleSet<3>&, bool, const std::vector<int>*);

}  // namespace gransph
