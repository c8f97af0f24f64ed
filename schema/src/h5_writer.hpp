#pragma once
// Internal: deterministic creation of HDF5 groups, attributes and datasets, each documented with `units`
// and `description` (a scalar attribute `x` is documented by sibling attributes `x.units`, `x.description`).
// Object timestamps are off everywhere; nothing depends on time, memory addresses or iteration order.

#include <string>
#include <vector>

#include "h5_handles.hpp"

namespace g2t::schema::h5 {

/// An open object and its path inside the file (for messages).
struct Node {
  hid_t id;
  std::string path;
};

class Writer {
 public:
  /// `file` is only used in messages. deflate_level 0 stores big datasets contiguous.
  Writer(std::string file, int deflate_level);

  [[noreturn]] void fail(const std::string& object, const std::string& what) const;
  hid_t check(hid_t id, const std::string& object, const char* what) const;
  void check(herr_t r, const std::string& object, const char* what) const;

  /// File creation property list with timestamps off (applies to the root group).
  Plist fileCreationPlist() const;

  Group group(const Node& parent, const std::string& name, const std::string& description) const;

  /// Scalar numeric attribute with its `.units` and `.description` siblings.
  template <typename T>
  void attr(const Node& obj, const std::string& name, T value, const std::string& units,
            const std::string& description) const {
    writeAttr(obj, name, TypeOf<T>::file(), TypeOf<T>::mem(), &value);
    documentAttr(obj, name, units, description);
  }
  /// Fixed-length UTF-8 string attribute (null-padded) with `.units` = "1" and `.description`.
  void attrText(const Node& obj, const std::string& name, const std::string& value,
                const std::string& description) const;
  /// A plain string attribute without siblings (used for `units`, `description` and the like).
  void rawText(const Node& obj, const std::string& name, const std::string& value) const;

  /// N-d dataset of `dims` from row-major `data` of the given memory type. `big` datasets are chunked and
  /// compressed (shuffle + deflate) when the writer's deflate level is > 0 and the dataset is not empty.
  Dataset dataset(const Node& g, const std::string& name, const void* data, const std::vector<hsize_t>& dims,
                  hid_t file_type, hid_t mem_type, const std::string& units, const std::string& description,
                  bool big = false) const;
  template <typename T>
  Dataset dataset(const Node& g, const std::string& name, const std::vector<T>& data,
                  const std::vector<hsize_t>& dims, const std::string& units, const std::string& description,
                  bool big = false) const {
    return dataset(g, name, data.data(), dims, TypeOf<T>::file(), TypeOf<T>::mem(), units, description, big);
  }
  /// Scalar fixed-length string dataset (for texts that may exceed the 64 KiB attribute limit).
  void textDataset(const Node& g, const std::string& name, const std::string& value,
                   const std::string& description) const;

 private:
  void writeAttr(const Node& obj, const std::string& name, hid_t file_type, hid_t mem_type, const void* v) const;
  void documentAttr(const Node& obj, const std::string& name, const std::string& units,
                    const std::string& description) const;
  Datatype textType(std::size_t length, const std::string& object) const;

  std::string file_;
  int deflate_level_;
};

}  // namespace g2t::schema::h5
