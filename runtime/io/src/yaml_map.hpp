#pragma once
/// @file yaml_map.hpp
/// (private) Strict, typed access to one YAML mapping of an input file. Every failure throws InputError
/// "<file>: key '<a.b>' (line N): <problem>", so that typos and wrong types are reported, not ignored.

#include <yaml-cpp/yaml.h>

#include <initializer_list>
#include <string>
#include <vector>

namespace g2t::io::detail {

/// Largest map or scenario YAML file read (real ones are well below 1 KiB).
constexpr std::size_t kMaxYamlBytes = 1u << 20;

/// Parses a YAML file whose top level must be a mapping. Throws InputError for a missing or unreadable
/// file, a syntax error (with its line) or a top level that is not a mapping.
YAML::Node loadYamlFile(const std::string& path);

class YamlMap {
 public:
  /// `prefix` is the dotted key path of this mapping ("" for the top level), used in messages.
  YamlMap(YAML::Node node, std::string file, std::string prefix);

  /// Throws for a key not in `allowed` (a typo) or a key given twice.
  void allowOnly(std::initializer_list<const char*> allowed) const;

  bool has(const std::string& key) const;
  /// Required values; throw when missing, of the wrong type, or (numbers) not finite.
  double number(const std::string& key) const;
  long long integer(const std::string& key) const;
  std::string text(const std::string& key) const;
  /// A sequence of exactly `count` finite numbers.
  std::vector<double> numbers(const std::string& key, std::size_t count) const;
  YamlMap child(const std::string& key) const;

  [[noreturn]] void fail(const std::string& key, const std::string& problem) const;
  const std::string& file() const { return file_; }

 private:
  YAML::Node required(const std::string& key) const;
  std::string path(const std::string& key) const;

  YAML::Node node_;
  std::string file_;
  std::string prefix_;
};

}  // namespace g2t::io::detail
