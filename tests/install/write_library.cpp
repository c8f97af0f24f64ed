// Writes the tests' synthetic primitive library (tests/runtime/synthetic_library.hpp) with a heuristic
// look-up table to the HDF5 file argv[1], for the installed-consumer test (check_install.sh).
#include <cstdio>

#include "g2t/runtime/primitive_set.hpp"
#include "g2t/schema/library_io.hpp"
#include "heuristic_table.hpp"
#include "synthetic_library.hpp"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s OUT.h5\n", argv[0]);
    return 2;
  }
  try {
    g2t::schema::Library lib = g2t::runtime::synth::makeSyntheticLibrary();
    const g2t::runtime::PrimitiveSet set(lib);
    lib.heuristic = g2t::runtime::synth::buildHeuristicTable(set, 4, 16.0);
    g2t::schema::writeLibrary(lib, argv[1]);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "write_library: %s\n", e.what());
    return 1;
  }
  return 0;
}
