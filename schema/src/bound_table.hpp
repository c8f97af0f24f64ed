#pragma once
// Internal: the optional /bounds group (schema/README.md): write, read, consistency rules, checksum.
#include <cstdint>
#include <optional>
#include <string>

#include "g2t/schema/library.hpp"
#include "h5_reader.hpp"
#include "h5_writer.hpp"

namespace g2t::schema::detail {

/// 64-bit hash of every stored value of `t` but the checksum itself (floats by their bits).
uint64_t boundChecksum(const BoundTable& t);
void writeBounds(const h5::Writer& w, const h5::Node& root, const BoundTable& t);
/// The group when present (and `load`); checks shapes, types and the checksum.
std::optional<BoundTable> readBounds(const h5::Reader& r, const h5::Node& root, const LatticeInfo& l, bool load);
/// Sizes against the lattice, version >= 1, heading rate finite and >= 0, no NaN or negative value;
/// throws FormatError naming the object.
void checkBounds(const Library& lib, const BoundTable& t, const std::string& file);

}  // namespace g2t::schema::detail
