// libFuzzer: the library loader on arbitrary HDF5 bytes (schema::readLibraryImage, HDF5's core driver),
// then the planner's rule set. Any outcome but a FormatError/invalid_argument or a valid library is a bug.
#include <cstddef>
#include <cstdint>
#include <stdexcept>

#include "g2t/schema/library_io.hpp"
#include "g2t/schema/validate.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, std::size_t size) {
  try {
    const g2t::schema::Library lib = g2t::schema::readLibraryImage(data, size, "<fuzz>");
    g2t::schema::validateForPlanning(lib, "<fuzz>");
  } catch (const g2t::schema::FormatError&) {
  }
  return 0;
}
