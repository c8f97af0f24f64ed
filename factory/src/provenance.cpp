// Build-environment facts for the provenance group. See provenance.hpp.
#include "g2t/factory/provenance.hpp"

#include <IpoptConfig.h>
#include <hdf5.h>
#include <openssl/evp.h>
#include <unistd.h>

#include <Eigen/Core>
#include <ctime>
#include <oneapi/tbb/version.h>
#include <stdexcept>

#ifndef G2T_GIT_DESCRIBE
#define G2T_GIT_DESCRIBE "unknown"
#endif

namespace g2t::factory {

std::string sha256Hex(const std::string& data) {
  unsigned char digest[EVP_MAX_MD_SIZE];
  unsigned int len = 0;
  if (EVP_Digest(data.data(), data.size(), digest, &len, EVP_sha256(), nullptr) != 1) {
    throw std::runtime_error("SHA-256 failed");
  }
  static const char* hex = "0123456789abcdef";
  std::string out;
  for (unsigned int i = 0; i < len; ++i) {
    out += hex[digest[i] >> 4];
    out += hex[digest[i] & 15];
  }
  return out;
}

std::string utcNowIso8601() {
  const std::time_t now = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&now, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

std::string hostName() {
  char buf[256] = {0};
  if (gethostname(buf, sizeof buf - 1) != 0) return "unknown";
  return buf;
}

std::string factoryVersion() { return G2T_GIT_DESCRIBE; }
std::string ipoptVersion() { return IPOPT_VERSION; }
std::string eigenVersion() {
  return std::to_string(EIGEN_WORLD_VERSION) + "." + std::to_string(EIGEN_MAJOR_VERSION) + "." + std::to_string(EIGEN_MINOR_VERSION);
}
std::string tbbVersion() { return TBB_VERSION_STRING; }
std::string hdf5Version() {
  unsigned maj = 0, min = 0, rel = 0;
  H5get_libversion(&maj, &min, &rel);
  return std::to_string(maj) + "." + std::to_string(min) + "." + std::to_string(rel);
}

}  // namespace g2t::factory
