#include "gransph/scene/silo_control.hpp"

#include <cerrno>
#include <cstring>

#include "gransph/core/error.hpp"

namespace gransph {

template <int D>
SiloControl<D>::SiloControl(const Settings& s, MPI_Comm comm)
    : s_(s), comm_(comm), geo_(s.silo, s.spacing, s.effective_wall_layers() * s.spacing) {
  MPI_Comm_rank(comm, &rank_);
  if (rank_ != 0 || !s.write_output) return;
  series_ = std::fopen((s.output_dir + "/silo.csv").c_str(), "w");
  wall_ = std::fopen((s.output_dir + "/silo_wall.csv").c_str(), "w");
  if (!series_ || !wall_) throw RunError("cannot write silo diagnostics in " + s.output_dir + ": " + std::strerror(errno));
  std::fprintf(series_, "time,discharged_mass,flow_rate,mass_in_silo,n_material\n");
  std::fprintf(wall_, "time,kind,height,normal_stress,count\n");
}

template <int D>
SiloControl<D>::~SiloControl() {
  if (series_) std::fclose(series_);
  if (wall_) std::fclose(wall_);
}

template <int D>
void SiloControl<D>::monitor(double time, double, double, const ParticleSet<D>& ps, double support) {
  // Normal stress on the side wall in height bins (material within one support of the wall),
  // and the pressure on the bottom (material within one support above it, off the outlet).
  const double R = 0.5 * s_.silo.diameter, H = s_.silo.fill_height;
  const int bins = std::max(4, static_cast<int>(H / (2.0 * s_.spacing)));
  const double bin = H / bins;
  std::vector<double> sum(bins + 1, 0.0), count(bins + 1, 0.0);
  for (std::size_t i = 0; i < ps.n_owned; ++i) {
    if (ps.kind[i] != Kind::Material) continue;
    const double z = ps.x[D - 1][i];
    std::array<double, D> n{};
    double rad = std::abs(ps.x[0][i]);
    n[0] = ps.x[0][i] >= 0.0 ? 1.0 : -1.0;
    if constexpr (D == 3) {
      if (s_.silo.shape == SiloShape::Cylinder) {
        rad = std::hypot(ps.x[0][i], ps.x[1][i]);
        n[0] = ps.x[0][i] / std::max(rad, 1e-12);
        n[1] = ps.x[1][i] / std::max(rad, 1e-12);
      }
    }
    if (rad > R - support && z > geo_.hopper_height() && z < H) {
      double sn = 0.0;
      for (int a = 0; a < D; ++a)
        for (int b = 0; b < D; ++b) sn += n[a] * ps.s[sym_index(a, b)][i] * n[b];
      const int k = std::min(bins - 1, static_cast<int>(z / bin));
      sum[k] += -sn;
      count[k] += 1.0;
    }
    std::array<double, D> p;
    for (int d = 0; d < D; ++d) p[d] = ps.x[d][i];
    auto below = p;
    below[D - 1] = -0.5 * s_.spacing;
    if (s_.silo.bottom == SiloBottom::Flat && z < support && z > 0.0 && !geo_.in_outlet(below)) {
      sum[bins] += -ps.s[D - 1][i];
      count[bins] += 1.0;
    }
  }
  MPI_Allreduce(MPI_IN_PLACE, sum.data(), bins + 1, MPI_DOUBLE, MPI_SUM, comm_);
  MPI_Allreduce(MPI_IN_PLACE, count.data(), bins + 1, MPI_DOUBLE, MPI_SUM, comm_);
  if (!wall_) return;
  for (int k = 0; k < bins; ++k)
    if (count[k] > 0) std::fprintf(wall_, "%.6e,wall,%.6e,%.6e,%.0f\n", time, (k + 0.5) * bin, sum[k] / count[k], count[k]);
  if (count[bins] > 0) std::fprintf(wall_, "%.6e,bottom,0,%.6e,%.0f\n", time, sum[bins] / count[bins], count[bins]);
  std::fflush(wall_);
  if (series_) std::fflush(series_);
}

template class SiloControl<2>;
template class SiloControl<3>;

}  // namespace gransph
