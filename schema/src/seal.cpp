// The library seal: see seal.hpp.
#include "seal.hpp"

#include <fcntl.h>
#include <unistd.h>
#include <zlib.h>

#include <algorithm>
#include <cerrno>
#include <cinttypes>
#include <cstdio>
#include <cstring>
#include <vector>

#include "g2t/schema/format_error.hpp"

namespace g2t::schema::detail {
namespace {

constexpr const char* kObject = "/(seal)";
constexpr const char* kMagic = "g2t-library-seal 1\n";
constexpr std::size_t kHeadBytes = 16;

std::uint32_t crcUpdate(std::uint32_t crc, const char* p, std::size_t n) {
  uLong c = crc;
  while (n > 0) {  // zlib takes uInt lengths
    const uInt step = static_cast<uInt>(n < (1u << 30) ? n : (1u << 30));
    c = crc32(c, reinterpret_cast<const Bytef*>(p), step);
    p += step;
    n -= step;
  }
  return static_cast<std::uint32_t>(c);
}

std::string hex(std::uint32_t v) {
  char b[16];
  std::snprintf(b, sizeof b, "0x%08" PRIx32, v);
  return b;
}

/// The seal's field lines, exactly as written (and required on reading).
std::string fieldsText(std::uint32_t crc, unsigned long long length) {
  char b[96];
  std::snprintf(b, sizeof b, "crc32 %s\nhdf5-bytes %llu\n", hex(crc).c_str(), length);
  return b;
}

struct Seal {
  std::uint32_t crc = 0;
  std::uint64_t length = 0;
};

/// Parses the 512 header bytes exactly as sealFor() writes them; anything else is refused.
Seal parse(const char* h, const std::string& name) {
  const std::size_t magic = std::strlen(kMagic);
  if (std::memcmp(h, kMagic, magic) != 0) {
    throw FormatError(name, kObject,
                      "no g2t library seal in the first 512 bytes: not a library written by lattice-factory "
                      "(files from before the seal must be rebuilt), or its first bytes are damaged");
  }
  Seal s;
  int used = 0;
  unsigned long long length = 0;
  unsigned crc = 0;
  const std::string fields(h + magic, kSealBytes - magic);
  if (std::sscanf(fields.c_str(), "crc32 0x%8x\nhdf5-bytes %20llu\n%n", &crc, &length, &used) != 2 || used <= 0) {
    throw FormatError(name, kObject, "damaged seal header (expected crc32 and hdf5-bytes lines)");
  }
  s.crc = crc;
  s.length = length;
  const std::string canonical = fieldsText(s.crc, length);
  if (fields.compare(0, canonical.size(), canonical) != 0 ||
      fields.find_first_not_of('\0', canonical.size()) != std::string::npos) {
    throw FormatError(name, kObject, "damaged seal header (not in the form the writer gives)");
  }
  return s;
}

void compare(const Seal& s, std::uint64_t length, std::uint32_t crc, const std::string& name) {
  if (length != s.length) {
    throw FormatError(name, kObject, "the file holds " + std::to_string(length) + " bytes after its seal, the seal says " +
                                         std::to_string(s.length) + ": truncated or extended");
  }
  if (crc != s.crc) {
    throw FormatError(name, kObject, "CRC-32 of the contents is " + hex(crc) + ", the seal says " + hex(s.crc) +
                                         ": the file is damaged");
  }
}

/// The 512-byte seal for contents of `length` bytes with CRC-32 `crc`.
std::string sealText(std::uint32_t crc, std::uint64_t length) {
  std::string seal = kMagic + fieldsText(crc, length);
  seal.resize(kSealBytes, '\0');
  return seal;
}

}  // namespace

std::string sealFor(std::string_view hdf5) { return sealText(crcUpdate(0, hdf5.data(), hdf5.size()), hdf5.size()); }

namespace {

struct Summed {
  std::uint32_t crc = 0;
  std::uint64_t length = 0;
  std::string head;  // the first kHeadBytes bytes after the seal (fewer in a shorter file)
};

/// CRC-32 and length of every byte of `fd` from offset 512 to its end, read in 1 MiB blocks.
Summed sumAfterSeal(int fd, const std::string& name) {
  Summed s;
  std::vector<char> buf(1 << 20);
  for (off_t at = static_cast<off_t>(kSealBytes);;) {
    const ssize_t got = ::pread(fd, buf.data(), buf.size(), at);
    if (got < 0) {
      if (errno == EINTR) continue;
      throw FormatError(name, "/", std::string("read error while summing the contents for the seal: ") + std::strerror(errno));
    }
    if (got == 0) break;
    const auto n = static_cast<std::size_t>(got);
    if (s.head.size() < kHeadBytes) s.head.append(buf.data(), std::min(n, kHeadBytes - s.head.size()));
    s.crc = crcUpdate(s.crc, buf.data(), n);
    s.length += n;
    at += got;
  }
  return s;
}

/// An open file descriptor, closed on scope exit.
struct Fd {
  int fd;
  ~Fd() {
    if (fd >= 0) ::close(fd);
  }
};

}  // namespace

std::string checkSealedFile(const std::string& path, std::uint64_t file_size) {
  if (file_size < kSealBytes) throw FormatError(path, kObject, "shorter than the 512-byte seal: not a library");
  const Fd f{::open(path.c_str(), O_RDONLY | O_CLOEXEC)};
  if (f.fd < 0) throw FormatError(path, "/", std::string("cannot open: ") + std::strerror(errno));
  char header[kSealBytes];
  if (::pread(f.fd, header, kSealBytes, 0) != static_cast<ssize_t>(kSealBytes)) {
    throw FormatError(path, kObject, "cannot read the seal");
  }
  const Seal s = parse(header, path);
  Summed sum = sumAfterSeal(f.fd, path);
  compare(s, sum.length, sum.crc, path);
  return std::move(sum.head);
}

std::string_view checkSealedImage(const void* bytes, std::size_t size, const std::string& name) {
  if (size < kSealBytes) throw FormatError(name, kObject, "shorter than the 512-byte seal: not a library");
  const char* p = static_cast<const char*>(bytes);
  const Seal s = parse(p, name);
  compare(s, size - kSealBytes, crcUpdate(0, p + kSealBytes, size - kSealBytes), name);
  return {p + kSealBytes, size - kSealBytes};
}

}  // namespace g2t::schema::detail
