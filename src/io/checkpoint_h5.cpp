#include "checkpoint_h5.hpp"

#include <sys/statvfs.h>

#include <cstdio>
#include <filesystem>

#include "gransph/core/error.hpp"

namespace gransph::h5 {

void require_space(const std::string& path, double bytes, MPI_Comm comm) {
  int rank = 0;
  MPI_Comm_rank(comm, &rank);
  // The arrays and attributes, and HDF5's metadata for some twenty datasets (~100 kB measured on
  // small files; 256 kB kept in hand).
  const double need = 1.05 * bytes + 256.0e3;
  double avail = -1.0;  // unknown: no check
  if (rank == 0) {
    const std::filesystem::path p(path);
    const std::filesystem::path dir = p.parent_path().empty() ? std::filesystem::path(".") : p.parent_path();
    struct statvfs sv {};
    if (statvfs(dir.c_str(), &sv) == 0) avail = static_cast<double>(sv.f_bavail) * static_cast<double>(sv.f_frsize);
  }
  MPI_Bcast(&avail, 1, MPI_DOUBLE, 0, comm);
  if (avail >= 0.0 && avail < need) {
    char b[512];
    std::snprintf(b, sizeof b, "not enough space to write %s: it needs about %.3g MB, %.3g MB are free", path.c_str(),
                  need / 1e6, avail / 1e6);
    throw RunError(b);
  }
}

void quiet() { H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr); }

Id create_parallel(const std::string& path, MPI_Comm comm) {
  quiet();
  Id fapl(H5Pcreate(H5P_FILE_ACCESS), H5Pclose);
  H5Pset_fapl_mpio(fapl.get(), comm, MPI_INFO_NULL);
  H5Pset_all_coll_metadata_ops(fapl.get(), true);
  H5Pset_coll_metadata_write(fapl.get(), true);
  return Id(H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, fapl.get()), H5Fclose);
}

Id open_parallel(const std::string& path, MPI_Comm comm) {
  quiet();
  Id fapl(H5Pcreate(H5P_FILE_ACCESS), H5Pclose);
  H5Pset_fapl_mpio(fapl.get(), comm, MPI_INFO_NULL);
  H5Pset_all_coll_metadata_ops(fapl.get(), true);
  return Id(H5Fopen(path.c_str(), H5F_ACC_RDONLY, fapl.get()), H5Fclose);
}

Id open_serial(const std::string& path) {
  quiet();
  return Id(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose);
}

namespace {

Id collective_transfer() {
  Id dxpl(H5Pcreate(H5P_DATASET_XFER), H5Pclose);
  H5Pset_dxpl_mpio(dxpl.get(), H5FD_MPIO_COLLECTIVE);
  return dxpl;
}

/// Select rows [offset, offset + count) of `space` (all columns); memory space to match.
Id select_rows(hid_t space, std::uint64_t count, std::uint64_t offset, int cols) {
  hsize_t start[2] = {offset, 0}, n[2] = {count, static_cast<hsize_t>(cols)};
  const int rank = cols == 1 ? 1 : 2;
  hsize_t mdims[2] = {count > 0 ? count : 1, static_cast<hsize_t>(cols)};
  Id mem(H5Screate_simple(rank, mdims, nullptr), H5Sclose);
  if (count == 0) {
    H5Sselect_none(space);
    H5Sselect_none(mem.get());
  } else {
    H5Sselect_hyperslab(space, H5S_SELECT_SET, start, nullptr, n, nullptr);
  }
  return mem;
}

}  // namespace

