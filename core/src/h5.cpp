#include "interlock/core/h5.hpp"

#include "interlock/core/error.hpp"

#include <cstdio>
#include <hdf5.h>

namespace interlock {
namespace {

struct Quiet {
  Quiet() { H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr); }
};
const Quiet quiet_once;

template <class T> hid_t mem_type();
template <> hid_t mem_type<double>() { return H5T_NATIVE_DOUBLE; }
template <> hid_t mem_type<std::int32_t>() { return H5T_NATIVE_INT32; }
template <> hid_t mem_type<std::int8_t>() { return H5T_NATIVE_INT8; }

template <class T>
void write_impl(hid_t file, const std::string& fpath, const std::string& path,
                const std::vector<T>& v, size_t cols) {
  if (cols == 0 || v.size() % cols != 0)
    throw Error("internal: " + path + ": size not a multiple of columns");
  const hsize_t dims[2] = {static_cast<hsize_t>(v.size() / cols), static_cast<hsize_t>(cols)};
  const hid_t space = H5Screate_simple(cols == 1 ? 1 : 2, dims, nullptr);
  const hid_t lcpl = H5Pcreate(H5P_LINK_CREATE);
  H5Pset_create_intermediate_group(lcpl, 1);
  const hid_t ds = H5Dcreate2(file, path.c_str(), mem_type<T>(), space, lcpl, H5P_DEFAULT,
                              H5P_DEFAULT);
  H5Pclose(lcpl);
  H5Sclose(space);
  if (ds < 0)
    fail(fpath, "cannot create dataset " + path);
  const herr_t st = v.empty() ? 0 : H5Dwrite(ds, mem_type<T>(), H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data());
  H5Dclose(ds);
  if (st < 0)
    fail(fpath, "cannot write dataset " + path);
}

template <class T>
std::vector<T> read_impl(hid_t file, const std::string& fpath, const std::string& path,
                         size_t* cols) {
  if (H5Lexists(file, path.c_str(), H5P_DEFAULT) <= 0)
    fail(fpath, "missing dataset " + path);
  const hid_t ds = H5Dopen2(file, path.c_str(), H5P_DEFAULT);
  if (ds < 0)
    fail(fpath, "cannot open dataset " + path);
  const hid_t space = H5Dget_space(ds);
  const int rank = H5Sget_simple_extent_ndims(space);
  hsize_t dims[2] = {0, 1};
  if (rank < 1 || rank > 2) {
    H5Sclose(space);
    H5Dclose(ds);
    fail(fpath, "dataset " + path + " has rank " + std::to_string(rank) + ", expected 1 or 2");
  }
  H5Sget_simple_extent_dims(space, dims, nullptr);
  H5Sclose(space);
  std::vector<T> v(static_cast<size_t>(dims[0] * (rank == 2 ? dims[1] : 1)));
  const herr_t st = v.empty() ? 0 : H5Dread(ds, mem_type<T>(), H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data());
  H5Dclose(ds);
  if (st < 0)
    fail(fpath, "cannot read dataset " + path + " (wrong type?)");
  if (cols)
    *cols = rank == 2 ? static_cast<size_t>(dims[1]) : 1;
  return v;
}

hid_t open_obj(hid_t file, const std::string& fpath, const std::string& obj) {
  const hid_t o = H5Oopen(file, obj.c_str(), H5P_DEFAULT);
  if (o < 0)
    fail(fpath, "missing group " + obj);
  return o;
}

} // namespace

H5File H5File::create(const std::string& path) {
  const hid_t id = H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  if (id < 0)
    fail(path, "cannot create HDF5 file");
  return H5File(id, path);
}

H5File H5File::open(const std::string& path) {
  if (std::FILE* probe = std::fopen(path.c_str(), "rb"))
    std::fclose(probe);
  else
    fail(path, "cannot open: no such file or not readable");
  if (H5Fis_hdf5(path.c_str()) <= 0)
    fail(path, "not an HDF5 file");
  const hid_t id = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (id < 0)
    fail(path, "cannot open HDF5 file");
  return H5File(id, path);
}

H5File H5File::open_rw(const std::string& path) {
  const hid_t id = H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  if (id < 0)
    fail(path, "cannot open HDF5 file for writing");
  return H5File(id, path);
}

void H5File::remove(const std::string& path) {
  if (exists(path))
    H5Ldelete(id_, path.c_str(), H5P_DEFAULT);
}

void H5File::flush() {
  if (H5Fflush(id_, H5F_SCOPE_GLOBAL) < 0)
    fail(path_, "could not be written to the disk");
}

H5File::H5File(H5File&& o) noexcept : id_(o.id_), path_(std::move(o.path_)) { o.id_ = -1; }

H5File::~H5File() {
  if (id_ >= 0)
    H5Fclose(id_);
}

void H5File::group(const std::string& path) {
  if (exists(path))
    return;
  const hid_t lcpl = H5Pcreate(H5P_LINK_CREATE);
  H5Pset_create_intermediate_group(lcpl, 1);
  const hid_t g = H5Gcreate2(id_, path.c_str(), lcpl, H5P_DEFAULT, H5P_DEFAULT);
  H5Pclose(lcpl);
  if (g < 0)
    fail(path_, "cannot create group " + path);
  H5Gclose(g);
}

bool H5File::exists(const std::string& path) const {
  if (path == "/")
    return true;
  // Check each level so that a missing parent does not raise an error.
  size_t pos = 1;
  while (true) {
    const size_t next = path.find('/', pos);
    const std::string part = path.substr(0, next);
    if (H5Lexists(id_, part.c_str(), H5P_DEFAULT) <= 0)
      return false;
    if (next == std::string::npos)
      return true;
    pos = next + 1;
  }
}

