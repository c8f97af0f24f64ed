#pragma once
// Internal: the optional /footprints group (schema/README.md): write, read, consistency rules, checksum.
#include <cstdint>
#include <optional>
#include <string>

#include "g2t/schema/library.hpp"
#include "h5_reader.hpp"
#include "h5_writer.hpp"

namespace g2t::schema::detail {

/// 64-bit hash of every stored value of `t` but the checksum itself (fields in a fixed order, as integers).
uint64_t footprintChecksum(const FootprintTable& t);
void writeFootprints(const h5::Writer& w, const h5::Node& root, const FootprintTable& t);
/// The group when present (and `load`); checks shapes, types and the checksum.
std::optional<FootprintTable> readFootprints(const h5::Reader& r, const h5::Node& root, bool load);
/// Structure: offsets start at 0, never decrease and end at the array sizes, one footprint per kept
/// primitive and per (heading, alpha), block runs inside the runs, boxes ordered; throws via `fail`.
void checkFootprints(const Library& lib, const FootprintTable& t, const std::string& file);

}  // namespace g2t::schema::detail
