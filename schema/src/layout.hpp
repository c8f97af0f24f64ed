#pragma once
// Internal: names and enumerations of the file layout shared by writer and reader (schema/README.md).

#include <cstdint>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "h5_handles.hpp"

namespace g2t::schema::layout {

inline constexpr const char* kFormatTag = "g2t-primitive-library";
inline constexpr const char* kStateColumns = "x3 y3 theta3 beta3 beta2 alpha omega";
inline constexpr const char* kStateUnits = "m m rad rad rad rad rad/m";

/// HDF5 file-format bounds of the writer: the 1.8 format (superblock version 2, version-2 object headers,
/// a checksum on every metadata block), so that HDF5 itself refuses damaged metadata (schema/README.md).
inline constexpr H5F_libver_t kLibverLow = H5F_LIBVER_V18;
inline constexpr H5F_libver_t kLibverHigh = H5F_LIBVER_V18;

/// Requires `head`, the first bytes of the HDF5 part of a library file (after the seal), to be an HDF5
/// signature followed by a superblock of version 2 or later (checksummed metadata); the old format
/// (superblock 0 or 1, unchecksummed object headers) is refused before HDF5 parses it. FormatError naming
/// `name` otherwise.
void requireChecksummedFormat(std::string_view head, const std::string& name);

/// (name, value) members of the HDF5 enum types.
std::vector<std::pair<const char*, int8_t>> directionMembers();
std::vector<std::pair<const char*, int8_t>> statusMembers();

/// An int8-based HDF5 enum type with the given members; invalid handle on failure.
h5::Datatype enumType(const std::vector<std::pair<const char*, int8_t>>& members);

}  // namespace g2t::schema::layout
