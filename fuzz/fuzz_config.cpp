// libFuzzer: the factory config loader (factory::parseConfig: YAML, keys, types, ranges, the vehicle
// file it names; "v.yaml" is the paper truck next to it).
#include <cstddef>
#include <cstdint>
#include <string>

#include "fuzz_support.hpp"
#include "g2t/factory/config.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, std::size_t size) {
  static const std::string file = [] {
    g2t::fuzz::put("v.yaml", "name: t\ngeometry: {L1: 4.66, L2: 3.75, L3: 7.59, M1: 1.0}\n");
    return (g2t::fuzz::scratch() / "config.yaml").string();
  }();
  try {
    (void)g2t::factory::parseConfig(std::string(reinterpret_cast<const char*>(data), size), file);
  } catch (const g2t::factory::ConfigError&) {
  }
  return 0;
}
