#pragma once
// Internal: a float32 dataset mapped read-only from the library file (ReadOptions::heuristic_in_place).
// Errors: FormatError naming the file and the dataset. Thread safe (no shared state).

#include <memory>
#include <string>

#include "g2t/schema/library.hpp"
#include "h5_reader.hpp"

namespace g2t::schema::detail {

/// Maps the values of `d` (opened by `r`, float32) when they lie in the file as plain bytes: contiguous
/// storage, no filters, no external file, little-endian IEEE float32 on a little-endian host, inside the
/// file opened by HDF5's default (sec2) driver. Returns null when the dataset is stored otherwise, the file
/// is opened another way (an in-memory image) or the system refuses the mapping (the caller then reads
/// it); throws FormatError when the dataset claims bytes beyond the end of the file.
std::shared_ptr<const MappedFloats> mapFloats(const h5::Reader& r, const h5::Data& d);

}  // namespace g2t::schema::detail
