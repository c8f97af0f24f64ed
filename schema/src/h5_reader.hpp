#pragma once
// Internal: checked access to an HDF5 file. Every accessor verifies presence, kind (group, dataset,
// attribute), rank, element type and plausible size before reading, and throws FormatError naming the
// file, the object path and the problem.

#include <cstdint>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "h5_handles.hpp"
#include "h5_writer.hpp"  // Node

namespace g2t::schema::h5 {

/// Asks the kernel to back [p, p + bytes) with transparent huge pages where it may (Linux madvise; a
/// no-op elsewhere or when THP is off). Called on freshly reserved, untouched memory before it is filled:
/// a 20 MB table then costs ~10 page faults instead of ~5000 (lattice-plan's start-up CPU 383 -> 233 ms
/// with glibc's equivalent tunable). Advice only: failures are ignored.
void adviseHugePages(void* p, std::size_t bytes);

/// `v` resized to `n` value-initialised elements, its memory advised for huge pages first when large.
template <typename T> void resizeLarge(std::vector<T>& v, std::size_t n) {
  if (n * sizeof(T) >= (std::size_t{4} << 20) && v.capacity() < n) {
    v.clear();
    v.shrink_to_fit();
    v.reserve(n);
    adviseHugePages(v.data(), n * sizeof(T));
  }
  v.resize(n);
}

/// An open dataset with its path and extent.
struct Data {
  Dataset ds;
  std::string path;
  std::vector<hsize_t> dims;
  hsize_t count = 0;  ///< number of elements
};

/// The element type a dataset or attribute must have.
struct Expect {
  H5T_class_t cls;
  std::size_t size;
  H5T_sign_t sign;   ///< integers only
  const char* name;  ///< for messages, e.g. "int32"
  const std::vector<std::pair<const char*, int8_t>>* members = nullptr;  ///< enums only
  template <typename T> static Expect of() {
    if constexpr (std::is_floating_point_v<T>) {
      return {H5T_FLOAT, sizeof(T), H5T_SGN_ERROR, TypeOf<T>::name()};
    } else {
      return {H5T_INTEGER, sizeof(T), std::is_signed_v<T> ? H5T_SGN_2 : H5T_SGN_NONE, TypeOf<T>::name()};
    }
  }
};

class Reader {
 public:
  Reader(std::string file, hsize_t file_size);

  [[noreturn]] void fail(const std::string& object, const std::string& problem) const;
  const std::string& file() const { return file_; }

  bool has(const Node& parent, const std::string& name) const;
  Group group(const Node& parent, const std::string& name) const;
  bool hasAttr(const Node& obj, const std::string& name) const;

  template <typename T> T attr(const Node& obj, const std::string& name) const {
    T v{};
    readAttr(obj, name, Expect::of<T>(), TypeOf<T>::mem(), &v);
    return v;
  }
  std::string text(const Node& obj, const std::string& name) const;       ///< string attribute
  std::string textDataset(const Node& g, const std::string& name) const;  ///< scalar string dataset

  /// Opens dataset `name` of `rank` with element type `e`; checks the size is plausible for the file.
  Data open(const Node& g, const std::string& name, int rank, const Expect& e) const;
  template <typename T> Data open(const Node& g, const std::string& name, int rank) const {
    return open(g, name, rank, Expect::of<T>());
  }
  /// Reads all of `d` converted to memory type `mem` into `out` (count elements of `elem_size` bytes).
  void read(const Data& d, hid_t mem, void* out) const;
  /// Rows [first, first + count) of a rank-1 or rank-2 dataset (all columns), row-major into `out`.
  void readRows(const Data& d, hsize_t first, hsize_t count, hid_t mem, void* out) const;
  template <typename T> std::vector<T> read(const Data& d) const {
    std::vector<T> v;
    resizeLarge(v, static_cast<std::size_t>(d.count));
    read(d, TypeOf<T>::mem(), v.data());
    return v;
  }
  /// Requires d.dims == want (use for every shape that follows from other objects).
  void requireDims(const Data& d, const std::vector<hsize_t>& want, const std::string& why) const;

 private:
  void checkType(hid_t type, const std::string& path, const Expect& e) const;
  void readAttr(const Node& obj, const std::string& name, const Expect& e, hid_t mem, void* out) const;

  std::string file_;
  hsize_t file_size_;
};

std::string child(const std::string& parent, const std::string& name);

}  // namespace g2t::schema::h5
