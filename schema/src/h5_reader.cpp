// Internal: see h5_reader.hpp.
#include "h5_reader.hpp"

#include <sys/mman.h>

#include <cstdint>

#include <algorithm>
#include <functional>
#include <sstream>

#include "g2t/schema/format_error.hpp"

namespace g2t::schema::h5 {

void adviseHugePages(void* p, std::size_t bytes) {
#if defined(__linux__) && defined(MADV_HUGEPAGE)
  constexpr std::uintptr_t kHuge = std::uintptr_t{2} << 20;
  const auto begin = (reinterpret_cast<std::uintptr_t>(p) + kHuge - 1) & ~(kHuge - 1);
  const auto end = (reinterpret_cast<std::uintptr_t>(p) + bytes) & ~(kHuge - 1);
  if (end > begin) (void)::madvise(reinterpret_cast<void*>(begin), end - begin, MADV_HUGEPAGE);
#else
  (void)p;
  (void)bytes;
#endif
}

namespace {

// Deflate cannot expand data by more than ~1032x; 1100x bounds a valid compressed dataset's size.
constexpr hsize_t kMaxDeflateRatio = 1100;
constexpr hsize_t kMaxElements = hsize_t{1} << 40;

std::string describeType(hid_t t) {
  std::ostringstream os;
  const std::size_t bits = H5Tget_size(t) * 8;
  switch (H5Tget_class(t)) {
    case H5T_INTEGER: os << (H5Tget_sign(t) == H5T_SGN_NONE ? "uint" : "int") << bits; break;
    case H5T_FLOAT: os << "float" << bits; break;
    case H5T_STRING: os << "string"; break;
    case H5T_ENUM: os << "enum of " << bits << " bits"; break;
    case H5T_COMPOUND: os << "compound"; break;
    default: os << "type class " << static_cast<int>(H5Tget_class(t)); break;
  }
  return os.str();
}

// A string held by an attribute or scalar dataset of string type `t` (fixed or variable length).
std::string readString(hid_t t, const std::string& path, const std::function<herr_t(hid_t, void*)>& readfn,
                       const Reader& r) {
  if (H5Tget_class(t) != H5T_STRING) r.fail(path, "is " + describeType(t) + ", expected a string");
  if (H5Tis_variable_str(t) > 0) {
    Datatype mem(H5Tcopy(H5T_C_S1));
    if (!mem.valid() || H5Tset_size(mem.get(), H5T_VARIABLE) < 0) r.fail(path, "cannot create a string type");
    char* p = nullptr;
    if (readfn(mem.get(), &p) < 0) r.fail(path, "cannot read string");
    std::string s = p ? p : "";
    H5free_memory(p);
    return s;
  }
  const std::size_t n = H5Tget_size(t);
  if (n == 0 || n > (std::size_t{1} << 31)) r.fail(path, "string of implausible size " + std::to_string(n));
  Datatype mem(H5Tcopy(t));
  if (!mem.valid()) r.fail(path, "cannot copy string type");
  std::string s(n, '\0');
  if (readfn(mem.get(), s.data()) < 0) r.fail(path, "cannot read string");
  if (H5Tget_strpad(t) == H5T_STR_NULLTERM) {
    s.resize(s.find('\0') == std::string::npos ? s.size() : s.find('\0'));
  } else {
    const char pad = H5Tget_strpad(t) == H5T_STR_SPACEPAD ? ' ' : '\0';
    while (!s.empty() && s.back() == pad) s.pop_back();
  }
  return s;
}

}  // namespace

std::string child(const std::string& parent, const std::string& name) {
  return parent == "/" ? "/" + name : parent + "/" + name;
}

Reader::Reader(std::string file, hsize_t file_size) : file_(std::move(file)), file_size_(file_size) {}

void Reader::fail(const std::string& object, const std::string& problem) const {
  const std::string detail = lastError();
  throw FormatError(file_, object, detail.empty() ? problem : problem + " (HDF5: " + detail + ")");
}

bool Reader::has(const Node& parent, const std::string& name) const {
  const htri_t r = H5Lexists(parent.id, name.c_str(), H5P_DEFAULT);
  if (r < 0) fail(child(parent.path, name), "cannot look up link");
  return r > 0;
}

Group Reader::group(const Node& parent, const std::string& name) const {
  const std::string path = child(parent.path, name);
  if (!has(parent, name)) fail(path, "missing group");
  H5O_info_t info;
  if (H5Oget_info_by_name2(parent.id, name.c_str(), &info, H5O_INFO_BASIC, H5P_DEFAULT) < 0) {
    fail(path, "cannot inspect object");
  }
  if (info.type != H5O_TYPE_GROUP) fail(path, "is not a group");
  Group g(H5Gopen2(parent.id, name.c_str(), H5P_DEFAULT));
  if (!g.valid()) fail(path, "cannot open group");
  return g;
}

bool Reader::hasAttr(const Node& obj, const std::string& name) const {
  const htri_t r = H5Aexists(obj.id, name.c_str());
  if (r < 0) fail(obj.path + "@" + name, "cannot look up attribute");
  return r > 0;
}

void Reader::checkType(hid_t type, const std::string& path, const Expect& e) const {
  const H5T_class_t cls = H5Tget_class(type);
  const std::string found = describeType(type);
  if (e.members != nullptr) {  // an int8 enum with exactly these members
    if (cls != H5T_ENUM || H5Tget_size(type) != 1) fail(path, "has type " + found + ", expected an int8 enum");
    const int n = H5Tget_nmembers(type);
    if (n != static_cast<int>(e.members->size())) {
      fail(path, "enum has " + std::to_string(n) + " members, expected " + std::to_string(e.members->size()));
    }
    for (const auto& [name, value] : *e.members) {
      int8_t v = 0;
      if (H5Tenum_valueof(type, name, &v) < 0 || v != value) {
        lastError();
        fail(path, std::string("enum member '") + name + "' missing or not " + std::to_string(value));
      }
    }
    return;
  }
  bool ok = cls == e.cls && H5Tget_size(type) == e.size;
  if (ok && cls == H5T_INTEGER) ok = H5Tget_sign(type) == e.sign;
  if (!ok) fail(path, "has type " + found + ", expected " + e.name);
}

void Reader::readAttr(const Node& obj, const std::string& name, const Expect& e, hid_t mem, void* out) const {
  const std::string path = obj.path + "@" + name;
  if (!hasAttr(obj, name)) fail(path, "missing attribute");
  Attribute a(H5Aopen(obj.id, name.c_str(), H5P_DEFAULT));
  if (!a.valid()) fail(path, "cannot open attribute");
  Dataspace s(H5Aget_space(a.get()));
  if (!s.valid() || H5Sget_simple_extent_npoints(s.get()) != 1) fail(path, "is not a single value");
  Datatype t(H5Aget_type(a.get()));
  if (!t.valid()) fail(path, "cannot get type");
  checkType(t.get(), path, e);
  if (H5Aread(a.get(), mem, out) < 0) fail(path, "cannot read attribute");
}

std::string Reader::text(const Node& obj, const std::string& name) const {
  const std::string path = obj.path + "@" + name;
  if (!hasAttr(obj, name)) fail(path, "missing attribute");
  Attribute a(H5Aopen(obj.id, name.c_str(), H5P_DEFAULT));
  if (!a.valid()) fail(path, "cannot open attribute");
  Dataspace s(H5Aget_space(a.get()));
  if (!s.valid() || H5Sget_simple_extent_npoints(s.get()) != 1) fail(path, "is not a single string");
  Datatype t(H5Aget_type(a.get()));
  if (!t.valid()) fail(path, "cannot get type");
  return readString(t.get(), path, [&](hid_t m, void* buf) { return H5Aread(a.get(), m, buf); }, *this);
}

std::string Reader::textDataset(const Node& g, const std::string& name) const {
  const std::string path = child(g.path, name);
  if (!has(g, name)) fail(path, "missing dataset");
  Dataset d(H5Dopen2(g.id, name.c_str(), H5P_DEFAULT));
  if (!d.valid()) fail(path, "cannot open dataset");
  Dataspace s(H5Dget_space(d.get()));
  if (!s.valid() || H5Sget_simple_extent_npoints(s.get()) != 1) fail(path, "is not a single string");
  Datatype t(H5Dget_type(d.get()));
  if (!t.valid()) fail(path, "cannot get type");
  return readString(t.get(), path,
                    [&](hid_t m, void* buf) { return H5Dread(d.get(), m, H5S_ALL, H5S_ALL, H5P_DEFAULT, buf); },
                    *this);
}

Data Reader::open(const Node& g, const std::string& name, int rank, const Expect& e) const {
  Data d;
  d.path = child(g.path, name);
  if (!has(g, name)) fail(d.path, "missing dataset");
  H5O_info_t info;
  if (H5Oget_info_by_name2(g.id, name.c_str(), &info, H5O_INFO_BASIC, H5P_DEFAULT) < 0) {
    fail(d.path, "cannot inspect object");
  }
  if (info.type != H5O_TYPE_DATASET) fail(d.path, "is not a dataset");
  d.ds = Dataset(H5Dopen2(g.id, name.c_str(), H5P_DEFAULT));
  if (!d.ds.valid()) fail(d.path, "cannot open dataset");
  Dataspace s(H5Dget_space(d.ds.get()));
  if (!s.valid()) fail(d.path, "cannot get dataspace");
  if (H5Sget_simple_extent_type(s.get()) != H5S_SIMPLE) fail(d.path, "is not an array (scalar or null dataspace)");
  const int r = H5Sget_simple_extent_ndims(s.get());
  if (r != rank) fail(d.path, "has rank " + std::to_string(r) + ", expected " + std::to_string(rank));
  d.dims.assign(static_cast<std::size_t>(rank), 0);
  if (H5Sget_simple_extent_dims(s.get(), d.dims.data(), nullptr) < 0) fail(d.path, "cannot get dimensions");
  d.count = 1;
  for (hsize_t n : d.dims) {
    if (n > kMaxElements || (n > 0 && d.count > kMaxElements / n)) fail(d.path, "has implausible dimensions");
    d.count *= n;
  }
  Datatype t(H5Dget_type(d.ds.get()));
  if (!t.valid()) fail(d.path, "cannot get type");
  checkType(t.get(), d.path, e);
  Plist dcpl(H5Dget_create_plist(d.ds.get()));
  if (!dcpl.valid()) fail(d.path, "cannot get creation properties");
  // Refuse before allocating: uncompressed data must fit in the file, compressed data in its stored
  // chunks times the largest ratio deflate can reach.
  const bool filtered = H5Pget_nfilters(dcpl.get()) > 0;
  const hsize_t bytes = d.count * e.size;
  const hsize_t stored = filtered ? std::min<hsize_t>(H5Dget_storage_size(d.ds.get()), file_size_) : file_size_;
  if (bytes > (filtered ? stored * kMaxDeflateRatio : file_size_)) {
    fail(d.path, "claims " + std::to_string(d.count) + " elements (" + std::to_string(bytes) + " bytes), more than " +
                     (filtered ? std::to_string(stored) + " stored compressed bytes" : "a file of " +
                     std::to_string(file_size_) + " bytes") + " can hold");
  }
  return d;
}

void Reader::read(const Data& d, hid_t mem, void* out) const {
  if (d.count == 0) return;
  if (H5Dread(d.ds.get(), mem, H5S_ALL, H5S_ALL, H5P_DEFAULT, out) < 0) fail(d.path, "cannot read dataset");
}

void Reader::readRows(const Data& d, hsize_t first, hsize_t count, hid_t mem, void* out) const {
  if (count == 0) return;
  if (d.dims.empty() || d.dims.size() > 2 || first + count > d.dims[0]) fail(d.path, "row range outside the dataset");
  Dataspace file_space(H5Dget_space(d.ds.get()));
  if (!file_space.valid()) fail(d.path, "cannot get dataspace");
  hsize_t start[2] = {first, 0}, extent[2] = {count, d.dims.size() == 2 ? d.dims[1] : 1};
  const int rank = static_cast<int>(d.dims.size());
  if (H5Sselect_hyperslab(file_space.get(), H5S_SELECT_SET, start, nullptr, extent, nullptr) < 0) {
    fail(d.path, "cannot select rows");
  }
  Dataspace mem_space(H5Screate_simple(rank, extent, nullptr));
  if (!mem_space.valid()) fail(d.path, "cannot create a memory dataspace");
  if (H5Dread(d.ds.get(), mem, mem_space.get(), file_space.get(), H5P_DEFAULT, out) < 0) fail(d.path, "cannot read dataset");
}

void Reader::requireDims(const Data& d, const std::vector<hsize_t>& want, const std::string& why) const {
  if (d.dims == want) return;
  auto show = [](const std::vector<hsize_t>& v) {
    std::string s = "[";
    for (std::size_t i = 0; i < v.size(); ++i) s += (i ? " x " : "") + std::to_string(v[i]);
    return s + "]";
  };
  fail(d.path, "has shape " + show(d.dims) + ", expected " + show(want) + " (" + why + ")");
}

}  // namespace g2t::schema::h5
