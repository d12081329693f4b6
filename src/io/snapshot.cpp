#include "gransph/io/snapshot.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <sstream>
#include <system_error>

#include "checkpoint_h5.hpp"
#include "gransph/core/error.hpp"
#include "gransph/io/output_dir.hpp"
#include "gransph/physics/stress_invariants.hpp"

namespace gransph {

namespace fs = std::filesystem;

namespace {

std::string snap_name(long step) {
  char b[64];
  std::snprintf(b, sizeof b, "snap_%09ld", step);
  return b;
}

struct Field {
  const char* name;
  const char* number_type;  // XDMF NumberType
  int precision;            // bytes
  int cols;                 // 1: scalar, 3: vector
};

// Datasets of a snapshot, as described in its XDMF (position is the geometry).
const Field kFields[] = {
    {"velocity", "Float", 8, 3},     {"pressure", "Float", 8, 1},       {"von_mises", "Float", 8, 1},
    {"density", "Float", 8, 1},      {"plastic_strain", "Float", 8, 1}, {"marker", "Float", 8, 1},
    {"kind", "UChar", 1, 1},         {"rank", "Int", 4, 1},             {"gid", "Int", 8, 1},
    {"stress", "Float", 8, 6},       {"level", "UChar", 1, 1},
};

void write_text_atomically(const std::string& path, const std::string& text) {
  OutputFile f(path);
  std::fwrite(text.data(), 1, text.size(), f.get());
  f.commit();
}

std::string xml_header() {
  return "<?xml version=\"1.0\" ?>\n<!DOCTYPE Xdmf SYSTEM \"Xdmf.dtd\" []>\n<Xdmf Version=\"3.0\">\n  <Domain>\n";
}

}  // namespace

std::string snapshot_grid_xml(const std::string& prefix, const std::string& h5_name, std::int64_t n, double time,
                              const std::string& in) {
  std::ostringstream o;
  o.precision(17);
  auto item = [&](const char* name, const char* type, int prec, int cols) {
    o << in << "    <DataItem Dimensions=\"" << n;
    if (cols > 1) o << " " << cols;
    o << "\" NumberType=\"" << type << "\" Precision=\"" << prec << "\" Format=\"HDF\">" << prefix << h5_name
      << ":/" << name << "</DataItem>\n";
  };
  o << in << "<Grid Name=\"particles\" GridType=\"Uniform\">\n";
  o << in << "  <Time Value=\"" << time << "\"/>\n";
  // One vertex cell per particle, with its connectivity spelled out: without it ParaView's XDMF3
  // readers load the points and arrays but no cells, and render nothing.
  o << in << "  <Topology TopologyType=\"Polyvertex\" NumberOfElements=\"" << n << "\" NodesPerElement=\"1\">\n";
  item("connectivity", "Int", 8, 1);
  o << in << "  </Topology>\n";
  o << in << "  <Geometry GeometryType=\"XYZ\">\n";
  item("position", "Float", 8, 3);
  o << in << "  </Geometry>\n";
  for (const Field& f : kFields) {
    o << in << "  <Attribute Name=\"" << f.name << "\" AttributeType=\""
      << (f.cols == 6 ? "Tensor6" : f.cols == 3 ? "Vector" : "Scalar")
      << "\" Center=\"Node\">\n";
    item(f.name, f.number_type, f.precision, f.cols);
    o << in << "  </Attribute>\n";
  }
  o << in << "</Grid>\n";
  return o.str();
}

template <int D>
std::string write_snapshot(const std::string& dir, const ParticleSet<D>& ps, double time, long step, MPI_Comm comm) {
  int rank = 0;
  MPI_Comm_rank(comm, &rank);
  const std::string base = snap_name(step);
  const std::string path = dir + "/" + base + ".h5", tmp = path + ".part";
  const std::uint64_t n = ps.n_owned;
  std::uint64_t offset = 0, total = 0;
  MPI_Exscan(&n, &offset, 1, MPI_UINT64_T, MPI_SUM, comm);
  if (rank == 0) offset = 0;
  MPI_Allreduce(&n, &total, 1, MPI_UINT64_T, MPI_SUM, comm);

  std::vector<double> pos(3 * n, 0.0), vel(3 * n, 0.0), p(n), q(n);
  for (std::size_t i = 0; i < n; ++i) {
    for (int d = 0; d < D; ++d) pos[3 * i + d] = ps.x[d][i], vel[3 * i + d] = ps.v[d][i];
    double s[6];
    for (int c = 0; c < 6; ++c) s[c] = ps.s[c][i];
    p[i] = pressure(s);
    q[i] = von_mises(s);
  }
  std::vector<std::int32_t> owner(n, rank);
  // The vertex cells (global point indices) and the full stress as XDMF's Tensor6 orders it:
  // xx, xy, xz, yy, yz, zz (tension positive, Pa).
  std::vector<std::int64_t> connectivity(n);
  std::vector<double> stress(6 * n);
  for (std::size_t i = 0; i < n; ++i) {
    connectivity[i] = static_cast<std::int64_t>(offset + i);
    const double t[6] = {ps.s[0][i], ps.s[3][i], ps.s[5][i], ps.s[1][i], ps.s[4][i], ps.s[2][i]};
    for (int c = 0; c < 6; ++c) stress[6 * i + c] = t[c];
  }
  // position, velocity (3 each), stress (6), pressure, von Mises, density, plastic strain, marker
  // (8 bytes each), kind and refinement level (1 each), rank (4), gid and connectivity (8 each)
  h5::require_space(tmp, static_cast<double>(total) * (17 * 8 + 2 + 4 + 8 + 8), comm);
  int ok = 1;
  {
    h5::Id file = h5::create_parallel(tmp, comm);
    if (!file.valid()) throw RunError("cannot create snapshot file " + tmp);
    const hid_t f = file.get();
    ok &= h5::write_attr(f, "format", std::string(snapshot_format_tag));
    ok &= h5::write_attr(f, "time", time);
    ok &= h5::write_attr(f, "step", static_cast<std::int64_t>(step));
    ok &= h5::write_attr(f, "n_particles", static_cast<std::int64_t>(total));
    ok &= h5::write_attr(f, "dim", std::int64_t{D});
    ok &= h5::write_block(f, "position", H5T_NATIVE_DOUBLE, pos.data(), n, offset, total, 3);
    ok &= h5::write_block(f, "velocity", H5T_NATIVE_DOUBLE, vel.data(), n, offset, total, 3);
    ok &= h5::write_block(f, "pressure", H5T_NATIVE_DOUBLE, p.data(), n, offset, total);
    ok &= h5::write_block(f, "von_mises", H5T_NATIVE_DOUBLE, q.data(), n, offset, total);
    ok &= h5::write_block(f, "density", H5T_NATIVE_DOUBLE, ps.rho.data(), n, offset, total);
    ok &= h5::write_block(f, "plastic_strain", H5T_NATIVE_DOUBLE, ps.plastic_strain.data(), n, offset, total);
    ok &= h5::write_block(f, "marker", H5T_NATIVE_DOUBLE, ps.marker.data(), n, offset, total);
    ok &= h5::write_block(f, "kind", H5T_NATIVE_UINT8, ps.kind.data(), n, offset, total);
    ok &= h5::write_block(f, "rank", H5T_NATIVE_INT32, owner.data(), n, offset, total);
    ok &= h5::write_block(f, "gid", H5T_NATIVE_INT64, ps.gid.data(), n, offset, total);
    ok &= h5::write_block(f, "connectivity", H5T_NATIVE_INT64, connectivity.data(), n, offset, total);
    ok &= h5::write_block(f, "stress", H5T_NATIVE_DOUBLE, stress.data(), n, offset, total, 6);
    ok &= h5::write_block(f, "level", H5T_NATIVE_UINT8, ps.level.data(), n, offset, total);
  }
  MPI_Allreduce(MPI_IN_PLACE, &ok, 1, MPI_INT, MPI_MIN, comm);
  char err[512] = "";
  if (rank == 0) {
    try {
      if (!ok) throw RunError("writing snapshot " + tmp + " failed");
      commit_file(tmp, path);
      write_text_atomically(dir + "/" + base + ".xmf",
                            xml_header() + snapshot_grid_xml("", base + ".h5", static_cast<std::int64_t>(total),
                                                             time, "    ") +
                                "  </Domain>\n</Xdmf>\n");
    } catch (const std::exception& e) {
      std::snprintf(err, sizeof err, "%s", e.what());
    }
  }
  MPI_Bcast(err, sizeof err, MPI_CHAR, 0, comm);
  if (err[0]) throw RunError(err);
  return path;
}

SnapshotSeries::SnapshotSeries(const Settings& s, MPI_Comm comm, double time_now, long step_now, bool restarting)
    : dir_(s.output_dir + "/snapshots"),
      index_(s.output_dir + "/snapshots.xmf"),
      comm_(comm),
      enabled_(s.write_output && s.snapshot_every_time > 0.0),
      every_(s.snapshot_every_time) {
  if (!enabled_) return;
  next_time_ = restarting ? every_ * (std::floor(time_now / every_) + 1.0) : time_now;
  if (restarting) last_step_ = step_now;
  int rank = 0;
  MPI_Comm_rank(comm, &rank);
  if (rank == 0) {
    ensure_directory(dir_);
    if (restarting) {
      // Index the snapshots of the run so far (a later restart rewrites those after it).
      std::error_code ec;
      for (fs::directory_iterator it(dir_, ec), end; !ec && it != end; it.increment(ec)) {
        const std::string name = it->path().filename().string();
        if (name.rfind("snap_", 0) != 0 || it->path().extension() != ".h5") continue;
        h5::Id f = h5::open_serial(it->path().string());
        std::string tag;
        std::int64_t st = 0, n = 0;
        double t = 0.0;
        if (!f.valid() || !h5::read_attr(f.get(), "format", tag) || tag != snapshot_format_tag ||
            !h5::read_attr(f.get(), "time", t) || !h5::read_attr(f.get(), "step", st) ||
            !h5::read_attr(f.get(), "n_particles", n) || st > step_now || name != snap_name(st) + ".h5")
          continue;
        entries_.push_back({t, static_cast<long>(st), n});
      }
      std::sort(entries_.begin(), entries_.end(), [](const Entry& a, const Entry& b) { return a.step < b.step; });
    }
  }
  MPI_Barrier(comm);
}

template <int D>
void SnapshotSeries::write(const ParticleSet<D>& ps, double time, long step) {
  if (!enabled_ || step == last_step_) return;
  std::uint64_t n = ps.n_owned, total = 0;
  MPI_Allreduce(&n, &total, 1, MPI_UINT64_T, MPI_SUM, comm_);
  write_snapshot<D>(dir_, ps, time, step, comm_);
  last_step_ = step;
  next_time_ = every_ * (std::floor(time / every_) + 1.0);
  entries_.push_back({time, step, static_cast<std::int64_t>(total)});
  int rank = 0;
  MPI_Comm_rank(comm_, &rank);
  if (rank == 0) write_index();
}

void SnapshotSeries::write_index() const {
  std::string text = xml_header() + "    <Grid Name=\"run\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
  for (const Entry& e : entries_)
    text += snapshot_grid_xml("snapshots/", snap_name(e.step) + ".h5", e.n, e.time, "      ");
  text += "    </Grid>\n  </Domain>\n</Xdmf>\n";
  write_text_atomically(index_, text);
}

template std::string write_snapshot<2>(const std::string&, const ParticleSet<2>&, double, long, MPI_Comm);
template std::string write_snapshot<3>(const std::string&, const ParticleSet<3>&, double, long, MPI_Comm);
template void SnapshotSeries::write<2>(const ParticleSet<2>&, double, long);
template void SnapshotSeries::write<3>(const ParticleSet<3>&, double, long);

}  // namespace gransph
