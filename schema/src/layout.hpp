#pragma once
// Internal: names and enumerations of the file layout shared by writer and reader (schema/README.md).

#include <cstdint>
#include <utility>
#include <vector>

#include "h5_handles.hpp"

namespace g2t::schema::layout {

inline constexpr const char* kFormatTag = "g2t-primitive-library";
inline constexpr const char* kStateColumns = "x3 y3 theta3 beta3 beta2 alpha omega";
inline constexpr const char* kStateUnits = "m m rad rad rad rad rad/m";

/// (name, value) members of the HDF5 enum types.
std::vector<std::pair<const char*, int8_t>> directionMembers();
std::vector<std::pair<const char*, int8_t>> statusMembers();

/// An int8-based HDF5 enum type with the given members; invalid handle on failure.
h5::Datatype enumType(const std::vector<std::pair<const char*, int8_t>>& members);

}  // namespace g2t::schema::layout
