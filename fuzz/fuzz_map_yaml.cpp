// libFuzzer: the ROS map_server YAML loader (io::loadMap) on arbitrary YAML; its image key may name the
// small valid image "m.pgm" that sits next to it.
#include <cstddef>
#include <cstdint>
#include <stdexcept>

#include "fuzz_support.hpp"
#include "g2t/io/errors.hpp"
#include "g2t/io/map_loader.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, std::size_t size) {
  static const bool ready = [] {
    g2t::fuzz::put("m.pgm", std::string("P5\n4 3\n255\n") + std::string(12, '\xff'));
    return true;
  }();
  (void)ready;
  try {
    (void)g2t::io::loadMap(g2t::fuzz::put("map.yaml", data, size));
  } catch (const g2t::io::InputError&) {
  }
  return 0;
}
