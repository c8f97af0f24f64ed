// Internal: see h5_writer.hpp.
#include "h5_writer.hpp"

#include <algorithm>
#include <utility>

#include "g2t/schema/format_error.hpp"

namespace g2t::schema::h5 {
namespace {

// 32 KiB of float64 per chunk: one primitive read on demand (Library::samples_on_demand) inflates a few
// chunks, not 512 KiB ones; whole-dataset reads pay ~1 us more per chunk.
constexpr hsize_t kChunkElements = hsize_t{1} << 12;

std::string child(const Node& parent, const std::string& name) {
  return parent.path == "/" ? "/" + name : parent.path + "/" + name;
}

}  // namespace

Writer::Writer(std::string file, int deflate_level) : file_(std::move(file)), deflate_level_(deflate_level) {}

void Writer::fail(const std::string& object, const std::string& what) const {
  const std::string detail = lastError();
  throw FormatError(file_, object, detail.empty() ? what : what + " (HDF5: " + detail + ")");
}

hid_t Writer::check(hid_t id, const std::string& object, const char* what) const {
  if (id < 0) fail(object, what);
  return id;
}

void Writer::check(herr_t r, const std::string& object, const char* what) const {
  if (r < 0) fail(object, what);
}

Plist Writer::fileCreationPlist() const {
  Plist p(check(H5Pcreate(H5P_FILE_CREATE), "/", "cannot create a file creation property list"));
  check(H5Pset_obj_track_times(p.get(), false), "/", "cannot disable timestamps");
  return p;
}

Group Writer::group(const Node& parent, const std::string& name, const std::string& description) const {
  const std::string path = child(parent, name);
  Plist gcpl(check(H5Pcreate(H5P_GROUP_CREATE), path, "cannot create a group property list"));
  check(H5Pset_obj_track_times(gcpl.get(), false), path, "cannot disable timestamps");
  Group g(check(H5Gcreate2(parent.id, name.c_str(), H5P_DEFAULT, gcpl.get(), H5P_DEFAULT), path,
                "cannot create group"));
  rawText({g.get(), path}, "description", description);
  return g;
}

Datatype Writer::textType(std::size_t length, const std::string& object) const {
  Datatype t(check(H5Tcopy(H5T_C_S1), object, "cannot create a string type"));
  check(H5Tset_size(t.get(), std::max<std::size_t>(length, 1)), object, "cannot size a string type");
  check(H5Tset_strpad(t.get(), H5T_STR_NULLPAD), object, "cannot set string padding");
  check(H5Tset_cset(t.get(), H5T_CSET_UTF8), object, "cannot set string character set");
  return t;
}

void Writer::rawText(const Node& obj, const std::string& name, const std::string& value) const {
  const std::string where = obj.path + "@" + name;
  Datatype t = textType(value.size(), where);
  Dataspace s(check(H5Screate(H5S_SCALAR), where, "cannot create a scalar dataspace"));
  Attribute a(check(H5Acreate2(obj.id, name.c_str(), t.get(), s.get(), H5P_DEFAULT, H5P_DEFAULT), where,
                    "cannot create attribute"));
  std::string padded = value;
  if (padded.empty()) padded.push_back('\0');
  check(H5Awrite(a.get(), t.get(), padded.data()), where, "cannot write attribute");
  check(a.close(), where, "cannot close attribute");
}

void Writer::writeAttr(const Node& obj, const std::string& name, hid_t file_type, hid_t mem_type,
                       const void* v) const {
  const std::string where = obj.path + "@" + name;
  Dataspace s(check(H5Screate(H5S_SCALAR), where, "cannot create a scalar dataspace"));
  Attribute a(check(H5Acreate2(obj.id, name.c_str(), file_type, s.get(), H5P_DEFAULT, H5P_DEFAULT), where,
                    "cannot create attribute"));
  check(H5Awrite(a.get(), mem_type, v), where, "cannot write attribute");
  check(a.close(), where, "cannot close attribute");
}

void Writer::documentAttr(const Node& obj, const std::string& name, const std::string& units,
                          const std::string& description) const {
  rawText(obj, name + ".units", units);
  rawText(obj, name + ".description", description);
}

void Writer::attrText(const Node& obj, const std::string& name, const std::string& value,
                      const std::string& description) const {
  rawText(obj, name, value);
  documentAttr(obj, name, "1", description);
}

Dataset Writer::dataset(const Node& g, const std::string& name, const void* data, const std::vector<hsize_t>& dims,
                        hid_t file_type, hid_t mem_type, const std::string& units, const std::string& description,
                        bool big) const {
  const std::string path = child(g, name);
  Dataspace s(check(H5Screate_simple(static_cast<int>(dims.size()), dims.data(), nullptr), path,
                    "cannot create dataspace"));
  Plist dcpl(check(H5Pcreate(H5P_DATASET_CREATE), path, "cannot create a dataset property list"));
  check(H5Pset_obj_track_times(dcpl.get(), false), path, "cannot disable timestamps");
  hsize_t n = 1;
  for (hsize_t d : dims) n *= d;
  if (big && deflate_level_ > 0 && n > 0) {
    std::vector<hsize_t> chunk(dims.size());
    for (std::size_t i = 0; i < dims.size(); ++i) {
      hsize_t rest = 1;
      for (std::size_t j = i + 1; j < dims.size(); ++j) rest *= dims[j];
      chunk[i] = std::clamp<hsize_t>(kChunkElements / rest, 1, dims[i]);
    }
    check(H5Pset_chunk(dcpl.get(), static_cast<int>(chunk.size()), chunk.data()), path, "cannot set chunking");
    check(H5Pset_shuffle(dcpl.get()), path, "cannot set the shuffle filter");
    check(H5Pset_deflate(dcpl.get(), static_cast<unsigned>(deflate_level_)), path, "cannot set deflate");
  }
  Dataset d(check(H5Dcreate2(g.id, name.c_str(), file_type, s.get(), H5P_DEFAULT, dcpl.get(), H5P_DEFAULT), path,
                  "cannot create dataset"));
  if (n > 0) check(H5Dwrite(d.get(), mem_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data), path, "cannot write dataset");
  rawText({d.get(), path}, "units", units);
  rawText({d.get(), path}, "description", description);
  return d;
}

void Writer::textDataset(const Node& g, const std::string& name, const std::string& value,
                         const std::string& description) const {
  const std::string path = child(g, name);
  Datatype t = textType(value.size(), path);
  Dataspace s(check(H5Screate(H5S_SCALAR), path, "cannot create a scalar dataspace"));
  Plist dcpl(check(H5Pcreate(H5P_DATASET_CREATE), path, "cannot create a dataset property list"));
  check(H5Pset_obj_track_times(dcpl.get(), false), path, "cannot disable timestamps");
  Dataset d(check(H5Dcreate2(g.id, name.c_str(), t.get(), s.get(), H5P_DEFAULT, dcpl.get(), H5P_DEFAULT), path,
                  "cannot create dataset"));
  std::string padded = value;
  if (padded.empty()) padded.push_back('\0');
  check(H5Dwrite(d.get(), t.get(), H5S_ALL, H5S_ALL, H5P_DEFAULT, padded.data()), path, "cannot write dataset");
  rawText({d.get(), path}, "units", "1");
  rawText({d.get(), path}, "description", description);
  check(d.close(), path, "cannot close dataset");
}

}  // namespace g2t::schema::h5
