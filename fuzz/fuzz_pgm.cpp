// libFuzzer: the PGM reader (P5 8/16-bit, P2) on arbitrary bytes.
#include <cstddef>
#include <cstdint>
#include <string>

#include "g2t/io/errors.hpp"
#include "g2t/io/pgm.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, std::size_t size) {
  try {
    // A small pixel limit keeps each input fast; the limit check itself is part of what is fuzzed.
    (void)g2t::io::parsePgm(std::string(reinterpret_cast<const char*>(data), size), "<fuzz>", 1 << 16);
  } catch (const g2t::io::InputError&) {
  }
  return 0;
}
