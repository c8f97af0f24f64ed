// Loads a library given on the command line with the installed runtime and prints its primitive count.
#include <cstdio>

#include "g2t/runtime/library_loader.hpp"
#include "g2t/runtime/planner.hpp"

int main(int argc, char** argv) {
  if (argc != 2) return 2;
  try {
    const g2t::schema::Library lib = g2t::runtime::loadLibrary(argv[1]);
    g2t::runtime::Planner planner(lib);
    std::printf("primitives %zu\n", lib.primitives.size());
  } catch (const std::exception& e) {
    std::printf("error: %s\n", e.what());
    return 1;
  }
  return 0;
}
