// libFuzzer: the scenario loader (io::loadScenario) on arbitrary YAML; "m.yaml" exists next to it.
#include <cstddef>
#include <cstdint>

#include "fuzz_support.hpp"
#include "g2t/io/errors.hpp"
#include "g2t/io/scenario_loader.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, std::size_t size) {
  static const bool ready = [] {
    g2t::fuzz::put("m.yaml", "image: m.pgm\nresolution: 0.1\norigin: [0, 0, 0]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.2\n");
    return true;
  }();
  (void)ready;
  try {
    (void)g2t::io::loadScenario(g2t::fuzz::put("s.scenario.yaml", data, size));
  } catch (const g2t::io::InputError&) {
  }
  return 0;
}
