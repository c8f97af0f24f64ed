// Internal: see layout.hpp.
#include "layout.hpp"

#include <cstring>

#include "g2t/schema/format_error.hpp"
#include "g2t/schema/library.hpp"

namespace g2t::schema::layout {

std::vector<std::pair<const char*, int8_t>> directionMembers() {
  return {{"backward", static_cast<int8_t>(Direction::kBackward)}, {"forward", static_cast<int8_t>(Direction::kForward)}};
}

std::vector<std::pair<const char*, int8_t>> statusMembers() {
  std::vector<std::pair<const char*, int8_t>> m;
  for (OcpStatus s : {OcpStatus::kSolved, OcpStatus::kInfeasible, OcpStatus::kFailed, OcpStatus::kTimeout,
                      OcpStatus::kCrashed, OcpStatus::kRejected}) {
    m.emplace_back(toString(s), static_cast<int8_t>(s));
  }
  return m;
}

h5::Datatype enumType(const std::vector<std::pair<const char*, int8_t>>& members) {
  h5::Datatype t(H5Tenum_create(H5T_STD_I8LE));
  if (!t.valid()) return t;
  for (const auto& [name, value] : members) {
    if (H5Tenum_insert(t.get(), name, &value) < 0) return h5::Datatype();
  }
  return t;
}

void requireChecksummedFormat(std::string_view head, const std::string& name) {
  static const char kSignature[8] = {'\x89', 'H', 'D', 'F', '\r', '\n', '\x1a', '\n'};
  if (head.size() < sizeof kSignature + 1 || std::memcmp(head.data(), kSignature, sizeof kSignature) != 0) {
    throw FormatError(name, "/", "not an HDF5 file (no HDF5 signature after the 512-byte seal)");
  }
  const int version = static_cast<unsigned char>(head[sizeof kSignature]);
  if (version < 2) {
    throw FormatError(name, "/",
                      "HDF5 superblock version " + std::to_string(version) +
                          ": the old HDF5 file format without metadata checksums (libraries written before "
                          "2026-12-22); this reader accepts only the checksummed format (superblock version 2 or "
                          "later, schema/README.md): rebuild the library with this lattice-factory");
  }
}

}  // namespace g2t::schema::layout
