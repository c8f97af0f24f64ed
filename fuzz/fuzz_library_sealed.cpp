// libFuzzer: what lies behind the library seal. The input is the HDF5 part of a library file; the target
// seals it (as a deliberately crafted file would be) and reads it with schema::readLibraryImage: HDF5, the
// layout checks, then the planner's rule set. Any outcome but a FormatError or a valid library is a bug.
// The seeds are libraries in HDF5's checksummed format (schema/README.md), so most mutations of metadata
// are refused by HDF5's checksums; old-format inputs are refused before HDF5 (fuzz/README.md).
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

#include "g2t/schema/library_io.hpp"
#include "g2t/schema/validate.hpp"
#include "seal.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, std::size_t size) {
  const std::string_view hdf5(reinterpret_cast<const char*>(data), size);
  std::string file = g2t::schema::detail::sealFor(hdf5);
  file.append(hdf5);
  try {
    const g2t::schema::Library lib = g2t::schema::readLibraryImage(file.data(), file.size(), "<fuzz>");
    g2t::schema::validateForPlanning(lib, "<fuzz>");
  } catch (const g2t::schema::FormatError&) {
  }
  return 0;
}
