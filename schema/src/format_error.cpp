// FormatError: "<file>: <object>: <problem>".
#include "g2t/schema/format_error.hpp"

#include <utility>

namespace g2t::schema {

FormatError::FormatError(std::string file, std::string object, std::string problem)
    : std::runtime_error((file.empty() ? std::string("<library>") : file) + ": " + (object.empty() ? "/" : object) +
                         ": " + problem),
      file_(std::move(file)),
      object_(std::move(object)),
      problem_(std::move(problem)) {}

}  // namespace g2t::schema
