/// @file yaml_map.cpp
/// Strict, typed access to YAML mappings with messages naming file, key and line.
#include "yaml_map.hpp"

#include <cmath>
#include <set>

#include "g2t/common/files.hpp"
#include "g2t/io/errors.hpp"

namespace g2t::io::detail {

namespace {
std::string lineOf(const YAML::Node& n) {
  const YAML::Mark m = n.Mark();
  return m.line >= 0 ? " (line " + std::to_string(m.line + 1) + ")" : std::string();
}
}  // namespace

YAML::Node loadYamlFile(const std::string& path) {
  std::string text;
  try {
    text = common::readFileCapped(path, kMaxYamlBytes, "YAML file");
  } catch (const common::FileError& e) {
    throw InputError(e.what());
  }
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw InputError(path + ": YAML syntax error at line " + std::to_string(e.mark.line + 1) + ": " + e.msg);
  }
  if (!root.IsMap()) throw InputError(path + ": the top level must be a mapping of keys to values");
  return root;
}

YamlMap::YamlMap(YAML::Node node, std::string file, std::string prefix)
    : node_(std::move(node)), file_(std::move(file)), prefix_(std::move(prefix)) {
  if (!node_.IsMap()) {
    throw InputError(file_ + ": " + (prefix_.empty() ? std::string("the top level") : "key '" + prefix_ + "'") +
                     lineOf(node_) + ": must be a mapping of keys to values");
  }
}

std::string YamlMap::path(const std::string& key) const { return prefix_.empty() ? key : prefix_ + "." + key; }

void YamlMap::fail(const std::string& key, const std::string& problem) const {
  const YAML::Node n = has(key) ? node_[key] : node_;
  throw InputError(file_ + ": key '" + path(key) + "'" + lineOf(n) + ": " + problem);
}

void YamlMap::allowOnly(std::initializer_list<const char*> allowed) const {
  const std::set<std::string> ok(allowed.begin(), allowed.end());
  std::set<std::string> seen;
  for (const auto& kv : node_) {
    if (!kv.first.IsScalar()) {
      throw InputError(file_ + ":" + lineOf(kv.first) + " keys must be plain names" +
                       (prefix_.empty() ? std::string() : " (inside '" + prefix_ + "')"));
    }
    const std::string key = kv.first.Scalar();
    if (!ok.count(key)) {
      std::string list;
      for (const char* a : allowed) list += (list.empty() ? "" : ", ") + std::string(a);
      throw InputError(file_ + ": unknown key '" + path(key) + "'" + lineOf(kv.first) + " (allowed here: " + list + ")");
    }
    if (!seen.insert(key).second) {
      throw InputError(file_ + ": key '" + path(key) + "'" + lineOf(kv.first) + " is given twice");
    }
  }
}

bool YamlMap::has(const std::string& key) const { return static_cast<bool>(node_[key]); }

YAML::Node YamlMap::required(const std::string& key) const {
  const YAML::Node n = node_[key];
  if (!n) throw InputError(file_ + ": missing required key '" + path(key) + "'");
  if (n.IsNull()) fail(key, "has no value");
  return n;
}

double YamlMap::number(const std::string& key) const {
  const YAML::Node n = required(key);
  double v = 0.0;
  if (!n.IsScalar() || !YAML::convert<double>::decode(n, v)) fail(key, "must be a number");
  if (!std::isfinite(v)) fail(key, "must be a finite number, got '" + n.Scalar() + "'");
  return v;
}

long long YamlMap::integer(const std::string& key) const {
  const YAML::Node n = required(key);
  long long v = 0;
  if (!n.IsScalar() || !YAML::convert<long long>::decode(n, v)) fail(key, "must be an integer");
  return v;
}

std::string YamlMap::text(const std::string& key) const {
  const YAML::Node n = required(key);
  if (!n.IsScalar()) fail(key, "must be a text value");
  return n.Scalar();
}

std::vector<double> YamlMap::numbers(const std::string& key, std::size_t count) const {
  const YAML::Node n = required(key);
  if (!n.IsSequence() || n.size() != count) {
    fail(key, "must be a list of " + std::to_string(count) + " numbers, e.g. [0.0, 0.0, 0.0]");
  }
  std::vector<double> out;
  for (std::size_t i = 0; i < count; ++i) {
    double v = 0.0;
    if (!n[i].IsScalar() || !YAML::convert<double>::decode(n[i], v) || !std::isfinite(v)) {
      fail(key, "element " + std::to_string(i) + " must be a finite number");
    }
    out.push_back(v);
  }
  return out;
}

YamlMap YamlMap::child(const std::string& key) const {
  const YAML::Node n = required(key);
  if (!n.IsMap()) fail(key, "must be a mapping, e.g. {x: 0, y: 0}");
  return YamlMap(n, file_, path(key));
}

}  // namespace g2t::io::detail