void H5File::write(const std::string& p, const std::vector<double>& v, size_t c) {
  write_impl(id_, path_, p, v, c);
}
void H5File::write(const std::string& p, const std::vector<std::int32_t>& v, size_t c) {
  write_impl(id_, path_, p, v, c);
}
void H5File::write(const std::string& p, const std::vector<std::int8_t>& v, size_t c) {
  write_impl(id_, path_, p, v, c);
}
std::vector<double> H5File::read_f64(const std::string& p, size_t* c) const {
  return read_impl<double>(id_, path_, p, c);
}
std::vector<std::int32_t> H5File::read_i32(const std::string& p, size_t* c) const {
  return read_impl<std::int32_t>(id_, path_, p, c);
}
std::vector<std::int8_t> H5File::read_i8(const std::string& p, size_t* c) const {
  return read_impl<std::int8_t>(id_, path_, p, c);
}

void H5File::attr(const std::string& obj, const std::string& name, const std::string& value) {
  const hid_t o = open_obj(id_, path_, obj);
  const hid_t type = H5Tcopy(H5T_C_S1);
  H5Tset_size(type, value.size() + 1);
  H5Tset_strpad(type, H5T_STR_NULLTERM);
  const hid_t space = H5Screate(H5S_SCALAR);
  if (H5Aexists(o, name.c_str()) > 0)
    H5Adelete(o, name.c_str());
  const hid_t a = H5Acreate2(o, name.c_str(), type, space, H5P_DEFAULT, H5P_DEFAULT);
  const herr_t st = H5Awrite(a, type, value.c_str());
  H5Aclose(a);
  H5Sclose(space);
  H5Tclose(type);
  H5Oclose(o);
  if (st < 0)
    fail(path_, "cannot write attribute " + obj + "@" + name);
}

void H5File::attr(const std::string& obj, const std::string& name, double value) {
  const hid_t o = open_obj(id_, path_, obj);
  const hid_t space = H5Screate(H5S_SCALAR);
  if (H5Aexists(o, name.c_str()) > 0)
    H5Adelete(o, name.c_str());
  const hid_t a = H5Acreate2(o, name.c_str(), H5T_NATIVE_DOUBLE, space, H5P_DEFAULT, H5P_DEFAULT);
  const herr_t st = H5Awrite(a, H5T_NATIVE_DOUBLE, &value);
  H5Aclose(a);
  H5Sclose(space);
  H5Oclose(o);
  if (st < 0)
    fail(path_, "cannot write attribute " + obj + "@" + name);
}

bool H5File::has_attr(const std::string& obj, const std::string& name) const {
  if (!exists(obj))
    return false;
  const hid_t o = open_obj(id_, path_, obj);
  const bool r = H5Aexists(o, name.c_str()) > 0;
  H5Oclose(o);
  return r;
}

std::string H5File::attr_text(const std::string& obj, const std::string& name) const {
  if (!has_attr(obj, name))
    fail(path_, "missing attribute " + obj + "@" + name);
  const hid_t o = open_obj(id_, path_, obj);
  const hid_t a = H5Aopen(o, name.c_str(), H5P_DEFAULT);
  const hid_t ftype = H5Aget_type(a);
  std::string out;
  if (H5Tget_class(ftype) != H5T_STRING) {
    H5Tclose(ftype);
    H5Aclose(a);
    H5Oclose(o);
    fail(path_, "attribute " + obj + "@" + name + " is not text");
  }
  const size_t n = H5Tget_size(ftype);
  std::string buf(n + 1, '\0');
  const hid_t mtype = H5Tcopy(H5T_C_S1);
  H5Tset_size(mtype, n + 1);
  H5Aread(a, mtype, buf.data());
  H5Tclose(mtype);
  H5Tclose(ftype);
  H5Aclose(a);
  H5Oclose(o);
  out = buf.c_str();
  return out;
}

double H5File::attr_number(const std::string& obj, const std::string& name) const {
  if (!has_attr(obj, name))
    fail(path_, "missing attribute " + obj + "@" + name);
  const hid_t o = open_obj(id_, path_, obj);
  const hid_t a = H5Aopen(o, name.c_str(), H5P_DEFAULT);
  double v = 0;
  const herr_t st = H5Aread(a, H5T_NATIVE_DOUBLE, &v);
  H5Aclose(a);
  H5Oclose(o);
  if (st < 0)
    fail(path_, "attribute " + obj + "@" + name + " is not a number");
  return v;
}

namespace {
herr_t collect_name(hid_t, const char* name, const H5A_info_t*, void* data) {
  static_cast<std::vector<std::string>*>(data)->emplace_back(name);
  return 0;
}
herr_t collect_link(hid_t, const char* name, const H5L_info_t*, void* data) {
  static_cast<std::vector<std::string>*>(data)->emplace_back(name);
  return 0;
}
} // namespace

std::vector<std::string> H5File::attr_names(const std::string& obj) const {
  std::vector<std::string> names;
  const hid_t o = open_obj(id_, path_, obj);
  hsize_t idx = 0;
  H5Aiterate2(o, H5_INDEX_CRT_ORDER, H5_ITER_INC, &idx, collect_name, &names);
  if (names.empty()) {
    idx = 0;
    H5Aiterate2(o, H5_INDEX_NAME, H5_ITER_INC, &idx, collect_name, &names);
  }
  H5Oclose(o);
  return names;
}

std::vector<std::string> H5File::members(const std::string& group) const {
  std::vector<std::string> names;
  if (!exists(group))
    return names;
  const hid_t g = open_obj(id_, path_, group);
  hsize_t idx = 0;
  H5Literate(g, H5_INDEX_NAME, H5_ITER_INC, &idx, collect_link, &names);
  H5Oclose(g);
  return names;
}

} // namespace interlock
