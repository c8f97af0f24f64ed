#pragma once
/// @file provenance.hpp
/// Facts about the build environment recorded in every library: versions, host, UTC times, SHA-256.

#include <string>

namespace g2t::factory {

std::string sha256Hex(const std::string& data);
std::string utcNowIso8601();
std::string hostName();
std::string factoryVersion();  ///< git describe of the source tree at configure time
std::string ipoptVersion();
std::string eigenVersion();
std::string tbbVersion();
std::string hdf5Version();

}  // namespace g2t::factory
