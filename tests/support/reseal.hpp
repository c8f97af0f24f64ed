#pragma once
// Test helper: rewrites the 512-byte seal of a library file after a test edited its HDF5 bytes in place, so
// that the edit reaches the checks behind the seal. Written from the layout in schema/README.md ("The
// seal"), apart from the writer's code, so a writer that drifts from the document fails the tests.
// Aborts (throws std::runtime_error) on I/O errors. Needs zlib.

#include <zlib.h>

#include <cstdio>
#include <fstream>
#include <iterator>
#include <stdexcept>
#include <string>

namespace g2t::test {

inline void resealLibrary(const std::string& path) {
  std::string bytes;
  {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw std::runtime_error("resealLibrary: cannot read " + path);
    bytes.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  }
  if (bytes.size() < 512) throw std::runtime_error("resealLibrary: " + path + " is shorter than a seal");
  const uLong crc = crc32(0L, reinterpret_cast<const Bytef*>(bytes.data() + 512), static_cast<uInt>(bytes.size() - 512));
  char header[512] = {};
  std::snprintf(header, sizeof header, "g2t-library-seal 1\ncrc32 0x%08lx\nhdf5-bytes %zu\n", crc, bytes.size() - 512);
  bytes.replace(0, 512, header, 512);
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  if (!out.flush()) throw std::runtime_error("resealLibrary: cannot write " + path);
}

}  // namespace g2t::test
