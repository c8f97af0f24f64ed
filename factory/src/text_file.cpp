// Whole-file text I/O. See text_file.hpp.
#include "g2t/factory/text_file.hpp"

#include "g2t/common/files.hpp"
#include "g2t/factory/config.hpp"

namespace g2t::factory {

std::string readTextFile(const std::string& path, const std::string& what) {
  try {
    return common::readFileCapped(path, kMaxTextFileBytes, what + " file");
  } catch (const common::FileError& e) {
    const std::string msg = e.what();
    // FileError says "<what> file <path>: problem"; ConfigError prefixes the path itself.
    const auto colon = msg.find(path + ": ");
    throw ConfigError(path, "", colon == std::string::npos ? msg : what + " file: " + msg.substr(colon + path.size() + 2));
  }
}

void writeTextFileAtomically(const std::string& path, const std::string& text) { common::writeFileAtomically(path, text); }

}  // namespace g2t::factory
