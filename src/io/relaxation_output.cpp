#include "gransph/io/relaxation_output.hpp"

#include <cstdio>

#include "gransph/core/error.hpp"
#include "gransph/io/output_dir.hpp"
#include "gransph/io/particle_output.hpp"

namespace gransph {

void write_relaxation_history(const std::string& path, const std::vector<std::array<double, 6>>& rows) {
  OutputFile out(path);
  std::FILE* f = out.get();
  std::fprintf(f, "iteration,pseudo_time,dt,force_ratio,kinetic_energy,ke_ratio\n");
  for (const auto& h : rows)
    std::fprintf(f, "%ld,%.9e,%.6e,%.6e,%.6e,%.6e\n", static_cast<long>(h[0]), h[1], h[2], h[3], h[4], h[5]);
  out.commit();
}

template <int D>
void write_relaxed_state(const ParticleSet<D>& ps, const std::string& path, MPI_Comm comm) {
  constexpr int cols = 1 + D + 1 + 6 + 1 + D;
  std::vector<double> mine;
  for (std::size_t i = 0; i < ps.n_owned; ++i) {
    if (ps.kind[i] != Kind::Material) continue;
    mine.push_back(static_cast<double>(ps.gid[i]));
    for (int d = 0; d < D; ++d) mine.push_back(ps.x[d][i]);
    mine.push_back(ps.marker[i]);
    for (int c = 0; c < 6; ++c) mine.push_back(ps.s[c][i]);
    mine.push_back(ps.mass[i]);  // layer means weight by it (an axisymmetric ring's mass grows with r)
    for (int d = 0; d < D; ++d) mine.push_back(ps.v[d][i]);  // where a relaxation that did not converge moves
  }
  const auto rows = gather_rows(mine, cols, comm);  // rank 0 only, in global-id order
  int rank = 0;
  MPI_Comm_rank(comm, &rank);
  if (rank != 0) return;
  OutputFile out(path);
  std::FILE* f = out.get();
  // Engine axes: the last one is vertical (y in plane strain and axisymmetric, z in 3D; x is
  // the radius and s_zz the hoop stress in axisymmetric runs); tension positive (Pa); mass in kg
  // (per unit depth in plane strain); velocity in m/s.
  std::fprintf(f, D == 2 ? "gid,x,y,marker,s_xx,s_yy,s_zz,s_xy,s_yz,s_zx,mass,v_x,v_y\n"
                         : "gid,x,y,z,marker,s_xx,s_yy,s_zz,s_xy,s_yz,s_zx,mass,v_x,v_y,v_z\n");
  for (const auto& r : rows) {
    std::fprintf(f, "%lld", static_cast<long long>(r[0]));
    for (int c = 1; c < cols; ++c) std::fprintf(f, ",%.9g", r[c]);
    std::fprintf(f, "\n");
  }
  out.commit();
}

template void write_relaxed_state<2>(const ParticleSet<2>&, const std::string&, MPI_Comm);
template void write_relaxed_state<3>(const ParticleSet<3>&, const std::string&, MPI_Comm);

}  // namespace gransph
