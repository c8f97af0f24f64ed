#pragma once
// Test helpers: damage a valid library file with raw HDF5 C calls (no g2t code), to test that the reader
// rejects what a buggy writer or a foreign tool could produce. Every helper aborts the test on HDF5 errors.
// Helpers that edit a sealed library reseal it (tests/support/reseal.hpp), so the edit reaches the checks
// behind the seal.

#include <hdf5.h>

#include <string>
#include <vector>

namespace g2t::schema::test {

/// Overwrites element `index` (row-major flat index) of dataset `dset` with `value` given
/// in the dataset's own file type (int8, int32, uint64, float64 ... little-endian, as written).
void overwriteElement(const std::string& file, const std::string& dset, hsize_t index, const void* value);
template <typename T>
void overwrite(const std::string& file, const std::string& dset, hsize_t index, T value) {
  overwriteElement(file, dset, index, &value);
}

/// Replaces root attribute `name` by a scalar int32 attribute.
void setRootInt(const std::string& file, const std::string& name, int value);
/// Replaces root attribute `name` by a fixed-length string attribute.
void setRootText(const std::string& file, const std::string& name, const std::string& value);
/// Deletes the link `path` (dataset, group or attribute-free object).
void deleteLink(const std::string& file, const std::string& path);
/// Replaces dataset `path` by one of file type `type`, shape `dims`, filled with zeros.
void replaceDataset(const std::string& file, const std::string& path, hid_t type, const std::vector<hsize_t>& dims);
/// Replaces attribute `attr` of object `obj` by a scalar float64.
void setDoubleAttr(const std::string& file, const std::string& obj, const std::string& attr, double value);
/// Deletes attribute `attr` of object `obj` (throws if it does not exist).
void deleteAttr(const std::string& file, const std::string& obj, const std::string& attr);
/// A valid HDF5 file that is not a library: one dataset /data, optionally a root string attribute format;
/// with `seal`, behind a valid library seal (as a library's bytes would be). In HDF5's 1.8 format
/// (superblock 2, checksummed metadata, as libraries are written), or with `old_format` in its earliest
/// format (superblock 0, unchecksummed object headers: libraries written before 2026-12-22).
void writeForeignHdf5(const std::string& file, const std::string& format_attr = "", bool seal = false,
                      bool old_format = false);

}  // namespace g2t::schema::test