bool write_block(hid_t file, const std::string& name, hid_t type, const void* data, std::uint64_t count,
                 std::uint64_t offset, std::uint64_t total, int cols) {
  hsize_t dims[2] = {total, static_cast<hsize_t>(cols)};
  Id space(H5Screate_simple(cols == 1 ? 1 : 2, dims, nullptr), H5Sclose);
  Id dset(H5Dcreate2(file, name.c_str(), type, space.get(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
          H5Dclose);
  if (!dset.valid()) return false;
  Id fspace(H5Dget_space(dset.get()), H5Sclose);
  Id mem = select_rows(fspace.get(), count, offset, cols);
  Id dxpl = collective_transfer();
  static const double dummy = 0.0;
  return H5Dwrite(dset.get(), type, mem.get(), fspace.get(), dxpl.get(), count ? data : &dummy) >= 0;
}

bool read_block(hid_t file, const std::string& name, hid_t type, void* data, std::uint64_t count,
                std::uint64_t offset, std::uint64_t total, std::string& why) {
  if (H5Lexists(file, name.c_str(), H5P_DEFAULT) <= 0) {
    why = "dataset '" + name + "' is missing";
    return false;
  }
  Id dset(H5Dopen2(file, name.c_str(), H5P_DEFAULT), H5Dclose);
  if (!dset.valid()) {
    why = "dataset '" + name + "' cannot be opened";
    return false;
  }
  Id fspace(H5Dget_space(dset.get()), H5Sclose);
  hsize_t dims[2] = {0, 0};
  if (H5Sget_simple_extent_ndims(fspace.get()) != 1 || H5Sget_simple_extent_dims(fspace.get(), dims, nullptr) != 1 ||
      dims[0] != total) {
    why = "dataset '" + name + "' does not hold one value per particle";
    return false;
  }
  Id ftype(H5Dget_type(dset.get()), H5Tclose);
  if (H5Tget_class(ftype.get()) != H5Tget_class(type) || H5Tget_size(ftype.get()) != H5Tget_size(type)) {
    why = "dataset '" + name + "' has the wrong element type";
    return false;
  }
  Id mem = select_rows(fspace.get(), count, offset, 1);
  Id dxpl = collective_transfer();
  double dummy[1];
  if (H5Dread(dset.get(), type, mem.get(), fspace.get(), dxpl.get(), count ? data : dummy) < 0) {
    why = "dataset '" + name + "' cannot be read (truncated or damaged file)";
    return false;
  }
  return true;
}

namespace {

bool write_attr_raw(hid_t loc, const std::string& name, hid_t type, const void* v, hsize_t n, bool array) {
  Id space(!array ? H5Screate(H5S_SCALAR) : n == 0 ? H5Screate(H5S_NULL) : H5Screate_simple(1, &n, nullptr),
           H5Sclose);
  Id a(H5Acreate2(loc, name.c_str(), type, space.get(), H5P_DEFAULT, H5P_DEFAULT), H5Aclose);
  if (!a.valid()) return false;
  return (array && n == 0) || H5Awrite(a.get(), type, v) >= 0;
}

template <class T>
bool read_scalar(hid_t loc, const std::string& name, hid_t type, T& v) {
  if (H5Aexists(loc, name.c_str()) <= 0) return false;
  Id a(H5Aopen(loc, name.c_str(), H5P_DEFAULT), H5Aclose);
  if (!a.valid()) return false;
  Id space(H5Aget_space(a.get()), H5Sclose);
  if (H5Sget_simple_extent_npoints(space.get()) != 1) return false;
  return H5Aread(a.get(), type, &v) >= 0;
}

}  // namespace

bool write_attr(hid_t loc, const std::string& name, double v) {
  return write_attr_raw(loc, name, H5T_NATIVE_DOUBLE, &v, 0, false);
}
bool write_attr(hid_t loc, const std::string& name, std::int64_t v) {
  return write_attr_raw(loc, name, H5T_NATIVE_INT64, &v, 0, false);
}
bool write_attr(hid_t loc, const std::string& name, std::uint64_t v) {
  return write_attr_raw(loc, name, H5T_NATIVE_UINT64, &v, 0, false);
}
bool write_attr(hid_t loc, const std::string& name, const std::vector<double>& v) {
  return write_attr_raw(loc, name, H5T_NATIVE_DOUBLE, v.data(), v.size(), true);
}
bool write_attr(hid_t loc, const std::string& name, const std::string& v) {
  Id type(H5Tcopy(H5T_C_S1), H5Tclose);
  H5Tset_size(type.get(), v.size() + 1);
  H5Tset_strpad(type.get(), H5T_STR_NULLTERM);
  return write_attr_raw(loc, name, type.get(), v.c_str(), 0, false);
}

bool read_attr(hid_t loc, const std::string& name, double& v) { return read_scalar(loc, name, H5T_NATIVE_DOUBLE, v); }
bool read_attr(hid_t loc, const std::string& name, std::int64_t& v) {
  return read_scalar(loc, name, H5T_NATIVE_INT64, v);
}
bool read_attr(hid_t loc, const std::string& name, std::uint64_t& v) {
  return read_scalar(loc, name, H5T_NATIVE_UINT64, v);
}
bool read_attr(hid_t loc, const std::string& name, std::vector<double>& v) {
  if (H5Aexists(loc, name.c_str()) <= 0) return false;
  Id a(H5Aopen(loc, name.c_str(), H5P_DEFAULT), H5Aclose);
  if (!a.valid()) return false;
  Id space(H5Aget_space(a.get()), H5Sclose);
  const hssize_t n = H5Sget_simple_extent_npoints(space.get());
  if (n < 0) return false;
  v.resize(static_cast<std::size_t>(n));
  if (n == 0) return true;
  return H5Aread(a.get(), H5T_NATIVE_DOUBLE, v.data()) >= 0;
}
bool read_attr(hid_t loc, const std::string& name, std::string& v) {
  if (H5Aexists(loc, name.c_str()) <= 0) return false;
  Id a(H5Aopen(loc, name.c_str(), H5P_DEFAULT), H5Aclose);
  if (!a.valid()) return false;
  Id ftype(H5Aget_type(a.get()), H5Tclose);
  if (H5Tget_class(ftype.get()) != H5T_STRING || H5Tis_variable_str(ftype.get()) > 0) return false;
  const std::size_t n = H5Tget_size(ftype.get());
  Id mtype(H5Tcopy(H5T_C_S1), H5Tclose);
  H5Tset_size(mtype.get(), n);
  std::string buf(n, '\0');
  if (H5Aread(a.get(), mtype.get(), buf.data()) < 0) return false;
  v.assign(buf.c_str());
  return true;
}

bool read_dataset_attr(hid_t file, const std::string& dataset, const std::string& name, std::uint64_t& v) {
  Id d(H5Dopen2(file, dataset.c_str(), H5P_DEFAULT), H5Dclose);
  return d.valid() && read_attr(d.get(), name, v);
}
bool write_dataset_attr(hid_t file, const std::string& dataset, const std::string& name, std::uint64_t v) {
  Id d(H5Dopen2(file, dataset.c_str(), H5P_DEFAULT), H5Dclose);
  return d.valid() && write_attr(d.get(), name, v);
}

}  // namespace gransph::h5
