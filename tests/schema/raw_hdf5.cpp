// Test helpers: see raw_hdf5.hpp. Plain HDF5 C calls; failures are gtest fatal failures via throw.
#include "raw_hdf5.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <iterator>
#include <stdexcept>

#include "reseal.hpp"

namespace g2t::schema::test {
namespace {

hid_t ok(hid_t id, const char* what) {
  if (id < 0) throw std::runtime_error(std::string("raw HDF5 helper failed: ") + what);
  return id;
}

bool sealed(const std::string& f) {
  std::ifstream in(f, std::ios::binary);
  std::string head(16, '\0');
  in.read(head.data(), static_cast<std::streamsize>(head.size()));
  return head == "g2t-library-seal";
}

/// Opened for writing; on close a sealed library is resealed, so the edit reaches the checks behind the seal.
struct RwFile {
  explicit RwFile(const std::string& f)
      : path(f), was_sealed(sealed(f)), id(ok(H5Fopen(f.c_str(), H5F_ACC_RDWR, H5P_DEFAULT), "H5Fopen")) {}
  ~RwFile() noexcept(false) {
    H5Fclose(id);
    if (was_sealed) g2t::test::resealLibrary(path);
  }
  std::string path;
  bool was_sealed;
  hid_t id;
};

}  // namespace

void overwriteElement(const std::string& file, const std::string& dset, hsize_t index, const void* value) {
  RwFile f(file);
  const hid_t d = ok(H5Dopen2(f.id, dset.c_str(), H5P_DEFAULT), "H5Dopen2");
  const hid_t type = ok(H5Dget_type(d), "H5Dget_type");
  const hid_t space = ok(H5Dget_space(d), "H5Dget_space");
  const int rank = H5Sget_simple_extent_ndims(space);
  std::vector<hsize_t> dims(static_cast<std::size_t>(rank)), start(dims.size()), count(dims.size(), 1);
  H5Sget_simple_extent_dims(space, dims.data(), nullptr);
  for (int k = rank - 1; k >= 0; --k) {  // unravel the row-major flat index
    start[k] = index % dims[k];
    index /= dims[k];
  }
  ok(H5Sselect_hyperslab(space, H5S_SELECT_SET, start.data(), nullptr, count.data(), nullptr), "select");
  const hsize_t one = 1;
  const hid_t mem = ok(H5Screate_simple(1, &one, nullptr), "H5Screate_simple");
  ok(H5Dwrite(d, type, mem, space, H5P_DEFAULT, value), "H5Dwrite");
  H5Sclose(mem);
  H5Sclose(space);
  H5Tclose(type);
  H5Dclose(d);
}

void setRootInt(const std::string& file, const std::string& name, int value) {
  RwFile f(file);
  if (H5Aexists(f.id, name.c_str()) > 0) ok(H5Adelete(f.id, name.c_str()), "H5Adelete");
  const hid_t s = ok(H5Screate(H5S_SCALAR), "H5Screate");
  const hid_t a = ok(H5Acreate2(f.id, name.c_str(), H5T_STD_I32LE, s, H5P_DEFAULT, H5P_DEFAULT), "H5Acreate2");
  ok(H5Awrite(a, H5T_NATIVE_INT, &value), "H5Awrite");
  H5Aclose(a);
  H5Sclose(s);
}

void setRootText(const std::string& file, const std::string& name, const std::string& value) {
  RwFile f(file);
  if (H5Aexists(f.id, name.c_str()) > 0) ok(H5Adelete(f.id, name.c_str()), "H5Adelete");
  const hid_t t = ok(H5Tcopy(H5T_C_S1), "H5Tcopy");
  H5Tset_size(t, value.size());
  const hid_t s = ok(H5Screate(H5S_SCALAR), "H5Screate");
  const hid_t a = ok(H5Acreate2(f.id, name.c_str(), t, s, H5P_DEFAULT, H5P_DEFAULT), "H5Acreate2");
  ok(H5Awrite(a, t, value.data()), "H5Awrite");
  H5Aclose(a);
  H5Sclose(s);
  H5Tclose(t);
}

void deleteLink(const std::string& file, const std::string& path) {
  RwFile f(file);
  ok(H5Ldelete(f.id, path.c_str(), H5P_DEFAULT), "H5Ldelete");
}

void replaceDataset(const std::string& file, const std::string& path, hid_t type, const std::vector<hsize_t>& dims) {
  RwFile f(file);
  ok(H5Ldelete(f.id, path.c_str(), H5P_DEFAULT), "H5Ldelete");
  const hid_t s = ok(H5Screate_simple(static_cast<int>(dims.size()), dims.data(), nullptr), "H5Screate_simple");
  const hid_t d = ok(H5Dcreate2(f.id, path.c_str(), type, s, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), "H5Dcreate2");
  hsize_t n = 1;
  for (hsize_t x : dims) n *= x;
  std::vector<char> zeros(n * H5Tget_size(type) + 1, 0);
  if (n > 0) ok(H5Dwrite(d, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, zeros.data()), "H5Dwrite");
  H5Dclose(d);
  H5Sclose(s);
}

void setDoubleAttr(const std::string& file, const std::string& obj, const std::string& attr, double value) {
  RwFile f(file);
  const hid_t o = ok(H5Oopen(f.id, obj.c_str(), H5P_DEFAULT), "H5Oopen");
  if (H5Aexists(o, attr.c_str()) > 0) ok(H5Adelete(o, attr.c_str()), "H5Adelete");
  const hid_t s = ok(H5Screate(H5S_SCALAR), "H5Screate");
  const hid_t a = ok(H5Acreate2(o, attr.c_str(), H5T_IEEE_F64LE, s, H5P_DEFAULT, H5P_DEFAULT), "H5Acreate2");
  ok(H5Awrite(a, H5T_NATIVE_DOUBLE, &value), "H5Awrite");
  H5Aclose(a);
  H5Sclose(s);
  H5Oclose(o);
}

void deleteAttr(const std::string& file, const std::string& obj, const std::string& attr) {
  RwFile f(file);
  const hid_t o = ok(H5Oopen(f.id, obj.c_str(), H5P_DEFAULT), "H5Oopen");
  ok(H5Adelete(o, attr.c_str()), "H5Adelete");
  H5Oclose(o);
}

void writeForeignHdf5(const std::string& file, const std::string& format_attr, bool seal, bool old_format) {
  const hid_t fapl = ok(H5Pcreate(H5P_FILE_ACCESS), "H5Pcreate");
  if (!old_format) ok(H5Pset_libver_bounds(fapl, H5F_LIBVER_V18, H5F_LIBVER_V18), "H5Pset_libver_bounds");
  const hid_t f = ok(H5Fcreate(file.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, fapl), "H5Fcreate");
  H5Pclose(fapl);
  const hsize_t n = 10;
  const hid_t s = ok(H5Screate_simple(1, &n, nullptr), "H5Screate_simple");
  const hid_t d = ok(H5Dcreate2(f, "data", H5T_IEEE_F64LE, s, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), "H5Dcreate2");
  const double v[10] = {1, 2, 3, 4, 5, 6, 7, 8, 9, 10};
  ok(H5Dwrite(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, v), "H5Dwrite");
  H5Dclose(d);
  H5Sclose(s);
  H5Fclose(f);
  if (!format_attr.empty()) setRootText(file, "format", format_attr);
  if (!seal) return;
  std::string bytes(512, '\0');  // HDF5 finds its superblock after the 512-byte user block
  {
    std::ifstream in(file, std::ios::binary);
    bytes.append(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  }
  std::ofstream(file, std::ios::binary | std::ios::trunc).write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  g2t::test::resealLibrary(file);
}

}  // namespace g2t::schema::test
