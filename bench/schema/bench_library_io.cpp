// bench_library_io LIB.h5 OUT_DIR [REPS]: reads LIB once, then writes it REPS times to OUT_DIR/copy.h5
// (schema::writeLibrary) and reads that copy REPS times (schema::readLibrary, the planner's options), printing
// per call the CPU time of this process (user + sys, getrusage) and the wall time, and the file's size.
// Quote the CPU times (the machine is shared); the old and new writer are compared by building this program
// at both commits and running them alternately in one job (bench/README.md).
#include <sys/resource.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <string>

#include "g2t/schema/library_io.hpp"

namespace {

double cpuSeconds() {
  rusage u {};
  ::getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_utime.tv_sec + u.ru_stime.tv_sec) +
         1e-6 * static_cast<double>(u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}

double wallSeconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

template <typename F>
void timed(const char* what, int rep, F f) {
  const double c0 = cpuSeconds(), w0 = wallSeconds();
  f();
  std::printf("%s %d: cpu %.3f s, wall %.3f s\n", what, rep, cpuSeconds() - c0, wallSeconds() - w0);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 3 || argc > 4) {
    std::fprintf(stderr, "usage: bench_library_io LIB.h5 OUT_DIR [REPS]\n");
    return 64;
  }
  const int reps = argc == 4 ? std::atoi(argv[3]) : 3;
  if (reps < 1) {
    std::fprintf(stderr, "bench_library_io: REPS must be a positive integer, got '%s'\n", argv[3]);
    return 64;
  }
  try {
    const std::string out = (std::filesystem::path(argv[2]) / "copy.h5").string();
    g2t::schema::Library lib;
    timed("read input", 0, [&] { lib = g2t::schema::readLibrary(argv[1]); });
    for (int i = 0; i < reps; ++i) timed("write", i, [&] { g2t::schema::writeLibrary(lib, out); });
    std::printf("size %ju bytes\n", static_cast<std::uintmax_t>(std::filesystem::file_size(out)));
    for (int i = 0; i < reps; ++i) {
      timed("read", i, [&] { (void)g2t::schema::readLibrary(out, g2t::schema::ReadOptions::runtime()); });
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_library_io: %s\n", e.what());
    return 1;
  }
  return 0;
}
