// libFuzzer: the library loader on arbitrary bytes as a file would hold them (schema::readLibraryImage):
// the seal check (schema/src/seal.hpp), then HDF5 and the layout checks, then the planner's rule set.
// Nearly every mutation is refused by the seal; fuzz_library_sealed fuzzes what lies behind it.
// Any outcome but a FormatError or a valid library is a bug.
#include <cstddef>
#include <cstdint>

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
